// The residual of a DFSPH solve at the current velocities, and each particle's next stiffness
// increment from it:
//   D_i = [V sum_j (v_i - v_j) . grad W_ij - rho_hat_i (v_i . P_i - F_i)] / (1 - Phi_i)   (d rho_hat / dt;
//         F_i the moving solids' wall flux, density.wgsl)
//   divergence solve:  r_i = dt D_i, kappa_i = max(omega r_i / (dt S_i), -total_i); a particle with
//                      rho_hat_i < DIVERGENCE_MIN_DENSITY = 1 (splashes, the free surface) is left out:
//                      kappa_i = -total_i, error 0 (src/reference/dfsph.rs)
//   density solve:     r_i = (rho_hat_i - 1) dt / dt_c + dt D_i,  kappa_i = max(omega r_i / (dt^2 S_i), -total_i)
// (the total never turns negative: no tension; dt_c = state.last_step_dt, the dt the controller
// chose, of which a step shortened to land on a target time removes only its share of the
// compression; the divergence kappa is stored times dt: src/reference/dfsph.rs)
// and the iteration's error, the mean of max(r_i, 0) (report_iteration_error, into the loop's
// partials). A step with dt = 0 (a reached target, a fault) has nothing to solve: kappa = 0,
// error 0. Entry points: predict_divergence, predict_density.
// in:  params, state.dt, solver, sorted_position, cell_start, density, dfsph_velocity,
//      dfsph_factor, dfsph_stiffness, dfsph_boundary (with boundaries), dfsph_wall_flux (moving solids)
// out: dfsph_kappa, loop_error

@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read> dfsph_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> dfsph_factor: array<f32>;
@group(0) @binding(auto) var<storage, read> dfsph_stiffness: array<vec2<f32>>;
@group(0) @binding(auto) var<storage, read_write> dfsph_kappa: array<f32>;
#if BOUNDARY_PRESSURE
@group(0) @binding(auto) var<storage, read> dfsph_boundary: array<vec4<f32>>;
#endif
#if MOVING_SOLIDS
@group(0) @binding(auto) var<storage, read> dfsph_wall_flux: array<f32>;
#endif

const DIVERGENCE_MIN_DENSITY: f32 = 1.0;

var<private> v_i: vec3<f32>;
var<private> rate_sum: f32;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    if (is_coincident(r2)) {
        return;
    }
    let r = sqrt(r2);
    let grad_w = kernel_gradient(x_ij, r, r * params.inv_h);
    rate_sum += dot(v_i - dfsph_velocity[j].xyz, grad_w);
}

// d rho_hat_i / dt at the current velocities.
fn density_rate(i: u32, rho_hat: f32) -> f32 {
    let x_i = sorted_position[i].xyz;
    v_i = dfsph_velocity[i].xyz;
    rate_sum = 0.0;
    visit_neighbours(i, x_i);
    var rate = solver.volume * rate_sum;
#if BOUNDARY_PRESSURE
    let boundary = dfsph_boundary[i];
#if MOVING_SOLIDS
    rate = (rate - rho_hat * (dot(v_i, boundary.xyz) - dfsph_wall_flux[i])) / boundary.w;
#else
    rate = (rate - rho_hat * dot(v_i, boundary.xyz)) / boundary.w;
#endif
#endif
    return rate;
}

// Sets particle i's next increment from its residual r, applied over `scale` (apply.wgsl's s);
// returns its error.
fn next_kappa(i: u32, r: f32, total: f32, scale: f32) -> f32 {
    let dt = state.dt;
    if (dt <= 0.0) {
        dfsph_kappa[i] = 0.0;
        return 0.0;
    }
    dfsph_kappa[i] = max(solver.relaxation * r * dfsph_factor[i] / (dt * scale), -total);
    return max(r, 0.0);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn predict_divergence(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                      @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    var error = 0.0;
    if (i < live_count()) {
        let rho_hat = density[i] / params.rest_density;
        let total = dfsph_stiffness[i].y;
        if (rho_hat >= DIVERGENCE_MIN_DENSITY) {
            error = next_kappa(i, state.dt * density_rate(i, rho_hat), total, 1.0);
        } else {
            // Left out: what the warm start gave it is taken back.
            dfsph_kappa[i] = -total;
        }
    }
    report_iteration_error(wid, nwg, lid, error);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn predict_density(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                   @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    var error = 0.0;
    if (i < live_count()) {
        let rho_hat = density[i] / params.rest_density;
        let chosen = max(state.last_step_dt, state.dt);
        let r = (rho_hat - 1.0) * (state.dt / chosen) + state.dt * density_rate(i, rho_hat);
        error = next_kappa(i, r, dfsph_stiffness[i].x, state.dt);
    }
    report_iteration_error(wid, nwg, lid, error);
}
