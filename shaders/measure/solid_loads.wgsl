// The loads readout (src/sim/measure.rs): the force and torque the fluid exerted on each solid
// in the last step, as the reaction of the solids' push and drag on every particle within h of
// one (boundary/solids.wgsl): for solid s and particle i, with c = 1 - boundary_coverage(x_i)
// (what every boundary leaves of the kernel) and Phi_s the solid's own coverage,
//   pressure force  F_p -= m gradient_calibration (a_s . n) n c / (1 - Phi_s), a_s = (p_i + p_wall,i)/rho_i
//                   Gamma_s n + hydrostatic_s the solid's push: its normal part only. The push's
//                   tangential part, -Sigma (g - (g . n) n), is the mirrored fluid's own pressure
//                   gradient along the face, which holds up the fluid beside a wall in the SPH sum;
//                   as a load it would make a frictionless vertical face carry weight (it took
//                   3.4 % off the submerged box's buoyancy). A dynamic body (DYNAMIC_BODIES) takes
//                   the whole push, the exact reaction of what its particles feel, so that fluid and
//                   bodies together conserve momentum
//   viscous force   F_v += m (mu / rho_i) Lambda_s (v_i - u_s) c / (1 - Phi_s)  (BOUNDARY_DRAG: no-slip;
//                   u_s a moving solid's wall velocity)
//   torque          T   += (x_i - d n - centre_s) x (F_p + F_v)  (at the particle's foot on the surface)
// Under DIVERGENCE_FREE (DFSPH) a dynamic body's pressure force is instead the exact reaction
// of the step's solves: a_s = K_i + K_bar_i with K = kappa_density + kappa_divergence / dt their
// stiffness totals (dfsph_stiffness; the divergence total is stored times dt) and K_bar their
// Shepard mean, as solver/dfsph/apply.wgsl pushed (the mean is linear, so the iterations' sum is
// the mean of the totals), so that fluid and bodies keep their momentum to round-off. The
// reported pressure weighs kappa by rho_hat and is the warm start in a step shortened to land on
// a time, which is what a static solid's load reads (a smooth reading at the target time).
// Under POSITION_BASED (PBF) a dynamic body's pressure force is the reaction of the velocity the
// step's projection gave the particle with the body's push, F_p = -m kick_i,s / span
// (pbf_body_kick, solver/pbf/project.wgsl; span the dt the controller chose, kick_span), so that
// F_p span is the impulse the fluid took. Every partial's w holds the pressure force's own torque,
// which the bodies pass scales with it (boundary/bodies.wgsl).
// From the state the last step's forces were computed on (the sorted order, its density and
// pressure; a moving solid where that step saw it, AFTER_TIME_STEP), so they are the loads
// that step applied. Partial sums per workgroup and solid, in
// the fixed tree order of core/statistics.wgsl; the host sums the workgroups in f64.
// in:  params, state.dt, forces, solids, wall_table, sorted_position, sorted_velocity, cell_start,
//      density, pressure, dfsph_stiffness (DIVERGENCE_FREE with bodies), pbf_body_kick
//      (POSITION_BASED with bodies), the boundary models' tables
// out: solid_load_partials[3 (MAX_SOLIDS workgroup + s) + k], k: 0 pressure force, 1 viscous
//      force, 2 torque (xyz); w of 0, 1, 2: the pressure force's torque

@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read> pressure: array<f32>;
@group(0) @binding(auto) var<storage, read_write> solid_load_partials: array<vec4<f32>>;
#if DIVERGENCE_FREE
#if DYNAMIC_BODIES
@group(0) @binding(auto) var<storage, read> dfsph_stiffness: array<vec2<f32>>;

// K_j, the stiffness particle j's solves pushed with over the step (m^2/s^2).
fn solved_stiffness(j: u32) -> f32 {
    let totals = dfsph_stiffness[j];
    return totals.x + select(0.0, totals.y / state.dt, state.dt > 0.0);
}

// sum_j K_j W_ij / rho_j (i included), whose Shepard mean is K_bar_i.
var<private> stiffness_sum: f32;
#endif
#endif

#if POSITION_BASED
#if DYNAMIC_BODIES
@group(0) @binding(auto) var<storage, read> pbf_body_kick: array<vec4<f32>>;

// Whether this step's projection gave particle i a kick from any body.
fn kicked(i: u32) -> bool {
    for (var k = 0u; k < solids.count; k++) {
        if (any(pbf_body_kick[body_kick_slot(i, k)].xyz != vec3<f32>(0.0))) {
            return true;
        }
    }
    return false;
}
#endif
#endif

