//! Emitters and drains on the GPU (src/flow/ has the scene's side and the rules). A scene with
//! either has *open flow* (flag OPEN_FLOW): its buffers hold `flow.capacity` particle slots, and
//! the live count is the `population` buffer's, which only the GPU changes. Every pass over the
//! particles (`Dispatch::Particles`) is dispatched indirectly from `live_dispatch`, which the
//! emission and the drains' count rewrite with the count (shaders/flow/params.wgsl `set_live`),
//! and works on slots 0..live_count() (shaders/core/common.wgsl): an empty slot launches
//! nothing. (Dispatching every slot and letting the empty ones return made a step on lavapipe
//! 1.8 times as dear with twice the slots: BENCHMARKS.md.) The iteration loops size their bodies
//! and take their means over the live particles, and whatever adds up per-workgroup partials
//! takes the live passes' workgroups only (`Population::groups`).
//!
//! | entry | part | what |
//! |---|---|---|
//! | emitters (EMITTERS) | flow, first in the step | `drive`: the fluid in each active nozzle's barrel moves at the jet's velocity; `emit`: the layers due are appended at slots alive.. (shaders/flow/emit.wgsl) |
//! | cell_key (DRAINS) | search | a particle inside a drain gets the key `dead_key`, one past the grid's, so the sort puts it after every live one |
//! | drains (DRAINS) | search, after the sort | alive = cell_start[dead_key], the drained counted (shaders/flow/drain.wgsl) |
//!
//! The reorder that follows copies only the live particles, so the drained ones are gone from
//! the step's sorted arrays, and the integration writes the live ones back to slots 0..alive.
//! Emission runs before the search so the new particles are sorted into the grid with the rest;
//! its overlap test searches the grid the last step sorted, at the particles' current positions.

use super::buffers::BufferSpec;
use super::program::{Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use crate::flow::{Flow, MAX_DRAINS, MAX_EMITTERS};
use crate::gpu::binding::{BufferKind, DataLayout};
use crate::gpu::shader::{Flags, ShaderError};
use crate::gpu::Workgroups;
use crate::scene::{Scene, SolverMethod};
use bytemuck::{Pod, Zeroable};

/// The population buffer's name.
pub const POPULATION: &str = "population";
/// The indirect arguments of the passes over the live particles: (x, y, 1) for workgroups of
/// the particle passes' size, then for the sort's 256 (shaders/flow/params.wgsl `set_live`).
pub const LIVE_DISPATCH: &str = "live_dispatch";
/// The sort's passes' literal workgroup size (shaders/neighbours/sort_count.wgsl).
pub const SORT_WORKGROUP: u32 = 256;

/// Nearest an emitted particle may start to one already there, in spacings: a point of a layer
/// closer than this to the fluid is left out (counted `blocked`). A jet leaving on time has its
/// previous layer one spacing ahead.
pub const CLEARANCE: f64 = 0.75;

/// Host mirror of `Population` in shaders/core/common.wgsl: the live count and its history.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct Population {
    pub alive: u32,
    pub emitted: u32,
    pub drained: u32,
    /// Emitted points left out because a whole layer would not fit in the capacity.
    pub refused: u32,
    /// Emitted points left out because fluid was in the way.
    pub blocked: u32,
    /// The id the next emitted particle gets.
    pub next_id: u32,
    /// Workgroups of a particle pass over the live particles (their partial sums are the ones
    /// to add up).
    pub groups: u32,
    pub _pad: u32,
    /// Per nozzle: the layers it has handled.
    pub layers: [u32; MAX_EMITTERS],
}

impl Population {
    /// The population a run starts with: `initial` particles, ids 0..initial, for particle
    /// passes of `workgroup_size`.
    pub fn initial(initial: u32, workgroup_size: u32) -> Self {
        let groups = Workgroups::for_items(initial, workgroup_size).total() as u32;
        Self { alive: initial, next_id: initial, groups, ..Self::default() }
    }
}

