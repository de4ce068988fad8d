//! The window's particle count for the adapter it runs on, when `--particles` does not set one.
//!
//! Real time needs the steps of one wall second to cover one simulated second:
//! cost(N) / dt(N) ≤ STEP_SHARE, where cost is the wall time of a step and the rest of the frame
//! draws. A step is measured on the adapter at a probe count; cost is modelled as affine in N
//! (a fixed overhead plus a per-particle part, fitted through two probes, or proportional through
//! one), and dt scales with the spacing, dt(N) = dt_p (N_p / N)^(1/3), up to time.dt_max. The
//! count is the largest in [MIN_PARTICLES, MAX_PARTICLES] that runs in real time with one step
//! under half a frame of the adapter's frame rate (`FrameRate`: 60 fps on a GPU, 20 on a CPU
//! adapter such as lavapipe, where 60 would leave no count that shows a flow); where none does,
//! the count that comes closest to real time. Probes follow the prediction (a GPU that scales up is
//! measured near the count it will run), so the model is only trusted near a measurement.

use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::World;
use anyhow::Result;
use std::time::Instant;

/// Fewest particles the window picks: below this a scene no longer shows its flow.
pub const MIN_PARTICLES: usize = 1_000;
/// Most particles the window picks on its own (`--particles` can ask for more).
pub const MAX_PARTICLES: usize = 2_000_000;
/// Share of wall time the steps may take in real time; drawing and the rest of the frame get
/// the remainder.
pub const STEP_SHARE: f64 = 0.6;
/// The frame rate the window's count is picked to keep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameRate(pub f64);

impl FrameRate {
    /// On a GPU.
    pub const GPU: FrameRate = FrameRate(60.0);
    /// On a CPU adapter (lavapipe, WARP).
    pub const CPU: FrameRate = FrameRate(20.0);

    /// The rate for an adapter of `device_type`.
    pub fn for_adapter(device_type: wgpu::DeviceType) -> Self {
        if device_type == wgpu::DeviceType::Cpu {
            Self::CPU
        } else {
            Self::GPU
        }
    }

    /// Longest single step that leaves a frame room to be drawn: half of it (s).
    pub fn max_step_seconds(self) -> f64 {
        0.5 / self.0
    }
}
/// Most probes before the choice is final.
const MAX_PROBES: usize = 4;
/// Untimed and timed steps of a probe.
const WARMUP_STEPS: u32 = 3;
const TIMED_STEPS: u32 = 10;

/// One measurement: a step's wall time and the time step the scene takes at a particle count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCost {
    pub particles: usize,
    pub seconds_per_step: f64,
    pub dt: f64,
}

/// The chosen count and what it is expected to give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    pub particles: usize,
    /// Predicted wall time of one step (s).
    pub step_seconds: f64,
    /// Predicted time step (s).
    pub dt: f64,
    /// Predicted simulated seconds per wall second, at most 1.
    pub speed: f64,
    /// The frame rate it was picked to keep.
    pub rate: FrameRate,
}

impl Choice {
    /// One line for the terminal: what was chosen and why. The speed is what the steps allow;
    /// drawing takes its share of each frame on top (the title shows the speed reached).
    pub fn describe(&self) -> String {
        let pace = if self.speed >= 1.0 {
            "so the steps keep up with real time".to_string()
        } else {
            format!(
                "so the steps allow at most {:.2}x real time, the most this solver gets here (real time needs a \
                 step under {:.2e} s)",
                self.speed,
                STEP_SHARE * self.dt
            )
        };
        format!(
            "chosen for this adapter: a step takes about {:.1} ms at dt = {:.2e} s, {pace}; the window keeps \
             >= {} fps and --particles N overrides",
            1e3 * self.step_seconds,
            self.dt,
            self.rate.0
        )
    }
}

