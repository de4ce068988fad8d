// The mouse stir: particles within `radius` of the ray under the cursor (along the whole ray, so
// the stir reaches through the fluid rather than only its first surface) are driven towards a
// stir velocity: speed `speed` along the mode's direction (away from the ray, towards it, or
// around it), weighted by (1 - d/radius)^2. The acceleration relaxes the particle's velocity
// component along that direction towards the stir speed over `response_time` and never exceeds
// speed / response_time, so stirring bounds both the force and the speed it can give. The pass is
// recorded only while the interaction is active.
// in:  params, stir, sorted_position, sorted_velocity
// in/out: acceleration (adds the stir), state.max_acceleration_bits (so dt sees the stir)

const STIR_PUSH: u32 = 0u;
const STIR_PULL: u32 = 1u;
const STIR_SWIRL: u32 = 2u;

struct StirParams {
    origin: vec3<f32>,
    radius: f32,
    // unit length
    direction: vec3<f32>,
    speed: f32,
    mode: u32,
    response_time: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(auto) var<uniform> stir: StirParams;
@group(0) @binding(auto) var<storage, read> sorted_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> acceleration: array<vec4<f32>>;

// Unit direction the stir drives a particle at offset `radial` (perpendicular to the ray) along.
fn stir_direction(radial: vec3<f32>, distance: f32) -> vec3<f32> {
    let outward = radial / distance;
    if (stir.mode == STIR_PUSH) {
        return outward;
    }
    if (stir.mode == STIR_PULL) {
        return -outward;
    }
    return cross(stir.direction, outward);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    let offset = sorted_position[i].xyz - stir.origin;
    let radial = offset - dot(offset, stir.direction) * stir.direction;
    let distance = length(radial);
    // On the axis the push/pull/swirl direction is undefined: leave those particles alone.
    if (distance >= stir.radius || distance < 1e-6 * stir.radius) {
        return;
    }
    let falloff = (1.0 - distance / stir.radius) * (1.0 - distance / stir.radius);
    let e = stir_direction(radial, distance);
    let shortfall = stir.speed - dot(sorted_velocity[i].xyz, e);
    let drive = falloff * clamp(shortfall / stir.response_time, 0.0, stir.speed / stir.response_time);
    let a = acceleration[i].xyz + drive * e;
    acceleration[i] = vec4<f32>(a, 0.0);
    atomicMax(&state.max_acceleration_bits, bitcast<u32>(length(a)));
}
