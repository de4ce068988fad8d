// The counting sort's first passes (sort.rs): cells' particle counts, and each particle's arrival
// rank in its cell. cell_start holds the counts until the prefix scan turns them into starts.
//   clear_counts: cell_start[k] = 0 for k = 0..=key_count
//   count_keys:   arrival[i] = the count of keys[i]'s cell before i was added (atomicAdd)
// The arrival ranks are unique within a cell but their order is whatever the atomics' order was;
// sort_place.wgsl turns them into a deterministic order.
// in:  cfg (n, key_count), keys
// out: cell_start (counts, length key_count + 1), arrival

@group(0) @binding(0) var<uniform> cfg: SortConfig;
@group(0) @binding(1) var<storage, read_write> cell_start: array<atomic<u32>>;
@group(0) @binding(2) var<storage, read> keys: array<u32>;
@group(0) @binding(3) var<storage, read_write> arrival: array<u32>;

@compute @workgroup_size(256)
fn clear_counts(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                @builtin(local_invocation_index) lid: u32) {
    let k = workgroup_index(wid, nwg) * 256u + lid;
    if (k <= cfg.key_count) {
        atomicStore(&cell_start[k], 0u);
    }
}

@compute @workgroup_size(256)
fn count_keys(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
              @builtin(local_invocation_index) lid: u32) {
    let i = workgroup_index(wid, nwg) * 256u + lid;
    if (i < cfg.n) {
        arrival[i] = atomicAdd(&cell_start[keys[i]], 1u);
    }
}
