// The counting sort's last passes (src/sim/neighbours/sort.rs), after the exclusive scan made
// cell_start[k] the first sorted position of cell k (cell_start[key_count] = n):
//   place_in_cells: slots[cell_start[k] + arrival[i]] = i, the cell's particles in arrival order
//   order_in_cells: sorted_order[cell_start[k] + rank] = i with rank = the number of the cell's
//                   particles with a smaller input index, so each cell keeps the input order: the
//                   sort is stable and the result deterministic. A cell of more than
//                   MAX_STABLE_CELL particles (many times any compression a running fluid
//                   reaches) keeps its arrival order instead, which bounds the work per particle.
// in:  sort_config (n, key_count), cell_start, sort_key, arrival, slots (for order_in_cells)
// out: slots (place_in_cells), sorted_order (input index of the particle at each sorted position)

const MAX_STABLE_CELL: u32 = 256u;

@group(0) @binding(auto) var<storage, read> cell_start: array<u32>;
@group(0) @binding(auto) var<storage, read> sort_key: array<u32>;
@group(0) @binding(auto) var<storage, read> arrival: array<u32>;
@group(0) @binding(auto) var<storage, read_write> slots: array<u32>;
@group(0) @binding(auto) var<storage, read_write> sorted_order: array<u32>;

@compute @workgroup_size(256)
fn place_in_cells(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                  @builtin(local_invocation_index) lid: u32) {
    let i = workgroup_index(wid, nwg) * 256u + lid;
    if (i < sort_items()) {
        slots[cell_start[sort_key[i]] + arrival[i]] = i;
    }
}

@compute @workgroup_size(256)
fn order_in_cells(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                  @builtin(local_invocation_index) lid: u32) {
    let i = workgroup_index(wid, nwg) * 256u + lid;
    if (i >= sort_items()) {
        return;
    }
    let key = sort_key[i];
    let start = cell_start[key];
    let end = cell_start[key + 1u];
    var rank = arrival[i];
    if (end - start <= MAX_STABLE_CELL) {
        rank = 0u;
        for (var s = start; s < end; s++) {
            rank += select(0u, 1u, slots[s] < i);
        }
    }
    sorted_order[start + rank] = i;
}
