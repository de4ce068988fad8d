//! Smoothing kernels on the CPU, in f64: the reference the WGSL kernels in `shaders/kernels.wgsl`
//! are tested against. Every kernel here has compact support `h` (the support radius, which is also
//! the grid cell size), and provides three radial functions:
//! - `w(r)`: the density kernel W(r),
//! - `dw(r)`: dW/dr of the kernel used for the pressure gradient (∇W = dw(r) · r̂),
//! - `laplacian(r)`: the (positive) Laplacian-like weight used by the viscosity term (seed eq. 6).

mod cubic_spline;
mod muller;
mod wendland_c2;

pub use cubic_spline::CubicSpline;
pub use muller::Muller;
pub use wendland_c2::WendlandC2;

use serde::Deserialize;

/// The radial functions of one smoothing kernel with support radius `h()`.
pub trait SmoothingKernel: Send + Sync {
    fn h(&self) -> f64;
    /// W(r): zero for r ≥ h.
    fn w(&self, r: f64) -> f64;
    /// dW/dr of the gradient kernel: ∇_i W(x_i − x_j) = dw(r) (x_i − x_j) / r. Zero for r ≥ h.
    fn dw(&self, r: f64) -> f64;
    /// Viscosity weight standing in for ∇²W in seed eq. (6); non-negative, zero for r ≥ h.
    fn laplacian(&self, r: f64) -> f64;
}

/// The kernels a scene can choose; the names are the scene file's `solver.kernel` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// Müller et al. 2003: poly6 density, spiky gradient, viscosity-kernel Laplacian.
    Muller,
    /// Cubic B-spline (Monaghan & Lattanzio 1985) with compact support h.
    CubicSpline,
    /// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 normalisation) with compact support h.
    WendlandC2,
}

impl KernelKind {
    pub const ALL: [KernelKind; 3] = [KernelKind::Muller, KernelKind::CubicSpline, KernelKind::WendlandC2];

    pub fn name(self) -> &'static str {
        match self {
            KernelKind::Muller => "muller",
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::WendlandC2 => "wendland_c2",
        }
    }

    /// The kernel with support radius `h`.
    pub fn with_support(self, h: f64) -> Box<dyn SmoothingKernel> {
        match self {
            KernelKind::Muller => Box::new(Muller::new(h)),
            KernelKind::CubicSpline => Box::new(CubicSpline::new(h)),
            KernelKind::WendlandC2 => Box::new(WendlandC2::new(h)),
        }
    }
}

/// Brookshaw's (1985) Laplacian weight −2 (dW/dr) / r, the consistent SPH Laplacian for kernels
/// whose own second derivative changes sign (it is the weight of Morris et al. 1997's viscosity).
fn brookshaw_laplacian(dw: f64, r: f64, h: f64) -> f64 {
    // The r → 0 limit of −2 dW/dr / r is finite for both spline kernels; the floor avoids 0/0.
    let r = r.max(1e-6 * h);
    -2.0 * dw / r
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// ∫ W dV over the support, by the midpoint rule on shells.
    fn volume_integral(f: impl Fn(f64) -> f64, h: f64) -> f64 {
        let n = 20_000;
        let dr = h / n as f64;
        (0..n)
            .map(|k| {
                let r = (k as f64 + 0.5) * dr;
                4.0 * PI * r * r * f(r) * dr
            })
            .sum()
    }

    #[test]
    fn every_kernel_is_normalised() {
        for kind in KernelKind::ALL {
            let k = kind.with_support(0.1);
            let integral = volume_integral(|r| k.w(r), k.h());
            assert!((integral - 1.0).abs() < 1e-6, "{kind:?}: ∫W = {integral}");
        }
    }

    #[test]
    fn gradient_kernels_are_normalised() {
        // ∫ |∇W| r dV = 3 for any normalised kernel (integration by parts of ∫ r·∇W dV = −3).
        for kind in KernelKind::ALL {
            let k = kind.with_support(0.1);
            let integral = volume_integral(|r| -k.dw(r) * r, k.h());
            assert!((integral - 3.0).abs() < 1e-5, "{kind:?}: ∫ -W' r dV = {integral}");
        }
    }

    #[test]
    fn kernels_vanish_outside_support_and_are_non_negative() {
        for kind in KernelKind::ALL {
            let k = kind.with_support(0.2);
            for step in 0..=200 {
                let r = step as f64 * 0.2 / 100.0;
                assert!(k.w(r) >= 0.0 && k.laplacian(r) >= 0.0 && k.dw(r) <= 0.0, "{kind:?} at r={r}");
                if r >= 0.2 {
                    assert_eq!((k.w(r), k.dw(r), k.laplacian(r)), (0.0, 0.0, 0.0), "{kind:?} at r={r}");
                }
            }
        }
    }

    #[test]
    fn derivative_matches_finite_difference_for_spline_kernels() {
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            let k = kind.with_support(1.0);
            for step in 1..99 {
                let r = step as f64 / 100.0;
                let fd = (k.w(r + 1e-6) - k.w(r - 1e-6)) / 2e-6;
                assert!((fd - k.dw(r)).abs() < 1e-5 * (1.0 + fd.abs()), "{kind:?} r={r}");
            }
        }
    }
}
