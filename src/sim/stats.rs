//! Per-frame statistics of a run: what `tamshy run --stats` writes, one row per frame.

use super::fault::{DtLimit, Fault};
use super::flow::Population;
use super::params::StepState;
use super::program::LoopState;

/// Partial sums the statistics pass writes per workgroup (shaders/statistics.wgsl).
pub const PARTIAL_STRIDE: usize = 8;
const KINETIC: usize = 0;
const POTENTIAL: usize = 1;
const DENSITY_ERROR_SUM: usize = 2;
const DENSITY_ERROR_MAX: usize = 3;
const MAX_SPEED: usize = 4;
const NONFINITE: usize = 5;
const OUTSIDE: usize = 6;

/// What one of the step's iteration loops (a solver's solve) did over a row's steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// The loop's name (`dfsph_divergence`, `dfsph_density`).
    pub name: String,
    /// Iterations per step, averaged over the steps since the previous row.
    pub iterations: f64,
    /// The largest final mean error of those steps (the solve's own measure, e.g. ρ/ρ0 − 1).
    pub error: f64,
    /// Whether the last step's solve met its tolerance (rather than stopping at its maximum).
    pub converged: bool,
    /// Iterations since the start.
    pub total_iterations: u64,
}

impl SolveStats {
    fn new(name: &str, state: &LoopState, previous: Option<&SolveStats>, substeps: u64) -> Self {
        let total = state.total_iterations as u64;
        let before = previous.map_or(0, |p| p.total_iterations);
        Self {
            name: name.to_owned(),
            iterations: if substeps == 0 { 0.0 } else { (total - before) as f64 / substeps as f64 },
            error: state.max_error as f64,
            converged: state.converged != 0,
            total_iterations: total,
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Simulated time (s).
    pub time: f64,
    /// dt the controller chose for the last step that advanced time (s); the frame's final step
    /// may have been shortened to land on the frame time.
    pub dt: f64,
    /// Steps taken since the previous row.
    pub substeps: u64,
    /// Steps taken since the start.
    pub steps: u64,
    pub max_speed: f64,
    /// Largest acceleration magnitude of the last step (m/s²), which drives its force dt bound.
    pub max_acceleration: f64,
    /// Mean of ρ/ρ0 − 1 over all particles (negative at free surfaces, where neighbours are missing).
    pub density_error_mean: f64,
    /// Max of ρ/ρ0 − 1 (the compression).
    pub density_error_max: f64,
    pub kinetic_energy: f64,
    /// Σ m (−g)·(x − domain min).
    pub potential_energy: f64,
    /// Particles put back on a wall since the previous row.
    pub wall_corrections: u64,
    /// Particles put back on a wall since the start.
    pub wall_corrections_total: u64,
    /// Particles with a NaN or infinite position, velocity or density.
    pub nonfinite: u64,
    /// Particles outside the domain box (always 0 unless something is broken).
    pub outside: u64,
    /// The last step's stability bound before clamping to [dt_min, dt_max].
    pub dt_bound: f64,
    /// What set the last dt.
    pub dt_limit: DtLimit,
    /// Steps after which dt was halved (density error or speed over the scene's [limits]).
    pub dt_cuts: u64,
    /// Speeds clamped to limits.velocity_cap since the start.
    pub speed_clamps: u64,
    /// The run's first fault, once there is one: the run has stopped in the state before it.
    pub fault: Option<Fault>,
    /// The solver's iteration loops, in step order (none for SESPH and WCSPH).
    pub solves: Vec<SolveStats>,
    /// Particles alive, and (with emitters or drains, `flow`) the counts that changed them.
    pub alive: u64,
    pub flow: Option<FlowCounts>,
}

/// A scene with open flow's counts since the start (src/sim/flow.rs `Population`):
/// alive = initial + emitted − drained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FlowCounts {
    pub emitted: u64,
    pub drained: u64,
    /// Emitted points left out because their layer would not fit in `flow.capacity`.
    pub refused: u64,
    /// Emitted points left out because fluid was in the way.
    pub blocked: u64,
}

impl From<&Population> for FlowCounts {
    fn from(p: &Population) -> Self {
        Self {
            emitted: p.emitted as u64,
            drained: p.drained as u64,
            refused: p.refused as u64,
            blocked: p.blocked as u64,
        }
    }
}

impl FrameStats {
    pub const CSV_HEADER: &'static str =
        "time,dt,substeps,steps,max_speed,max_acceleration,density_error_mean,density_error_max,\
kinetic_energy,potential_energy,wall_corrections,nonfinite,outside,dt_bound,dt_limit,dt_cuts,speed_clamps,\
divergence_iterations,divergence_error,density_iterations,density_error";

