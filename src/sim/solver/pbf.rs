//! Position Based Fluids (Macklin & Müller 2013) on the GPU: no equation of state and no
//! pressure force; each step projects the positions the last step predicted (x + dt v + dt² a,
//! which the last step's integration left) onto the density constraint C_i = ρ_i/ρ0 − 1 ≤ 0 by a
//! Jacobi iteration run as a GPU-decided loop (src/sim/program/iteration.rs), and the velocities
//! follow the projection. With y the positions being projected, V = m/ρ0, γ the gradient
//! calibration, the boundaries' coverage Φ and push P at y_i, S0 a rest particle's Σ_k |∇_k C|²
//! (`Scene::rest_constraint_diagonal`); the f64 twin is src/reference/pbf.rs:
//!
//! ```text
//! ρ_i = m Σ_j W(y_ij) / (1 − Φ_i)
//! λ_i = max(C_i, 0) / (S_i + ε S0),  S_i = γ [|V Σ_j ∇W(y_ij) − P_i|² + V² Σ_j |∇W(y_ij)|²] / (1 − Φ_i)
//! Δy_i = −γ [V Σ_j (λ_i + λ_j + s_ij) ∇W(y_ij) − 2 λ_i P_i],  s_ij = (k/S0) (W(y_ij)/W(Δq))⁴
//! v_i = v_i + (y_i − x_i)/dt_last,  then XSPH  v_i += c V Σ_j W_ij (v_j − v_i)
//! a_i = ε (N_i × ω_i),  ω_i = γ V Σ_j (v_i − v_j) × ∇W_ij,  N_i = η_i/|η_i|,  η_i = V Σ_j (|ω_j| − |ω_i|) ∇W_ij
//! ```
//!
//! the last, Fedkiw et al.'s vorticity confinement as Macklin & Müller use it, only where ε > 0.
//!
//! S_i is DFSPH's Jacobi diagonal (src/sim/solver/dfsph.rs): the constraint's response to λ_i
//! alone. Unlike Macklin & Müller, C is one-sided (a particle below ρ0 has λ = 0: the fluid never
//! pulls, as the other solvers clamp their pressure at 0); the walls are mirrored fluid at λ_i;
//! ε and k are in units of S0 so that they mean the same at every spacing and kernel. Each
//! iteration is project (the displacements), displace (y += Δy, then the boundary models put a
//! particle back on a wall or out of a solid) and constraint (ρ, λ and the error at the new y),
//! until at least `min_iterations` have run and the mean max(C_i, 0) is at most the tolerance, or
//! `max_iterations` have run.
//!
//! The step's entries, all before the time step (the projection needs the last step's dt, which
//! `state.dt` still holds, not this one's):
//!
//! | entry | what |
//! |---|---|
//! | projection: begin | y = the predicted positions, then ρ and λ there (positions.wgsl `begin`, constraint.wgsl) |
//! | projection | loop of project, displace, constraint (project.wgsl, positions.wgsl `displace`, constraint.wgsl) |
//! | projection: finish | v from the displacement, y into sorted_position, the pressure Σλ ρ²/(ρ0 dt²) (positions.wgsl `finish`) |
//! | xsph | the XSPH smoothing, where c > 0 (xsph.wgsl) |
//! | vorticity | ω, where ε > 0 (shaders/measure/vorticity.wgsl; the accelerations pass adds the confinement, confinement.wgsl) |
//! | accelerations | viscosity, drag, gravity, fields for the next prediction (shaders/forces/accelerations.wgsl under SOLVED_PRESSURE, POSITION_BASED) |
//!
//! so the stir, the time step and integration are every solver's: integration's x + dt(v + dt a)
//! is the next step's prediction. The pairs are those within h at the step's start that are
//! still within h at y (one neighbour set through the iterations, as Macklin & Müller keep).
//! A step after one that did not move (the first, or one after a reached target) projects
//! nothing: its positions were not predicted.
//!
//! With dynamic bodies the projection sums, per particle and solid (`pbf_body_kick`), the
//! velocity each body's share of the push term gives the particle, 2 γ λ_i P_s,i / dt_p over the
//! iterations, and a particle put back out of a body gives it −m Δy / dt_p: the loads pass takes
//! their reaction, so fluid and bodies keep their momentum (src/boundary/solids/body.rs). The
//! accelerations pass adds the bodies' push at zero pressure (their hydrostatic term), which the
//! mirrored fluid at λ_i lacks, and the body takes its reaction too.

