// DFSPH's parameter block (the `solver` uniform; src/sim/solver/dfsph.rs `DfsphParams`) and the
// buffers its passes share, all per particle in the step's sorted order (src/sim/solver/dfsph.rs
// has the equations):
//   dfsph_velocity   the velocity the solves correct: v, then v* = v + dt a, then the step's
//   dfsph_factor     1 / S_i, the Jacobi diagonal's inverse (0: nothing to push against)
//   dfsph_boundary   (P_i, 1 - Phi_i): the walls' and solids' push and the kernel they leave
//   dfsph_kappa      the stiffness each particle applies next (m^2/s^2)
//   dfsph_stiffness  this step's totals so far (density solve, divergence solve; a dynamic body's
//                    loads are their reaction: measure/solid_loads.wgsl)
//   dfsph_carried    the last totals in the order the next step starts from: its warm start
//   dfsph_warm       that warm start, gathered into this step's order

struct DfsphParams {
    // V = m / rho0
    volume: f32,
    // 1 / C, C the lattice's gradient moment (src/scene/spawn.rs `Scene::gradient_calibration`)
    gradient_calibration: f32,
    // the Jacobi relaxation omega in delta kappa = omega r / (dt^2 S)
    relaxation: f32,
    _pad0: u32,
}

@group(0) @binding(auto) var<uniform> solver: DfsphParams;
