// The vorticity, the curl of the velocity field, at each particle:
//   omega_i = gamma V sum_j (v_i - v_j) x grad W_ij      (2 Omega for a rigid spin at Omega)
// with V = m / rho0 and gamma the lattice's gradient calibration (`vorticity_params`), over the
// sorted state (sorted_position, sorted_velocity and the cells they were sorted into). Pairs
// closer than 1e-6 h are skipped. Two users: PBF's vorticity confinement, inside the step at the
// projected state (src/sim/solver/pbf.rs), and the vorticity colour mode, on request after a
// step (src/sim/vorticity.rs). The f64 twin is src/reference/vorticity.rs.
// in:  params, vorticity_params, sorted_position, cell_start, sorted_velocity
// out: vorticity (omega, |omega|)

struct VorticityParams {
    // V = m / rho0
    volume: f32,
    // 1 / C, C the lattice's gradient moment (src/scene/spawn.rs `Scene::gradient_calibration`)
    gradient_calibration: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(auto) var<uniform> vorticity_params: VorticityParams;
@group(0) @binding(auto) var<storage, read> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> vorticity: array<vec4<f32>>;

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
    if (i >= live_count()) {
        return;
    }
    v_i = sorted_velocity[i].xyz;
    curl_sum = vec3<f32>(0.0);
    visit_neighbours(i, sorted_position[i].xyz);
    let omega = vorticity_params.gradient_calibration * vorticity_params.volume * curl_sum;
    vorticity[i] = vec4<f32>(omega, length(omega));
}
