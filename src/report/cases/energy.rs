//! Energy in a closed inviscid box: kinetic + gravitational + elastic energy of a collapsing
//! column, whose drift is what the integrator, the wall contacts and the pressure clamp add or
//! take away.

use super::{draw, linear, metric, Case, Curve, Measurement, Plan};
use crate::report::plot::{Chart, Marker};
use crate::report::run::{Run, Snapshot};
use crate::report::{Mode, RunRecord};
use crate::scene::{Scene, SolverMethod};
use anyhow::Result;
use std::path::{Path, PathBuf};

pub struct Energy;

/// Samples per run.
const SAMPLES: usize = 25;

/// The elastic energy per unit mass e(ρ) = ∫_ρ0^ρ p(ρ') / ρ'² dρ' of the equation of state; with
/// the pressure clamped at zero, e is zero below rest density.
pub fn elastic_energy(method: SolverMethod, clamped: bool, rest_density: f64, density: f64) -> f64 {
    if clamped && density <= rest_density {
        return 0.0;
    }
    let (rho0, rho) = (rest_density, density);
    let coefficient = method.pressure_coefficient(rho0);
    match method {
        SolverMethod::Sesph { .. } => coefficient * ((rho / rho0).ln() + rho0 / rho - 1.0),
        SolverMethod::Wcsph { .. } => {
            coefficient * ((rho.powi(6) - rho0.powi(6)) / (6.0 * rho0.powi(7)) + 1.0 / rho - 1.0 / rho0)
        }
        // Incompressible: the pressure is a constraint force, which stores no energy.
        SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => 0.0,
    }
}

/// Σ m |g| (y − y_min): the gravitational energy above the floor.
fn potential_energy(scene: &Scene, snapshot: &Snapshot, mass: f64) -> f64 {
    -mass * snapshot.position.iter().map(|x| scene.forces.gravity.dot(*x - scene.domain.min)).sum::<f64>()
}

/// Σ m (v²/2 + |g| (y − y_min) + e(ρ)/C): the pressure forces are the gradient calibration 1/C
/// times the gradient of Σ m e(ρ), so the energy they exchange is e/C.
fn total_energy(scene: &Scene, snapshot: &Snapshot, mass: f64) -> f64 {
    let elastic: f64 = snapshot
        .density
        .iter()
        .map(|&rho| {
            elastic_energy(scene.solver.method, scene.solver.clamp_negative_pressure, scene.fluid.rest_density, rho)
        })
        .sum();
    snapshot.kinetic_energy(mass)
        + potential_energy(scene, snapshot, mass)
        + mass * scene.gradient_calibration() * elastic
}

impl Case for Energy {
    fn id(&self) -> &'static str {
        "energy"
    }

    fn title(&self) -> &'static str {
        "Energy in a closed inviscid box"
    }

    fn resolution_meaning(&self) -> &'static str {
        "particles per column width"
    }

    fn error_definition(&self) -> &'static str {
        "max over the run of |E(t) − E(0)| / E_p(0), E = Σ m (v²/2 + g h + e(ρ)/C) with e the elastic \
         energy of the equation of state, 1/C the gradient calibration, and E_p(0) the initial potential energy above the floor; 25 samples"
    }

    fn target(&self) -> Option<super::Target> {
        None
    }

    fn plan(&self, mode: Mode) -> Plan {
        match mode {
            Mode::Quick => Plan { resolutions: &[8, 10, 12], cfls: &[0.2, 0.4] },
            Mode::Full => Plan { resolutions: &[16, 32, 64], cfls: &[0.1, 0.2, 0.4] },
        }
    }

    fn length(&self, base: &Scene) -> f64 {
        let (min, max) = base.fluid.blocks[0].shape.bounding_box();
        max.x - min.x
    }

    fn measure(&self, run: &mut Run) -> Result<Measurement> {
        let scene = run.scene().clone();
        let mass = scene.particle_mass();
        let start = run.snapshot();
        let initial = total_energy(&scene, &start, mass);
        let potential = potential_energy(&scene, &start, mass);
        let mut drift = vec![(0.0, 0.0)];
        for k in 1..=SAMPLES {
            let t = scene.end_time * k as f64 / SAMPLES as f64;
            run.advance_to(t)?;
            drift.push((t, (total_energy(&scene, &run.snapshot(), mass) - initial) / potential));
        }
        let error = drift.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
        let end = drift.last().map_or(f64::NAN, |p| p.1);
        Ok(Measurement {
            error,
            metrics: vec![metric("energy_drift_max", error), metric("energy_drift_end", end)],
            curves: vec![Curve { name: "drift".into(), points: drift }],
        })
    }

    fn plots(&self, finest: &[&RunRecord], dir: &Path) -> Result<Vec<PathBuf>> {
        let chart = Chart {
            title: "Closed inviscid box: energy drift (finest runs)".into(),
            x: linear("t (s)"),
            y: linear("(E(t) − E(0)) / E_p(0)"),
            series: super::finest_curves(finest, "drift", Marker::LineAndPoints),
        };
        Ok(vec![draw(&chart, dir, "energy_drift.png")?])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_energy_is_the_integral_of_p_over_rho_squared() {
        let rho0 = 1000.0;
        for law in [SolverMethod::Sesph { stiffness: 400.0 }, SolverMethod::Wcsph { sound_speed: 20.0 }] {
            let pressure = |rho: f64| match law {
                SolverMethod::Sesph { stiffness } => stiffness * (rho - rho0),
                SolverMethod::Wcsph { sound_speed } => {
                    rho0 * sound_speed * sound_speed / 7.0 * ((rho / rho0).powi(7) - 1.0)
                }
                SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => {
                    unreachable!("only the state equations are integrated")
                }
            };
            assert_eq!(elastic_energy(law, false, rho0, rho0), 0.0);
            for rho in [980.0, 1010.0, 1050.0] {
                let d = 1e-3;
                let slope =
                    (elastic_energy(law, false, rho0, rho + d) - elastic_energy(law, false, rho0, rho - d)) / (2.0 * d);
                let expected = pressure(rho) / (rho * rho);
                assert!(
                    (slope - expected).abs() < 1e-6 * expected.abs().max(1e-3),
                    "{law:?} at {rho}: {slope} vs {expected}"
                );
                assert!(elastic_energy(law, false, rho0, rho) > 0.0, "stored energy is positive off rest");
            }
            assert_eq!(elastic_energy(law, true, rho0, 980.0), 0.0, "no tension, no energy below rho0");
        }
    }
}
