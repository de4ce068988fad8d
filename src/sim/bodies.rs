//! The dynamic bodies' part of the step (src/boundary/solids/body.rs has the equations), in a
//! scene with `[solids.body]`: after the time step and the solver's corrections, before
//! integration,
//!
//! | entry | what |
//! |---|---|
//! | body loads | the fluid's force and torque on every solid from this step's state, per workgroup (shaders/measure/solid_loads.wgsl, the loads readout's pass) |
//! | bodies | each body's loads summed, the body integrated, the contacts resolved (shaders/boundary/bodies.wgsl) |
//!
//! so integration's correction meets each body between its old pose and its new one, and the
//! next step's forces see it at the new one. The loads stay in `solid_load_partials`, which is
//! what `World::read_solid_loads` reads (there is no loads readout then).

use super::measure::{add_load_partials, loads_stage};
use super::program::{Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use crate::boundary::solids::{any_body, SHAPE_MODULES};
use crate::gpu::shader::ShaderError;
use crate::scene::Scene;

/// The body loads' entry name.
pub const BODY_LOADS: &str = "body loads";

/// Adds the bodies' entries to `program` where `scene` has bodies.
pub fn add_to(
    program: &mut StepProgram,
    composer: &Composer<'_>,
    scene: &Scene,
    particles: u32,
) -> Result<(), ShaderError> {
    if !any_body(&scene.solids) {
        return Ok(());
    }
    add_load_partials(program, particles);
    program.add_entry(ProgramEntry::once(BODY_LOADS, Part::Advance, vec![loads_stage(composer, scene, particles)?]));
    let writes = composer.with_flag("BODIES_PASS", true);
    let source = writes.compose(&[&["core/common"], SHAPE_MODULES, &["boundary/bodies"]].concat())?;
    let stage = Stage::new("bodies", source, "main", Dispatch::Workgroups(1));
    program.add_entry(ProgramEntry::once("bodies", Part::Advance, vec![stage]));
    Ok(())
}
