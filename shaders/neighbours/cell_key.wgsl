// Grid hashing: the cell key of every particle, the sort key of the counting sort. DRAINS: a
// particle inside a drain gets flow.dead_key instead, past every cell, so the sort puts it after
// the live particles (src/sim/flow.rs).
// in:  params, position (current order); flow (DRAINS)
// out: sort_key[i] = key of the cell holding particle i
// Composed after core/common, flow/params and neighbours/grid.

@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> sort_key: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
#if DRAINS
    let x = position[i].xyz;
    sort_key[i] = select(cell_key(cell_of(x)), flow.dead_key, in_drain(x));
#else
    sort_key[i] = cell_key(cell_of(position[i].xyz));
#endif
}