/// Predicts a step's cost and dt at `n` from the measurements (nearest two by count).
fn predict(measurements: &[StepCost], n: usize, dt_max: f64) -> (f64, f64) {
    let mut nearest: Vec<&StepCost> = measurements.iter().collect();
    nearest.sort_by(|a, b| distance(a.particles, n).total_cmp(&distance(b.particles, n)));
    let reference = nearest[0];
    let per_particle = match nearest.get(1) {
        Some(other) if other.particles != reference.particles => {
            let slope = (other.seconds_per_step - reference.seconds_per_step)
                / (other.particles as f64 - reference.particles as f64);
            slope.max(0.0)
        }
        _ => reference.seconds_per_step / reference.particles as f64,
    };
    // Extrapolated down to few particles, the line may reach zero; a step never costs less than
    // a twentieth of a measured one (its fixed overhead).
    let cost = (reference.seconds_per_step + per_particle * (n as f64 - reference.particles as f64))
        .max(reference.seconds_per_step * 0.05);
    let dt = (reference.dt * (reference.particles as f64 / n as f64).cbrt()).min(dt_max);
    (cost, dt)
}

/// Ratio distance between two counts.
fn distance(a: usize, b: usize) -> f64 {
    (a as f64 / b as f64).ln().abs()
}

/// The count to run at `rate`, from the measurements so far (see the module comment).
pub fn choose(measurements: &[StepCost], dt_max: f64, rate: FrameRate) -> Choice {
    let mut candidates = Vec::new();
    let mut n = MIN_PARTICLES as f64;
    while n <= MAX_PARTICLES as f64 {
        candidates.push(n.round() as usize);
        n *= 1.1;
    }
    let evaluate = |particles: usize| {
        let (step_seconds, dt) = predict(measurements, particles, dt_max);
        Choice { particles, step_seconds, dt, speed: (STEP_SHARE * dt / step_seconds).min(1.0), rate }
    };
    let choices: Vec<Choice> = candidates.into_iter().map(evaluate).collect();
    let fluent = |c: &&Choice| c.step_seconds <= rate.max_step_seconds();
    if let Some(largest) = choices.iter().filter(fluent).rfind(|c| c.speed >= 1.0) {
        return *largest;
    }
    // No count runs in real time: the fastest (`max_by` keeps the last, larger count on a tie).
    choices.iter().filter(fluent).max_by(|a, b| a.speed.total_cmp(&b.speed)).copied().unwrap_or(choices[0])
}

/// Measures a step of `scene` as it is on `ctx` (in a World of its own, so the one on display is
/// not stepped).
pub fn measure(ctx: &GpuContext, scene: &Scene) -> Result<StepCost> {
    let mut world = World::new(ctx, scene)?;
    world.step(WARMUP_STEPS);
    world.read_state();
    let started = Instant::now();
    world.step(TIMED_STEPS);
    let state = world.read_state();
    let seconds_per_step = started.elapsed().as_secs_f64() / TIMED_STEPS as f64;
    let dt = if state.last_step_dt > 0.0 { state.last_step_dt as f64 } else { scene.time.dt_max };
    Ok(StepCost { particles: world.particle_count() as usize, seconds_per_step, dt })
}

/// `scene` respaced to the count this adapter runs best, with the choice.
pub fn fit_to_adapter(ctx: &GpuContext, scene: &Scene) -> Result<(Scene, Choice)> {
    let start = scene.particle_count().clamp(MIN_PARTICLES, 16 * MIN_PARTICLES);
    let rate = FrameRate::for_adapter(ctx.adapter.get_info().device_type);
    let choice = search(start, scene.time.dt_max, rate, |n| measure(ctx, &scene.with_particle_count(n)?))?;
    Ok((scene.with_particle_count(choice.particles)?, choice))
}

