// The state-equation solver's parameter block (the `solver` uniform; src/sim/solver/
// state_equation.rs `StateEquationParams`): the factor of the equation of state.

struct StateEquationParams {
    // k (SESPH) or B = rho0 c0^2 / 7 (Tait), from src/scene/model.rs `SolverMethod`
    pressure_coefficient: f32,
    // 1 / C, C the lattice's gradient moment (src/scene/spawn.rs `Scene::gradient_calibration`)
    gradient_calibration: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(auto) var<uniform> solver: StateEquationParams;
