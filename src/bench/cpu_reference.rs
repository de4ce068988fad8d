//! Wall-clock time of the f64 CPU reference's step (single-threaded, neighbour search included):
//! the baseline the GPU path has to beat at the same particle count.

use super::statistics::median;
use crate::reference::{ReferenceParams, ReferenceState};
use crate::scene::{InitialParticles, Scene};
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReferenceTiming {
    /// ms of each step, in the order they ran.
    pub step_ms: Vec<f64>,
    /// The median of `step_ms`.
    pub ms_per_step: f64,
}

/// Steps the reference `steps` times from `initial` (the scene's spawned particles) and times
/// each step on its own.
pub fn time_reference_steps(scene: &Scene, initial: &InitialParticles, steps: u32) -> ReferenceTiming {
    let params = ReferenceParams::from_scene(scene, scene.smoothing_length(), scene.particle_mass());
    let mut state = ReferenceState::new(initial.positions.clone(), initial.velocities.clone());
    let step_ms: Vec<f64> = (0..steps)
        .map(|_| {
            let started = Instant::now();
            state.step(&params);
            1e3 * started.elapsed().as_secs_f64()
        })
        .collect();
    ReferenceTiming { ms_per_step: median(&step_ms), step_ms }
}
