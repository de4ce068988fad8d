// Symplectic Euler (seed eqs. 12-13): v += dt a, then x += dt v with the new v; with a velocity
// cap (params.velocity_cap > 0) speeds are clamped to it. Then the box walls: a particle past a
// wall is put back on it, its normal velocity reversed and scaled by the restitution if it still
// points outward, its tangential velocity reduced by the friction; one past a periodic face
// (PERIODIC) re-enters through the opposite face. No particle can leave the box.
// A step with dt = 0 (a reached target, or a fault) copies the state through unchanged, so a NaN
// acceleration cannot leak into it; a particle whose update is not finite keeps its old state
// and records the fault. Writes the new state back in the sorted order, which becomes the order
// the next step starts from.
// in:  params, state.dt, sorted_position, sorted_velocity, sorted_id, acceleration
// out: position, velocity, particle_id; state.wall_corrections (particles put back),
//      state.speed_clamps, state.fault

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read_write> state: StepState;
@group(0) @binding(2) var<storage, read> sorted_position: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> sorted_id: array<u32>;
@group(0) @binding(5) var<storage, read> acceleration: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> position: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> velocity: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> particle_id: array<u32>;

fn capped(v: vec3<f32>) -> vec3<f32> {
    let speed = length(v);
    if (params.velocity_cap > 0.0 && speed > params.velocity_cap) {
        atomicAdd(&state.speed_clamps, 1u);
        return v * (params.velocity_cap / speed);
    }
    return v;
}

#if PERIODIC
// A particle that left through a periodic face comes back in through the opposite one.
fn wrap_periodic(x: vec3<f32>) -> vec3<f32> {
    return x - (params.domain_max - params.domain_min) * floor((x - params.domain_min) * params.inv_period);
}
#endif

// Puts a particle that left the box back on the wall; returns whether it had to.
fn resolve_walls(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    var corrected = false;
    for (var k = 0; k < 3; k++) {
        if (params.inv_period[k] > 0.0) {
            continue;
        }
        var outward = 0.0;
        if ((*x)[k] < params.domain_min[k]) {
            (*x)[k] = params.domain_min[k];
            outward = -1.0;
        } else if ((*x)[k] > params.domain_max[k]) {
            (*x)[k] = params.domain_max[k];
            outward = 1.0;
        }
        if (outward != 0.0) {
            corrected = true;
            let normal_speed = (*v)[k];
            *v *= 1.0 - params.friction;
            (*v)[k] = normal_speed;
            if (normal_speed * outward > 0.0) {
                (*v)[k] = -params.restitution * normal_speed;
            }
        }
    }
    return corrected;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= params.particle_count) {
        return;
    }
    let dt = state.dt;
    let x_old = sorted_position[i].xyz;
    let v_old = sorted_velocity[i].xyz;
    var x = x_old;
    var v = v_old;
    if (dt > 0.0) {
        v = capped(v_old + dt * acceleration[i].xyz);
        x = x_old + dt * v;
#if PERIODIC
        x = wrap_periodic(x);
#endif
        if (resolve_walls(&x, &v)) {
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