/// Probes from `start` and then near each prediction, until the choice lies within a factor 2
/// of a measurement or the probes run out.
fn search(
    start: usize,
    dt_max: f64,
    rate: FrameRate,
    mut measure: impl FnMut(usize) -> Result<StepCost>,
) -> Result<Choice> {
    let mut probe = start;
    let mut measurements = Vec::new();
    loop {
        measurements.push(measure(probe)?);
        let choice = choose(&measurements, dt_max, rate);
        let nearest =
            measurements.iter().map(|m| distance(m.particles, choice.particles)).fold(f64::INFINITY, f64::min);
        if nearest < 2f64.ln() || measurements.len() == MAX_PROBES {
            return Ok(choice);
        }
        // A scaling-up GPU is approached in steps of at most 16x, where the model is still sound.
        probe = choice.particles.min(16 * probe);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What an adapter with this overhead and per-particle cost would measure at `n`, with the
    /// dam break's dt of 3.4e-4 s at 6 750 particles.
    fn measured(n: usize, overhead: f64, per_particle: f64) -> StepCost {
        let dt = 3.4e-4 * (6750.0 / n as f64).cbrt();
        StepCost { particles: n, seconds_per_step: overhead + per_particle * n as f64, dt }
    }

    #[test]
    fn a_slow_adapter_takes_the_fewest_particles_and_says_how_far_from_real_time() {
        // lavapipe-like: 5 ms overhead, 6 µs per particle.
        let slow = |n| measured(n, 5e-3, 6e-6);
        let choice = choose(&[slow(6750), slow(1000)], 2e-3, FrameRate::CPU);
        assert_eq!(choice.particles, MIN_PARTICLES);
        assert!(choice.speed < 0.1 && choice.speed > 0.01, "{choice:?}");
        assert!(choice.describe().contains("x real time, the most"), "{}", choice.describe());
    }

    #[test]
    fn a_fast_adapter_scales_up_to_the_largest_real_time_count() {
        // GPU-like: 50 µs overhead, 0.1 ns per particle.
        let fast = |n| measured(n, 5e-5, 1e-10);
        let choice = search(6750, 2e-3, FrameRate::GPU, |n| Ok(fast(n))).unwrap();
        assert!(choice.particles > 50_000, "{choice:?}");
        assert!(choice.step_seconds <= 0.5 / 60.0, "{choice:?}");
        assert_eq!(choice.speed, 1.0, "{choice:?}");
        // The true cost of the next candidate up would no longer be real time.
        let next = fast((choice.particles as f64 * 1.1) as usize);
        assert!(next.seconds_per_step / next.dt > 0.9 * STEP_SHARE, "{choice:?}: {next:?}");
        assert!(choice.describe().contains("keep up with real time") && choice.describe().contains(">= 60 fps"));
    }

    #[test]
    fn a_gpu_keeps_60_fps_where_a_cpu_adapter_keeps_20() {
        assert_eq!(FrameRate::for_adapter(wgpu::DeviceType::DiscreteGpu), FrameRate::GPU);
        assert_eq!(FrameRate::for_adapter(wgpu::DeviceType::Cpu), FrameRate::CPU);
        // Steps of 4 ms overhead plus 0.1 µs per particle at long time steps (0.2 s at 6 750
        // particles): in real time up to 25 ms a step, so the frame rate alone sets the count,
        // and 60 fps takes fewer.
        let overhead = |n| StepCost { particles: n, seconds_per_step: 4e-3 + 1e-7 * n as f64, dt: 0.2 };
        let gpu = search(6750, 0.2, FrameRate::GPU, |n| Ok(overhead(n))).unwrap();
        let cpu = search(6750, 0.2, FrameRate::CPU, |n| Ok(overhead(n))).unwrap();
        assert!(gpu.step_seconds <= 0.5 / 60.0 && cpu.step_seconds <= 0.5 / 20.0, "{gpu:?} {cpu:?}");
        assert!(gpu.particles < cpu.particles / 2, "{gpu:?} {cpu:?}");
    }

    #[test]
    fn the_count_stays_in_range_and_keeps_the_frame_rate() {
        let huge_gpu = |n| measured(n, 1e-5, 1e-13);
        let capped = search(6750, 2e-3, FrameRate::GPU, |n| Ok(huge_gpu(n))).unwrap().particles;
        assert!(capped <= MAX_PARTICLES && capped as f64 > MAX_PARTICLES as f64 / 1.1, "{capped}");
        // A step that never fits the frame: still the fewest particles, never fewer.
        let hopeless = |n| measured(n, 0.2, 1e-5);
        assert_eq!(search(6750, 2e-3, FrameRate::GPU, |n| Ok(hopeless(n))).unwrap().particles, MIN_PARTICLES);
    }
}
