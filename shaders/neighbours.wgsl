// Neighbour visiting over the sorted particle order. The including pass declares
// `sorted_position`, `sorted_key`, `cell_start` and
// `fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32)`, which is called for every j (i itself
// included) with r2 = |x_i - x_j|^2 < h^2. Composed after grid.wgsl.
// Dense grid: cells are numbered x-fastest, so the three cells x-1..x+1 of each of the 9 (y, z)
// rows around a particle hold one contiguous run of the sorted order; the loop walks 9 runs
// instead of 27 cells (fewer loop heads and less divergence between neighbouring invocations).
// A run starts at its first occupied cell, found from `cell_start` validated against `sorted_key`
// (a stale start left by an earlier step points at a particle of another cell, so no clearing
// pass is needed), and ends where the key passes the row's last cell.
// GRID_HASH: the 27 cells are visited one by one; a bucket shared by several cells holds
// particles of all of them, so each particle's own cell is recomputed and compared before it
// counts: no neighbour is missed or counted twice.

fn visit_candidate(i: u32, j: u32, x_i: vec3<f32>, h2: f32) {
    let x_ij = x_i - sorted_position[j].xyz;
    let r2 = dot(x_ij, x_ij);
    if (r2 < h2) {
        interact(i, j, x_ij, r2);
    }
}

#if GRID_HASH
fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let n = params.particle_count;
    let h2 = params.h * params.h;
    let home = cell_of(x_i);
    for (var dz = -1; dz <= 1; dz++) {
        for (var dy = -1; dy <= 1; dy++) {
            for (var dx = -1; dx <= 1; dx++) {
                let c = home + vec3<i32>(dx, dy, dz);
                let key = cell_key(c);
                for (var j = cell_start[key]; j < n && sorted_key[j] == key; j++) {
                    if (all(cell_of(sorted_position[j].xyz) == c)) {
                        visit_candidate(i, j, x_i, h2);
                    }
                }
            }
        }
    }
}
#else
// Index of the first particle in cells first..last (consecutive keys), or n when all are empty.
fn run_start(first: u32, last: u32, n: u32) -> u32 {
    for (var key = first; key <= last; key++) {
        let j = cell_start[key];
        if (j < n && sorted_key[j] == key) {
            return j;
        }
    }
    return n;
}

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let n = params.particle_count;
    let h2 = params.h * params.h;
    let home = cell_of(x_i);
    let dims = vec3<i32>(params.grid_dims);
    let x_first = max(home.x - 1, 0);
    let x_last = min(home.x + 1, dims.x - 1);
    for (var dz = -1; dz <= 1; dz++) {
        for (var dy = -1; dy <= 1; dy++) {
            let row = home.yz + vec2<i32>(dy, dz);
            if (any(row < vec2<i32>(0)) || any(row >= dims.yz)) {
                continue;
            }
            let first = cell_key(vec3<i32>(x_first, row));
            let last = first + u32(x_last - x_first);
            for (var j = run_start(first, last, n); j < n && sorted_key[j] <= last; j++) {
                visit_candidate(i, j, x_i, h2);
            }
        }
    }
}
#endif
