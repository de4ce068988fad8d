//! `tamshy report`: error against run time on scenes with known answers. Each case of `cases`
//! runs for every solver at several resolutions (and, where the time step matters, several CFL
//! numbers); each run records its wall time, steps, particles and the case's error measures,
//! and `output` writes report.md, results.csv and the plots.

mod analytic;
mod cases;
pub mod metrics;
mod output;
mod plot;
mod refdata;
mod run;

pub use cases::{Curve, Measurement, Metric};
pub use output::write_report;

use crate::gpu::GpuContext;
use crate::scene::{Scene, SolverMethod};
use anyhow::Result;
use std::time::Instant;

/// Pixel size of every plot.
const PLOT_SIZE: (u32, u32) = (960, 640);

/// How much the report runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The resolutions that finish in minutes on a software rasteriser (lavapipe).
    Quick,
    /// Finer resolutions and more time-step factors, meant for a GPU.
    Full,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Quick => "quick",
            Mode::Full => "full",
        }
    }
}

/// One run: what was run, what it cost and what it measured.
pub struct RunRecord {
    pub case: &'static str,
    /// The pressure solver, at the case scene's sound speed (`SolverMethod::named`).
    pub solver: SolverMethod,
    pub resolution: u32,
    pub cfl: f64,
    pub scene: Scene,
    pub particles: u32,
    pub steps: u64,
    /// Wall time spent stepping (readbacks for measuring excluded).
    pub wall_seconds: f64,
    /// GPU time of one step from timestamp queries, where the adapter has them.
    pub gpu_step_seconds: Option<f64>,
    /// |M(end) − M(0)| / M(0) over the particles still finite and inside the box.
    pub mass_error: f64,
    /// The measurement, or why the run did not finish.
    pub outcome: Result<Measurement, String>,
}

impl RunRecord {
    /// The series label and the resolution, e.g. "wcsph CFL 0.4 n=16".
    pub fn label(&self) -> String {
        format!("{} n={}", self.series_label(), self.resolution)
    }

    /// The solver and CFL number: one line of an error-against-time plot.
    pub fn series_label(&self) -> String {
        format!("{} CFL {}", self.solver.name(), self.cfl)
    }

    pub fn error(&self) -> f64 {
        self.outcome.as_ref().map_or(f64::NAN, |m| m.error)
    }

    /// The value of the metric `name`; NaN when the run failed or has no such metric.
    pub fn metric(&self, name: &str) -> f64 {
        let metrics = self.outcome.as_ref().map(|m| m.metrics.as_slice()).unwrap_or_default();
        metrics.iter().find(|m| m.name == name).map_or(f64::NAN, |m| m.value)
    }
}

/// Everything one `tamshy report` ran.
pub struct Report {
    pub adapter: String,
    pub mode: Mode,
    pub records: Vec<RunRecord>,
    pub wall_seconds: f64,
}

/// The validation cases' ids, in report order (what `--case` filters on).
pub fn case_ids() -> Vec<&'static str> {
    cases::all().iter().map(|c| c.id()).collect()
}

/// Runs every case whose id contains `filter` (all when None), only `solver`'s runs when one is
/// named, calling `progress` after each run.
pub fn run_report(
    ctx: &GpuContext,
    mode: Mode,
    filter: Option<&str>,
    solver: Option<&str>,
    mut progress: impl FnMut(&RunRecord),
) -> Result<Report> {
    let start = Instant::now();
    let mut records = Vec::new();
    for case in cases::all().iter().filter(|c| filter.is_none_or(|f| c.id().contains(f))) {
        let runs = planned_runs(case.as_ref(), mode)?;
        for run in runs.into_iter().filter(|r| solver.is_none_or(|s| r.scene.solver.method.name() == s)) {
            let record = run_one(ctx, case.as_ref(), run.scene, run.resolution, run.cfl);
            progress(&record);
            records.push(record);
        }
    }
    Ok(Report { adapter: ctx.describe(), mode, records, wall_seconds: start.elapsed().as_secs_f64() })
}

/// One run a plan makes: its scene, resolution and CFL number.
struct PlannedRun {
    scene: Scene,
    resolution: u32,
    cfl: f64,
}

/// The runs of `case` in `mode`'s plan, in report order: each solver, each CFL number, each resolution.
fn planned_runs(case: &dyn cases::Case, mode: Mode) -> Result<Vec<PlannedRun>> {
    let base = cases::base_scene(case)?;
    let plan = case.plan(mode);
    let mut runs = Vec::new();
    for solver in SolverMethod::NAMES {
        for &cfl in plan.cfls {
            for &resolution in plan.resolutions {
                runs.push(PlannedRun {
                    scene: cases::scene_for(case, &base, resolution, solver, cfl)?,
                    resolution,
                    cfl,
                });
            }
        }
    }
    Ok(runs)
}

