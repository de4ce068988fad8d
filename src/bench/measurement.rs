//! One particle count measured: the scene respaced to it, the GPU step timed (and profiled per
//! pass), the neighbour interactions counted, and optionally the CPU reference and the renderer
//! timed at the same count. A count the scene or the adapter refuses is skipped with the reason.

use super::cpu_reference::{ReferenceTimer, ReferenceTiming};
use super::gpu_step::{time_gpu_steps, GpuStepTiming, StepTimingPlan};
use super::render_fps::{time_frames, RenderTiming};
use crate::gpu::GpuContext;
use crate::reference::NeighbourList;
use crate::scene::Scene;
use crate::sim::World;
use anyhow::Result;
use serde::Serialize;

/// Relative margin inside h within which a pair counts as on the support's edge.
const SUPPORT_EDGE: f64 = 1e-6;

/// What to measure at each particle count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasurementPlan {
    pub step: StepTimingPlan,
    /// CPU reference steps to time; 0 leaves the reference out.
    pub reference_steps: u32,
    /// Renderer frames to time; 0 leaves the renderer out.
    pub render_frames: u32,
}

/// The memory the World's buffers take (its estimate, which is also what it checks against the
/// adapter's limits).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MemoryFigures {
    pub total_bytes: u64,
    /// The per-particle buffers alone.
    pub per_particle_buffer_bytes: u64,
    pub grid_bytes: u64,
    /// Everything, the grid included, divided by the particle count.
    pub bytes_per_particle: f64,
}

/// The CPU reference at the same count, and how the GPU compares.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReferenceComparison {
    pub timing: ReferenceTiming,
    pub particle_steps_per_second: f64,
    /// GPU particle-steps/s over the reference's: above 1 when the GPU path is faster.
    pub gpu_speedup: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Measurement {
    pub scene: String,
    pub requested_particles: usize,
    pub particles: u32,
    /// Ordered pairs (i, j ≠ i) closer than h in the spawned state, counted on the CPU: the pairs
    /// the density and forces passes each evaluate per step. Lattice pairs at exactly h (where
    /// every kernel is zero) are left out.
    pub neighbour_pairs: u64,
    pub neighbours_per_particle: f64,
    pub memory: MemoryFigures,
    pub gpu: GpuStepTiming,
    pub particle_steps_per_second: f64,
    pub neighbour_interactions_per_second: f64,
    pub reference: Option<ReferenceComparison>,
    pub render: Option<RenderTiming>,
}

/// A count that was not measured, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Skipped {
    pub requested_particles: usize,
    pub reason: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    /// Boxed: a measurement is far larger than a skip.
    Measured(Box<Measurement>),
    Skipped(Skipped),
}

impl Outcome {
    pub fn measured(&self) -> Option<&Measurement> {
        match self {
            Outcome::Measured(m) => Some(m),
            Outcome::Skipped(_) => None,
        }
    }

    pub fn requested_particles(&self) -> usize {
        match self {
            Outcome::Measured(m) => m.requested_particles,
            Outcome::Skipped(s) => s.requested_particles,
        }
    }
}

/// Measures `scene` respaced to about `requested` particles. Refusals by the scene (an impossible
/// count) or the adapter (buffers over its limits, out of memory) are `Outcome::Skipped`; a step
/// that faults while being timed is an error.
pub fn measure(ctx: &GpuContext, scene: &Scene, requested: usize, plan: &MeasurementPlan) -> Result<Outcome> {
    let skipped = |reason: String| Ok(Outcome::Skipped(Skipped { requested_particles: requested, reason }));
    let scene = match scene.with_particle_count(requested) {
        Ok(scene) => scene,
        Err(error) => return skipped(error.to_string()),
    };
    let mut world = match World::new(ctx, &scene) {
        Ok(world) => world,
        Err(error) => return skipped(error.to_string()),
    };
    let initial = scene.spawn();
    let particles = world.particle_count();
    // With h = 2 spacings, the initial lattice has pairs at exactly h, which rounding would put on
    // either side of it; a hair's shorter radius leaves them all out (their weight is zero anyway).
    let h = scene.smoothing_length() * (1.0 - SUPPORT_EDGE);
    let neighbour_pairs = NeighbourList::build(&initial.positions, h).pair_count() as u64;
    // The reference's steps run between the GPU's batches (the rest after them), so both see the
    // same stretch of a shared machine's load.
    let mut reference = (plan.reference_steps > 0).then(|| ReferenceTimer::new(&scene, &initial));
    let mut reference_step = || {
        if let Some(timer) = reference.as_mut().filter(|t| t.steps_taken() < plan.reference_steps) {
            timer.step();
        }
    };
    let gpu = time_gpu_steps(&mut world, &plan.step, &mut reference_step)?;
    for _ in 0..plan.reference_steps {
        reference_step();
    }
    let particle_steps_per_second = particles as f64 * 1e3 / gpu.ms_per_step;
    let reference = reference.map(|timer| {
        let timing = timer.timing();
        let reference_rate = particles as f64 * 1e3 / timing.ms_per_step;
        ReferenceComparison {
            timing,
            particle_steps_per_second: reference_rate,
            gpu_speedup: particle_steps_per_second / reference_rate,
        }
    });
    let render = (plan.render_frames > 0).then(|| time_frames(ctx, &scene, plan.render_frames)).transpose()?;
    let estimate = world.memory();
    Ok(Outcome::Measured(Box::new(Measurement {
        scene: scene.name.clone(),
        requested_particles: requested,
        particles,
        neighbour_pairs,
        neighbours_per_particle: neighbour_pairs as f64 / particles.max(1) as f64,
        memory: MemoryFigures {
            total_bytes: estimate.total_bytes,
            per_particle_buffer_bytes: estimate.per_particle_bytes,
            grid_bytes: estimate.grid_bytes,
            bytes_per_particle: estimate.total_bytes as f64 / particles.max(1) as f64,
        },
        particle_steps_per_second,
        neighbour_interactions_per_second: neighbour_pairs as f64 * 1e3 / gpu.ms_per_step,
        gpu,
        reference,
        render,
    })))
}
