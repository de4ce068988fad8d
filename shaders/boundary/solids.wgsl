// The solids boundary model (src/boundary/solids/mod.rs): obstacles and containers of any shape
// (boundary/solid_shapes.wgsl), each seen from a particle as the plane wall tangent to its
// nearest surface point, with the box walls' mirrored lattice (boundary/wall_table.wgsl) at the
// distance d from it along its normal n. Per solid, from the table at d:
//   coverage Phi, push Gamma n (1/m), no-slip weight Lambda (1/m^2) and the hydrostatic
//   extrapolation -(g . n) Pi n - Sigma (g - (g . n) n) (the box walls' per axis, turned onto n)
// and over the solids the product rule: the coverage is 1 - prod (1 - Phi_s), and each solid's
// push, drag and extrapolation is scaled by the other solids' (1 - Phi), as the box walls combine
// their axes. Exact for plane faces; at an obstacle's convex edge or corner, where the solid
// fills less of the kernel than the tangent plane, it overstates the coverage (src/boundary/
// solids/mod.rs says by how much).
// Hooks here: coverage (the density pass), pressure acceleration and push (the forces site).
// in:  params, solids (boundary/solids_params.wgsl), wall_table

struct SolidTerms {
    missing: f32,
    push: vec3<f32>,
    drag: f32,
    hydrostatic: vec3<f32>,
}

// One solid's terms at x, alone.
fn solid_terms(s: Solid, x: vec3<f32>) -> SolidTerms {
    let surface = solid_surface(s, x);
    let sample = wall_sample(surface.x);
    let n = surface.yzw;
    let g = params.gravity;
    let g_normal = dot(g, n);
    let inv_h = params.inv_h;
    return SolidTerms(
        sample.terms.x,
        sample.terms.y * inv_h * n,
        sample.terms.z * inv_h * inv_h,
        -g_normal * sample.terms.w * n - sample.hydrostatic.x * (g - g_normal * n),
    );
}

// Every solid's terms at x, combined by the product rule.
fn solids_terms(x: vec3<f32>) -> SolidTerms {
    var total = SolidTerms(0.0, vec3<f32>(0.0), 0.0, vec3<f32>(0.0));
    var left = 1.0;
    for (var k = 0u; k < solids.count; k++) {
        let terms = solid_terms(solids.solids[k], x);
        let others = 1.0 - terms.missing;
        total.push = total.push * others + terms.push * left;
        total.drag = total.drag * others + terms.drag * left;
        total.hydrostatic = total.hydrostatic * others + terms.hydrostatic * left;
        left *= others;
    }
    total.missing = 1.0 - left;
    return total;
}

// The kernel fraction the solids cover at x.
fn solids_coverage(x: vec3<f32>) -> f32 {
    return solids_terms(x).missing;
}

// The pressure push of terms on a particle of pressure p and density rho, the fluid's pressure
// at it being p_wall: the mirrored particles at rho with p_b = p_wall + rho g . (x_b - x).
fn solid_push(terms: SolidTerms, p: f32, p_wall: f32, rho: f32) -> vec3<f32> {
    return ((p + p_wall) / rho) * terms.push + terms.hydrostatic;
}

// The solids' kernel gradient at x, the factor of (p + p_wall) / rho in their push.
fn solids_push(x: vec3<f32>) -> vec3<f32> {
    return solids_terms(x).push;
}

fn solids_pressure_acceleration(x: vec3<f32>, p: f32, p_wall: f32, rho: f32) -> vec3<f32> {
    return solid_push(solids_terms(x), p, p_wall, rho);
}
