// DFSPH's first pass: each particle's density, as every solver computes it
// (rho_i = m sum_j W_ij / (1 - Phi_i), Phi the boundaries' coverage; solver/summed_density.wgsl), and what the step's solves
// hold fixed: the boundaries' push P_i and the free fraction 1 - Phi_i, and the Jacobi factor
//   1 / S_i,  S_i = gamma [|V sum_j grad W_ij - P_i|^2 + V^2 sum_j |grad W_ij|^2] / (1 - Phi_i)
// (src/sim/solver/dfsph.rs). Pairs closer than 1e-6 h count in the density only.
// in:  params, solver, sorted_position, cell_start, the boundary models' tables
// out: density, dfsph_factor, dfsph_boundary (with boundaries), dfsph_wall_flux (moving solids:
//      their walls' flux F_i = sum_s P_s . u_s); state.max_density_error_bits,
//      state.fault

@group(0) @binding(auto) var<storage, read_write> density: array<f32>;
@group(0) @binding(auto) var<storage, read_write> dfsph_factor: array<f32>;
#if BOUNDARY_PRESSURE
@group(0) @binding(auto) var<storage, read_write> dfsph_boundary: array<vec4<f32>>;
#endif
#if MOVING_SOLIDS
@group(0) @binding(auto) var<storage, read_write> dfsph_wall_flux: array<f32>;
#endif

var<private> kernel_sum: f32;
var<private> gradient_sum: vec3<f32>;
var<private> gradient_squares: f32;
var<workgroup> workgroup_max_density_error: atomic<u32>;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    let r = sqrt(r2);
    let q = r * params.inv_h;
    kernel_sum += kernel_w(q);
    if (is_coincident(r2)) {
        return;
    }
    let grad_w = kernel_gradient(x_ij, r, q);
    gradient_sum += grad_w;
    gradient_squares += dot(grad_w, grad_w);
}

// The particle's density and factor; returns its compression max(rho/rho0 - 1, 0).
fn particle_density(i: u32) -> f32 {
    kernel_sum = 0.0;
    gradient_sum = vec3<f32>(0.0);
    gradient_squares = 0.0;
    let x_i = sorted_position[i].xyz;
    check_position(i, x_i);
    visit_neighbours(i, x_i);
    let free = 1.0 - boundary_coverage(x_i);
    var push = vec3<f32>(0.0);
#if BOUNDARY_PRESSURE
    push = boundary_push(x_i);
    dfsph_boundary[i] = vec4<f32>(push, free);
#endif
#if MOVING_SOLIDS
    dfsph_wall_flux[i] = boundary_flux(x_i);
#endif
    let rho = summed_density(i, kernel_sum, free);
    let volume = solver.volume;
    let gradient = volume * gradient_sum - push;
    let diagonal = solver.gradient_calibration * (dot(gradient, gradient) + volume * volume * gradient_squares) / free;
    dfsph_factor[i] = select(0.0, 1.0 / diagonal, diagonal > 0.0);
    density[i] = rho;
    if (!is_finite(rho)) {
        return 0.0;
    }
    return max(rho / params.rest_density - 1.0, 0.0);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < live_count()) {
        atomicMax(&workgroup_max_density_error, bitcast<u32>(particle_density(i)));
    }
    workgroupBarrier();
    if (lid == 0u) {
        atomicMax(&state.max_density_error_bits, atomicLoad(&workgroup_max_density_error));
    }
}
