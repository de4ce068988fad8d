//! The pressure solvers against each other (`cargo bench --bench solvers`): the same scene under
//! each solver, simulated for the same time as `tamshy run` would (frame by frame, the statistics
//! read once a frame), with what the comparison needs: steps and mean dt, iterations per step of
//! each solve, ms per step, wall seconds per simulated second and the largest density error of
//! the statistics rows. The runs are interleaved by the caller, so that a noisy machine's drift
//! falls on every solver alike.

use crate::bench::report::grouped;
use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::World;
use anyhow::{bail, Result};
use serde::Serialize;
use std::fmt::Write;
use std::time::Instant;

/// One solver's run.
#[derive(Clone, Debug, Serialize)]
pub struct SolverRun {
    pub scene: String,
    /// `solver.method`.
    pub solver: String,
    pub particles: u32,
    pub steps: u64,
    /// Simulated seconds.
    pub simulated: f64,
    pub wall_seconds: f64,
    /// Each solve's iterations per step (its loop's name and mean), none for SESPH and WCSPH.
    pub iterations: Vec<(String, f64)>,
    /// The largest max(ρ/ρ0 − 1) of the statistics rows.
    pub max_density_error: f64,
}

impl SolverRun {
    pub fn mean_dt(&self) -> f64 {
        self.simulated / self.steps.max(1) as f64
    }

    pub fn ms_per_step(&self) -> f64 {
        1e3 * self.wall_seconds / self.steps.max(1) as f64
    }

    pub fn wall_per_simulated(&self) -> f64 {
        self.wall_seconds / self.simulated.max(f64::MIN_POSITIVE)
    }
}

/// Simulates `scene` for `time` seconds; a run that stops on a fault is an error naming it.
pub fn run(ctx: &GpuContext, scene: &Scene, time: f64) -> Result<SolverRun> {
    let mut world = World::new(ctx, scene)?;
    let frames = (time / scene.time.frame_interval).ceil().max(1.0) as u64;
    let mut last = world.statistics();
    let mut max_density_error = last.density_error_max;
    let started = Instant::now();
    for frame in 1..=frames {
        world.advance_to((frame as f64 * scene.time.frame_interval).min(time));
        last = world.statistics();
        if let Some(fault) = last.fault {
            bail!("{}: {}", scene.name, world.fault_report(fault).stopped());
        }
        max_density_error = max_density_error.max(last.density_error_max);
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    let steps = last.steps.max(1);
    Ok(SolverRun {
        scene: scene.name.clone(),
        solver: scene.solver.method.name().to_owned(),
        particles: world.particle_count(),
        steps: last.steps,
        simulated: last.time,
        wall_seconds,
        iterations: last.solves.iter().map(|s| (s.name.clone(), s.total_iterations as f64 / steps as f64)).collect(),
        max_density_error,
    })
}

/// The runs as a Markdown table, each figure its own column.
pub fn markdown(runs: &[SolverRun]) -> String {
    let mut text = String::from(
        "| scene | solver | particles | steps | mean dt (s) | iterations per step | ms per step | wall s per simulated s | max density error |\n\
         |---|---|---:|---:|---:|---|---:|---:|---:|\n",
    );
    for run in runs {
        let iterations = if run.iterations.is_empty() {
            "–".to_owned()
        } else {
            run.iterations.iter().map(|(name, n)| format!("{n:.2} ({name})")).collect::<Vec<_>>().join(", ")
        };
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} | {:.2e} | {} | {:.1} | {:.1} | {:.1} % |",
            run.scene,
            run.solver.to_uppercase(),
            grouped(run.particles as u64),
            run.steps,
            run.mean_dt(),
            iterations,
            run.ms_per_step(),
            run.wall_per_simulated(),
            100.0 * run.max_density_error
        );
    }
    text
}