    /// The columns a scene with emitters or drains adds after `CSV_HEADER`.
    pub const CSV_FLOW_HEADER: &'static str = ",alive,emitted,drained,refused,blocked";

    /// The CSV header of a scene, with the flow's columns where it has open flow.
    pub fn csv_header(open_flow: bool) -> String {
        format!("{}{}", Self::CSV_HEADER, if open_flow { Self::CSV_FLOW_HEADER } else { "" })
    }

    /// The loops the CSV columns report, by their names' endings (0 where the solver has none).
    const CSV_SOLVES: [&'static str; 2] = ["_divergence", "_density"];

    /// Combines the GPU step state, the previous row's counters, the per-workgroup partials of
    /// the `particle_count` live particles, the iteration loops' states (`loops`: name and
    /// state, in step order) and, with open flow, the population.
    pub fn from_gpu(
        state: &StepState,
        previous: Option<&FrameStats>,
        partials: &[f32],
        particle_count: u32,
        loops: &[(String, LoopState)],
        flow: Option<&Population>,
    ) -> Self {
        let mut sums = [0.0f64; 7];
        sums[DENSITY_ERROR_MAX] = f64::NEG_INFINITY;
        for chunk in partials.chunks_exact(PARTIAL_STRIDE) {
            for k in [KINETIC, POTENTIAL, DENSITY_ERROR_SUM, NONFINITE, OUTSIDE] {
                sums[k] += chunk[k] as f64;
            }
            for k in [DENSITY_ERROR_MAX, MAX_SPEED] {
                sums[k] = sums[k].max(chunk[k] as f64);
            }
        }
        let steps = state.steps as u64;
        let corrections = state.wall_corrections as u64;
        let (previous_steps, previous_corrections) = previous.map_or((0, 0), |p| (p.steps, p.wall_corrections_total));
        let finite_count = (particle_count as f64 - sums[NONFINITE]).max(1.0);
        Self {
            time: state.time(),
            dt: state.last_step_dt as f64,
            substeps: steps - previous_steps,
            steps,
            max_speed: sums[MAX_SPEED],
            max_acceleration: state.last_max_acceleration as f64,
            density_error_mean: sums[DENSITY_ERROR_SUM] / finite_count,
            density_error_max: if particle_count == 0 { 0.0 } else { sums[DENSITY_ERROR_MAX] },
            kinetic_energy: sums[KINETIC],
            potential_energy: sums[POTENTIAL],
            wall_corrections: corrections - previous_corrections,
            wall_corrections_total: corrections,
            nonfinite: sums[NONFINITE] as u64,
            outside: sums[OUTSIDE] as u64,
            dt_bound: state.last_dt_bound as f64,
            dt_limit: DtLimit::from_code(state.dt_limit),
            dt_cuts: state.dt_cuts as u64,
            speed_clamps: state.speed_clamps as u64,
            fault: Fault::decode(state),
            solves: loops
                .iter()
                .map(|(name, loop_state)| {
                    let before = previous.and_then(|p| p.solves.iter().find(|s| &s.name == name));
                    SolveStats::new(name, loop_state, before, steps - previous_steps)
                })
                .collect(),
            alive: particle_count as u64,
            flow: flow.map(FlowCounts::from),
        }
    }

    /// The solve whose loop name ends with `ending`.
    pub fn solve(&self, ending: &str) -> Option<&SolveStats> {
        self.solves.iter().find(|s| s.name.ends_with(ending))
    }

    pub fn csv_row(&self) -> String {
        let solves: String = Self::CSV_SOLVES
            .iter()
            .map(|ending| {
                let solve = self.solve(ending).cloned().unwrap_or_default();
                format!(",{:.3},{:.6e}", solve.iterations, solve.error)
            })
            .collect();
        let flow = match &self.flow {
            Some(f) => format!(",{},{},{},{},{}", self.alive, f.emitted, f.drained, f.refused, f.blocked),
            None => String::new(),
        };
        format!(
            "{:.9},{:.6e},{},{},{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{},{:.6e},{},{},{}{solves}{flow}",
            self.time,
            self.dt,
            self.substeps,
            self.steps,
            self.max_speed,
            self.max_acceleration,
            self.density_error_mean,
            self.density_error_max,
            self.kinetic_energy,
            self.potential_energy,
            self.wall_corrections,
            self.nonfinite,
            self.outside,
            self.dt_bound,
            self.dt_limit.label(),
            self.dt_cuts,
            self.speed_clamps
        )
    }
}
