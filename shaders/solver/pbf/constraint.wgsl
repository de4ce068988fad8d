// PBF's constraint pass: each particle's density at the positions y being projected and its
// multiplier (src/sim/solver/pbf.rs), with V = m / rho0, gamma the gradient calibration and the
// boundaries' coverage Phi and push P at y_i:
//   rho_i    = m sum_j W(y_ij) / (1 - Phi_i)                 (i included, solver/summed_density.wgsl;
//                                                             C_i = rho_i / rho0 - 1)
//   S_i      = gamma [|V sum_j grad W(y_ij) - P_i|^2 + V^2 sum_j |grad W(y_ij)|^2] / (1 - Phi_i)
//   lambda_i = max(C_i, 0) / (S_i + softening)               (0 in a step after one that did not move)
// The pairs are those the neighbour search found within h at the step's start (the grid's
// sorted_position) that are still within h at y, as PBF keeps one neighbour set through its
// iterations. Pairs closer than 1e-6 h count in the density only. The error the loop compares
// with its tolerance is the mean of max(C_i, 0) (0 in a step that projects nothing, which then
// stops at its minimum iterations).
// in:  params, state.dt, solver, sorted_position, cell_start, pbf_position, the boundary models'
//      tables
// out: density, pbf_lambda, pbf_boundary (with boundaries), loop_error; state.fault

@group(0) @binding(auto) var<storage, read> pbf_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> density: array<f32>;
@group(0) @binding(auto) var<storage, read_write> pbf_lambda: array<f32>;
#if BOUNDARY_PRESSURE
@group(0) @binding(auto) var<storage, read_write> pbf_boundary: array<vec4<f32>>;
#endif

var<private> y_i: vec3<f32>;
var<private> kernel_sum: f32;
var<private> gradient_sum: vec3<f32>;
var<private> gradient_squares: f32;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2_start: f32) {
    let h = params.h;
    let y_ij = separation(y_i, pbf_position[j].xyz);
    let r2 = dot(y_ij, y_ij);
    if (r2 >= h * h) {
        return;
    }
    let r = sqrt(r2);
    let q = r * params.inv_h;
    kernel_sum += kernel_w(q);
    if (is_coincident(r2)) {
        return;
    }
    let grad_w = kernel_gradient(y_ij, r, q);
    gradient_sum += grad_w;
    gradient_squares += dot(grad_w, grad_w);
}

// Particle i's density and multiplier; returns its compression max(C_i, 0).
fn particle_constraint(i: u32) -> f32 {
    y_i = pbf_position[i].xyz;
    kernel_sum = 0.0;
    gradient_sum = vec3<f32>(0.0);
    gradient_squares = 0.0;
    check_position(i, y_i);
    visit_neighbours(i, sorted_position[i].xyz);
    let free = 1.0 - boundary_coverage(y_i);
    var push = vec3<f32>(0.0);
#if BOUNDARY_PRESSURE
    push = boundary_push(y_i);
    pbf_boundary[i] = vec4<f32>(push, free);
#endif
    let rho = summed_density(i, kernel_sum, free);
    density[i] = rho;
    let volume = solver.volume;
    let gradient = volume * gradient_sum - push;
    let diagonal = solver.gradient_calibration * (dot(gradient, gradient) + volume * volume * gradient_squares) / free;
    let compression = max(rho / params.rest_density - 1.0, 0.0);
    let denominator = diagonal + solver.softening;
    let projecting = state.dt > 0.0;
    pbf_lambda[i] = select(0.0, compression / denominator, projecting && denominator > 0.0);
    return select(0.0, compression, projecting && is_finite(rho));
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    var error = 0.0;
    if (i < live_count()) {
        error = particle_constraint(i);
    }
    report_iteration_error(wid, nwg, lid, error);
}
