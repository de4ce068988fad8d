// What an iteration loop's body reports (src/sim/program/iteration.rs): each workgroup's sum of
// its invocations' errors, which end_iteration (iteration.wgsl) totals and compares with the
// loop's tolerance. The body's entry point calls report_iteration_error once from every
// invocation, in uniform control flow (it has barriers), with 0 for invocations past the last item.
// out: loop_error[workgroup index]

@group(0) @binding(auto) var<storage, read_write> loop_error: array<f32>;

var<workgroup> iteration_error_sums: array<f32, WORKGROUP_SIZE>;

fn report_iteration_error(wid: vec3<u32>, nwg: vec3<u32>, lid: u32, error: f32) {
    iteration_error_sums[lid] = error;
    for (var stride = WORKGROUP_SIZE / 2u; stride > 0u; stride = stride >> 1u) {
        workgroupBarrier();
        if (lid < stride) {
            iteration_error_sums[lid] += iteration_error_sums[lid + stride];
        }
    }
    workgroupBarrier();
    if (lid == 0u) {
        loop_error[workgroup_index(wid, nwg)] = iteration_error_sums[0];
    }
}
