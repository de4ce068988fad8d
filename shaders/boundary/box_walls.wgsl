// The box-walls boundary model (src/boundary/box_walls.rs): the walls as a continuation of the
// fluid lattice. The fluid missing beyond each wall plane within h is restored from a per-scene
// table, `box_walls_table`: 256 samples over q = d/h in [0, 1] of [Phi, h Gamma, h^2 Lambda, 0]. A
// periodic axis has no walls.
//   missing: 1 - prod_axes (1 - Phi_axis)                (box_walls_density = rho0 * this)
//   push:    Gamma_axis n scaled by the other axes' (1 - Phi)
//                                                        (1/m, into the box; box_walls_pressure_acceleration
//                                                        = p rho0/rho^2 * this)
//   drag:    sum_axes Lambda_axis scaled by the other axes' (1 - Phi)
//                                                        (1/m^2; no-slip: box_walls_drag.wgsl)
// Hooks here: density (the density pass) and pressure acceleration (the forces pass).
// in:  params, box_walls_table

@group(0) @binding(auto) var<storage, read> box_walls_table: array<vec4<f32>>;

const BOX_WALLS_TABLE_LAST: u32 = 255u;

struct BoxWallTerms {
    missing: f32,
    push: vec3<f32>,
    drag: f32,
}

fn box_walls_sample(d: f32) -> vec4<f32> {
    let q = d * params.inv_h;
    if (q >= 1.0) {
        return vec4<f32>(0.0);
    }
    let t = max(q, 0.0) * f32(BOX_WALLS_TABLE_LAST);
    let k = min(u32(t), BOX_WALLS_TABLE_LAST - 1u);
    return mix(box_walls_table[k], box_walls_table[k + 1u], t - f32(k));
}

// Per axis, from its two walls: the fraction missing, the push (1/m, into the box) and the drag
// weight (1/m^2).
fn box_walls_axis_terms(x: vec3<f32>, axis: i32) -> vec3<f32> {
    if (params.inv_period[axis] > 0.0) {
        return vec3<f32>(0.0);
    }
    let low = box_walls_sample(x[axis] - params.domain_min[axis]);
    let high = box_walls_sample(params.domain_max[axis] - x[axis]);
    let inv_h = params.inv_h;
    return vec3<f32>(low.x + high.x, (low.y - high.y) * inv_h, (low.z + high.z) * inv_h * inv_h);
}

fn box_walls_terms(x: vec3<f32>) -> BoxWallTerms {
    let tx = box_walls_axis_terms(x, 0);
    let ty = box_walls_axis_terms(x, 1);
    let tz = box_walls_axis_terms(x, 2);
    let inside = vec3<f32>(1.0) - vec3<f32>(tx.x, ty.x, tz.x);
    let others = vec3<f32>(inside.y * inside.z, inside.x * inside.z, inside.x * inside.y);
    return BoxWallTerms(
        1.0 - inside.x * inside.y * inside.z,
        vec3<f32>(tx.y, ty.y, tz.y) * others,
        dot(vec3<f32>(tx.z, ty.z, tz.z), others),
    );
}

// The density the walls add at x: rho0 times the kernel fraction beyond them.
fn box_walls_density(x: vec3<f32>) -> f32 {
    return params.rest_density * box_walls_terms(x).missing;
}

// The walls' pressure push at x on a particle of pressure p and density rho: the gradient of
// their density share rho0 Phi, so the walls give back the energy they store.
fn box_walls_pressure_acceleration(x: vec3<f32>, p: f32, rho: f32) -> vec3<f32> {
    return p * params.rest_density / (rho * rho) * box_walls_terms(x).push;
}
