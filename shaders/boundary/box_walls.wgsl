// The box-walls boundary model (src/boundary/box_walls.rs): the walls as mirrored fluid continuing
// the lattice. The fluid missing beyond each wall plane within h comes from the per-scene table
// of boundary/wall_table.wgsl. A periodic axis has no walls. Per point:
//   missing: 1 - prod_axes (1 - Phi_axis)        (box_walls_coverage; density rho = S / (1 - this))
//   push:    Gamma_axis n, lift: Pi_axis, shear: Sigma_axis, each scaled by the other axes' (1 - Phi)
//            (box_walls_pressure_acceleration = (p + p_wall)/rho push - g_axis lift along the axis
//            - (g - g_axis) shear across it)
//   drag:    sum_axes Lambda_axis scaled by the other axes' (1 - Phi)
//                                                (1/m^2; no-slip: box_walls_drag.wgsl)
// Hooks here: coverage (the density pass), pressure acceleration and push (the forces site).
// in:  params, wall_table (boundary/wall_table.wgsl)

struct BoxWallTerms {
    missing: f32,
    push: vec3<f32>,
    drag: f32,
    lift: vec3<f32>,
    shear: vec3<f32>,
}

// Per axis, from its two walls: the fraction missing, the push (1/m, into the box), the drag
// weight (1/m^2) and the lift (dimensionless).
fn box_walls_axis_terms(x: vec3<f32>, axis: i32) -> WallSample {
    if (params.inv_period[axis] > 0.0) {
        return WallSample(vec4<f32>(0.0), vec4<f32>(0.0));
    }
    let low = wall_sample(x[axis] - params.domain_min[axis]);
    let high = wall_sample(params.domain_max[axis] - x[axis]);
    let inv_h = params.inv_h;
    let l = low.terms;
    let u = high.terms;
    return WallSample(
        vec4<f32>(l.x + u.x, (l.y - u.y) * inv_h, (l.z + u.z) * inv_h * inv_h, l.w + u.w),
        low.hydrostatic + high.hydrostatic,
    );
}

fn box_walls_terms(x: vec3<f32>) -> BoxWallTerms {
    let sx = box_walls_axis_terms(x, 0);
    let sy = box_walls_axis_terms(x, 1);
    let sz = box_walls_axis_terms(x, 2);
    let tx = sx.terms;
    let ty = sy.terms;
    let tz = sz.terms;
    let inside = vec3<f32>(1.0) - vec3<f32>(tx.x, ty.x, tz.x);
    let others = vec3<f32>(inside.y * inside.z, inside.x * inside.z, inside.x * inside.y);
    return BoxWallTerms(
        1.0 - inside.x * inside.y * inside.z,
        vec3<f32>(tx.y, ty.y, tz.y) * others,
        dot(vec3<f32>(tx.z, ty.z, tz.z), others),
        vec3<f32>(tx.w, ty.w, tz.w) * others,
        vec3<f32>(sx.hydrostatic.x, sy.hydrostatic.x, sz.hydrostatic.x) * others,
    );
}

// The kernel fraction the walls cover at x.
fn box_walls_coverage(x: vec3<f32>) -> f32 {
    return box_walls_terms(x).missing;
}

// The walls' kernel gradient at x, the factor of (p + p_wall) / rho in their push.
fn box_walls_push(x: vec3<f32>) -> vec3<f32> {
    return box_walls_terms(x).push;
}

// The walls' pressure push at x on a particle of pressure p and density rho, the fluid's pressure
// there being p_wall: the pair form with mirrored particles at rho and p_b = p_wall + rho g . (x_b - x).
fn box_walls_pressure_acceleration(x: vec3<f32>, p: f32, p_wall: f32, rho: f32) -> vec3<f32> {
    let terms = box_walls_terms(x);
    let g = params.gravity;
    let hydrostatic = -g * (terms.lift - terms.shear) - g * (terms.shear.x + terms.shear.y + terms.shear.z);
    return ((p + p_wall) / rho) * terms.push + hydrostatic;
}
