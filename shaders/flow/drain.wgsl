// The drains' count, one thread after the counting sort (src/sim/flow.rs): the cell-key pass
// gave every particle in a drain the key flow.dead_key, past every cell, so the sort placed the
// live particles first and cell_start[dead_key] is how many there are. The reorder that follows
// copies only those: the drained are gone.
// in:  flow.dead_key, cell_start; in/out: population (alive, drained), live_dispatch

@group(0) @binding(auto) var<storage, read> cell_start: array<u32>;

@compute @workgroup_size(1)
fn main() {
    let kept = cell_start[flow.dead_key];
    population.drained += population.alive - kept;
    set_live(kept);
}
