// Symplectic Euler (seed eqs. 12-13): v += dt a, then x += dt v with the new v; with a velocity
// cap (params.velocity_cap > 0) speeds are clamped to it. Then the boundary models correct the
// new state, given the step's displacement and its dt (boundary_correct: the periodic model wraps a particle
// that left through a periodic face back in through the opposite one, the box walls put one past
// a wall back on it, the solids one inside a solid back where it entered), so no particle can
// leave the box or end inside a solid.
// A step with dt = 0 (a reached target, or a fault) copies the state through unchanged, so a NaN
// acceleration cannot leak into it; a particle whose update is not finite keeps its old state
// and records the fault. Writes the new state back in the sorted order, which becomes the order
// the next step starts from.
// in:  params, state.dt, sorted_position, sorted_velocity, sorted_id, acceleration
// out: position, velocity, particle_id; state.wall_corrections (particles a boundary put back),
//      state.speed_clamps, state.fault

@group(0) @binding(auto) var<storage, read> sorted_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> sorted_id: array<u32>;
@group(0) @binding(auto) var<storage, read> acceleration: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> particle_id: array<u32>;

fn capped(v: vec3<f32>) -> vec3<f32> {
    let speed = length(v);
    if (params.velocity_cap > 0.0 && speed > params.velocity_cap) {
        atomicAdd(&state.speed_clamps, 1u);
        return v * (params.velocity_cap / speed);
    }
    return v;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    let dt = state.dt;
    let x_old = sorted_position[i].xyz;
    let v_old = sorted_velocity[i].xyz;
    var x = x_old;
    var v = v_old;
    if (dt > 0.0) {
        v = capped(v_old + dt * acceleration[i].xyz);
        let moved = dt * v;
        x = x_old + moved;
        if (boundary_correct(moved, dt, &x, &v)) {
            atomicAdd(&state.wall_corrections, 1u);
        }
        if (!is_finite3(x) || !is_finite3(v)) {
            record_fault(i, select(FAULT_VELOCITY, FAULT_POSITION, is_finite3(v)), state.steps);
            x = x_old;
            v = v_old;
        }
    }
    position[i] = vec4<f32>(x, 1.0);
    velocity[i] = vec4<f32>(v, 0.0);
    particle_id[i] = sorted_id[i];
}
