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

/// The reference stepped from the scene's spawned particles, one timed step at a time, so that
/// its steps can be interleaved with the GPU's batches (a shared machine's load then falls on
/// both alike).
pub struct ReferenceTimer {
    params: ReferenceParams,
    state: ReferenceState,
    step_ms: Vec<f64>,
}

impl ReferenceTimer {
    pub fn new(scene: &Scene, initial: &InitialParticles) -> Self {
        let params = ReferenceParams::from_scene(scene, scene.smoothing_length(), scene.particle_mass());
        let state = ReferenceState::new(initial.positions.clone(), initial.velocities.clone());
        Self { params, state, step_ms: Vec::new() }
    }

    pub fn steps_taken(&self) -> u32 {
        self.step_ms.len() as u32
    }

    pub fn step(&mut self) {
        let started = Instant::now();
        self.state.step(&self.params);
        self.step_ms.push(1e3 * started.elapsed().as_secs_f64());
    }

    pub fn timing(self) -> ReferenceTiming {
        ReferenceTiming { ms_per_step: median(&self.step_ms), step_ms: self.step_ms }
    }
}
