// The fluid's pressure at a particle as the walls and solids mirror it (BOUNDARY_PRESSURE): the
// Shepard interpolation p_wall = sum_j V_j p_j W_ij / sum_j V_j W_ij with V_j = m / rho_j (the m
// cancels), i itself included. The forces pass accumulates it in its neighbour loop, the solids'
// loads readout in its own.
//   shepard_start(rho_i, p_i): the sums with i's own term; shepard_add(w_ij, rho_j, p_j) per
//   neighbour; shepard_pressure_at() the result; shepard_mean(sum) another quantity's with the
//   same weights.

#if BOUNDARY_PRESSURE
var<private> shepard_pressure: f32;
var<private> shepard_weight: f32;

fn shepard_start(rho_i: f32, p_i: f32) {
    shepard_weight = kernel_w(0.0) / rho_i;
    shepard_pressure = shepard_weight * p_i;
}

fn shepard_add(w_ij: f32, rho_j: f32, p_j: f32) {
    let weight = w_ij / rho_j;
    shepard_pressure += weight * p_j;
    shepard_weight += weight;
}

fn shepard_pressure_at() -> f32 {
    return shepard_pressure / shepard_weight;
}

// The Shepard mean of another quantity whose sum with the same weights (W_ij / rho_j, i's own
// included) is `weighted_sum`.
fn shepard_mean(weighted_sum: f32) -> f32 {
    return weighted_sum / shepard_weight;
}
#endif
