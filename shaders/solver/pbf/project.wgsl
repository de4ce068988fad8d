// One Jacobi iteration of PBF's projection: every particle's displacement from the multipliers
// (src/sim/solver/pbf.rs),
//   delta_i = -gamma [V sum_j (lambda_i + lambda_j + s_ij) grad W(y_ij) - 2 lambda_i P_i]
// the walls being mirrored fluid at lambda_i, and (PBF_TENSILE) Macklin & Mueller's tensile term
//   s_ij = (k / S0) (W(y_ij) / W(delta q))^4
// a repulsion between close pairs that keeps the free surface from clumping. The pairs are the
// constraint pass's (within h at the step's start and at y). No displacement in a step after
// one that did not move (its positions were not predicted).
// With bodies (DYNAMIC_BODIES), each body's share of the push term, 2 gamma lambda_i P_k,i with
// P_k,i = (1 - Phi_i) / (1 - Phi_k) Gamma_k n_k (its own push scaled by what the other
// boundaries leave, as the product rule composes P_i), is the velocity 2 gamma lambda_i P_k,i / dt
// it gives the particle over the projection's dt (projection_dt), summed into pbf_body_kick: the
// body takes its reaction, so fluid and bodies keep their momentum.
// in:  params, state.dt, solver, sorted_position, cell_start, pbf_position, pbf_lambda,
//      pbf_boundary (with boundaries; and the solids' tables with bodies)
// out: pbf_delta; in/out: pbf_lambda_total, pbf_body_kick (DYNAMIC_BODIES)

@group(0) @binding(auto) var<storage, read> pbf_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> pbf_lambda: array<f32>;
@group(0) @binding(auto) var<storage, read_write> pbf_delta: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> pbf_lambda_total: array<f32>;
#if BOUNDARY_PRESSURE
@group(0) @binding(auto) var<storage, read> pbf_boundary: array<vec4<f32>>;
#endif
#if DYNAMIC_BODIES
@group(0) @binding(auto) var<storage, read_write> pbf_body_kick: array<vec4<f32>>;
#endif

var<private> y_i: vec3<f32>;
var<private> lambda_i: f32;
var<private> pair_sum: vec3<f32>;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2_start: f32) {
    let h = params.h;
    let y_ij = separation(y_i, pbf_position[j].xyz);
    let r2 = dot(y_ij, y_ij);
    if (r2 >= h * h || is_coincident(r2)) {
        return;
    }
    let r = sqrt(r2);
    let q = r * params.inv_h;
    var s = 0.0;
#if PBF_TENSILE
    let ratio = kernel_w(q) * solver.inv_tensile_w;
    let ratio2 = ratio * ratio;
    s = solver.tensile_scale * ratio2 * ratio2;
#endif
    pair_sum += (lambda_i + pbf_lambda[j] + s) * kernel_gradient(y_ij, r, q);
}

#if BOUNDARY_PRESSURE
#if DYNAMIC_BODIES
// Adds each body's share of particle i's push term, given the kernel fraction the boundaries
// leave at y_i, to the particle's kicks.
fn kick_bodies(i: u32, free: f32) {
    let rate = 2.0 * solver.gradient_calibration * lambda_i / projection_dt();
    for (var k = 0u; k < solids.count; k++) {
        if (!is_body(k)) {
            continue;
        }
        let terms = solid_terms(k, y_i);
        let slot = body_kick_slot(i, k);
        let kick = rate * body_share(terms, free) * terms.push;
        pbf_body_kick[slot] = vec4<f32>(pbf_body_kick[slot].xyz + kick, 0.0);
    }
}
#endif
#endif

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    var delta = vec3<f32>(0.0);
    if (state.dt > 0.0) {
        y_i = pbf_position[i].xyz;
        lambda_i = pbf_lambda[i];
        pair_sum = vec3<f32>(0.0);
        visit_neighbours(i, sorted_position[i].xyz);
        var sum = solver.volume * pair_sum;
#if BOUNDARY_PRESSURE
        let boundary = pbf_boundary[i];
        sum -= 2.0 * lambda_i * boundary.xyz;
#if DYNAMIC_BODIES
        if (lambda_i > 0.0 && boundary.w < 1.0) {
            kick_bodies(i, boundary.w);
        }
#endif
#endif
        delta = -solver.gradient_calibration * sum;
        pbf_lambda_total[i] += lambda_i;
    }
    pbf_delta[i] = vec4<f32>(delta, 0.0);
}
