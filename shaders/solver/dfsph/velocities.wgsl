// DFSPH's per-particle bookkeeping around its two solves (no neighbours):
//   begin_divergence: the solve starts from the step's velocity, v = sorted_velocity, with
//                     WARM_START of the last step's divergence stiffness as its first increment (the
//                     warm start,
//                     read through sorted_order from dfsph_carried, which the last step left in
//                     its order)
//   begin_density:    v* = v + dt a (a: the accelerations pass and the stir), warm start likewise
//                     (dfsph_warm keeps both warm starts in this step's order)
//   finish:           the acceleration integration applies, (v* - sorted_velocity) / dt, so the
//                     boundaries' corrections and the velocity cap act as for every solver; the
//                     pressure p = (kappa + kappa_div / dt) rho^2 / rho0 that both solves applied
//                     over the step (the divergence kappa is stored times dt); the totals carried
//                     to the next step, but for a step shortened to land on a target time, which
//                     passes its own warm start on and reports it (its totals answer a fraction of
//                     a step)
// in:  params, state.dt, sorted_order, sorted_velocity, density, acceleration (begin_density)
// in/out: dfsph_velocity, dfsph_kappa, dfsph_stiffness, dfsph_carried, dfsph_warm, acceleration,
//         pressure

@group(0) @binding(auto) var<storage, read> sorted_order: array<u32>;
@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read_write> acceleration: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> pressure: array<f32>;
@group(0) @binding(auto) var<storage, read_write> dfsph_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> dfsph_kappa: array<f32>;
@group(0) @binding(auto) var<storage, read_write> dfsph_stiffness: array<vec2<f32>>;
@group(0) @binding(auto) var<storage, read_write> dfsph_carried: array<vec2<f32>>;
@group(0) @binding(auto) var<storage, read_write> dfsph_warm: array<vec2<f32>>;

// The share of the last step's stiffness a solve starts from (src/reference/dfsph.rs
// `WARM_START`: with all of it a settling tank bounced without end).
const WARM_START: f32 = 0.5;

@compute @workgroup_size(WORKGROUP_SIZE)
fn begin_divergence(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                    @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    dfsph_velocity[i] = sorted_velocity[i];
    let warm = dfsph_carried[sorted_order[i]];
    dfsph_warm[i] = warm;
    dfsph_kappa[i] = WARM_START * warm.y;
    dfsph_stiffness[i] = vec2<f32>(0.0);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn begin_density(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                 @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    dfsph_velocity[i] += vec4<f32>(state.dt * acceleration[i].xyz, 0.0);
    dfsph_kappa[i] = WARM_START * dfsph_warm[i].x;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn finish(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
          @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    let dt = state.dt;
    let change = dfsph_velocity[i].xyz - sorted_velocity[i].xyz;
    acceleration[i] = vec4<f32>(select(vec3<f32>(0.0), change / dt, dt > 0.0), 0.0);
    // A step shortened to land on a target time (or not taken) passes its own warm start on, and
    // reports it as its pressure: its totals answer a fraction of a step.
    let whole = dt > 0.0 && dt >= state.last_step_dt;
    let stiffness = select(dfsph_warm[i], dfsph_stiffness[i], whole);
    dfsph_carried[i] = stiffness;
    let rho = density[i];
    let step = select(state.last_step_dt, dt, whole);
    let divergence = select(0.0, stiffness.y / step, step > 0.0);
    pressure[i] = (stiffness.x + divergence) * rho * rho / params.rest_density;
}
