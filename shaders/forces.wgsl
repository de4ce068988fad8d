// Accelerations of every particle, and the maxima the adaptive time step needs.
//   pressure, SESPH (seed eq. 4 / rho_i, the pair's pressures summed): a_i -= (1/rho_i) sum_j m
//                                   (p_i + p_j) / rho_j grad W_ij. The seed's mean (p_i + p_j) / 2
//                                   gives grad p / 2, since sum_j m/rho_j grad W_ij ~ 0: the fluid
//                                   would settle at twice the hydrostatic pressure
//   pressure, EOS_TAIT (WCSPH, Becker & Teschner 2007): a_i -= sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij,
//                                   the variational form (the gradient of sum_k m e(rho_k)), which
//                                   with the walls' push below conserves energy
//   VISCOSITY_LAPLACIAN (eq. 6):    a_i += (mu/rho_i) sum_j m (v_j - v_i) / rho_j L(r_ij)
//   VISCOSITY_ARTIFICIAL (Monaghan): a_i -= sum_j m Pi_ij grad W_ij, Pi_ij for approaching pairs
//   walls (walls.wgsl):             a_i += (p_i rho0 / rho_i^2) sum_walls Gamma(d) n, the
//                                   gradient of the walls' share rho0 Phi of the density: a wall
//                                   force that is not this gradient heats a tank at rest
//   WALL_NO_SLIP:                   a_i -= (mu / rho_i) Lambda(d) v_i, the walls' fluid moving
//                                   with the mirrored velocity (Morris et al. 1997)
//   gravity, and FORCE_FIELDS: the scene's uniform, point and damping (a -= rate v) fields
// Pairs closer than 1e-6 h are skipped (their direction is undefined); they still count in density.
// in:  params, sorted_position, sorted_velocity, cell_start, density, pressure,
//      wall_table
// out: acceleration (sorted order); state.max_speed_bits, state.max_acceleration_bits (atomicMax
//      of non-negative f32 bit patterns, which order like the floats); state.fault for a
//      non-finite velocity or acceleration (guards.wgsl)

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> sorted_position: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read> density: array<f32>;
@group(0) @binding(5) var<storage, read> pressure: array<f32>;
@group(0) @binding(6) var<storage, read_write> acceleration: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> state: StepState;
@group(0) @binding(8) var<storage, read> wall_table: array<vec4<f32>>;

var<private> v_i: vec3<f32>;
var<private> rho_i: f32;
var<private> p_i: f32;
#if EOS_TAIT
var<private> p_over_rho2_i: f32;
#endif
var<private> pressure_sum: vec3<f32>;
#if VISCOSITY_LAPLACIAN
var<private> viscosity_sum: vec3<f32>;
#endif
#if VISCOSITY_ARTIFICIAL
var<private> artificial_sum: vec3<f32>;
#endif

var<workgroup> workgroup_max_speed: atomic<u32>;
var<workgroup> workgroup_max_acceleration: atomic<u32>;

// The constant factors (m, m/2) are applied once per particle in particle_acceleration, and the
// divisions are folded so a pair costs one reciprocal square root and at most two divisions.
fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    let h = params.h;
    if (r2 < 1e-12 * h * h) {
        return;
    }
    let inv_r = inverseSqrt(r2);
    let q = r2 * inv_r * params.inv_h;
    let grad_w = (kernel_dw(q) * inv_r) * x_ij;
    let rho_j = density[j];
#if EOS_TAIT
    pressure_sum += (p_over_rho2_i + pressure[j] / (rho_j * rho_j)) * grad_w;
#else
    pressure_sum += (p_i + pressure[j]) / rho_j * grad_w;
#endif
#if VISCOSITY_LAPLACIAN
    viscosity_sum += (sorted_velocity[j].xyz - v_i) * (kernel_laplacian(q) / rho_j);
#endif
#if VISCOSITY_ARTIFICIAL
    let v_ij = v_i - sorted_velocity[j].xyz;
    let approach = dot(v_ij, x_ij);
    if (approach < 0.0) {
        // Pi_ij / (-alpha c0 m): mu_ij / rho_bar in one division
        let pi_ij = 2.0 * h * approach / ((r2 + 0.01 * h * h) * (rho_i + rho_j));
        artificial_sum += pi_ij * grad_w;
    }
#endif
}

#if FORCE_FIELDS
fn in_region(field: ForceField, x: vec3<f32>) -> bool {
    let inside = all(x >= field.region_min.xyz) && all(x <= field.region_max.xyz);
    return field.region_max.w == 0.0 || inside;
}

fn field_acceleration(x: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    var a = vec3<f32>(0.0);
    for (var f = 0u; f < params.field_count; f++) {
        let field = params.fields[f];
        if (field.kind == FIELD_UNIFORM) {
            if (in_region(field, x)) {
                a += field.vector.xyz;
            }
        } else if (field.kind == FIELD_DAMPING) {
            if (in_region(field, x)) {
                a -= field.vector.w * v;
            }
        } else {
            let d = field.vector.xyz - x;
            let dist = length(d);
            let radius = field.region_min.w;
            if (dist < radius && dist > 1e-6 * radius) {
                a += field.vector.w * (1.0 - dist / radius) * d / dist;
            }
        }
    }
    return a;
}
#endif

fn particle_acceleration(i: u32) -> vec3<f32> {
    let x_i = sorted_position[i].xyz;
    v_i = sorted_velocity[i].xyz;
    rho_i = density[i];
    p_i = pressure[i];
#if EOS_TAIT
    p_over_rho2_i = p_i / (rho_i * rho_i);
#endif
    pressure_sum = vec3<f32>(0.0);
#if VISCOSITY_LAPLACIAN
    viscosity_sum = vec3<f32>(0.0);
#endif
#if VISCOSITY_ARTIFICIAL
    artificial_sum = vec3<f32>(0.0);
#endif
    visit_neighbours(i, x_i);
    let walls = wall_terms(x_i);
    let wall_pressure = p_i * params.rest_density / (rho_i * rho_i) * walls.push;
#if EOS_TAIT
    var a = wall_pressure - params.mass * pressure_sum + params.gravity;
#else
    var a = wall_pressure - params.mass * pressure_sum / rho_i + params.gravity;
#endif
#if VISCOSITY_LAPLACIAN
    a += params.mass * params.dynamic_viscosity / rho_i * viscosity_sum;
#endif
#if WALL_NO_SLIP
    a -= params.dynamic_viscosity / rho_i * walls.drag * v_i;
#endif
#if VISCOSITY_ARTIFICIAL
    a += params.mass * params.artificial_alpha * params.sound_speed * artificial_sum;
#endif
#if FORCE_FIELDS
    a += field_acceleration(x_i, v_i);
#endif
    return a;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < params.particle_count) {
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
