// The impulses the particles' corrections give the bodies, under DYNAMIC_BODIES: a particle that
// a body's correction puts back changes its velocity by dv (boundary/solids_correct.wgsl), and
// the body takes -m dv at that point, so fluid and bodies keep their momentum through collisions
// as through the boundary's push (src/boundary/solids/body.rs). Summed in integer atomics, 6 a
// body (the impulse xyz, its moment about the body's centre xyz) in units of
// body_params.impulse_unit.x N s (the particle mass times 1e-5 m/s: a sum of integers does not
// depend on the order the particles add in), by the integration's correction; the bodies pass
// applies them at the start of the next step and zeroes them.
// in/out: body_impulses

#if DYNAMIC_BODIES
const BODY_IMPULSE_COUNTS: u32 = 6u;

@group(0) @binding(auto) var<storage, read_write> body_impulses: array<atomic<i32>>;

// Adds the impulse j (N s), given at the point x, to body k's.
fn add_body_impulse(k: u32, j: vec3<f32>, x: vec3<f32>) {
    let moment = cross(x - body_state[k].position.xyz, j);
    let unit = body_params.impulse_unit.x;
    for (var c = 0u; c < 3u; c++) {
        atomicAdd(&body_impulses[BODY_IMPULSE_COUNTS * k + c], i32(round(j[c] / unit)));
        atomicAdd(&body_impulses[BODY_IMPULSE_COUNTS * k + 3u + c], i32(round(moment[c] / unit)));
    }
}

// Body k's summed impulse and moment (N s, N m s), zeroed.
fn take_body_impulse(k: u32) -> array<vec3<f32>, 2> {
    var sums = array<vec3<f32>, 2>(vec3<f32>(0.0), vec3<f32>(0.0));
    let unit = body_params.impulse_unit.x;
    for (var c = 0u; c < 3u; c++) {
        sums[0][c] = f32(atomicExchange(&body_impulses[BODY_IMPULSE_COUNTS * k + c], 0)) * unit;
        sums[1][c] = f32(atomicExchange(&body_impulses[BODY_IMPULSE_COUNTS * k + 3u + c], 0)) * unit;
    }
    return sums;
}
#endif
