// Shared declarations of every step shader: the scene's core constants (`SimParams`, the `params`
// uniform), the step's GPU-side state (`StepState`: dt, time and the reductions the time step
// needs), fault and limit codes, and index helpers for dispatches split over two dimensions.
// Mirrors src/sim/params.rs field by field (a unit test compares the offsets).
// Bindings are declared with `@binding(auto)`: the composer (src/gpu/shader.rs) numbers them and
// the host binds each by its name from the buffer table (src/sim/buffers.rs); a declaration an
// entry point does not use is left out of its layout.

// Invocations per workgroup of the particle passes, chosen per adapter by the host
// (GpuContext::workgroup_size) as a pipeline constant.
override WORKGROUP_SIZE: u32 = 256u;

struct SimParams {
    domain_min: vec3<f32>,
    h: f32,
    domain_max: vec3<f32>,
    mass: f32,
    gravity: vec3<f32>,
    rest_density: f32,
    grid_dims: vec3<u32>,
    // the particle slots the buffers hold: the particles of a closed scene, flow.capacity with
    // emitters or drains (then live_count() says how many are alive)
    particle_count: u32,
    inv_h: f32,
    // c0 of the solver (src/scene/model.rs `SolverMethod::sound_speed`): the CFL condition's
    // signal speed and the artificial viscosity's
    sound_speed: f32,
    cfl: f32,
    dt_min: f32,
    dt_max: f32,
    // > 0: every step uses this dt
    dt_fixed: f32,
    target_time: f32,
    hash_mask: u32,
    // normalisation of W, dW/dr and the viscosity weight for the chosen kernel and h
    kernel_w: f32,
    kernel_dw: f32,
    kernel_laplacian: f32,
    // [limits]: above either, dt is halved for the next steps (timestep.wgsl)
    max_density_error: f32,
    // 1 / cell edge of the neighbour grid per axis (h/2 dense, h hash; stretched to tile a
    // periodic axis)
    inv_cell_size: vec3<f32>,
    // max_mach c0
    speed_bound: f32,
    // 1 / period along a periodic axis, 0 along a wall axis
    inv_period: vec3<f32>,
    // > 0: speeds are clamped to this (integrate.wgsl)
    velocity_cap: f32,
    // the fastest a scripted solid's point can move (src/scene/spawn.rs `Scene::solid_speed_bound`,
    // 0 without one): the time step's CFL condition takes no lower flow speed (timestep.wgsl)
    solid_speed: f32,
}

@group(0) @binding(auto) var<uniform> params: SimParams;


struct StepState {
    dt: f32,
    // simulated time, as a compensated (Kahan) sum so long runs do not drift in f32
    time: f32,
    time_compensation: f32,
    steps: u32,
    max_speed_bits: atomic<u32>,
    max_acceleration_bits: atomic<u32>,
    wall_corrections: atomic<u32>,
    // steps after which the density error or speed bound was exceeded, so dt was halved
    dt_cuts: u32,
    last_max_speed: f32,
    last_max_acceleration: f32,
    // the stability bound before clamping to [dt_min, dt_max]
    last_dt_bound: f32,
    // dt the controller chose for the last step that advanced time, before that step was
    // shortened to land on the target time (dt is 0 once the target is reached)
    last_step_dt: f32,
    max_density_error_bits: atomic<u32>,
    // factor the stability bound is multiplied by: halved on every cut, recovering by 10% a step
    dt_scale: f32,
    // the first fault: (sorted particle index << 4) | FAULT_* code, NO_FAULT when none; for
    // FAULT_DT_BELOW_MIN the index field holds the LIMIT_* condition instead
    fault: atomic<u32>,
    // the step the fault happened in, NO_FAULT when none
    fault_step: atomic<u32>,
    // LIMIT_* condition that set the last dt
    dt_limit: u32,
    last_max_density_error: f32,
    // particles whose speed was clamped to params.velocity_cap
    speed_clamps: atomic<u32>,
    // LIMIT_DENSITY_CUT or LIMIT_SPEED_CUT: what caused the latest cut
    last_cut: u32,
}

