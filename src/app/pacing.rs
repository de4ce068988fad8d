//! Real-time pacing: simulated time follows wall time, with at most `max_substeps` steps per
//! frame and no more steps than leave the frame within FRAME_TIME (22 fps) at the measured costs.
//! A frame costs its steps plus the rest (drawing, presenting): the step's cost is measured on
//! its own when a scene opens (drawing excluded, see `sizing::measure`), the rest is tracked from
//! each frame's wall time minus its steps. When the machine cannot keep up, simulated time slows
//! down instead of the frame rate dropping: the UI stays responsive and the step never falls ever
//! further behind.

/// Frames longer than this (a stall, a drag of the window) advance the simulation by this much.
pub const MAX_FRAME_ADVANCE: f64 = 1.0 / 20.0;
/// Wall time a frame may take, its steps and its drawing together: 22 fps, a margin above the 20
/// the window keeps, so that the steps get what drawing leaves of it.
pub const FRAME_TIME: f64 = 1.0 / 22.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePlan {
    pub steps: u32,
    /// Simulated time the steps of this frame end at.
    pub target: f64,
    /// Simulated seconds per wall second this frame (1 in real time).
    pub speed: f64,
}

#[derive(Clone, Debug)]
pub struct Pacing {
    target: f64,
    pub max_substeps: u32,
    /// Wall seconds per step, measured without drawing (0 while unknown).
    step_cost: f64,
    /// Wall seconds of a frame besides its steps, a running average (0 before any frame).
    frame_overhead: f64,
}

impl Pacing {
    /// Pacing from `time` on, with a step measured to cost `step_cost` wall seconds (0: unknown,
    /// learnt from the frames).
    pub fn new(time: f64, max_substeps: u32, step_cost: f64) -> Self {
        Self { target: time, max_substeps: max_substeps.max(1), step_cost: step_cost.max(0.0), frame_overhead: 0.0 }
    }

    /// Records that a frame with `steps` steps took `wall_dt` seconds in all. The steps' share is
    /// the measured cost; what is left is the frame's overhead. A frame faster than its steps
    /// at that cost shows the steps are cheaper than measured.
    pub fn measure(&mut self, wall_dt: f64, steps: u32) {
        if steps == 0 || wall_dt.is_nan() || wall_dt <= 0.0 {
            return;
        }
        let per_step = wall_dt / steps as f64;
        if self.step_cost == 0.0 || per_step < self.step_cost {
            self.step_cost = per_step;
        }
        let overhead = (wall_dt - steps as f64 * self.step_cost).max(0.0);
        self.frame_overhead = 0.8 * self.frame_overhead + 0.2 * overhead;
    }

    /// Most steps this frame: the substep cap, lowered to what leaves the frame within
    /// FRAME_TIME, and at least one.
    fn step_limit(&self) -> f64 {
        let affordable = if self.step_cost > 0.0 {
            ((FRAME_TIME - self.frame_overhead) / self.step_cost).floor()
        } else {
            f64::INFINITY
        };
        affordable.min(self.max_substeps as f64).max(1.0)
    }

    pub fn target(&self) -> f64 {
        self.target
    }

    /// Restarts pacing at `time` (after a reset, a single step or a pause).
    pub fn restart(&mut self, time: f64) {
        self.target = time;
    }

    /// The steps of a frame that took `wall_dt` seconds, given the time step the controller is
    /// choosing now.
    pub fn plan(&mut self, wall_dt: f64, dt_estimate: f64) -> FramePlan {
        let wanted = wall_dt.clamp(0.0, MAX_FRAME_ADVANCE);
        if wanted <= 0.0 || dt_estimate.is_nan() || dt_estimate <= 0.0 {
            return FramePlan { steps: 0, target: self.target, speed: 0.0 };
        }
        let steps = (wanted / dt_estimate).ceil().min(self.step_limit());
        let advance = wanted.min(steps * dt_estimate);
        self.target += advance;
        FramePlan { steps: steps as u32, target: self.target, speed: advance / wall_dt.max(wanted) }
    }

    /// Tells the pacer where the simulation really is (read back asynchronously). When the steps
    /// fell behind the target, because dt shrank below the estimate, the lag is dropped rather
    /// than caught up later.
    pub fn observe(&mut self, time: f64) {
        if self.target - time > MAX_FRAME_ADVANCE {
            self.target = time + MAX_FRAME_ADVANCE;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fast_machine_runs_in_real_time() {
        let mut pacing = Pacing::new(0.0, 100, 0.0);
        let plan = pacing.plan(1.0 / 60.0, 1e-3);
        assert_eq!(plan.steps, 17);
        assert!((plan.target - 1.0 / 60.0).abs() < 1e-12);
        assert!((plan.speed - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_slow_machine_slows_simulated_time() {
        let mut pacing = Pacing::new(0.0, 4, 0.0);
        let plan = pacing.plan(1.0 / 30.0, 1e-3);
        assert_eq!(plan.steps, 4);
        assert!((plan.target - 4e-3).abs() < 1e-12);
        assert!((plan.speed - 0.12).abs() < 1e-9);
    }

    #[test]
    fn steps_fill_what_drawing_leaves_of_the_frame() {
        // Steps of 6 ms and 20 ms of drawing: four steps fit in 45 ms, not one as the whole frame
        // time per step would say.
        let mut pacing = Pacing::new(0.0, 100, 6e-3);
        for _ in 0..30 {
            let steps = pacing.plan(FRAME_TIME, 1e-4).steps;
            pacing.measure(20e-3 + steps as f64 * 6e-3, steps);
        }
        assert!((pacing.frame_overhead - 20e-3).abs() < 1e-4, "{pacing:?}");
        assert_eq!(pacing.plan(FRAME_TIME, 1e-4).steps, 4);
        // Steps dearer than the whole frame: still one per frame.
        let mut slow = Pacing::new(0.0, 100, 0.2);
        slow.measure(0.25, 1);
        assert_eq!(slow.plan(FRAME_TIME, 1e-4).steps, 1);
        // Unmeasured steps are learnt from the frames.
        let mut fast = Pacing::new(0.0, 100, 0.0);
        fast.measure(0.01, 100);
        assert_eq!(fast.plan(FRAME_TIME, 1e-4).steps, 100);
    }

    #[test]
    fn stalls_and_lag_are_bounded() {
        let mut pacing = Pacing::new(1.0, 1000, 0.0);
        let plan = pacing.plan(3.0, 1e-3);
        assert!((plan.target - 1.0 - MAX_FRAME_ADVANCE).abs() < 1e-12);
        pacing.plan(MAX_FRAME_ADVANCE, 1e-3);
        pacing.observe(1.0);
        assert!((pacing.target() - 1.0 - MAX_FRAME_ADVANCE).abs() < 1e-12);
        assert_eq!(pacing.plan(0.0, 1e-3).steps, 0);
        assert_eq!(pacing.plan(0.01, 0.0).steps, 0);
    }
}
