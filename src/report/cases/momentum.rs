//! Momentum conservation: colliding blocks in a box periodic along every axis, with no gravity,
//! so no external force acts and Σ m v must keep its initial value.

use super::{draw, linear, metric, Case, Curve, Measurement, Plan};
use crate::report::plot::{Chart, Marker};
use crate::report::run::Run;
use crate::report::{Mode, RunRecord};
use crate::scene::Scene;
use anyhow::Result;
use std::path::{Path, PathBuf};

pub struct Momentum;

/// Samples per run.
const SAMPLES: usize = 10;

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
        "max over the run of |Σ m v(t) − Σ m v(0)| / Σ m |v(0)|, sampled at 10 times"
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
        let initial = start.momentum(mass);
        let scale = mass * start.velocity.iter().map(|v| v.length()).sum::<f64>();
        let mut drift = vec![(0.0, 0.0)];
        for k in 1..=SAMPLES {
            let t = scene.end_time * k as f64 / SAMPLES as f64;
            run.advance_to(t)?;
            drift.push((t, (run.snapshot().momentum(mass) - initial).length() / scale));
        }
        let error = drift.iter().map(|p| p.1).fold(0.0, f64::max);
        Ok(Measurement {
            error,
            metrics: vec![metric("momentum_drift", error)],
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
