// The accelerations pass: for the state-equation solvers (SESPH, WCSPH) their pressure and the
// non-pressure forces fused into one neighbour loop; for a solver that solves for its pressure
// (SOLVED_PRESSURE: DFSPH, src/sim/solver/dfsph.rs; PBF, src/sim/solver/pbf.rs) the non-pressure
// forces alone, for DFSPH with the walls' hydrostatic extrapolation (their push at zero pressure),
// which the solve then completes (PBF, POSITION_BASED, projects its positions off the walls
// instead, and takes the dynamic bodies' alone: boundary/solids.wgsl bodies_hydrostatic). And the
// maxima the adaptive time step needs.
//   pressure, SESPH (seed eq. 4 / rho_i, the pair's pressures summed): a_i -= (1/rho_i) sum_j m
//                                   (p_i + p_j) / rho_j grad W_ij. The seed's mean (p_i + p_j) / 2
//                                   gives grad p / 2, since sum_j m/rho_j grad W_ij ~ 0: the fluid
//                                   would settle at twice the hydrostatic pressure
//   pressure, EOS_TAIT (WCSPH, Becker & Teschner 2007): a_i -= sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij,
//                                   the variational form (the gradient of sum_k m e(rho_k)), which
//                                   conserves energy between fluid particles (the walls' mirrored
//                                   push does not: docs/VALIDATION.md, energy)
//   both pressure forms are scaled by solver.gradient_calibration, which makes the gradient exact
//                                   on the rest lattice (src/scene/spawn.rs `gradient_calibration`)
//   boundaries (BOUNDARY_PRESSURE, boundary_pressure_acceleration): the walls push as mirrored
//                                   fluid whose pressure the fluid's sets: p_wall, the Shepard
//                                   interpolation of the pressure at x_i, sum_j V_j p_j W_ij /
//                                   sum_j V_j W_ij (V_j = m/rho_j, i itself included), which the
//                                   walls extrapolate hydrostatically into the wall
//                                   (boundary/shepard_pressure.wgsl, boundary/box_walls.wgsl,
//                                   boundary/solids.wgsl); (BOUNDARY_DRAG, no-slip walls) they
//                                   drag with the mirrored velocity
//   viscosities (forces/viscosity.wgsl), gravity, FORCE_FIELDS (forces/fields.wgsl), and PBF's
//                                   VORTICITY_CONFINEMENT (solver/pbf/confinement.wgsl)
// Pairs closer than 1e-6 h are skipped (their direction is undefined); they still count in density.
// in:  params, solver (its `gradient_calibration`), forces, sorted_position, sorted_velocity,
//      cell_start, density, pressure (not under SOLVED_PRESSURE), the boundary models' tables
// out: acceleration (sorted order); state.max_speed_bits, state.max_acceleration_bits (atomicMax
//      of non-negative f32 bit patterns, which order like the floats); state.fault for a
//      non-finite velocity or acceleration (guards.wgsl)

@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
#if !SOLVED_PRESSURE
@group(0) @binding(auto) var<storage, read> pressure: array<f32>;
#endif
@group(0) @binding(auto) var<storage, read_write> acceleration: array<vec4<f32>>;

var<private> v_i: vec3<f32>;
var<private> rho_i: f32;
#if !SOLVED_PRESSURE
var<private> p_i: f32;
#if EOS_TAIT
var<private> p_over_rho2_i: f32;
#endif
var<private> pressure_sum: vec3<f32>;
#endif

var<workgroup> workgroup_max_speed: atomic<u32>;
var<workgroup> workgroup_max_acceleration: atomic<u32>;

// The constant factors (m, m/2) are applied once per particle in particle_acceleration, and the
// divisions are folded so a pair costs one reciprocal square root and at most two divisions.
fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    if (is_coincident(r2)) {
        return;
    }
    let inv_r = inverseSqrt(r2);
    let q = r2 * inv_r * params.inv_h;
    let grad_w = (kernel_dw(q) * inv_r) * x_ij;
    let rho_j = density[j];
#if !SOLVED_PRESSURE
#if BOUNDARY_PRESSURE
    shepard_add(kernel_w(q), rho_j, pressure[j]);
#endif
#if EOS_TAIT
    pressure_sum += (p_over_rho2_i + pressure[j] / (rho_j * rho_j)) * grad_w;
#else
    pressure_sum += (p_i + pressure[j]) / rho_j * grad_w;
#endif
#endif
    add_viscosity_pair(j, x_ij, r2, q, grad_w, rho_j);
#if VORTICITY_CONFINEMENT
    add_confinement_pair(j, grad_w);
#endif
}

fn particle_acceleration(i: u32) -> vec3<f32> {
    let x_i = sorted_position[i].xyz;
    v_i = sorted_velocity[i].xyz;
    rho_i = density[i];
#if !SOLVED_PRESSURE
    p_i = pressure[i];
#if EOS_TAIT
    p_over_rho2_i = p_i / (rho_i * rho_i);
#endif
    pressure_sum = vec3<f32>(0.0);
#if BOUNDARY_PRESSURE
    shepard_start(rho_i, p_i);
#endif
#endif
    clear_viscosity();
#if VORTICITY_CONFINEMENT
    clear_confinement(i);
#endif
    visit_neighbours(i, x_i);
#if SOLVED_PRESSURE
    var pressure_acceleration = vec3<f32>(0.0);
#if BOUNDARY_PRESSURE
#if !POSITION_BASED
    pressure_acceleration = boundary_pressure_acceleration(x_i, 0.0, 0.0, rho_i);
#else
#if DYNAMIC_BODIES
    pressure_acceleration = bodies_hydrostatic(x_i, 1.0 - boundary_coverage(x_i));
#endif
#endif
#endif
#else
#if EOS_TAIT
    var pressure_acceleration = -params.mass * pressure_sum;
#else
    var pressure_acceleration = -params.mass * pressure_sum / rho_i;
#endif
#if BOUNDARY_PRESSURE
    pressure_acceleration += boundary_pressure_acceleration(x_i, p_i, shepard_pressure_at(), rho_i);
#endif
#endif
    var a = solver.gradient_calibration * pressure_acceleration + params.gravity;
#if VISCOSITY_LAPLACIAN
    a += laplacian_viscosity_acceleration();
#endif
#if BOUNDARY_DRAG
    a -= boundary_drag(x_i, v_i, rho_i);
#endif
#if VISCOSITY_ARTIFICIAL
    a += artificial_viscosity_acceleration();
#endif
#if FORCE_FIELDS
    a += field_acceleration(x_i, v_i);
#endif
#if VORTICITY_CONFINEMENT
    a += confinement_acceleration();
#endif
    return a;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < live_count()) {
        let a = particle_acceleration(i);
        acceleration[i] = vec4<f32>(a, 0.0);
        if (!is_finite3(v_i)) {
            record_fault(i, FAULT_VELOCITY, state.steps + 1u);
        } else if (!is_finite3(a)) {
            record_fault(i, FAULT_ACCELERATION, state.steps + 1u);
        } else {
            atomicMax(&workgroup_max_speed, bitcast<u32>(length(v_i)));
            atomicMax(&workgroup_max_acceleration, bitcast<u32>(length(a)));
        }
    }
    workgroupBarrier();
    if (lid == 0u) {
        atomicMax(&state.max_speed_bits, atomicLoad(&workgroup_max_speed));
        atomicMax(&state.max_acceleration_bits, atomicLoad(&workgroup_max_acceleration));
    }
}
