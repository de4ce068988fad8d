//! Wendland C2 kernel in 3D with compact support h, q = r/h: W = 21/(2π h³) (1 − q)⁴ (1 + 4q).
//! Smooth, positive Fourier transform (no pairing instability); viscosity uses Brookshaw's Laplacian.

use super::{brookshaw_laplacian, SmoothingKernel};
use std::f64::consts::PI;

pub struct WendlandC2 {
    h: f64,
    sigma: f64,
}

impl WendlandC2 {
    pub fn new(h: f64) -> Self {
        Self { h, sigma: 21.0 / (2.0 * PI * h.powi(3)) }
    }
}

impl SmoothingKernel for WendlandC2 {
    fn h(&self) -> f64 {
        self.h
    }

    fn w(&self, r: f64) -> f64 {
        let q = r / self.h;
        if q >= 1.0 {
            return 0.0;
        }
        self.sigma * (1.0 - q).powi(4) * (1.0 + 4.0 * q)
    }

    fn dw(&self, r: f64) -> f64 {
        let q = r / self.h;
        if q >= 1.0 {
            return 0.0;
        }
        self.sigma / self.h * -20.0 * q * (1.0 - q).powi(3)
    }

    fn laplacian(&self, r: f64) -> f64 {
        if r >= self.h {
            return 0.0;
        }
        brookshaw_laplacian(self.dw(r), r, self.h)
    }
}
