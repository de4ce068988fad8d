//! Wall-clock time of the GPU step, and its per-pass GPU time.
//!
//! Warm-up steps first (the driver finishes compiling and allocating on the first dispatches),
//! then batches of steps, each recorded into one submission exactly as a run does and timed from
//! submit to completion; ms per step is the median over batches. The profiled steps that give the
//! per-pass times come last, so their pass boundaries do not touch the timed batches.

use super::statistics::median;
use crate::sim::{Fault, PassTimings, StageTime, World};
use anyhow::{bail, Result};
use serde::Serialize;
use std::time::Instant;

/// With no fixed batch size, a batch is sized to take about this long, so that the submit and
/// wait overhead stays small on a fast GPU while a slow adapter still gets several batches.
const BATCH_SECONDS: f64 = 0.5;
/// Most steps in one batch (one submission), as `World::advance_to` records at most.
const MAX_STEPS_PER_BATCH: u32 = 256;

/// Steps profiled per pass by default; the per-pass times are their medians.
pub const PROFILED_STEPS: u32 = 3;

/// How the step is timed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTimingPlan {
    pub warmup_steps: u32,
    /// Steps per timed batch; `None` sizes batches from the warm-up to take about `BATCH_SECONDS`.
    pub steps_per_batch: Option<u32>,
    pub batches: u32,
    /// Steps profiled with timestamps (the per-pass times are their medians); 0 for none.
    pub profiled_steps: u32,
}

/// What the timing found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GpuStepTiming {
    pub warmup_steps: u32,
    pub steps_per_batch: u32,
    /// ms per step of each batch, in the order they ran.
    pub batch_ms_per_step: Vec<f64>,
    /// The median of `batch_ms_per_step`.
    pub ms_per_step: f64,
    /// Median GPU time of each stage over the profiled steps; `None` without timestamp queries.
    pub passes: Option<PassTimings>,
    pub profiled_steps: u32,
}

/// Submits `steps` steps and waits for them; fails if they did not all advance time (a fault, or
/// a target time reached), since steps that do nothing would time as impossibly fast.
pub(crate) fn run_steps(world: &mut World, steps: u32) -> Result<f64> {
    let before = world.read_state().steps;
    let started = Instant::now();
    world.step(steps);
    let state = world.read_state();
    let seconds = started.elapsed().as_secs_f64();
    if state.steps != before + steps {
        let why = match Fault::decode(&state) {
            Some(fault) => world.fault_report(fault).to_string(),
            None => "the steps stopped advancing".to_string(),
        };
        bail!("the benchmark's steps did not all run ({} of {steps}): {why}", state.steps - before);
    }
    Ok(seconds)
}

/// Times `world`'s step as `plan` says, calling `after_batch` after each timed batch (outside
/// its timing). The world advances by every step taken.
pub fn time_gpu_steps(
    world: &mut World,
    plan: &StepTimingPlan,
    mut after_batch: impl FnMut(),
) -> Result<GpuStepTiming> {
    world.clear_target_time();
    let warmup: Vec<f64> = (0..plan.warmup_steps).map(|_| run_steps(world, 1)).collect::<Result<_>>()?;
    let steps_per_batch = plan.steps_per_batch.unwrap_or_else(|| {
        let step_seconds = median(&warmup);
        // Without a warm-up to go by, one step per batch is the safe guess.
        if step_seconds.is_finite() && step_seconds > 0.0 {
            (BATCH_SECONDS / step_seconds).ceil().clamp(1.0, MAX_STEPS_PER_BATCH as f64) as u32
        } else {
            1
        }
    });
    let batch_ms_per_step: Vec<f64> = (0..plan.batches)
        .map(|_| {
            let seconds = run_steps(world, steps_per_batch)?;
            after_batch();
            Ok(1e3 * seconds / steps_per_batch as f64)
        })
        .collect::<Result<_>>()?;
    let profiles: Vec<PassTimings> = (0..plan.profiled_steps).map_while(|_| world.profile_step()).collect();
    Ok(GpuStepTiming {
        warmup_steps: plan.warmup_steps,
        steps_per_batch,
        ms_per_step: median(&batch_ms_per_step),
        batch_ms_per_step,
        passes: median_passes(&profiles),
        profiled_steps: profiles.len() as u32,
    })
}

/// Each stage's median over several profiled steps (which all have the same stages).
fn median_passes(profiles: &[PassTimings]) -> Option<PassTimings> {
    let first = profiles.first()?;
    let stages = first
        .stages
        .iter()
        .enumerate()
        .map(|(index, stage)| {
            let samples: Vec<f64> = profiles.iter().map(|p| p.stages[index].seconds).collect();
            StageTime { stage: stage.stage.clone(), seconds: median(&samples) }
        })
        .collect();
    Some(PassTimings { stages })
}
