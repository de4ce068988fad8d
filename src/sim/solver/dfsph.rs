//! Divergence-free SPH (Bender & Koschier 2015, 2017) on the GPU: no equation of state; each step
//! solves for the pressure that keeps the density at ρ0 (the density solve) and, before it, for
//! the one that makes the velocity field divergence-free (the divergence solve), each a Jacobi
//! iteration run as a GPU-decided loop (src/sim/program/iteration.rs) that stops once its mean
//! error is at most the scene's tolerance. The equations, in ρ̂ = ρ/ρ0 with V = m/ρ0, the
//! boundaries' coverage Φ and push P (their kernel gradient, into the fluid), γ the gradient
//! calibration, are those of the f64 twin src/reference/dfsph.rs:
//!
//! ```text
//! D_i   = [V Σ_j (v_i − v_j)·∇W_ij − ρ̂_i (v_i·P_i − F_i)] / (1 − Φ_i)             (dρ̂_i/dt)
//! a_i   = −γ [V Σ_j (κ_i + κ_j) ∇W_ij − (κ_i + κ̄_i) P_i]                       (stiffness κ = p ρ0/ρ²)
//! S_i   = γ [|V Σ_j ∇W_ij − P_i|² + V² Σ_j |∇W_ij|²] / (1 − Φ_i)                (the Jacobi diagonal)
//! Δκ_i  = max(ω r_i / (dt² S_i), −κ_i total),  r_i = dt D_i (divergence) or ρ̂_i − 1 + dt D_i (density)
//! ```
//!
//! F_i = Σ_s P_s·u_s is the flux of moving solids' walls (u_s their velocity; 0 at rest),
//! computed in the density pass into `dfsph_wall_flux` only in scenes whose solids move.
//! The walls are mirrored fluid at κ_i + κ̄_i (κ̄ the Shepard mean), as the state-equation walls
//! mirror p̄; their hydrostatic extrapolation, which needs no κ, is in the accelerations pass.
//!
//! The step's entries (the time step sits between the two parts, since the solves need its dt):
//!
//! | entry | part | what |
//! |---|---|---|
//! | density | solve | ρ, 1/S, (P, 1 − Φ) (shaders/solver/dfsph/density.wgsl); each particle's neighbours, which every later pass reads from the list instead of walking the grid (src/sim/neighbours/list.rs) |
//! | accelerations | solve | viscosity, drag, gravity, fields, the walls' hydrostatic term, with the maxima for dt (shaders/forces/accelerations.wgsl under SOLVED_PRESSURE) |
//! | divergence: begin | correct | v from the step; the last step's divergence stiffness as the first increment (the warm start) |
//! | divergence solve | correct | loop of apply, predict (shaders/solver/dfsph/apply.wgsl, predict.wgsl) |
//! | density: begin | correct | v* = v + dt a; the last step's stiffness as the first increment |
//! | density solve | correct | loop of apply, predict |
//! | finish | correct | the acceleration (v* − v)/dt that integration applies, p = κ ρ²/ρ0, the totals carried |
//!
//! Unlike Bender & Koschier's order, the non-pressure forces act on the velocity before the
//! divergence solve rather than after it, so that one neighbour search and one time step per step
//! serve both solves (the state-equation solvers' step, with the solves inserted after its time
//! step). The CFL condition then uses the speed the step starts with; c0 = 0.

use super::{accelerations_pass, PressureSolver};
use crate::boundary::{BoundarySet, HookSite};
use crate::gpu::shader::{Flags, ShaderError};
use crate::scene::{IterativeSolve, Scene};
use crate::sim::buffers::BufferSpec;
use crate::sim::neighbours::list::{NeighbourList, LISTED_LOOP, RECORDING_LOOP};
use crate::sim::program::{Composer, Convergence, Dispatch, Part, ProgramEntry, Repeat, Stage};
use bytemuck::{Pod, Zeroable};

/// Host mirror of `DfsphParams` in shaders/solver/dfsph/params.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct DfsphParams {
    /// V = m / ρ0.
    pub volume: f32,
    pub gradient_calibration: f32,
    /// ω in Δκ = ω r / (dt² S).
    pub relaxation: f32,
    pub _pad: u32,
}

/// The names of the loops' buffers (`{name}_state` holds what the last step's solve did).
pub const DIVERGENCE_LOOP: &str = "dfsph_divergence";
pub const DENSITY_LOOP: &str = "dfsph_density";

pub struct Dfsph {
    solve: IterativeSolve,
    params: DfsphParams,
    /// Whether walls or solids push (their per-particle terms are kept then).
    boundaries: bool,
    /// Whether moving solids sweep the kernel (their flux is kept then).
    moving_walls: bool,
    /// The density pass records each particle's neighbours; the passes after it read them.
    neighbours: NeighbourList,
}

impl Dfsph {
    pub fn new(scene: &Scene, solve: IterativeSolve, boundaries: &BoundarySet) -> Self {
        let mass = scene.particle_mass();
        Self {
            solve,
            params: DfsphParams {
                volume: (mass / scene.fluid.rest_density) as f32,
                gradient_calibration: scene.gradient_calibration() as f32,
                relaxation: solve.relaxation as f32,
                _pad: 0,
            },
            boundaries: boundaries.pushes(),
            moving_walls: boundaries.moves(),
            neighbours: NeighbourList::new(scene),
        }
    }

