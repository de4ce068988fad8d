// PBF's vorticity (VORTICITY_CONFINEMENT): each particle's
//   omega_i = gamma V sum_j (v_i - v_j) x grad W_ij      (the curl of v: 2 Omega for a rigid spin)
// at the projected state (after the XSPH smoothing), for the confinement the accelerations pass
// adds (solver/pbf/confinement.wgsl). Pairs closer than 1e-6 h are skipped.
// in:  params, solver, sorted_position, cell_start, sorted_velocity
// out: pbf_vorticity (omega, |omega|)

@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> pbf_vorticity: array<vec4<f32>>;

var<private> v_i: vec3<f32>;
var<private> curl_sum: vec3<f32>;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    if (is_coincident(r2)) {
        return;
    }
    let r = sqrt(r2);
    let grad_w = kernel_gradient(x_ij, r, r * params.inv_h);
    curl_sum += cross(v_i - sorted_velocity[j].xyz, grad_w);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= params.particle_count) {
        return;
    }
    v_i = sorted_velocity[i].xyz;
    curl_sum = vec3<f32>(0.0);
    visit_neighbours(i, sorted_position[i].xyz);
    let omega = solver.gradient_calibration * solver.volume * curl_sum;
    pbf_vorticity[i] = vec4<f32>(omega, length(omega));
}
