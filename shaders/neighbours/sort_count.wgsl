// The counting sort's first passes (src/sim/neighbours/sort.rs): cells' particle counts, and
// each particle's arrival rank in its cell. cell_start holds the counts until the prefix scan
// turns them into starts.
//   clear_counts: cell_start[k] = 0 for k = 0..=key_count
//   count_keys:   arrival[i] = the count of sort_key[i]'s cell before i was added (atomicAdd)
// The arrival ranks are unique within a cell but their order is whatever the atomics' order was;
// sort_place.wgsl turns them into a deterministic order.
// in:  sort_config (n, key_count), sort_key
// out: cell_start (counts, length key_count + 1), arrival

@group(0) @binding(auto) var<storage, read_write> cell_start: array<atomic<u32>>;
@group(0) @binding(auto) var<storage, read> sort_key: array<u32>;
@group(0) @binding(auto) var<storage, read_write> arrival: array<u32>;

@compute @workgroup_size(256)
fn clear_counts(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                @builtin(local_invocation_index) lid: u32) {
    let k = workgroup_index(wid, nwg) * 256u + lid;
    if (k <= sort_config.key_count) {
        atomicStore(&cell_start[k], 0u);
    }
}

@compute @workgroup_size(256)
fn count_keys(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
              @builtin(local_invocation_index) lid: u32) {
    let i = workgroup_index(wid, nwg) * 256u + lid;
    if (i < sort_items()) {
        arrival[i] = atomicAdd(&cell_start[sort_key[i]], 1u);
    }
}
