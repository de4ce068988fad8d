// The state-equation solver's density and pressure (fused: pressure needs only the particle's
// own density).
// rho_i = sum_j m W_ij over all j within h, i included (seed eq. 2), divided by the kernel
// fraction the boundary models leave to the fluid (1 - boundary_coverage: the walls are mirrored
// fluid at rho_i, src/boundary/box_walls.rs), then the equation of state:
//   EOS_TAIT:  p = B ((rho / rho0)^7 - 1)   (WCSPH)
//   otherwise: p = k (rho - rho0)           (the seed's SESPH law)
//   CLAMP_NEGATIVE_PRESSURE: p = max(p, 0)  (no tension at the free surface)
// A non-finite position, density (solver/summed_density.wgsl) or pressure is recorded as the
// run's fault (guards.wgsl).
// in:  params, solver (params.wgsl), sorted_position, cell_start (neighbours/visit.wgsl), the
//      boundary models' tables
// out: density, pressure (sorted order); state.max_density_error_bits (atomicMax of the
//      non-negative compression's f32 bits), state.fault

@group(0) @binding(auto) var<storage, read_write> density: array<f32>;
@group(0) @binding(auto) var<storage, read_write> pressure: array<f32>;

var<private> kernel_sum: f32;
var<workgroup> workgroup_max_density_error: atomic<u32>;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    kernel_sum += kernel_w(sqrt(r2) * params.inv_h);
}

fn equation_of_state(rho: f32) -> f32 {
#if EOS_TAIT
    let x = rho / params.rest_density;
    let x2 = x * x;
    let x3 = x2 * x;
    var p = solver.pressure_coefficient * (x3 * x3 * x - 1.0);
#else
    var p = solver.pressure_coefficient * (rho - params.rest_density);
#endif
#if CLAMP_NEGATIVE_PRESSURE
    p = max(p, 0.0);
#endif
    return p;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < live_count()) {
        let rho = particle_density(i);
        let compression = max(rho / params.rest_density - 1.0, 0.0);
        atomicMax(&workgroup_max_density_error, bitcast<u32>(compression));
    }
    workgroupBarrier();
    if (lid == 0u) {
        atomicMax(&state.max_density_error_bits, atomicLoad(&workgroup_max_density_error));
    }
}

fn particle_density(i: u32) -> f32 {
    kernel_sum = 0.0;
    let x_i = sorted_position[i].xyz;
    check_position(i, x_i);
    visit_neighbours(i, x_i);
    let rho = summed_density(i, kernel_sum, 1.0 - boundary_coverage(x_i));
    let p = equation_of_state(rho);
    density[i] = rho;
    pressure[i] = p;
    if (is_finite(rho) && !is_finite(p)) {
        record_fault(i, FAULT_PRESSURE, state.steps + 1u);
    }
    // A NaN compares false: keep it out of the maximum (the fault above reports it).
    return select(params.rest_density, rho, is_finite(rho));
}
