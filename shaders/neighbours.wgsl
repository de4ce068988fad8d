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
// PERIODIC (dense only): along a periodic axis the cell range wraps around the grid (a wrapped
// x range is two runs) and x_ij is the separation from j's nearest image.

fn visit_candidate(i: u32, j: u32, x_i: vec3<f32>, x_j: vec3<f32>, h2: f32) {
    var x_ij = x_i - x_j;
#if PERIODIC
    // The nearest image of j (the period is more than 2h, so at most one is within h).
    x_ij -= (params.domain_max - params.domain_min) * round(x_ij * params.inv_period);
#endif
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

// Distance from `p` to cell `c` of an axis with cells of `size`; along a periodic axis to the
// cell's nearest image, which with a range capped at one period need not be the one at `c`.
fn cell_gap(p: f32, c: i32, size: f32, axis: i32) -> f32 {
    let lo = f32(c) * size;
#if PERIODIC
    if (params.inv_period[axis] > 0.0) {
        let period = params.domain_max[axis] - params.domain_min[axis];
        return min(gap(p, lo, size), min(gap(p, lo - period, size), gap(p, lo + period, size)));
    }
#endif
    return gap(p, lo, size);
}

// The particles of the cells first..last (keys) of one row.
fn visit_run(i: u32, x_i: vec3<f32>, first: u32, last: u32, h2: f32) {
    let n = params.particle_count;
    for (var j = run_start(first, last, n); j < n; j++) {
        let candidate = sorted_position[j];
        if (key_of(candidate) > last) {
            break;
        }
        visit_candidate(i, j, x_i, candidate.xyz, h2);
    }
}

// A cell index range's cell, brought into the grid along periodic axes.
fn wrap_cell(c: vec3<i32>) -> vec3<i32> {
#if PERIODIC
    let dims = vec3<i32>(params.grid_dims);
    return ((c % dims) + dims) % dims;
#else
    return c;
#endif
}

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let h2 = params.h * params.h;
    let size = 1.0 / params.inv_cell_size;
    let local = x_i - params.domain_min;
    let dims = vec3<i32>(params.grid_dims);
    var lo = cell_of(x_i - vec3<f32>(params.h));
    var hi = cell_of(x_i + vec3<f32>(params.h));
#if PERIODIC
    // Along a periodic axis the range runs past the grid's ends and is wrapped where it is
    // looked up; capped at one period so that no cell is visited twice.
    let periodic = params.inv_period > vec3<f32>(0.0);
    let lo_open = vec3<i32>(floor((local - vec3<f32>(params.h)) * params.inv_cell_size));
    let hi_open = vec3<i32>(floor((local + vec3<f32>(params.h)) * params.inv_cell_size));
    lo = select(lo, lo_open, periodic);
    hi = select(hi, min(hi_open, lo_open + dims - vec3<i32>(1)), periodic);
#endif
    for (var z = lo.z; z <= hi.z; z++) {
        let gap_z = cell_gap(local.z, z, size.z, 2);
        for (var y = lo.y; y <= hi.y; y++) {
            let gap_y = cell_gap(local.y, y, size.y, 1);
            if (gap_y * gap_y + gap_z * gap_z >= h2) {
                continue;
            }
            let row = cell_key(wrap_cell(vec3<i32>(0, y, z)));
#if PERIODIC
            if (lo.x < 0 || hi.x >= dims.x) {
                // The run wraps: from lo to the row's end, then from its start to hi.
                visit_run(i, x_i, row + u32(wrap_cell(lo).x), row + u32(dims.x - 1), h2);
                visit_run(i, x_i, row, row + u32(wrap_cell(hi).x), h2);
                continue;
            }
#endif
            visit_run(i, x_i, row + u32(lo.x), row + u32(hi.x), h2);
        }
    }
}
#endif
