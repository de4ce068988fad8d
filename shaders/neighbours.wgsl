// Neighbour visiting over the sorted particle order: the 27 cells around a particle's cell,
// each cell's particles found from `cell_start` and validated against `sorted_key` (a stale start
// left by an earlier step points at a particle of another cell, so no clearing pass is needed).
// The including pass declares `sorted_position`, `sorted_key`, `cell_start` and
// `fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32)`, which is called for every j (i itself
// included) with r2 = |x_i - x_j|^2 < h^2. Composed after grid.wgsl.
// GRID_HASH: a bucket shared by several cells holds particles of all of them, so each particle's
// own cell is recomputed and compared before it counts: no neighbour is missed or counted twice.

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let n = params.particle_count;
    let h2 = params.h * params.h;
    let home = cell_of(x_i);
    for (var dz = -1; dz <= 1; dz++) {
        for (var dy = -1; dy <= 1; dy++) {
            for (var dx = -1; dx <= 1; dx++) {
                let c = home + vec3<i32>(dx, dy, dz);
                if (!cell_in_grid(c)) {
                    continue;
                }
                let key = cell_key(c);
                var j = cell_start[key];
                loop {
                    if (j >= n || sorted_key[j] != key) {
                        break;
                    }
                    let x_j = sorted_position[j].xyz;
#if GRID_HASH
                    if (any(cell_of(x_j) != c)) {
                        j++;
                        continue;
                    }
#endif
                    let x_ij = x_i - x_j;
                    let r2 = dot(x_ij, x_ij);
                    if (r2 < h2) {
                        interact(i, j, x_ij, r2);
                    }
                    j++;
                }
            }
        }
    }
}
