//! Hydrostatic tank: after settling, the pressure below the surface against p = ρ0 g (H − y).

use super::{draw, finest_curves, linear, metric, series, Case, Measurement, Plan, Target};
use crate::report::analytic::hydrostatic_pressure;
use crate::report::metrics::{max_relative, relative_l2};
use crate::report::plot::{Chart, Marker};
use crate::report::run::Run;
use crate::report::{Mode, RunRecord};
use crate::scene::Scene;
use anyhow::Result;
use std::path::{Path, PathBuf};

pub struct Hydrostatic;

/// The free surface H: the top of the first block (the water is spawned at rest up to it).
fn surface(scene: &Scene) -> f64 {
    scene.fluid.blocks[0].shape.bounding_box().1.y
}

impl Case for Hydrostatic {
    fn id(&self) -> &'static str {
        "hydrostatic"
    }

    fn title(&self) -> &'static str {
        "Hydrostatic tank"
    }

    fn resolution_meaning(&self) -> &'static str {
        "particles per water depth H"
    }

    fn error_definition(&self) -> &'static str {
        "relative L2 error of the pressure against ρ0 g (H − y) at t = end_time, over the particles at \
         least h below the initial surface H (the kernel is truncated within h of the free surface)"
    }

    fn target(&self) -> Option<Target> {
        Some(Target { bound: 0.02, statement: "hydrostatic pressure L2 error ≤ 2% after settling" })
    }

    fn plan(&self, mode: Mode) -> Plan {
        match mode {
            Mode::Quick => Plan { resolutions: &[10, 16, 24], cfls: &[0.4] },
            // The static answer does not depend on the time step.
            Mode::Full => Plan { resolutions: &[20, 40, 80, 160], cfls: &[0.4] },
        }
    }

    fn length(&self, base: &Scene) -> f64 {
        surface(base) - base.domain.min.y
    }

    fn measure(&self, run: &mut Run) -> Result<Measurement> {
        let scene = run.scene().clone();
        run.advance_to(scene.end_time)?;
        let snapshot = run.snapshot();
        let (rho0, g, h) = (scene.fluid.rest_density, -scene.forces.gravity.y, scene.smoothing_length());
        let top = surface(&scene);
        let depth_scale = top - scene.domain.min.y;
        // (simulated, exact) pressures of the particles `indices`.
        let pressures = |indices: &[usize]| -> (Vec<f64>, Vec<f64>) {
            indices
                .iter()
                .map(|&i| (snapshot.pressure[i], hydrostatic_pressure(rho0, g, top, snapshot.position[i].y)))
                .unzip()
        };
        let below: Vec<usize> = (0..snapshot.position.len()).filter(|&i| top - snapshot.position[i].y >= h).collect();
        let (pressure, exact) = pressures(&below);
        let density_error =
            below.iter().map(|&i| (snapshot.density[i] / rho0 - 1.0).abs()).sum::<f64>() / below.len().max(1) as f64;
        let mass = scene.particle_mass();
        let total_mass = mass * snapshot.position.len() as f64;
        let kinetic = snapshot.kinetic_energy(mass) / (total_mass * g * depth_scale);
        let error = relative_l2(&pressure, &exact);
        // The same away from the walls (at least h from every wall face), where the walls'
        // equilibrium bias does not reach.
        let inner: Vec<usize> = below
            .iter()
            .copied()
            .filter(|&i| {
                let x = snapshot.position[i];
                (0..3).all(|k| {
                    scene.domain.periodic[k] || (x[k] - scene.domain.min[k] >= h && scene.domain.max[k] - x[k] >= h)
                })
            })
            .collect();
        let (inner_pressure, inner_exact) = pressures(&inner);
        let all: Vec<usize> = (0..snapshot.position.len()).collect();
        let (all_pressure, all_exact) = pressures(&all);
        // The first layer at each wall (within one spacing of it, h below the surface): the
        // relative error of its total pressure, the worst wall's.
        let spacing = scene.fluid.spacing;
        let walls = (0..3).filter(|&k| !scene.domain.periodic[k]).flat_map(|k| {
            let (low, high) = (scene.domain.min[k], scene.domain.max[k]);
            [(k, low, 1.0), (k, high, -1.0)]
        });
        let wall_layer = walls
            .filter_map(|(k, plane, side)| {
                let layer: Vec<usize> =
                    below.iter().copied().filter(|&i| (snapshot.position[i][k] - plane) * side < spacing).collect();
                let (pressure, exact) = pressures(&layer);
                let exact: f64 = exact.iter().sum();
                (exact > 0.0).then(|| (pressure.iter().sum::<f64>() / exact - 1.0).abs())
            })
            .fold(0.0, f64::max);
        let profile = (0..snapshot.position.len())
            .map(|i| ((top - snapshot.position[i].y) / depth_scale, snapshot.pressure[i] / (rho0 * g * depth_scale)))
            .collect();
        Ok(Measurement {
            error,
            metrics: vec![
                metric("pressure_l2", error),
                metric("pressure_max_rel", max_relative(&pressure, &exact)),
                metric("pressure_l2_interior", relative_l2(&inner_pressure, &inner_exact)),
                metric("pressure_l2_all", relative_l2(&all_pressure, &all_exact)),
                metric("wall_layer_error", wall_layer),
                metric("density_error_mean", density_error),
                metric("kinetic_residual", kinetic),
            ],
            curves: vec![super::Curve { name: "pressure".into(), points: profile }],
        })
    }

    fn plots(&self, finest: &[&RunRecord], dir: &Path) -> Result<Vec<PathBuf>> {
        let mut all = finest_curves(finest, "pressure", Marker::Points);
        all.push(series("ρ0 g (H − y)", vec![(0.0, 0.0), (1.0, 1.0)], Marker::Line));
        let chart = Chart {
            title: "Hydrostatic tank: pressure against depth after settling (finest runs)".into(),
            x: linear("depth below the surface (H − y) / H"),
            y: linear("pressure p / (ρ0 g H)"),
            series: all,
        };
        Ok(vec![draw(&chart, dir, "hydrostatic_pressure.png")?])
    }
}
