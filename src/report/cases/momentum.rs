//! Momentum conservation: colliding blocks and a thrown body in a box periodic along every axis,
//! with no gravity, so no external force acts and Σ m v of the fluid plus every body's M (v + T)
//! (T the coupling's velocity in transit, src/boundary/solids/body.rs) must keep its initial value.

use super::{draw, linear, metric, Case, Curve, Measurement, Plan};
use crate::boundary::solids::BodyState;
use crate::report::plot::{Chart, Marker};
use crate::report::run::Run;
use crate::report::run::Snapshot;
use crate::report::{Mode, RunRecord};
use crate::scene::Scene;
use anyhow::Result;
use glam::DVec3;
use std::path::{Path, PathBuf};

pub struct Momentum;

/// Samples per run.
const SAMPLES: usize = 10;

/// Each solid's mass, 0 for one that is not a body.
fn body_masses(scene: &Scene) -> impl Iterator<Item = f64> + '_ {
    scene.solids.iter().map(|s| s.body.map_or(0.0, |b| b.mass))
}

/// The fluid's momentum in `snapshot` and that of `bodies`, read at the same time.
fn total_momentum(scene: &Scene, snapshot: &Snapshot, bodies: &[BodyState]) -> DVec3 {
    let held: DVec3 = body_masses(scene).zip(bodies).map(|(m, b)| b.momentum(m)).sum();
    snapshot.momentum(scene.particle_mass()) + held
}

impl Case for Momentum {
    fn id(&self) -> &'static str {
        "momentum"
    }

    fn title(&self) -> &'static str {
        "Momentum in a periodic box"
    }

    fn resolution_meaning(&self) -> &'static str {
        "particles per box width"
    }

    fn error_definition(&self) -> &'static str {
        "max over the run of |P(t) − P(0)| / (Σ m |v(0)| + Σ M |V(0)|), P = Σ m v + Σ M (V + T) of the fluid and \
         the bodies, sampled at 10 times"
    }

    fn target(&self) -> Option<super::Target> {
        None
    }

    fn plan(&self, mode: Mode) -> Plan {
        match mode {
            Mode::Quick => Plan { resolutions: &[12, 18, 24], cfls: &[0.4] },
            Mode::Full => Plan { resolutions: &[24, 48, 96], cfls: &[0.4] },
        }
    }

    fn length(&self, base: &Scene) -> f64 {
        base.domain.size().x
    }

    fn measure(&self, run: &mut Run) -> Result<Measurement> {
        let scene = run.scene().clone();
        let mass = scene.particle_mass();
        let start = run.snapshot();
        let bodies_start = run.world.read_bodies();
        let initial = total_momentum(&scene, &start, &bodies_start);
        let bodies_speed: f64 = body_masses(&scene).zip(&bodies_start).map(|(m, b)| m * b.velocity.length()).sum();
        let scale = mass * start.velocity.iter().map(|v| v.length()).sum::<f64>() + bodies_speed;
        let mut drift = vec![(0.0, 0.0)];
        let mut bodies_end = bodies_start.clone();
        for k in 1..=SAMPLES {
            let t = scene.end_time * k as f64 / SAMPLES as f64;
            run.advance_to(t)?;
            bodies_end = run.world.read_bodies();
            drift.push((t, (total_momentum(&scene, &run.snapshot(), &bodies_end) - initial).length() / scale));
        }
        let error = drift.iter().map(|p| p.1).fold(0.0, f64::max);
        // How much momentum the bodies traded with the fluid: the coupling had something to keep.
        let traded: DVec3 = body_masses(&scene)
            .zip(bodies_end.iter().zip(&bodies_start))
            .map(|(m, (now, then))| m * (now.velocity - then.velocity))
            .sum();
        Ok(Measurement {
            error,
            metrics: vec![metric("momentum_drift", error), metric("body_momentum_traded", traded.length() / scale)],
            curves: vec![Curve { name: "drift".into(), points: drift }],
        })
    }

    fn plots(&self, finest: &[&RunRecord], dir: &Path) -> Result<Vec<PathBuf>> {
        let lines = super::finest_curves(finest, "drift", Marker::LineAndPoints);
        let chart = Chart {
            title: "Periodic box without external force: momentum drift (finest runs)".into(),
            x: linear("t (s)"),
            y: linear("|ΔΣ m v| / Σ m |v(0)|"),
            series: lines,
        };
        Ok(vec![draw(&chart, dir, "momentum_drift.png")?])
    }
}
