// Smoothing kernels, one selected per scene by flag (KERNEL_MULLER, KERNEL_CUBIC_SPLINE,
// KERNEL_WENDLAND_C2); the f64 twins are in src/kernel/. in: params (the normalisations, h).
// All take q = r / h; the normalisations (which carry the powers of h) come from the host so the
// f32 arithmetic here stays near 1.
//   kernel_w(q)          W(r)
//   kernel_dw(q)         dW/dr of the gradient kernel (<= 0)
//   kernel_laplacian(q)  the viscosity weight standing in for the Laplacian of W (>= 0)
// and, for every kernel, the pair helpers of the neighbour passes:
//   is_coincident(r2)           a pair nearer than 1e-6 h, whose direction is unusable (its
//                               gradient terms are left out)
//   kernel_gradient(x, r, q)    grad W_ij = W'(r) / r x_ij, for |x_ij| = r = q h

#if KERNEL_MULLER
fn kernel_w(q: f32) -> f32 {
    let d = 1.0 - q * q;
    return params.kernel_w * d * d * d;
}

fn kernel_dw(q: f32) -> f32 {
    let d = 1.0 - q;
    return params.kernel_dw * d * d;
}

#if VISCOSITY_LAPLACIAN
fn kernel_laplacian(q: f32) -> f32 {
    return params.kernel_laplacian * (1.0 - q);
}
#endif
#endif

#if KERNEL_CUBIC_SPLINE
fn kernel_w(q: f32) -> f32 {
    if (q <= 0.5) {
        return params.kernel_w * (6.0 * (q * q * q - q * q) + 1.0);
    }
    let d = 1.0 - q;
    return params.kernel_w * 2.0 * d * d * d;
}

fn kernel_dw(q: f32) -> f32 {
    if (q <= 0.5) {
        return params.kernel_dw * 6.0 * (3.0 * q * q - 2.0 * q);
    }
    let d = 1.0 - q;
    return params.kernel_dw * -6.0 * d * d;
}
#endif

#if KERNEL_WENDLAND_C2
fn kernel_w(q: f32) -> f32 {
    let d = 1.0 - q;
    return params.kernel_w * d * d * d * d * (1.0 + 4.0 * q);
}

fn kernel_dw(q: f32) -> f32 {
    let d = 1.0 - q;
    return params.kernel_dw * -20.0 * q * d * d * d;
}
#endif

#if VISCOSITY_LAPLACIAN
#if !KERNEL_MULLER
// Brookshaw's weight -2 (dW/dr) / r, with r floored as in src/kernel/mod.rs.
fn kernel_laplacian(q: f32) -> f32 {
    return -2.0 * kernel_dw(q) / (max(q, 1e-6) * params.h);
}
#endif
#endif

fn is_coincident(r2: f32) -> bool {
    return r2 < 1e-12 * params.h * params.h;
}

fn kernel_gradient(x_ij: vec3<f32>, r: f32, q: f32) -> vec3<f32> {
    return (kernel_dw(q) / r) * x_ij;
}
