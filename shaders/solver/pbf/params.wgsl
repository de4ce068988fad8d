// PBF's parameter block (the `solver` uniform; src/sim/solver/pbf.rs `PbfParams`) and the
// buffers its passes share, all per particle in the step's sorted order (src/sim/solver/pbf.rs
// has the equations):
//   pbf_position      the positions being projected, y (starts as sorted_position, the positions
//                     the last step predicted)
//   pbf_lambda        lambda_i, each particle's constraint multiplier at y (m^2)
//   pbf_boundary      (P_i, 1 - Phi_i) at y: the walls' and solids' push and the kernel they leave
//   pbf_delta         the displacement the current iteration gives each particle
//   pbf_lambda_total  the multipliers summed over the step's iterations (its pressure)
//   pbf_velocity      the projected velocities before the XSPH smoothing (PBF_XSPH)
//   vorticity         (omega, |omega|) at the projected state (VORTICITY_CONFINEMENT;
//                     measure/vorticity.wgsl, with its vorticity_params)

struct PbfParams {
    // V = m / rho0
    volume: f32,
    // 1 / C, C the lattice's gradient moment (src/scene/spawn.rs `Scene::gradient_calibration`)
    gradient_calibration: f32,
    // epsilon S0: the constraint's softening in lambda = C / (S + epsilon S0)
    softening: f32,
    // k / S0 of the tensile term s_corr = (k / S0) (W(r) / W(delta q))^4
    tensile_scale: f32,
    // 1 / W(delta q)
    inv_tensile_w: f32,
    // c of the XSPH smoothing
    xsph: f32,
    // epsilon of the vorticity confinement (m/s)
    vorticity_confinement: f32,
    _pad0: u32,
}

@group(0) @binding(auto) var<uniform> solver: PbfParams;