/// `live_dispatch` for `alive` live particles and particle passes of `workgroup_size`.
pub fn live_arguments(alive: u32, workgroup_size: u32) -> [u32; 6] {
    let passes = Workgroups::for_items(alive, workgroup_size);
    let sort = Workgroups::for_items(alive, SORT_WORKGROUP);
    [passes.x, passes.y, 1, sort.x, sort.y, 1]
}

/// Host mirror of `Nozzle` in shaders/flow/params.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct NozzleGpu {
    pub centre: [f32; 3],
    pub speed: f32,
    pub direction: [f32; 3],
    /// s / u, between layers (s).
    pub interval: f32,
    /// The plane's basis (src/flow `Emitter::basis`).
    pub u: [f32; 3],
    pub start: f32,
    pub v: [f32; 3],
    /// f32::MAX for a nozzle that never stops.
    pub stop: f32,
    /// Its points in `nozzle_points`.
    pub first_point: u32,
    pub point_count: u32,
    pub radius: f32,
    pub _pad: u32,
}

/// Host mirror of `FlowParams` in shaders/flow/params.wgsl (the `flow` uniform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FlowParams {
    pub nozzles: [NozzleGpu; MAX_EMITTERS],
    pub drain_min: [[f32; 4]; MAX_DRAINS],
    pub drain_max: [[f32; 4]; MAX_DRAINS],
    pub nozzle_count: u32,
    pub drain_count: u32,
    /// The drained particles' sort key: the grid's key count.
    pub dead_key: u32,
    /// The rest spacing (m).
    pub spacing: f32,
    /// (CLEARANCE spacings)².
    pub clearance2: f32,
    pub _pad: [u32; 3],
}

