// Box walls as a continuation of the fluid lattice (src/boundary/wall.rs): the fluid missing
// beyond each wall plane within h is restored from a per-scene table. Needs `params` and
// `wall_table: array<vec2<f32>>` (256 samples over q = d/h in [0, 1] of [Phi, h Gamma]).
//   wall_density_fraction(x): 1 - prod_axes (1 - Phi_axis)   (density += rho0 * this)
//   wall_push(x):             Gamma_axis n scaled by the other axes' (1 - Phi)
//                             (1/m, into the box; acceleration += p/rho * this)

const WALL_TABLE_LAST: u32 = 255u;

fn wall_sample(d: f32) -> vec2<f32> {
    let q = d * params.inv_h;
    if (q >= 1.0) {
        return vec2<f32>(0.0);
    }
    let t = max(q, 0.0) * f32(WALL_TABLE_LAST);
    let k = min(u32(t), WALL_TABLE_LAST - 1u);
    return mix(wall_table[k], wall_table[k + 1u], t - f32(k));
}

// Per axis: the fraction missing beyond its two walls, and its push (1/m, into the box).
fn axis_terms(x: vec3<f32>, axis: i32) -> vec2<f32> {
    let low = wall_sample(x[axis] - params.domain_min[axis]);
    let high = wall_sample(params.domain_max[axis] - x[axis]);
    return vec2<f32>(low.x + high.x, (low.y - high.y) * params.inv_h);
}

fn wall_density_fraction(x: vec3<f32>) -> f32 {
    let inside = vec3<f32>(1.0) - vec3<f32>(axis_terms(x, 0).x, axis_terms(x, 1).x, axis_terms(x, 2).x);
    return 1.0 - inside.x * inside.y * inside.z;
}

fn wall_push(x: vec3<f32>) -> vec3<f32> {
    let tx = axis_terms(x, 0);
    let ty = axis_terms(x, 1);
    let tz = axis_terms(x, 2);
    let inside = vec3<f32>(1.0 - tx.x, 1.0 - ty.x, 1.0 - tz.x);
    return vec3<f32>(tx.y * inside.y * inside.z, ty.y * inside.x * inside.z, tz.y * inside.x * inside.y);
}
