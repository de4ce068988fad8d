// The solids boundary model (src/boundary/solids/mod.rs): obstacles and containers of any shape
// (boundary/solid_shapes.wgsl), each seen from a particle as the plane wall tangent to its
// nearest surface point, with the box walls' mirrored lattice (boundary/wall_table.wgsl) at the
// distance d from it along its normal n (a sphere's table its own, the plane's scaled for its
// curvature: boundary/solid_curved_table.wgsl). Per solid, from the table at d:
//   coverage Phi, push Gamma n (1/m), no-slip weight Lambda (1/m^2) and the hydrostatic
//   extrapolation -(g . n) Pi n - Sigma (g - (g . n) n) (the box walls' per axis, turned onto n)
// and over the solids the product rule: the coverage is 1 - prod (1 - Phi_s), and each solid's
// push, drag and extrapolation is scaled by the other solids' (1 - Phi), as the box walls combine
// their axes. Exact for plane faces; at an obstacle's convex edge or corner, where the solid
// fills less of the kernel than the tangent plane, it overstates the coverage (src/boundary/
// solids/mod.rs says by how much).
// A moving solid (MOVING_SOLIDS) is all this at its pose at the step's time, its mirrored fluid
// moving with the wall's velocity u and accelerating with it: the extrapolation takes g - a_wall
// (the pressure that accelerates the fluid with the wall), the drag v - u, and the density rate
// of a solved pressure the wall's flux P . u (boundary/solid_motion.wgsl).
// Hooks here: coverage (the density pass), pressure acceleration, push and (moving) flux (the
// forces site).
// in:  params, solids (boundary/solids_params.wgsl), wall_table

struct SolidTerms {
    missing: f32,
    push: vec3<f32>,
    drag: f32,
    hydrostatic: vec3<f32>,
#if MOVING_SOLIDS
    // Lambda u: the drag weight times the wall's velocity
    dragged: vec3<f32>,
    // P . u: the push times the wall's velocity
    flux: f32,
#endif
}

// Solid k's terms at x, alone.
fn solid_terms(k: u32, x: vec3<f32>) -> SolidTerms {
    let s = solid_at(k);
    let surface = solid_surface(s, x);
    let sample = solid_wall_sample(s, surface.x);
    let n = surface.yzw;
    var g = params.gravity;
#if MOVING_SOLIDS
    let motion = solid_moving(k, solids_time());
    let wall = x - surface.x * n;
    g -= point_acceleration(motion, wall);
    let u = point_velocity(motion, wall);
#endif
    let g_normal = dot(g, n);
    let inv_h = params.inv_h;
    let push = sample.terms.y * inv_h * n;
    let drag = sample.terms.z * inv_h * inv_h;
    return SolidTerms(
        sample.terms.x,
        push,
        drag,
        -g_normal * sample.terms.w * n - sample.hydrostatic.x * (g - g_normal * n),
#if MOVING_SOLIDS
        drag * u,
        dot(push, u),
#endif
    );
}

// Every solid's terms at x, combined by the product rule.
fn solids_terms(x: vec3<f32>) -> SolidTerms {
#if MOVING_SOLIDS
    var total = SolidTerms(0.0, vec3<f32>(0.0), 0.0, vec3<f32>(0.0), vec3<f32>(0.0), 0.0);
#else
    var total = SolidTerms(0.0, vec3<f32>(0.0), 0.0, vec3<f32>(0.0));
#endif
    var left = 1.0;
    for (var k = 0u; k < solids.count; k++) {
        let terms = solid_terms(k, x);
        let others = 1.0 - terms.missing;
        total.push = total.push * others + terms.push * left;
        total.drag = total.drag * others + terms.drag * left;
        total.hydrostatic = total.hydrostatic * others + terms.hydrostatic * left;
#if MOVING_SOLIDS
        total.dragged = total.dragged * others + terms.dragged * left;
        total.flux = total.flux * others + terms.flux * left;
#endif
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
    return solid_push_by(terms, (p + p_wall) / rho);
}

// The push of terms whose pressure gradient factor is `stiffness`: (p + p_wall) / rho for a
// state equation, DFSPH's kappa_i + kappa_bar_i (its solves' own form of the same term).
fn solid_push_by(terms: SolidTerms, stiffness: f32) -> vec3<f32> {
    return stiffness * terms.push + terms.hydrostatic;
}

#if DYNAMIC_BODIES
#if POSITION_BASED
// Body k's share of x's boundary terms: its own, scaled by what the other boundaries leave of the
// kernel (`left`, all of them together, over its own 1 - Phi), as the product rule composes them.
fn body_share(terms: SolidTerms, left: f32) -> f32 {
    return select(0.0, left / (1.0 - terms.missing), terms.missing < 1.0);
}

// PBF: the bodies' push at zero pressure at x (their hydrostatic extrapolation, each body's
// share), which the accelerations pass adds to the prediction, as DFSPH's does for every
// boundary: PBF's projection pushes with the mirrored fluid at lambda_i, the particle's own
// multiplier, and the fluid beside a body's face would otherwise feel the pressure at its own
// depth mirrored into the body. The loads pass gives each body the reaction.
fn bodies_hydrostatic(x: vec3<f32>, left: f32) -> vec3<f32> {
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < solids.count; k++) {
        if (is_body(k)) {
            let terms = solid_terms(k, x);
            sum += body_share(terms, left) * terms.hydrostatic;
        }
    }
    return sum;
}
#endif
#endif

// The solids' kernel gradient at x, the factor of (p + p_wall) / rho in their push.
fn solids_push(x: vec3<f32>) -> vec3<f32> {
    return solids_terms(x).push;
}

fn solids_pressure_acceleration(x: vec3<f32>, p: f32, p_wall: f32, rho: f32) -> vec3<f32> {
    return solid_push(solids_terms(x), p, p_wall, rho);
}

#if MOVING_SOLIDS
// The moving walls' flux at x, sum_s P_s . u_s: a solved pressure's density rate at a particle
// moving with v is -rho_hat (v . P - flux).
fn solids_flux(x: vec3<f32>) -> f32 {
    return solids_terms(x).flux;
}
#endif
