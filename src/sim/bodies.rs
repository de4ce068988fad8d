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
//!
//! A grab (the mouse's, src/interaction/grab.rs) pulls one point of one body towards a target
//! with a critically damped spring per unit mass, F = M (k (target − p) − c u_p), u_p the point's
//! velocity, applied at the point (so it turns the body too): `World::set_grab` writes the
//! `body_grab` uniform the bodies pass reads.

use super::measure::{add_load_partials, loads_stage};
use super::program::{Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use crate::boundary::solids::{any_body, SHAPE_MODULES};
use crate::gpu::shader::ShaderError;
use crate::scene::Scene;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// The grab uniform's name.
pub const BODY_GRAB: &str = "body_grab";

/// A spring pulling `anchor` (a point of body `body`, in its own frame) to `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrabForce {
    /// The body's index among the scene's solids.
    pub body: usize,
    pub anchor: Vec3,
    pub target: Vec3,
    /// k (1/s²).
    pub stiffness: f32,
    /// c (1/s).
    pub damping: f32,
}

/// Host mirror of `BodyGrab` in shaders/boundary/bodies.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GrabParams {
    /// xyz: the target; w: 1 while grabbing.
    pub goal: [f32; 4],
    /// xyz: the anchor in the body's frame; w: the body's index.
    pub anchor: [f32; 4],
    /// x: k, y: c.
    pub gains: [f32; 4],
}

impl GrabParams {
    pub fn new(grab: Option<&GrabForce>) -> Self {
        match grab {
            Some(g) => Self {
                goal: g.target.extend(1.0).to_array(),
                anchor: g.anchor.extend(g.body as f32).to_array(),
                gains: [g.stiffness, g.damping, 0.0, 0.0],
            },
            None => Self::default(),
        }
    }
}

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
    program.add_buffer(crate::sim::buffers::BufferSpec::uniform(BODY_GRAB, &GrabParams::default()));
    program.add_entry(ProgramEntry::once(BODY_LOADS, Part::Advance, vec![loads_stage(composer, scene, particles)?]));
    let writes = composer.with_flag("BODIES_PASS", true);
    let source =
        writes.compose(&[&["core/common"], SHAPE_MODULES, &["boundary/body_impulses", "boundary/bodies"]].concat())?;
    let stage = Stage::new("bodies", source, "main", Dispatch::Workgroups(1));
    program.add_entry(ProgramEntry::once("bodies", Part::Advance, vec![stage]));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::solids::{BodiesGpu, BodyParamsGpu, BodyStateGpu};
    use crate::gpu::binding::{assert_layout_with, host_layout};
    use crate::gpu::shader::Flags;

    #[test]
    fn the_bodies_blocks_match_the_wgsl() {
        let mut flags = Flags::new();
        crate::sim::flow::closed(&mut flags)
            .set("SOLID_MESHES", false)
            .set("MOVING_SOLIDS", true)
            .set("DYNAMIC_BODIES", true)
            .set("BODIES_PASS", true)
            .set("SOLVED_PRESSURE", true)
            .set("POSITION_BASED", true)
            .set("DIVERGENCE_FREE", true)
            .set("AFTER_TIME_STEP", false);
        let modules = [&["core/common"], SHAPE_MODULES, &["boundary/body_impulses", "boundary/bodies"]].concat();
        assert_layout_with(&modules, &flags, "BodyGrab", host_layout!(GrabParams { goal, anchor, gains }));
        assert_layout_with(&modules, &flags, "BodyParams", host_layout!(BodyParamsGpu { inverse_inertia, reach }));
        assert_layout_with(&modules, &flags, "Bodies", host_layout!(BodiesGpu { bodies, impulse_unit }));
        let state = host_layout!(BodyStateGpu {
            position,
            rotation,
            velocity,
            angular_velocity,
            previous_position,
            previous_rotation,
            acceleration,
            angular_acceleration,
            transit,
            held,
            held_spin
        });
        assert_layout_with(&modules, &flags, "BodyState", state);
    }
}