/// The scene of every run `mode`'s plan makes, each with its label (e.g. "poiseuille wcsph CFL
/// 0.4 n=16"): what `run_report` would run, for checks that need no GPU.
pub fn planned_scenes(mode: Mode) -> Result<Vec<(String, Scene)>> {
    let mut scenes = Vec::new();
    for case in cases::all() {
        for run in planned_runs(case.as_ref(), mode)? {
            let label =
                format!("{} {} CFL {} n={}", case.id(), run.scene.solver.method.name(), run.cfl, run.resolution);
            scenes.push((label, run.scene));
        }
    }
    Ok(scenes)
}

/// One run of the case `case_id` (its scene at `resolution` with the solver method named `solver`
/// and `cfl`), as the report would make it.
pub fn run_single(ctx: &GpuContext, case_id: &str, solver: &str, resolution: u32, cfl: f64) -> Result<RunRecord> {
    let cases = cases::all();
    let Some(case) = cases.iter().find(|c| c.id() == case_id) else {
        anyhow::bail!("no validation case named `{case_id}`");
    };
    let base = cases::base_scene(case.as_ref())?;
    let scene = cases::scene_for(case.as_ref(), &base, resolution, solver, cfl)?;
    Ok(run_one(ctx, case.as_ref(), scene, resolution, cfl))
}

fn run_one(ctx: &GpuContext, case: &dyn cases::Case, scene: Scene, resolution: u32, cfl: f64) -> RunRecord {
    let mut record = RunRecord {
        case: case.id(),
        solver: scene.solver.method,
        resolution,
        cfl,
        particles: scene.particle_count() as u32,
        scene,
        steps: 0,
        wall_seconds: 0.0,
        gpu_step_seconds: None,
        mass_error: f64::NAN,
        outcome: Err(String::new()),
    };
    let mut run = match run::Run::new(ctx, &record.scene) {
        Ok(run) => run,
        Err(e) => {
            record.outcome = Err(format!("{e:#}"));
            return record;
        }
    };
    record.outcome = case.measure(&mut run).map_err(|e| format!("{e:#}"));
    record.steps = run.steps();
    record.wall_seconds = run.wall_seconds();
    let end = run.snapshot();
    let domain = &record.scene.domain;
    record.mass_error = 1.0 - end.intact(domain.min, domain.max) as f64 / end.position.len().max(1) as f64;
    if record.outcome.is_ok() {
        record.gpu_step_seconds = median_gpu_step(&run.world);
    }
    record
}

/// The median of three profiled steps (they advance the state, so only after measuring).
fn median_gpu_step(world: &crate::sim::World) -> Option<f64> {
    let mut totals: Vec<f64> =
        (0..3).map(|_| world.profile_step().map(|t| t.total_seconds())).collect::<Option<_>>()?;
    totals.sort_by(f64::total_cmp);
    Some(totals[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_planned_run_has_a_valid_scene() {
        // Both plans, so a resolution the scene checks would refuse (too many cells, a period
        // under 2h) is caught here rather than on the GPU machine `--full` is meant for.
        for case in cases::all() {
            let base = cases::base_scene(case.as_ref()).unwrap_or_else(|e| panic!("{}: {e:#}", case.id()));
            for mode in [Mode::Quick, Mode::Full] {
                let plan = case.plan(mode);
                assert!(plan.resolutions.len() >= 3, "{}: at least three resolutions", case.id());
                for &n in plan.resolutions {
                    for solver in SolverMethod::NAMES {
                        let scene = cases::scene_for(case.as_ref(), &base, n, solver, plan.cfls[0])
                            .unwrap_or_else(|e| panic!("{} n = {n}: {e:#}", case.id()));
                        assert!((scene.fluid.spacing * n as f64 - case.length(&base)).abs() < 1e-12);
                    }
                }
            }
        }
    }

    #[test]
    fn solvers_share_the_scene_sound_speed() {
        let case = &cases::all()[0];
        let base = cases::base_scene(case.as_ref()).unwrap();
        let c0 = base.sound_speed();
        let sesph = cases::scene_for(case.as_ref(), &base, 10, "sesph", 0.4).unwrap();
        assert_eq!(sesph.solver.method, SolverMethod::Sesph { stiffness: c0 * c0 });
        assert!((sesph.sound_speed() - c0).abs() < 1e-12);
        let wcsph = cases::scene_for(case.as_ref(), &base, 10, "wcsph", 0.4).unwrap();
        assert_eq!(wcsph.solver.method, SolverMethod::Wcsph { sound_speed: c0 });
        assert!(cases::scene_for(case.as_ref(), &base, 10, "nothing", 0.4).is_err());
    }
}