    fn convergence(&self, name: &str, tolerance: f64, particles: u32) -> Convergence {
        Convergence {
            name: name.to_owned(),
            max_iterations: self.solve.max_iterations,
            min_iterations: self.solve.min_iterations,
            tolerance: tolerance as f32,
            error_items: particles,
        }
    }
}

/// One solve's two entries: its start (the velocities it corrects, the last step's stiffness as
/// the first increment: the warm start) and its loop of apply and predict.
struct SolveStages {
    velocities: String,
    apply: String,
    predict: String,
    particles: u32,
}

impl SolveStages {
    fn entries(&self, solve: &str, loop_: Convergence) -> [ProgramEntry; 2] {
        let each = Dispatch::Particles(self.particles);
        let apply = Stage::new(format!("{solve}: apply"), self.apply.clone(), &format!("apply_{solve}"), each);
        let predict = Stage::new(format!("{solve}: predict"), self.predict.clone(), &format!("predict_{solve}"), each);
        let start = Stage::new(format!("{solve}: begin"), self.velocities.clone(), &format!("begin_{solve}"), each);
        let mut iterations = ProgramEntry::once(format!("{solve} solve"), Part::Correct, vec![apply, predict]);
        iterations.repeat = Repeat::Until(loop_);
        [ProgramEntry::once(format!("{solve}: begin"), Part::Correct, vec![start]), iterations]
    }
}

impl PressureSolver for Dfsph {
    fn method(&self) -> &'static str {
        "dfsph"
    }

    fn flags(&self, flags: &mut Flags) {
        flags
            .set("EOS_TAIT", false)
            .set("CLAMP_NEGATIVE_PRESSURE", false)
            .set("SOLVED_PRESSURE", true)
            .set("POSITION_BASED", false)
            .set("DIVERGENCE_FREE", true)
            .set("VORTICITY_CONFINEMENT", false);
    }

    fn parameters(&self) -> BufferSpec {
        BufferSpec::uniform("solver", &self.params)
    }

    fn buffers(&self, particles: u32) -> Vec<BufferSpec> {
        let mut buffers = vec![
            BufferSpec::per_particle("dfsph_velocity", 16, particles),
            BufferSpec::per_particle("dfsph_factor", 4, particles),
            BufferSpec::per_particle("dfsph_kappa", 4, particles),
            BufferSpec::per_particle("dfsph_stiffness", 8, particles),
            BufferSpec::per_particle("dfsph_carried", 8, particles),
            BufferSpec::per_particle("dfsph_warm", 8, particles),
        ];
        if self.boundaries {
            buffers.push(BufferSpec::per_particle("dfsph_boundary", 16, particles));
        }
        if self.moving_walls {
            buffers.push(BufferSpec::per_particle("dfsph_wall_flux", 4, particles));
        }
        buffers.extend(self.neighbours.buffers(particles));
        buffers
    }

    fn entries(&self, composer: &Composer<'_>, particles: u32) -> Result<Vec<ProgramEntry>, ShaderError> {
        let each = Dispatch::Particles(particles);
        // The density pass records the neighbours; every pass after it reads them.
        let recording = [&RECORDING_LOOP[..], &["solver/dfsph/params"]].concat();
        let shared = [&LISTED_LOOP[..], &["solver/dfsph/params"]].concat();
        // The forces site brings the walls' push (and, with no-slip walls, the drag, which reads `forces`).
        let with_forces = [&recording[..], &["forces/params", "solver/summed_density"]].concat();
        let density =
            composer.compose_pass(&with_forces, &[HookSite::Density, HookSite::Forces], "solver/dfsph/density")?;
        let accelerations = accelerations_pass(composer, &LISTED_LOOP, &["solver/dfsph/params"], &[])?;
        let with_error = [&shared[..], &["core/iteration_error"]].concat();
        let stages = SolveStages {
            velocities: composer.compose(&["core/common", "solver/dfsph/params", "solver/dfsph/velocities"])?,
            apply: composer.compose(&[&shared[..], &["solver/dfsph/apply"]].concat())?,
            predict: composer.compose(&[&with_error[..], &["solver/dfsph/predict"]].concat())?,
            particles,
        };
        let mut entries = vec![
            ProgramEntry::once("density", Part::Solve, vec![Stage::new("density", density, "main", each)]),
            ProgramEntry::once(
                "accelerations",
                Part::Solve,
                vec![Stage::new("accelerations", accelerations, "main", each)],
            ),
        ];
        let divergence = self.convergence(DIVERGENCE_LOOP, self.solve.divergence_tolerance, particles);
        entries.extend(stages.entries("divergence", divergence));
        let density_loop = self.convergence(DENSITY_LOOP, self.solve.tolerance, particles);
        entries.extend(stages.entries("density", density_loop));
        let finish = Stage::new("finish", stages.velocities.clone(), "finish", each);
        entries.push(ProgramEntry::once("finish", Part::Correct, vec![finish]));
        Ok(entries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameter_block_matches_the_wgsl() {
        let layout = host_layout!(DfsphParams { volume, gradient_calibration, relaxation });
        assert_layout(&["solver/dfsph/params"], "DfsphParams", layout);
    }
}
