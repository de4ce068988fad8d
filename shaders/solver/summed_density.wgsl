// What every solver's density pass shares (src/sim/solver/): the density by kernel summation
// (seed eq. 2) completed by the boundary models,
//   rho_i = m sum_j W_ij / (1 - Phi_i)   (Phi_i the kernel share the walls and solids cover)
// and the faults such a pass records (guards.wgsl): a non-finite position before the neighbour
// visit, a non-finite density after it.
// in: params, state.steps; out: state.fault

fn check_position(i: u32, x_i: vec3<f32>) {
    if (!is_finite3(x_i)) {
        record_fault(i, FAULT_POSITION, state.steps + 1u);
    }
}

// The density of particle i from its kernel sum sum_j W_ij and its free fraction 1 - Phi_i.
fn summed_density(i: u32, kernel_sum: f32, free: f32) -> f32 {
    let rho = params.mass * kernel_sum / free;
    if (!is_finite(rho)) {
        record_fault(i, FAULT_DENSITY, state.steps + 1u);
    }
    return rho;
}
