// The solids' no-slip drag (src/boundary/solids/mod.rs, scenes with domain.no_slip): the box
// walls' mirrored velocity (boundary/box_walls_drag.wgsl) at each solid's tangent plane,
// a_i -= (mu / rho_i) Lambda (v_i - u), u the wall's velocity (zero but for a moving solid). A
// forces-pass hook (boundary_drag); composed with solids.wgsl and forces/params.wgsl.
// in:  params, forces, solids, wall_table

fn solid_drag(terms: SolidTerms, v: vec3<f32>, rho: f32) -> vec3<f32> {
#if MOVING_SOLIDS
    return forces.dynamic_viscosity / rho * (terms.drag * v - terms.dragged);
#else
    return forces.dynamic_viscosity / rho * terms.drag * v;
#endif
}

fn solids_drag(x: vec3<f32>, v: vec3<f32>, rho: f32) -> vec3<f32> {
    return solid_drag(solids_terms(x), v, rho);
}
