//! Müller, Charypar & Gross 2003 ("Particle-based fluid simulation for interactive applications"):
//! poly6 for density, the spiky kernel's gradient for pressure (it does not vanish at r → 0, so
//! close pairs still repel), and the viscosity kernel's Laplacian 45/(π h⁶)(h − r).

use super::SmoothingKernel;
use std::f64::consts::PI;

pub struct Muller {
    h: f64,
    poly6: f64,
    spiky_gradient: f64,
}

impl Muller {
    pub fn new(h: f64) -> Self {
        Self { h, poly6: 315.0 / (64.0 * PI * h.powi(9)), spiky_gradient: -45.0 / (PI * h.powi(6)) }
    }
}

impl SmoothingKernel for Muller {
    fn h(&self) -> f64 {
        self.h
    }

    fn w(&self, r: f64) -> f64 {
        if r >= self.h {
            return 0.0;
        }
        let d = self.h * self.h - r * r;
        self.poly6 * d * d * d
    }

    fn dw(&self, r: f64) -> f64 {
        if r >= self.h {
            return 0.0;
        }
        let d = self.h - r;
        self.spiky_gradient * d * d
    }

    fn laplacian(&self, r: f64) -> f64 {
        if r >= self.h {
            return 0.0;
        }
        -self.spiky_gradient * (self.h - r)
    }
}
