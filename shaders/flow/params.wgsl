// The open flow's parameters (src/sim/flow.rs `FlowParams`, the `flow` uniform): the nozzles,
// the drains' boxes and the drained particles' sort key; and the test whether a point is in a
// drain. Empty in a closed scene (OPEN_FLOW off).
// A nozzle's layer is its points `nozzle_points[first_point ..][.. point_count]`, (x, y) along
// its plane's basis (u, v); layer k is due at start + k interval and leaves at `speed` along
// `direction` (src/flow/mod.rs has the rules).

#if OPEN_FLOW
struct Nozzle {
    centre: vec3<f32>,
    speed: f32,
    direction: vec3<f32>,
    interval: f32,
    u: vec3<f32>,
    start: f32,
    v: vec3<f32>,
    // 3.4e38 for a nozzle that never stops
    stop: f32,
    first_point: u32,
    point_count: u32,
    radius: f32,
    _pad0: u32,
}

struct FlowParams {
    nozzles: array<Nozzle, 8>,
    drain_min: array<vec4<f32>, 8>,
    drain_max: array<vec4<f32>, 8>,
    nozzle_count: u32,
    drain_count: u32,
    // one past the grid's keys: the counting sort puts a drained particle after every live one
    dead_key: u32,
    spacing: f32,
    // (0.75 spacing)^2: an emitted point nearer than this to the fluid is left out
    clearance2: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(auto) var<uniform> flow: FlowParams;
// the passes over the live particles' indirect arguments: (x, y, 1) for WORKGROUP_SIZE, then
// for the sort's 256 (src/sim/flow.rs LIVE_DISPATCH)
@group(0) @binding(auto) var<storage, read_write> live_dispatch: array<u32>;

// Makes `alive` the live count, and sizes the passes over the live particles to it.
fn set_live(alive: u32) {
    population.alive = alive;
    let passes = live_workgroups(alive, WORKGROUP_SIZE);
    let sort = live_workgroups(alive, 256u);
    population.groups = passes.x * passes.y;
    live_dispatch[0] = passes.x;
    live_dispatch[1] = passes.y;
    live_dispatch[3] = sort.x;
    live_dispatch[4] = sort.y;
}
#endif

#if DRAINS
fn in_drain(x: vec3<f32>) -> bool {
    for (var d = 0u; d < flow.drain_count; d++) {
        if (all(x >= flow.drain_min[d].xyz) && all(x <= flow.drain_max[d].xyz)) {
            return true;
        }
    }
    return false;
}
#endif
