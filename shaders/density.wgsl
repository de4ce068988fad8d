// Density and pressure (fused: pressure needs only the particle's own density).
// rho_i = sum_j m W_ij over all j within h, i included (seed eq. 2), plus rho0 times the kernel
// fraction beyond the box walls (walls.wgsl), then the equation of state:
//   EOS_TAIT:  p = B ((rho / rho0)^7 - 1)   (WCSPH)
//   otherwise: p = k (rho - rho0)           (the seed's SESPH law)
//   CLAMP_NEGATIVE_PRESSURE: p = max(p, 0)  (no tensile attraction at the free surface)
// A non-finite position, density or pressure is recorded as the run's fault (guards.wgsl).
// in:  params, sorted_position, cell_start, wall_table
// out: density, pressure (sorted order); state.max_density_error_bits (atomicMax of the
//      non-negative compression's f32 bits), state.fault

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read> sorted_position: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read_write> density: array<f32>;
@group(0) @binding(4) var<storage, read_write> pressure: array<f32>;
@group(0) @binding(5) var<storage, read> wall_table: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> state: StepState;

var<private> kernel_sum: f32;
var<workgroup> workgroup_max_density_error: atomic<u32>;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    kernel_sum += kernel_w(sqrt(r2) * params.inv_h);
}

fn equation_of_state(rho: f32) -> f32 {
#if EOS_TAIT
    let x = rho / params.rest_density;
    let x2 = x * x;
    let x3 = x2 * x;
    var p = params.pressure_coefficient * (x3 * x3 * x - 1.0);
#else
    var p = params.pressure_coefficient * (rho - params.rest_density);
#endif
#if CLAMP_NEGATIVE_PRESSURE
    p = max(p, 0.0);
#endif
    return p;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < params.particle_count) {
        let rho = particle_density(i);
        let compression = max(rho / params.rest_density - 1.0, 0.0);
        atomicMax(&workgroup_max_density_error, bitcast<u32>(compression));
    }
    workgroupBarrier();
    if (lid == 0u) {
        atomicMax(&state.max_density_error_bits, atomicLoad(&workgroup_max_density_error));
    }
}

fn particle_density(i: u32) -> f32 {
    kernel_sum = 0.0;
    let x_i = sorted_position[i].xyz;
    let step = state.steps + 1u;
    if (!is_finite3(x_i)) {
        record_fault(i, FAULT_POSITION, step);
    }
    visit_neighbours(i, x_i);
    let rho = params.mass * kernel_sum + params.rest_density * wall_terms(x_i).missing;
    let p = equation_of_state(rho);
    density[i] = rho;
    pressure[i] = p;
    if (!is_finite(rho)) {
        record_fault(i, FAULT_DENSITY, step);
    } else if (!is_finite(p)) {
        record_fault(i, FAULT_PRESSURE, step);
    }
    // A NaN compares false: keep it out of the maximum (the fault above reports it).
    return select(params.rest_density, rho, is_finite(rho));
}