@group(0) @binding(auto) var<storage, read_write> state: StepState;

// The dt a position-based projection at a step's start spans (PBF: solver/pbf/, before this
// step's time step): the last step's as its controller chose it, so a step shortened to land on
// a target time, which predicted a fraction of the motion, has the rest removed as well.
fn projection_dt() -> f32 {
    return max(state.dt, state.last_step_dt);
}

// The span a PBF body's pressure load is read as a force over, after the time step (the loads
// and bodies passes): the dt the controller chose for this step (or, at a reached target, for
// the last one), whether or not it was shortened, so that a step shortened to land on a time
// reads no spike; the bodies pass gives the body that load times it.
fn kick_span() -> f32 {
    return state.last_step_dt;
}

#if OPEN_FLOW
// The particle population of a scene with emitters or drains (src/sim/flow.rs `Population`):
// slots 0..alive hold the live particles, in the order the last step left them; the emission
// pass appends to them and the drain count shortens them (shaders/flow/).
struct Population {
    alive: u32,
    emitted: u32,
    drained: u32,
    // points of layers left out whole because the buffers were full (alive + layer > capacity)
    refused: u32,
    // points of emitted layers left out because fluid was in the way
    blocked: u32,
    // the id the next emitted particle gets
    next_id: u32,
    // workgroups of a particle pass over the live particles: the partial sums to add up
    groups: u32,
    _pad0: u32,
    // per nozzle: the layers it has handled (emitted, refused or blocked)
    layers: array<u32, 8>,
}

@group(0) @binding(auto) var<storage, read_write> population: Population;

// The workgroups (x, y) of a pass of `size` invocations over `items`, split over two dimensions
// as the host splits them (src/gpu/compute.rs `Workgroups::for_items`).
fn live_workgroups(items: u32, size: u32) -> vec2<u32> {
    let count = (items + size - 1u) / size;
    if (count <= 65535u) {
        return vec2<u32>(count, 1u);
    }
    let y = (count + 65534u) / 65535u;
    return vec2<u32>((count + y - 1u) / y, y);
}
#endif

// The particles a pass works on, slots 0..live_count(): every slot of a closed scene
// (params.particle_count), the live ones where emitters and drains change the count on the GPU.
fn live_count() -> u32 {
#if OPEN_FLOW
    return population.alive;
#else
    return params.particle_count;
#endif
}


const NO_FAULT: u32 = 0xffffffffu;
const FAULT_POSITION: u32 = 1u;
const FAULT_VELOCITY: u32 = 2u;
const FAULT_DENSITY: u32 = 3u;
const FAULT_PRESSURE: u32 = 4u;
const FAULT_ACCELERATION: u32 = 5u;
const FAULT_DT_BELOW_MIN: u32 = 6u;

const LIMIT_CFL: u32 = 0u;
const LIMIT_VISCOUS: u32 = 1u;
const LIMIT_FORCE: u32 = 2u;
const LIMIT_DT_MAX: u32 = 3u;
const LIMIT_FIXED: u32 = 4u;
// the bound was scaled down after the density error (or the speed) exceeded its limit
const LIMIT_DENSITY_CUT: u32 = 5u;
const LIMIT_SPEED_CUT: u32 = 6u;

// NaN and infinities have every exponent bit set; reading the bits keeps the test from being
// folded away by fast-math assumptions.
fn is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

fn is_finite3(v: vec3<f32>) -> bool {
    return is_finite(v.x) && is_finite(v.y) && is_finite(v.z);
}

fn workgroup_index(wid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return wid.x + wid.y * nwg.x;
}

fn global_index(wid: vec3<u32>, nwg: vec3<u32>, lid: u32) -> u32 {
    return workgroup_index(wid, nwg) * WORKGROUP_SIZE + lid;
}