// Per thread, then per workgroup, a solid's loads: xyz the pressure force, the viscous force and
// their torque (the order of solid_load_partials); w the pressure force's own torque, which the
// bodies pass stretches with PBF's pressure force in a shortened step and holds alone in a step
// of dt = 0.
var<workgroup> loads: array<array<vec4<f32>, 3>, WORKGROUP_SIZE>;

// The forces pass's pairs: those closer than 1e-6 h (i itself) are left out.
fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    if (!is_coincident(r2)) {
        let w_ij = kernel_w(sqrt(r2) * params.inv_h);
        shepard_add(w_ij, density[j], pressure[j]);
#if DIVERGENCE_FREE
#if DYNAMIC_BODIES
        stiffness_sum += w_ij / density[j] * solved_stiffness(j);
#endif
#endif
    }
}

// Solid k's load from particle i at x, given what the boundaries leave of its kernel and the
// pressure gradient factors of its push: x for a static solid, y for a body (solid_push_by).
fn particle_load(k: u32, i: u32, x: vec3<f32>, left: f32, stiffness: vec2<f32>) -> array<vec4<f32>, 3> {
    let s = solid_at(k);
    let terms = solid_terms(k, x);
    let share = left / (1.0 - terms.missing);
    let rho = density[i];
    let surface = solid_surface(s, x);
    let n = surface.yzw;
    let push = solid_push_by(terms, stiffness.x);
    var reaction = dot(push, n) * n;
#if DYNAMIC_BODIES
    // A body takes the whole reaction, so fluid and bodies together keep their momentum.
    if (is_body(k)) {
        reaction = solid_push_by(terms, stiffness.y);
    }
#endif
    var force = -params.mass * solids.gradient_calibration * share * reaction;
#if POSITION_BASED
#if DYNAMIC_BODIES
    // PBF: the reaction of the velocity the projection's push gave the particle, and of the
    // push at zero pressure the accelerations give it over this step's dt (bodies_hydrostatic).
    if (is_body(k)) {
        let hydrostatic = state.dt * solids.gradient_calibration * share * terms.hydrostatic;
        force = -params.mass * (pbf_body_kick[body_kick_slot(i, k)].xyz + hydrostatic) / max(kick_span(), 1e-30);
    }
#endif
#endif
    var viscous = vec3<f32>(0.0);
#if BOUNDARY_DRAG
    viscous = params.mass * share * solid_drag(terms, sorted_velocity[i].xyz, rho);
#endif
    let arm = x - surface.x * n - s.position.xyz;
    let pressure_torque = cross(arm, force);
    return array<vec4<f32>, 3>(
        vec4<f32>(force, pressure_torque.x),
        vec4<f32>(viscous, pressure_torque.y),
        vec4<f32>(cross(arm, force + viscous), pressure_torque.z),
    );
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    var near = false;
    var x = vec3<f32>(0.0);
    var stiffness = vec2<f32>(0.0);
    var left = 1.0;
    if (i < live_count()) {
        x = sorted_position[i].xyz;
        near = solids_coverage(x) > 0.0;
#if POSITION_BASED
#if DYNAMIC_BODIES
        // A particle the projection pushed from a body may have ended it out of the body's reach.
        near = near || kicked(i);
#endif
#endif
        if (near) {
            let rho = density[i];
            shepard_start(rho, pressure[i]);
#if DIVERGENCE_FREE
#if DYNAMIC_BODIES
            let k_i = solved_stiffness(i);
            stiffness_sum = kernel_w(0.0) / rho * k_i;
#endif
#endif
            visit_neighbours(i, x);
            stiffness = vec2<f32>((pressure[i] + shepard_pressure_at()) / rho);
#if DIVERGENCE_FREE
#if DYNAMIC_BODIES
            stiffness.y = k_i + shepard_mean(stiffness_sum);
#endif
#endif
            left = 1.0 - boundary_coverage(x);
        }
    }
    let w = workgroup_index(wid, nwg);
    for (var k = 0u; k < solids.count; k++) {
        var load = array<vec4<f32>, 3>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
        if (near) {
            load = particle_load(k, i, x, left, stiffness);
        }
        workgroupBarrier();
        loads[lid] = load;
        for (var stride = WORKGROUP_SIZE / 2u; stride > 0u; stride = stride >> 1u) {
            workgroupBarrier();
            if (lid < stride) {
                for (var c = 0; c < 3; c++) {
                    loads[lid][c] += loads[lid + stride][c];
                }
            }
        }
        workgroupBarrier();
        if (lid == 0u) {
            for (var c = 0u; c < 3u; c++) {
                solid_load_partials[3u * (MAX_SOLIDS * w + k) + c] = loads[0][c];
            }
        }
    }
}
