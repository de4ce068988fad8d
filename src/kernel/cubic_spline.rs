//! Cubic B-spline kernel (Monaghan & Lattanzio 1985) written with compact support h, q = r/h:
//! W = 8/(π h³) · { 6(q³ − q²) + 1 for q ≤ ½ ; 2(1 − q)³ for ½ < q ≤ 1 }.
//! Its own second derivative changes sign, so viscosity uses Brookshaw's Laplacian.

use super::{brookshaw_laplacian, SmoothingKernel};
use std::f64::consts::PI;

pub struct CubicSpline {
    h: f64,
    sigma: f64,
}

impl CubicSpline {
    pub fn new(h: f64) -> Self {
        Self { h, sigma: 8.0 / (PI * h.powi(3)) }
    }
}

impl SmoothingKernel for CubicSpline {
    fn h(&self) -> f64 {
        self.h
    }

    fn w(&self, r: f64) -> f64 {
        let q = r / self.h;
        if q >= 1.0 {
            0.0
        } else if q <= 0.5 {
            self.sigma * (6.0 * (q * q * q - q * q) + 1.0)
        } else {
            self.sigma * 2.0 * (1.0 - q).powi(3)
        }
    }

    fn dw(&self, r: f64) -> f64 {
        let q = r / self.h;
        let scale = self.sigma / self.h;
        if q >= 1.0 {
            0.0
        } else if q <= 0.5 {
            scale * 6.0 * (3.0 * q * q - 2.0 * q)
        } else {
            scale * -6.0 * (1.0 - q).powi(2)
        }
    }

    fn laplacian(&self, r: f64) -> f64 {
        if r >= self.h {
            return 0.0;
        }
        brookshaw_laplacian(self.dw(r), r, self.h)
    }
}
