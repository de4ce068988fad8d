//! A scene's step program. The entries, in order:
//!
//! | entry | part | from |
//! |---|---|---|
//! | emitters (scenes with emitters) | flow | src/sim/flow.rs |
//! | cell_key, counting sort, (drains,) reorder | search | src/sim/neighbours/, src/sim/flow.rs |
//! | the solver's (density, forces for SESPH / WCSPH) | solve | src/sim/solver/ |
//! | stir (switchable) | interaction | shaders/interaction/stir.wgsl |
//! | timestep | advance | shaders/core/ |
//! | the solver's that need dt (DFSPH's solves) | correct | src/sim/solver/ |
//! | body loads, bodies (scenes with bodies) | advance | src/sim/bodies.rs |
//! | integrate | advance | shaders/core/ |
//!
//! and the `statistics` readout, with the `probes` and `solid_loads` readouts where the scene has
//! probes or solids (src/sim/measure.rs). The flags every stage is composed with come from the kernel,
//! the grid, the non-pressure forces, the solver and the boundary models; a term the scene does
//! not use is not in the WGSL, so it is neither compiled nor executed.

use super::{Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use crate::boundary::solids::{any_body, SHAPE_MODULES};
use crate::boundary::{BoundarySet, DomainBoundary, HookSite};
use crate::gpu::shader::{Flags, ShaderError};
use crate::gpu::Workgroups;
use crate::kernel::KernelKind;
use crate::scene::Scene;
use crate::sim::buffers::{BufferSpec, Extent};
use crate::sim::neighbours;
use crate::sim::params::{ForceParams, SimParams, StepState};
use crate::sim::solver::{self, PressureSolver};
use crate::sim::stats::PARTIAL_STRIDE;
use crate::sim::stir::StirParams;

/// What the boundary models of `scene` are built from.
pub fn domain_boundary(scene: &Scene) -> DomainBoundary {
    DomainBoundary {
        periodic: scene.domain.periodic,
        kernel: scene.solver.kernel,
        h: scene.smoothing_length(),
        spacing: scene.fluid.spacing,
        restitution: scene.domain.restitution,
        friction: scene.domain.friction,
        no_slip: scene.domain.no_slip && scene.viscosity.kinematic > 0.0,
        solids: scene.solids.clone(),
        gradient_calibration: scene.gradient_calibration(),
        rest_density: scene.fluid.rest_density,
        particle_mass: scene.particle_mass(),
    }
}

/// The kernel's flag (one of KERNEL_MULLER, KERNEL_CUBIC_SPLINE, KERNEL_WENDLAND_C2).
fn kernel_flags(kernel: KernelKind, flags: &mut Flags) {
    flags
        .set("KERNEL_MULLER", kernel == KernelKind::Muller)
        .set("KERNEL_CUBIC_SPLINE", kernel == KernelKind::CubicSpline)
        .set("KERNEL_WENDLAND_C2", kernel == KernelKind::WendlandC2);
}

/// The non-pressure forces' flags.
fn force_flags(scene: &Scene, flags: &mut Flags) {
    flags
        .set("VISCOSITY_LAPLACIAN", scene.viscosity.kinematic > 0.0)
        .set("VISCOSITY_ARTIFICIAL", scene.viscosity.artificial > 0.0)
        .set("FORCE_FIELDS", !scene.forces.fields.is_empty());
}

/// The flags every stage of `scene`'s step is composed with, given its solver and boundaries.
fn step_flags(scene: &Scene, solver: &dyn PressureSolver, boundaries: &BoundarySet) -> Flags {
    let mut flags = Flags::new();
    kernel_flags(scene.solver.kernel, &mut flags);
    force_flags(scene, &mut flags);
    neighbours::flags(scene, &mut flags);
    solver.flags(&mut flags);
    boundaries.flags(&mut flags);
    crate::sim::flow::flags(scene, &mut flags);
    flags
}

/// The flags every stage of `scene`'s step is composed with.
pub fn scene_flags(scene: &Scene) -> Flags {
    let boundaries = BoundarySet::new(&domain_boundary(scene));
    step_flags(scene, solver::for_scene(scene, &boundaries).as_ref(), &boundaries)
}

/// The buffers every step has: the core constants and state, the particles in the order the
/// last step left them, what the solver leaves for the rest of the step, the statistics'
/// partials and the stir's parameters.
fn core_buffers(scene: &Scene, particles: u32, workgroup_size: u32) -> Vec<BufferSpec> {
    // Surplus workgroups of a two-dimensional dispatch write partials too: size for all of them.
    let partials = Workgroups::for_items(particles, workgroup_size).total() * PARTIAL_STRIDE as u64;
    vec![
        BufferSpec::uniform("params", &SimParams::new(scene, particles)),
        BufferSpec::uniform("forces", &ForceParams::new(scene)),
        BufferSpec::storage_value("state", &StepState::initial()),
        BufferSpec::per_particle("position", 16, particles),
        BufferSpec::per_particle("velocity", 16, particles),
        BufferSpec::per_particle("particle_id", 4, particles),
        BufferSpec::per_particle("density", 4, particles),
        BufferSpec::per_particle("pressure", 4, particles),
        BufferSpec::per_particle("acceleration", 16, particles),
        BufferSpec::array("statistics_partials", 4, partials, Extent::Workgroups),
        BufferSpec::uniform("stir", &StirParams::default()),
    ]
}

impl StepProgram {
    /// The step of `scene` for `particles` particles, its particle passes in workgroups of
    /// `workgroup_size`.
    pub fn for_scene(scene: &Scene, particles: u32, workgroup_size: u32) -> Result<Self, ShaderError> {
        let boundaries = BoundarySet::new(&domain_boundary(scene));
        let solver = solver::for_scene(scene, &boundaries);
        let composer = Composer::new(step_flags(scene, solver.as_ref(), &boundaries), &boundaries);
        let mut program = StepProgram::new(workgroup_size);
        program.add_buffers(core_buffers(scene, particles, workgroup_size));
        let grid_keys = crate::sim::params::key_count(scene, particles);
        program.add_buffers(crate::sim::flow::buffers(scene, particles, grid_keys, workgroup_size));
        crate::sim::flow::add_emitters(&mut program, &composer, scene, particles)?;
        program.add_buffers(
            boundaries.tables().into_iter().map(|t| BufferSpec::table(t.name, t.kind, t.layout, t.contents)),
        );
        neighbours::add_to(&mut program, &composer, scene, particles)?;
        program.add_buffer(solver.parameters());
        program.add_buffers(solver.buffers(particles));
        let (corrections, solve): (Vec<_>, Vec<_>) =
            solver.entries(&composer, particles)?.into_iter().partition(|entry| entry.part == Part::Correct);
        for entry in solve {
            program.add_entry(entry);
        }
        let each = Dispatch::Particles(particles);
        let stir = composer.compose(&["core/common", "interaction/stir"])?;
        let mut stir = ProgramEntry::once("stir", Part::Interaction, vec![Stage::new("stir", stir, "main", each)]);
        stir.switchable = true;
        program.add_entry(stir);
        let mut timestep_modules = vec!["core/common", "core/guards", "forces/params"];
        if any_body(&scene.solids) {
            // The time step reads the bodies' speeds.
            timestep_modules.extend_from_slice(SHAPE_MODULES);
        }
        timestep_modules.push("core/timestep");
        let timestep = composer.compose(&timestep_modules)?;
        let timestep = Stage::new("timestep", timestep, "main", Dispatch::Workgroups(1));
        program.add_entry(ProgramEntry::once("timestep", Part::Advance, vec![timestep]));
        for entry in corrections {
            program.add_entry(entry);
        }
        crate::sim::bodies::add_to(&mut program, &composer, scene, particles)?;
        let integrate =
            composer.compose_pass(&["core/common", "core/guards"], &[HookSite::Integrate], "core/integrate")?;
        program.add_entry(ProgramEntry::once(
            "integrate",
            Part::Advance,
            vec![Stage::new("integrate", integrate, "main", each)],
        ));
        let statistics = composer.compose(&["core/common", "core/statistics"])?;
        let statistics = Stage::new("statistics", statistics, "main", each);
        program.add_readout(ProgramEntry::once("statistics", Part::Readout, vec![statistics]));
        crate::sim::measure::add_to(&mut program, &composer, scene, particles)?;
        program.open_flow = scene.flow.is_open();
        Ok(program)
    }
}
