// One Jacobi update of a DFSPH solve: every particle's velocity takes the pressure acceleration
// of the stiffness increments kappa (dfsph_kappa),
//   v_i -= s gamma [V sum_j (kappa_i + kappa_j) grad W_ij - (kappa_i + kappa_bar_i) P_i]
// with s = dt for the density solve and 1 for the divergence solve (whose kappa is stored times
// dt, so its warm start does not depend on the step: src/reference/dfsph.rs),
// the walls mirrored fluid at kappa_i + kappa_bar_i, kappa_bar_i the Shepard mean
// sum_j kappa_j W_ij / rho_j / sum_j W_ij / rho_j (i included), and its total gains kappa_i.
// Entry points: apply_divergence (total .y), apply_density (total .x).
// in:  params, state.dt, solver, sorted_position, cell_start, density, dfsph_kappa,
//      dfsph_boundary (with boundaries)
// in/out: dfsph_velocity, dfsph_stiffness

@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read> dfsph_kappa: array<f32>;
@group(0) @binding(auto) var<storage, read_write> dfsph_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> dfsph_stiffness: array<vec2<f32>>;
#if BOUNDARY_PRESSURE
@group(0) @binding(auto) var<storage, read> dfsph_boundary: array<vec4<f32>>;
#endif

var<private> kappa_i: f32;
var<private> pair_sum: vec3<f32>;
var<private> shepard_sum: f32;
var<private> shepard_weight: f32;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    if (is_coincident(r2)) {
        return;
    }
    let r = sqrt(r2);
    let q = r * params.inv_h;
    let kappa_j = dfsph_kappa[j];
    pair_sum += (kappa_i + kappa_j) * kernel_gradient(x_ij, r, q);
    let weight = kernel_w(q) / density[j];
    shepard_sum += weight * kappa_j;
    shepard_weight += weight;
}

// The velocity change of particle i over s.
fn apply(i: u32) -> vec3<f32> {
    let x_i = sorted_position[i].xyz;
    kappa_i = dfsph_kappa[i];
    pair_sum = vec3<f32>(0.0);
    shepard_weight = kernel_w(0.0) / density[i];
    shepard_sum = shepard_weight * kappa_i;
    visit_neighbours(i, x_i);
    var a = solver.volume * pair_sum;
#if BOUNDARY_PRESSURE
    a -= (kappa_i + shepard_sum / shepard_weight) * dfsph_boundary[i].xyz;
#endif
    return -solver.gradient_calibration * a;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn apply_divergence(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                    @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < live_count()) {
        dfsph_velocity[i] += vec4<f32>(apply(i), 0.0);
        dfsph_stiffness[i].y += kappa_i;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn apply_density(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                 @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < live_count()) {
        dfsph_velocity[i] += vec4<f32>(state.dt * apply(i), 0.0);
        dfsph_stiffness[i].x += kappa_i;
    }
}
