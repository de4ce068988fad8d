//! The measurements a scene asks for, as readouts outside the step (run on request, e.g. once per
//! written frame; a scene without them has neither their passes nor their buffers):
//! - `probes` (shaders/measure/probes.wgsl): the fluid's pressure at each `[[probes]]` point,
//!   as a gauge there reads it;
//! - `solid_loads` (shaders/measure/solid_loads.wgsl): the pressure and viscous force and the
//!   torque the fluid exerted on each solid in the last step, summed per workgroup on the GPU and
//!   over the workgroups here in f64.
//!
//! Both read the state the last step's forces were computed on (the sorted order and its
//! density and pressure), so the loads are exactly the reaction of the accelerations that step
//! applied.

use super::buffers::{BufferSpec, Extent};
use super::neighbours::NEIGHBOUR_LOOP;
use super::program::{domain_boundary, Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use crate::boundary::solids::{any_body, SolidLoad, MAX_SOLIDS, SHAPE_MODULES, TERMS_MODULES};
use crate::boundary::HookSite;
use crate::gpu::binding::{BufferKind, DataLayout};
use crate::gpu::shader::ShaderError;
use crate::gpu::Workgroups;
use crate::scene::Scene;
use glam::{DVec3, Vec4};

/// The probes readout's entry name.
pub const PROBES: &str = "probes";
/// The loads readout's entry name.
pub const SOLID_LOADS: &str = "solid_loads";
/// vec4s per workgroup and solid in `solid_load_partials`: pressure force, viscous force, torque.
const LOAD_VECTORS: u64 = 3;

/// One probe's reading.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProbeReading {
    /// Pressure (Pa); 0 where the probe is dry.
    pub pressure: f64,
    /// The fluid's share of the probe's kernel (about 1 inside the fluid, ½ on a flat wall).
    pub fluid: f64,
}

/// Adds the readouts `scene` asks for, with their buffers: probes where it has `[[probes]]`,
/// loads where it has solids.
pub fn add_to(
    program: &mut StepProgram,
    composer: &Composer<'_>,
    scene: &Scene,
    particles: u32,
) -> Result<(), ShaderError> {
    if !scene.probes.is_empty() {
        let points: Vec<Vec4> = scene.probes.iter().map(|p| p.position.as_vec3().extend(0.0)).collect();
        program.add_buffer(BufferSpec::table(
            "probe_points",
            BufferKind::Storage,
            DataLayout::Array { stride: 16 },
            bytemuck::cast_slice(&points).to_vec(),
        ));
        program.add_buffer(BufferSpec::array("probe_values", 8, points.len() as u64, Extent::Fixed));
        let source = composer.compose(&[&NEIGHBOUR_LOOP[..], &["measure/probes"]].concat())?;
        let stage = Stage::new("probes", source, "main", Dispatch::Workgroups(points.len().div_ceil(64) as u32));
        program.add_readout(ProgramEntry::once(PROBES, Part::Readout, vec![stage]));
    }
    // With bodies the loads are part of the step (src/sim/bodies.rs), which leaves them there.
    if !scene.solids.is_empty() && !any_body(&scene.solids) {
        add_load_partials(program, particles);
        let stage = loads_stage(composer, scene, particles)?;
        program.add_readout(ProgramEntry::once(SOLID_LOADS, Part::Readout, vec![stage]));
    }
    Ok(())
}

/// The loads' per-workgroup partial sums, `solid_load_partials`.
pub fn add_load_partials(program: &mut StepProgram, particles: u32) {
    let workgroups = Workgroups::for_items(particles, program.workgroup_size).total();
    program.add_buffer(BufferSpec::array(
        "solid_load_partials",
        16,
        workgroups * MAX_SOLIDS as u64 * LOAD_VECTORS,
        Extent::Workgroups,
    ));
}

/// The loads pass, run after the time step (as a readout after the step, or in the step before
/// the bodies pass): a moving solid is seen where that step's forces saw it.
pub fn loads_stage(composer: &Composer<'_>, scene: &Scene, particles: u32) -> Result<Stage, ShaderError> {
    let mut shared = [&NEIGHBOUR_LOOP[..], &["forces/params"], SHAPE_MODULES, TERMS_MODULES].concat();
    if domain_boundary(scene).no_slip {
        shared.push("boundary/solids_drag");
    }
    shared.push("boundary/shepard_pressure");
    let after_time_step = composer.with_flag("AFTER_TIME_STEP", true);
    let source = after_time_step.compose_pass(&shared, &[HookSite::Density], "measure/solid_loads")?;
    Ok(Stage::new("solid loads", source, "main", Dispatch::Particles(particles)))
}

/// The probes' readings from `probe_values` (pressure, fluid share per probe).
pub fn decode_probes(values: &[[f32; 2]]) -> Vec<ProbeReading> {
    values.iter().map(|v| ProbeReading { pressure: v[0] as f64, fluid: v[1] as f64 }).collect()
}

/// The vec4s of `solid_load_partials` one workgroup writes.
pub fn loads_per_workgroup() -> usize {
    MAX_SOLIDS * LOAD_VECTORS as usize
}

/// The loads of the first `solids` solids from all of `solid_load_partials` (one block of
/// `MAX_SOLIDS` solids per workgroup): each solid's partials summed in f64.
pub fn decode_loads(partials: &[[f32; 4]], solids: usize) -> Vec<SolidLoad> {
    let vector = |v: [f32; 4]| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64);
    let per_workgroup = loads_per_workgroup();
    (0..solids)
        .map(|s| {
            let mut load = SolidLoad::default();
            for block in partials.chunks_exact(per_workgroup) {
                let at = LOAD_VECTORS as usize * s;
                load.pressure_force += vector(block[at]);
                load.viscous_force += vector(block[at + 1]);
                load.torque += vector(block[at + 2]);
            }
            load
        })
        .collect()
}
