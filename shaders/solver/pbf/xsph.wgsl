// PBF's XSPH velocity smoothing (Schechter & Bridson 2012, as Macklin & Mueller use it): each
// particle's velocity moves the share c toward its neighbourhood's kernel-weighted mean,
//   v_i = u_i + c V sum_j W_ij (u_j - u_i)     (u the projected velocities, pbf_velocity)
// at the projected positions (sorted_position once the projection's finish has run). A step
// after one that did not move keeps its velocities.
// in:  params, state.dt, solver, sorted_position, cell_start, pbf_velocity
// out: sorted_velocity

@group(0) @binding(auto) var<storage, read> pbf_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> sorted_velocity: array<vec4<f32>>;

var<private> u_i: vec3<f32>;
var<private> smoothing: vec3<f32>;

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    smoothing += kernel_w(sqrt(r2) * params.inv_h) * (pbf_velocity[j].xyz - u_i);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    u_i = pbf_velocity[i].xyz;
    var v = u_i;
    if (state.dt > 0.0) {
        smoothing = vec3<f32>(0.0);
        visit_neighbours(i, sorted_position[i].xyz);
        v += solver.xsph * solver.volume * smoothing;
    }
    sorted_velocity[i] = vec4<f32>(v, 0.0);
}
