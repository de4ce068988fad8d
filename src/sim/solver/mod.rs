//! Pressure solvers behind one seam. A solver turns the sorted particles and their neighbours
//! into densities, pressures and accelerations: it returns its entries of the step (between the
//! neighbour search and the time step), its parameter block (the `solver` uniform) and any
//! buffers of its own, and declares the flags its WGSL tests. The world builds and runs whatever
//! it returns; nothing else in the step knows which solver it is.
//!
//! The contract with the rest of the step: the solver's entries read `sorted_position`,
//! `sorted_velocity` and `cell_start` (and may call the boundary hooks), and leave `density` and
//! `pressure` (for statistics, the renderer and exports) and `acceleration` (which the stir adds to
//! and integration applies) in the sorted order, with the step state's maxima for the time step.
//! A position-based solver (PBF) may also replace `sorted_position` and `sorted_velocity` with the
//! state it projected, before its accelerations: what follows it in the step then starts there.
//!
//! - `state_equation.rs`: SESPH and WCSPH, pressure from an equation of state.
//! - `dfsph.rs`: divergence-free SPH, pressure solved for by two GPU-decided iteration loops;
//!   its solves need the step's dt, so its entries of `Part::Correct` run after the time step.
//! - `pbf.rs`: Position Based Fluids, the positions the last step predicted projected onto the
//!   density constraint by a GPU-decided loop before the step's forces.
//!
//! All use the accelerations pass (shaders/forces/accelerations.wgsl, `accelerations_pass`):
//! the state-equation solvers with their pressure in it, DFSPH and PBF without (SOLVED_PRESSURE).
//!
//! Adding a solver: its file here implementing `PressureSolver`, its WGSL under
//! shaders/solver/, one arm in `for_scene`, and its keys in `SolverMethod` (src/scene/model.rs,
//! parsed in src/scene/file.rs).

pub mod dfsph;
pub mod pbf;
mod state_equation;

pub use dfsph::{Dfsph, DfsphParams};
pub use pbf::{Pbf, PbfParams};
pub use state_equation::{StateEquation, StateEquationParams};

use super::buffers::BufferSpec;
use super::program::{Composer, ProgramEntry};
use crate::boundary::{BoundarySet, HookSite};
use crate::gpu::shader::{Flags, ShaderError};
use crate::scene::{Scene, SolverMethod};

pub trait PressureSolver {
    /// The `solver.method` it implements.
    fn method(&self) -> &'static str;
    /// The flags its WGSL tests, each declared on or off.
    fn flags(&self, flags: &mut Flags);
    /// Its parameter block, bound as `solver`.
    fn parameters(&self) -> BufferSpec;
    /// Buffers of its own beyond the step's (none for a state-equation solver).
    fn buffers(&self, _particles: u32) -> Vec<BufferSpec> {
        Vec::new()
    }
    /// Its entries of the step, in order.
    fn entries(&self, composer: &Composer<'_>, particles: u32) -> Result<Vec<ProgramEntry>, ShaderError>;
}

/// The registry: the solver a scene's `solver.method` names, for the step whose boundary models
/// are `boundaries`.
pub fn for_scene(scene: &Scene, boundaries: &BoundarySet) -> Box<dyn PressureSolver> {
    match scene.solver.method {
        SolverMethod::Sesph { .. } | SolverMethod::Wcsph { .. } => Box::new(StateEquation::new(scene)),
        SolverMethod::Dfsph(solve) => Box::new(Dfsph::new(scene, solve, boundaries)),
        SolverMethod::Pbf(solve) => Box::new(Pbf::new(scene, solve, boundaries)),
    }
}

/// The accelerations pass (shaders/forces/accelerations.wgsl) visiting its neighbours by
/// `neighbour_loop` (NEIGHBOUR_LOOP, or the list's LISTED_LOOP), with the solver's modules
/// `solver_modules`: its parameter block (which has its `gradient_calibration`) and any term of
/// its own the pass calls; at the forces site, and at `sites` besides (PBF's bodies' push needs
/// the coverage).
pub fn accelerations_pass(
    composer: &Composer<'_>,
    neighbour_loop: &[&str],
    solver_modules: &[&str],
    sites: &[HookSite],
) -> Result<String, ShaderError> {
    let modules = [
        neighbour_loop,
        solver_modules,
        &["forces/params", "forces/viscosity", "forces/fields", "boundary/shepard_pressure"],
    ]
    .concat();
    let sites = [sites, &[HookSite::Forces]].concat();
    composer.compose_pass(&modules, &sites, "forces/accelerations")
}
