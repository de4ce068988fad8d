// The viscous pair terms, shared by every pass that sums forces over neighbours:
//   VISCOSITY_LAPLACIAN (seed eq. 6):  a_i += (mu/rho_i) sum_j m (v_j - v_i) / rho_j L(r_ij)
//   VISCOSITY_ARTIFICIAL (Monaghan):   a_i -= sum_j m Pi_ij grad W_ij, for approaching pairs only,
//                                      Pi_ij = -alpha c0 mu_ij / rho_bar_ij,
//                                      mu_ij = h v_ij.x_ij / (r^2 + 0.01 h^2)
// The including pass declares the privates `v_i` and `rho_i` (the particle's own velocity and
// density), calls clear_viscosity() before its neighbour loop and add_viscosity_pair() for every
// neighbour, and adds the accelerations below; the constant factors are applied once there.
// in:  forces (forces/params.wgsl), sorted_velocity, kernels.wgsl

#if VISCOSITY_LAPLACIAN
var<private> viscosity_sum: vec3<f32>;
#endif
#if VISCOSITY_ARTIFICIAL
var<private> artificial_sum: vec3<f32>;
#endif

fn clear_viscosity() {
#if VISCOSITY_LAPLACIAN
    viscosity_sum = vec3<f32>(0.0);
#endif
#if VISCOSITY_ARTIFICIAL
    artificial_sum = vec3<f32>(0.0);
#endif
}

// Neighbour j's viscous terms: x_ij, r2 = |x_ij|^2, q = r / h, grad_w = grad W_ij, rho_j.
fn add_viscosity_pair(j: u32, x_ij: vec3<f32>, r2: f32, q: f32, grad_w: vec3<f32>, rho_j: f32) {
#if VISCOSITY_LAPLACIAN
    viscosity_sum += (sorted_velocity[j].xyz - v_i) * (kernel_laplacian(q) / rho_j);
#endif
#if VISCOSITY_ARTIFICIAL
    let h = params.h;
    let v_ij = v_i - sorted_velocity[j].xyz;
    let approach = dot(v_ij, x_ij);
    if (approach < 0.0) {
        // Pi_ij / (-alpha c0 m): mu_ij / rho_bar in one division
        let pi_ij = 2.0 * h * approach / ((r2 + 0.01 * h * h) * (rho_i + rho_j));
        artificial_sum += pi_ij * grad_w;
    }
#endif
}

#if VISCOSITY_LAPLACIAN
fn laplacian_viscosity_acceleration() -> vec3<f32> {
    return params.mass * forces.dynamic_viscosity / rho_i * viscosity_sum;
}
#endif

#if VISCOSITY_ARTIFICIAL
fn artificial_viscosity_acceleration() -> vec3<f32> {
    return params.mass * forces.artificial_alpha * params.sound_speed * artificial_sum;
}
#endif
