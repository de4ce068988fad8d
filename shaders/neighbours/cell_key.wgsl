// Grid hashing: the cell key of every particle, the sort key of the counting sort.
// in:  params, position (current order)
// out: sort_key[i] = key of the cell holding particle i
// Composed after core/common and neighbours/grid.

@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> sort_key: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= params.particle_count) {
        return;
    }
    sort_key[i] = cell_key(cell_of(position[i].xyz));
}