use super::{accelerations_pass, PressureSolver};
use crate::boundary::solids::any_body;
use crate::boundary::{BoundarySet, HookSite};
use crate::gpu::shader::{Flags, ShaderError};
use crate::scene::{PositionBased, Scene};
use crate::sim::buffers::{BufferSpec, Extent};
use crate::sim::neighbours::NEIGHBOUR_LOOP;
use crate::sim::program::{Composer, Convergence, Dispatch, Part, ProgramEntry, Repeat, Stage};
use crate::sim::vorticity::{self, VorticityParams};
use bytemuck::{Pod, Zeroable};

/// Host mirror of `PbfParams` in shaders/solver/pbf/params.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct PbfParams {
    /// V = m / ρ0.
    pub volume: f32,
    pub gradient_calibration: f32,
    /// ε S0.
    pub softening: f32,
    /// k / S0.
    pub tensile_scale: f32,
    /// 1 / W(Δq).
    pub inv_tensile_w: f32,
    /// XSPH c.
    pub xsph: f32,
    /// ε of the vorticity confinement (m/s).
    pub vorticity_confinement: f32,
    pub _pad: u32,
}

impl PbfParams {
    pub fn new(scene: &Scene, solve: &PositionBased) -> Self {
        let h = scene.smoothing_length();
        let rest = scene.rest_constraint_diagonal();
        let tensile_w = scene.solver.kernel.with_support(h).w(solve.tensile_distance * h);
        Self {
            volume: (scene.particle_mass() / scene.fluid.rest_density) as f32,
            gradient_calibration: scene.gradient_calibration() as f32,
            softening: (solve.relaxation * rest) as f32,
            tensile_scale: (solve.tensile_strength / rest) as f32,
            inv_tensile_w: (1.0 / tensile_w) as f32,
            xsph: solve.xsph as f32,
            vorticity_confinement: solve.vorticity_confinement as f32,
            _pad: 0,
        }
    }
}

/// The name of the projection loop's buffers.
pub const PROJECTION_LOOP: &str = "pbf_density";

pub struct Pbf {
    solve: PositionBased,
    params: PbfParams,
    /// Whether walls or solids push (their per-particle terms are kept then).
    boundaries: bool,
    /// The scene's solids where one is a body (the kicks' slots per particle), else 0.
    body_slots: u32,
    /// The confinement's curl (measure/vorticity.wgsl).
    vorticity: VorticityParams,
}

impl Pbf {
    pub fn new(scene: &Scene, solve: PositionBased, boundaries: &BoundarySet) -> Self {
        Self {
            solve,
            params: PbfParams::new(scene, &solve),
            boundaries: boundaries.pushes(),
            body_slots: if any_body(&scene.solids) { scene.solids.len() as u32 } else { 0 },
            vorticity: VorticityParams::new(scene),
        }
    }

    fn xsph(&self) -> bool {
        self.solve.xsph > 0.0
    }

    fn confinement(&self) -> bool {
        self.solve.vorticity_confinement > 0.0
    }
}

