// Vorticity confinement (Fedkiw, Stam & Jensen 2001, as Macklin & Mueller use it in PBF), which
// puts back the small-scale swirl the projection and XSPH damp, for the accelerations pass
// (VORTICITY_CONFINEMENT):
//   a_i += epsilon (N_i x omega_i),  N_i = eta_i / |eta_i|,  eta_i = V sum_j (|omega_j| - |omega_i|) grad W_ij
// (eta the gradient of |omega|, N pointing toward the stronger swirl; epsilon in m/s,
// solver.vorticity_confinement). The including pass calls clear_confinement(i) before its
// neighbour loop, add_confinement_pair(j, grad W_ij) for every neighbour (closer than 1e-6 h
// skipped) and adds confinement_acceleration().
// in:  solver, vorticity (measure/vorticity.wgsl)

@group(0) @binding(auto) var<storage, read> vorticity: array<vec4<f32>>;

var<private> vorticity_i: vec4<f32>;
var<private> swirl_gradient: vec3<f32>;

fn clear_confinement(i: u32) {
    vorticity_i = vorticity[i];
    swirl_gradient = vec3<f32>(0.0);
}

fn add_confinement_pair(j: u32, grad_w: vec3<f32>) {
    swirl_gradient += (vorticity[j].w - vorticity_i.w) * grad_w;
}

fn confinement_acceleration() -> vec3<f32> {
    let eta = solver.volume * swirl_gradient;
    let size = length(eta);
    if (size <= 0.0) {
        return vec3<f32>(0.0);
    }
    return solver.vorticity_confinement * cross(eta / size, vorticity_i.xyz);
}