fn f32x3(v: glam::DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

impl FlowParams {
    /// The flow of `scene`, whose grid has `grid_keys` keys; with the nozzles' points laid end
    /// to end as `nozzle_points` holds them (x, y along each nozzle's basis).
    pub fn new(scene: &Scene, grid_keys: u32) -> (Self, Vec<[f32; 2]>) {
        let flow: &Flow = &scene.flow;
        let spacing = scene.fluid.spacing;
        let mut params = FlowParams::zeroed();
        let mut points = Vec::new();
        for (k, emitter) in flow.emitters.iter().enumerate() {
            let offsets = emitter.layer_offsets(spacing);
            let (u, v) = emitter.basis();
            params.nozzles[k] = NozzleGpu {
                centre: f32x3(emitter.position),
                speed: emitter.speed(spacing) as f32,
                direction: f32x3(emitter.direction),
                interval: emitter.layer_interval(spacing) as f32,
                u: f32x3(u),
                start: emitter.start as f32,
                v: f32x3(v),
                stop: if emitter.stop.is_finite() { emitter.stop as f32 } else { f32::MAX },
                first_point: points.len() as u32,
                point_count: offsets.len() as u32,
                radius: emitter.radius as f32,
                _pad: 0,
            };
            points.extend(offsets.iter().map(|o| [o.x as f32, o.y as f32]));
        }
        for (k, drain) in flow.drains.iter().enumerate() {
            let [x, y, z] = f32x3(drain.min);
            params.drain_min[k] = [x, y, z, 0.0];
            let [x, y, z] = f32x3(drain.max);
            params.drain_max[k] = [x, y, z, 0.0];
        }
        params.nozzle_count = flow.emitters.len() as u32;
        params.drain_count = flow.drains.len() as u32;
        params.dead_key = grid_keys;
        params.spacing = spacing as f32;
        params.clearance2 = ((CLEARANCE * spacing).powi(2)) as f32;
        if points.is_empty() {
            // A storage binding holds one element at least.
            points.push([0.0; 2]);
        }
        (params, points)
    }
}

/// The flow's flags: OPEN_FLOW, EMITTERS, DRAINS, and FLOW_WARM_START where the solver carries a
/// warm start per particle (DFSPH), which an emitted particle starts without.
pub fn flags(scene: &Scene, flags: &mut Flags) {
    let flow = &scene.flow;
    flags
        .set("OPEN_FLOW", flow.is_open())
        .set("EMITTERS", !flow.emitters.is_empty())
        .set("DRAINS", !flow.drains.is_empty())
        .set("FLOW_WARM_START", !flow.emitters.is_empty() && matches!(scene.solver.method, SolverMethod::Dfsph(_)));
}

/// The flags of a program with no flow (a standalone sort or scan).
pub fn closed(flags: &mut Flags) -> &mut Flags {
    flags.set("OPEN_FLOW", false).set("EMITTERS", false).set("DRAINS", false).set("FLOW_WARM_START", false)
}

/// The sort's key range for a grid of `grid_keys` keys: one more with drains (the dead key).
pub fn sort_keys(scene: &Scene, grid_keys: u32) -> u32 {
    grid_keys + u32::from(!scene.flow.drains.is_empty())
}

/// Where a scene has open flow: the `flow` uniform, the nozzles' points and the live passes'
/// arguments. Every program has the `population`, which the renderers and statistics read in a
/// closed scene too (all its slots alive).
pub fn buffers(scene: &Scene, slots: u32, grid_keys: u32, workgroup_size: u32) -> Vec<BufferSpec> {
    let mut buffers = vec![BufferSpec::storage_value(POPULATION, &Population::initial(slots, workgroup_size))];
    if scene.flow.is_open() {
        let arguments = live_arguments(slots, workgroup_size);
        let mut live = BufferSpec::table(
            LIVE_DISPATCH,
            BufferKind::Storage,
            DataLayout::Array { stride: 4 },
            bytemuck::cast_slice(&arguments).to_vec(),
        );
        live.indirect = true;
        buffers.push(live);
        let (params, points) = FlowParams::new(scene, grid_keys);
        buffers.push(BufferSpec::uniform("flow", &params));
        let layout = DataLayout::Array { stride: 8 };
        buffers.push(BufferSpec::table(
            "nozzle_points",
            BufferKind::Storage,
            layout,
            bytemuck::cast_slice(&points).to_vec(),
        ));
    }
    buffers
}

/// The emitters' entry, first in the step (scenes with emitters).
pub fn add_emitters(
    program: &mut StepProgram,
    composer: &Composer<'_>,
    scene: &Scene,
    slots: u32,
) -> Result<(), ShaderError> {
    if scene.flow.emitters.is_empty() {
        return Ok(());
    }
    let modules = [&crate::sim::neighbours::NEIGHBOUR_LOOP[..], &["flow/params", "flow/emit"]].concat();
    let source = composer.compose(&modules)?;
    let stages = vec![
        Stage::new("nozzle drive", source.clone(), "drive", Dispatch::Particles(slots)),
        Stage::new("emit layers", source, "emit", Dispatch::Workgroups(1)),
    ];
    program.add_entry(ProgramEntry::once("emitters", Part::Flow, stages));
    Ok(())
}

/// The drains' count, after the sort (scenes with drains).
pub fn drain_entry(composer: &Composer<'_>, scene: &Scene) -> Result<Option<ProgramEntry>, ShaderError> {
    if scene.flow.drains.is_empty() {
        return Ok(None);
    }
    let source = composer.compose(&["core/common", "flow/params", "flow/drain"])?;
    let stage = Stage::new("count drained", source, "main", Dispatch::Workgroups(1));
    Ok(Some(ProgramEntry::once("drains", Part::Search, vec![stage])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout_with, host_layout};

    #[test]
    fn the_flow_blocks_match_the_wgsl() {
        let mut flags = Flags::new();
        closed(&mut flags).set("OPEN_FLOW", true).set("DRAINS", true).set("EMITTERS", true);
        let modules = ["core/common", "flow/params"];
        let nozzle = host_layout!(NozzleGpu {
            centre,
            speed,
            direction,
            interval,
            u,
            start,
            v,
            stop,
            first_point,
            point_count,
            radius
        });
        assert_layout_with(&modules, &flags, "Nozzle", nozzle);
        let params = host_layout!(FlowParams {
            nozzles,
            drain_min,
            drain_max,
            nozzle_count,
            drain_count,
            dead_key,
            spacing,
            clearance2
        });
        assert_layout_with(&modules, &flags, "FlowParams", params);
        let population =
            host_layout!(Population { alive, emitted, drained, refused, blocked, next_id, groups, layers });
        assert_layout_with(&modules, &flags, "Population", population);
    }
}