impl PressureSolver for Pbf {
    fn method(&self) -> &'static str {
        "pbf"
    }

    fn flags(&self, flags: &mut Flags) {
        flags
            .set("EOS_TAIT", false)
            .set("CLAMP_NEGATIVE_PRESSURE", false)
            .set("SOLVED_PRESSURE", true)
            .set("POSITION_BASED", true)
            .set("DIVERGENCE_FREE", false)
            .set("PBF_TENSILE", self.solve.tensile_strength > 0.0)
            .set("PBF_XSPH", self.xsph())
            .set("VORTICITY_CONFINEMENT", self.confinement());
    }

    fn parameters(&self) -> BufferSpec {
        BufferSpec::uniform("solver", &self.params)
    }

    fn buffers(&self, particles: u32) -> Vec<BufferSpec> {
        let mut buffers = vec![
            BufferSpec::per_particle("pbf_position", 16, particles),
            BufferSpec::per_particle("pbf_lambda", 4, particles),
            BufferSpec::per_particle("pbf_delta", 16, particles),
            BufferSpec::per_particle("pbf_lambda_total", 4, particles),
        ];
        if self.boundaries {
            buffers.push(BufferSpec::per_particle("pbf_boundary", 16, particles));
        }
        if self.body_slots > 0 {
            let slots = particles as u64 * self.body_slots as u64;
            buffers.push(BufferSpec::array("pbf_body_kick", 16, slots, Extent::Particles).working());
        }
        if self.xsph() {
            buffers.push(BufferSpec::per_particle("pbf_velocity", 16, particles));
        }
        if self.confinement() {
            buffers.extend(vorticity::buffers(&self.vorticity, particles));
        }
        buffers
    }

    fn entries(&self, composer: &Composer<'_>, particles: u32) -> Result<Vec<ProgramEntry>, ShaderError> {
        let each = Dispatch::Particles(particles);
        let shared = [&NEIGHBOUR_LOOP[..], &["solver/pbf/params"]].concat();
        // The forces site brings the walls' push (and, with no-slip walls, the drag, which reads `forces`).
        let constraint_modules =
            [&shared[..], &["forces/params", "solver/summed_density", "core/iteration_error"]].concat();
        let constraint = composer.compose_pass(
            &constraint_modules,
            &[HookSite::Density, HookSite::Forces],
            "solver/pbf/constraint",
        )?;
        // With bodies the projection reads their push at y, and the accelerations their push at
        // zero pressure: the solids' terms and the coverage, which the density site brings.
        let project_sites: &[HookSite] = if self.body_slots > 0 { &[HookSite::Density] } else { &[] };
        let project = composer.compose_pass(&shared, project_sites, "solver/pbf/project")?;
        let positions = composer.compose_pass(
            &["core/common", "core/guards", "core/separation", "solver/pbf/params"],
            &[HookSite::Integrate],
            "solver/pbf/positions",
        )?;
        let projection = Convergence {
            name: PROJECTION_LOOP.to_owned(),
            max_iterations: self.solve.max_iterations,
            min_iterations: self.solve.min_iterations,
            tolerance: self.solve.tolerance as f32,
            error_items: particles,
        };
        let constraint_stage = || Stage::new("constraint", constraint.clone(), "main", each);
        // The first constraint pass is outside the loop; its error sums land where the loop's
        // first iteration overwrites them.
        let begin =
            vec![Stage::new("begin", positions.clone(), "begin", each), projection.alias_body(constraint_stage())];
        let body = vec![
            Stage::new("project", project, "main", each),
            Stage::new("displace", positions.clone(), "displace", each),
            constraint_stage(),
        ];
        let mut iterations = ProgramEntry::once("projection", Part::Solve, body);
        iterations.repeat = Repeat::Until(projection);
        let mut entries = vec![
            ProgramEntry::once("projection: begin", Part::Solve, begin),
            iterations,
            ProgramEntry::once(
                "projection: finish",
                Part::Solve,
                vec![Stage::new("finish", positions, "finish", each)],
            ),
        ];
        if self.xsph() {
            let xsph = composer.compose(&[&shared[..], &["solver/pbf/xsph"]].concat())?;
            entries.push(ProgramEntry::once("xsph", Part::Solve, vec![Stage::new("xsph", xsph, "main", each)]));
        }
        let mut solver_modules = vec!["solver/pbf/params"];
        if self.confinement() {
            let vorticity = composer.compose(&vorticity::modules())?;
            entries.push(ProgramEntry::once(
                "vorticity",
                Part::Solve,
                vec![Stage::new("vorticity", vorticity, "main", each)],
            ));
            solver_modules.push("solver/pbf/confinement");
        }
        let accelerations = accelerations_pass(composer, &NEIGHBOUR_LOOP, &solver_modules, project_sites)?;
        entries.push(ProgramEntry::once(
            "accelerations",
            Part::Solve,
            vec![Stage::new("accelerations", accelerations, "main", each)],
        ));
        Ok(entries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameter_block_matches_the_wgsl() {
        let layout = host_layout!(PbfParams {
            volume,
            gradient_calibration,
            softening,
            tensile_scale,
            inv_tensile_w,
            xsph,
            vorticity_confinement
        });
        assert_layout(&["solver/pbf/params"], "PbfParams", layout);
    }
}
