// PBF's per-particle bookkeeping around its projection (no neighbours; src/sim/solver/pbf.rs):
//   begin:  the projection starts from the positions the last step predicted, y = sorted_position
//           (and, with bodies, no kicks from them yet: pbf_body_kick)
//   displace: y += delta, then the boundary models' correction (boundary_correct: back on a wall,
//           out of a solid, wrapped along a periodic axis), so no iteration leaves the domain; a
//           body takes the reaction of the velocity its correction gives (solids_correct.wgsl)
//   finish: the projected state: the velocity takes the projection's displacement over the last
//           step's dt (the one the controller chose, if the step was shortened to land on a
//           target time), v = sorted_velocity + (y - sorted_position) / dt (to the nearest image
//           along a periodic axis), and y becomes the step's position; the pressure is the one
//           the multipliers applied, p = (sum lambda) rho^2 / (rho0 dt^2) (the displacement
//           -gamma V sum (lambda_i + lambda_j) grad W over a step is dt^2 times the pressure
//           acceleration of the stiffness lambda / dt^2); the largest compression for the time
//           step. A step after one that did not move (the first, one after a reached target)
//           leaves its state as it is.
// in:  params, state.dt, sorted_velocity, density, pbf_delta, pbf_lambda_total
// in/out: sorted_position, pbf_position, pbf_lambda_total and pbf_body_kick (zeroed by begin),
//         sorted_velocity or (PBF_XSPH) pbf_velocity, pressure; state.max_density_error_bits

@group(0) @binding(auto) var<storage, read_write> sorted_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read> pbf_delta: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> pbf_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> pbf_lambda_total: array<f32>;
@group(0) @binding(auto) var<storage, read_write> pressure: array<f32>;
#if PBF_XSPH
@group(0) @binding(auto) var<storage, read_write> pbf_velocity: array<vec4<f32>>;
#endif
#if DYNAMIC_BODIES
@group(0) @binding(auto) var<storage, read_write> pbf_body_kick: array<vec4<f32>>;
#endif

var<workgroup> workgroup_max_density_error: atomic<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn begin(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
         @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    pbf_position[i] = sorted_position[i];
    pbf_lambda_total[i] = 0.0;
#if DYNAMIC_BODIES
    for (var k = 0u; k < solids.count; k++) {
        pbf_body_kick[body_kick_slot(i, k)] = vec4<f32>(0.0);
    }
#endif
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn displace(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    let delta = pbf_delta[i].xyz;
    var y = pbf_position[i].xyz + delta;
    // The correction's velocity change is not this step's to make: the velocity follows y. The
    // displacement takes no time (a moving solid is where the step starts).
    var unused = vec3<f32>(0.0);
    boundary_correct(delta, 0.0, &y, &unused);
    pbf_position[i] = vec4<f32>(y, 1.0);
}

// The projected velocity of particle i.
fn projected(i: u32) -> vec4<f32> {
    let v = sorted_velocity[i];
    if (state.dt <= 0.0) {
        return v;
    }
    // Over the dt the last step chose, not the fraction a step shortened to land on a time took.
    let dt = projection_dt();
    let y = pbf_position[i];
    let moved = separation(y.xyz, sorted_position[i].xyz);
    sorted_position[i] = y;
    let rho = density[i];
    pressure[i] = pbf_lambda_total[i] * rho * rho / (params.rest_density * dt * dt);
    return v + vec4<f32>(moved / dt, 0.0);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn finish(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
          @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < live_count()) {
        let v = projected(i);
#if PBF_XSPH
        pbf_velocity[i] = v;
#else
        sorted_velocity[i] = v;
#endif
        let compression = max(density[i] / params.rest_density - 1.0, 0.0);
        atomicMax(&workgroup_max_density_error, bitcast<u32>(select(0.0, compression, is_finite(compression))));
    }
    workgroupBarrier();
    if (lid == 0u) {
        atomicMax(&state.max_density_error_bits, atomicLoad(&workgroup_max_density_error));
    }
}
