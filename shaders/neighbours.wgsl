// Neighbour visiting over the sorted particle order. The including pass declares
// `sorted_position`, `sorted_key`, `cell_start` and
// `fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32)`, which is called for every j (i itself
// included) with r2 = |x_i - x_j|^2 < h^2. Composed after grid.wgsl.
// Only the cells that overlap the cube x_i +- h are visited (2-3 per axis with cells of edge h,
// 4-5 with h/2).
// Dense grid (cells of h/2, numbered x-fastest): the cells of one (y, z) row hold one contiguous
// run of the sorted order, so the loop walks one run per row, and skips rows whose y-z extent is
// farther than h from the particle. A run starts at its first occupied cell, found from
// `cell_start` validated against `sorted_key` (a stale start left by an earlier step points at a
// particle of another cell, so no clearing pass is needed), and ends where the key passes the
// row's last cell; the key is read with the candidate's position (sorted_position.w).
// GRID_HASH: the cells are visited one by one; a bucket shared by several cells holds particles
// of all of them, so each particle's own cell is recomputed and compared before it counts: no
// neighbour is missed or counted twice.

fn visit_candidate(i: u32, j: u32, x_i: vec3<f32>, x_j: vec3<f32>, h2: f32) {
    let x_ij = x_i - x_j;
    let r2 = dot(x_ij, x_ij);
    if (r2 < h2) {
        interact(i, j, x_ij, r2);
    }
}

// A candidate's cell key, which reorder.wgsl stores in sorted_position.w.
fn key_of(candidate: vec4<f32>) -> u32 {
    return bitcast<u32>(candidate.w);
}

#if GRID_HASH
fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let n = params.particle_count;
    let h2 = params.h * params.h;
    let lo = cell_of(x_i - vec3<f32>(params.h));
    let hi = cell_of(x_i + vec3<f32>(params.h));
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            for (var x = lo.x; x <= hi.x; x++) {
                let c = vec3<i32>(x, y, z);
                let key = cell_key(c);
                let start = cell_start[key];
                if (start >= n || sorted_key[start] != key) {
                    continue;
                }
                for (var j = start; j < n; j++) {
                    let candidate = sorted_position[j];
                    if (key_of(candidate) != key) {
                        break;
                    }
                    if (all(cell_of(candidate.xyz) == c)) {
                        visit_candidate(i, j, x_i, candidate.xyz, h2);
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

// Distance from `p` to the interval [lo, lo + size] (0 inside it).
fn gap(p: f32, lo: f32, size: f32) -> f32 {
    return max(max(lo - p, p - (lo + size)), 0.0);
}

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let n = params.particle_count;
    let h2 = params.h * params.h;
    let size = 1.0 / params.inv_cell_size;
    let local = x_i - params.domain_min;
    let lo = cell_of(x_i - vec3<f32>(params.h));
    let hi = cell_of(x_i + vec3<f32>(params.h));
    for (var z = lo.z; z <= hi.z; z++) {
        let gap_z = gap(local.z, f32(z) * size, size);
        for (var y = lo.y; y <= hi.y; y++) {
            let gap_y = gap(local.y, f32(y) * size, size);
            if (gap_y * gap_y + gap_z * gap_z >= h2) {
                continue;
            }
            let first = cell_key(vec3<i32>(lo.x, y, z));
            let last = first + u32(hi.x - lo.x);
            for (var j = run_start(first, last, n); j < n; j++) {
                let candidate = sorted_position[j];
                if (key_of(candidate) > last) {
                    break;
                }
                visit_candidate(i, j, x_i, candidate.xyz, h2);
            }
        }
    }
}
#endif
