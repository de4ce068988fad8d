//! Known answers: the hydrostatic pressure at rest and the start-up plane Poiseuille flow.

use std::f64::consts::PI;

/// p = ρ0 g (H − z) below a free surface at height H, 0 above it.
pub fn hydrostatic_pressure(rest_density: f64, gravity: f64, surface: f64, z: f64) -> f64 {
    rest_density * gravity * (surface - z).max(0.0)
}

/// Flow between walls at y = 0 and y = width, driven from rest by a body force along x
/// (Morris, Fox & Zhu 1997, eq. 21): the steady parabola less its Fourier modes decaying at
/// rates (2n + 1)² π² ν / width².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poiseuille {
    pub width: f64,
    pub viscosity: f64,
    pub force: f64,
}

/// Modes summed; the (2n + 1)⁻³ terms are below 1e-9 of the first beyond this.
const POISEUILLE_MODES: usize = 1000;

impl Poiseuille {
    /// v_x(y, t); `t = f64::INFINITY` gives the steady profile F y (L − y) / (2ν).
    pub fn velocity(&self, y: f64, t: f64) -> f64 {
        let (l, nu, f) = (self.width, self.viscosity, self.force);
        let steady = f / (2.0 * nu) * y * (l - y);
        if t.is_infinite() {
            return steady;
        }
        let transient: f64 = (0..POISEUILLE_MODES)
            .map(|n| {
                let k = (2 * n + 1) as f64;
                4.0 * f * l * l / (nu * PI.powi(3) * k.powi(3))
                    * (PI * k * y / l).sin()
                    * (-k * k * PI * PI * nu * t / (l * l)).exp()
            })
            .sum();
        steady - transient
    }

    /// The steady centre-line speed F L² / (8ν).
    pub fn peak_speed(&self) -> f64 {
        self.force * self.width * self.width / (8.0 * self.viscosity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::refdata::morris_poiseuille;

    #[test]
    fn the_series_reproduces_the_tabulated_start_up_flow() {
        let flow = Poiseuille { width: 1e-3, viscosity: 1e-6, force: 2e-4 };
        assert!((flow.peak_speed() - 2.5e-5).abs() < 1e-18);
        let table = morris_poiseuille();
        let (t, y, v) =
            (table.column("t_s").unwrap(), table.column("y_m").unwrap(), table.column("vx_poiseuille").unwrap());
        for k in 0..t.len() {
            let time = if t[k] >= 1e9 { f64::INFINITY } else { t[k] };
            let ours = flow.velocity(y[k], time);
            assert!(
                (ours - v[k]).abs() <= 1e-4 * flow.peak_speed(),
                "t = {}, y = {}: {ours:e} vs {:e}",
                t[k],
                y[k],
                v[k]
            );
        }
        // At rest at t = 0 and on the walls.
        assert!(flow.velocity(0.5e-3, 0.0).abs() < 1e-9 * flow.peak_speed());
        assert_eq!(flow.velocity(0.0, 0.3), 0.0);
    }

    #[test]
    fn hydrostatic_pressure_grows_with_depth_and_is_zero_above_the_surface() {
        assert_eq!(hydrostatic_pressure(1000.0, 10.0, 0.5, 0.25), 2500.0);
        assert_eq!(hydrostatic_pressure(1000.0, 10.0, 0.5, 0.7), 0.0);
    }
}
