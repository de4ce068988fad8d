// Per-workgroup partial statistics, summed on the host in f64 (a fixed tree order, so the numbers
// are reproducible): kinetic energy, potential energy relative to the domain's lowest corner,
// sum and max of the density error rho/rho0 - 1, max speed, non-finite particles, particles
// outside the box.
// in:  params, position, velocity, density (all in the same, sorted order)
// out: statistics_partials[8 * workgroup + k], k as in src/sim/stats.rs

@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read_write> statistics_partials: array<f32>;

const STAT_COUNT: u32 = 7u;
const LARGEST: f32 = 3.0e38;

var<workgroup> sums: array<array<f32, 7>, WORKGROUP_SIZE>;

fn particle_statistics(i: u32) -> array<f32, 7> {
    var s = array<f32, 7>(0.0, 0.0, 0.0, -LARGEST, 0.0, 0.0, 0.0);
    let x = position[i].xyz;
    let v = velocity[i].xyz;
    let rho = density[i];
    let finite = is_finite(x.x) && is_finite(x.y) && is_finite(x.z) && is_finite(v.x) && is_finite(v.y)
        && is_finite(v.z) && is_finite(rho);
    if (!finite) {
        s[5] = 1.0;
        return s;
    }
    let error = rho / params.rest_density - 1.0;
    s[0] = 0.5 * params.mass * dot(v, v);
    s[1] = -params.mass * dot(params.gravity, x - params.domain_min);
    s[2] = error;
    s[3] = error;
    s[4] = length(v);
    let outside = any(x < params.domain_min) || any(x > params.domain_max);
    s[6] = select(0.0, 1.0, outside);
    return s;
}

fn combine(a: array<f32, 7>, b: array<f32, 7>) -> array<f32, 7> {
    return array<f32, 7>(a[0] + b[0], a[1] + b[1], a[2] + b[2], max(a[3], b[3]), max(a[4], b[4]),
                         a[5] + b[5], a[6] + b[6]);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    var s = array<f32, 7>(0.0, 0.0, 0.0, -LARGEST, 0.0, 0.0, 0.0);
    if (i < live_count()) {
        s = particle_statistics(i);
    }
    sums[lid] = s;
    for (var stride = WORKGROUP_SIZE / 2u; stride > 0u; stride = stride >> 1u) {
        workgroupBarrier();
        if (lid < stride) {
            sums[lid] = combine(sums[lid], sums[lid + stride]);
        }
    }
    workgroupBarrier();
    if (lid == 0u) {
        let w = workgroup_index(wid, nwg);
        let total = sums[0];
        for (var k = 0u; k < STAT_COUNT; k++) {
            statistics_partials[8u * w + k] = total[k];
        }
    }
}
