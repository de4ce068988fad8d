// The grid walk over the sorted particle order (the neighbour search's result: cell k's
// particles are cell_start[k] .. cell_start[k + 1] of the sorted order, exact for empty cells
// too). `walk_grid(i, x_i)` calls the including pass's
// `fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32)` for every j (i itself included) with
// r2 = |x_i - x_j|^2 < h^2, in a fixed order, and before it `note_neighbour(i, j)`. The module
// composed after this one defines both `note_neighbour` and the passes' `visit_neighbours`:
// walk.wgsl (the walk itself), record.wgsl (the walk, keeping each particle's neighbours in a
// list) or listed.wgsl (the list, in the walk's order). Composed after grid.wgsl and
// core/separation.wgsl.
// Dense grid (cells of h/2, numbered x-fastest): the cells of one (y, z) row hold one contiguous
// run of the sorted order, so the loop walks one run per row, with bounds read from cell_start
// up front. Rows whose y-z extent is farther than h from the particle are skipped, and a row's
// run covers only the sphere's chord through the row's nearest point (about 2.5 candidates per
// neighbour instead of 3.2 for the full 2h width).
// GRID_HASH: the cells of edge h around the particle are visited one by one; a bucket shared by
// several cells holds particles of all of them, so each particle's own cell is recomputed and
// compared before it counts: no neighbour is missed or counted twice.
// PERIODIC (dense only; the periodic boundary model is present): along a periodic axis the cell
// range wraps around the grid (a wrapped x range is two runs) and x_ij is the separation from
// j's nearest image (core/separation.wgsl).
// One stage has one `interact`: a pass that needs two different neighbour sums folds them into it.
// in:  params, sorted_position, cell_start

@group(0) @binding(auto) var<storage, read> sorted_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> cell_start: array<u32>;

fn visit_candidate(i: u32, j: u32, x_i: vec3<f32>, x_j: vec3<f32>, h2: f32) {
    var x_ij = x_i - x_j;
#if PERIODIC
    x_ij = nearest_image(x_ij);
#endif
    let r2 = dot(x_ij, x_ij);
    if (r2 < h2) {
        note_neighbour(i, j);
        interact(i, j, x_ij, r2);
    }
}

#if GRID_HASH
fn walk_grid(i: u32, x_i: vec3<f32>) {
    let h2 = params.h * params.h;
    let lo = cell_of(x_i - vec3<f32>(params.h));
    let hi = cell_of(x_i + vec3<f32>(params.h));
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            for (var x = lo.x; x <= hi.x; x++) {
                let c = vec3<i32>(x, y, z);
                let key = cell_key(c);
                let end = cell_start[key + 1u];
                for (var j = cell_start[key]; j < end; j++) {
                    let x_j = sorted_position[j].xyz;
                    if (all(cell_of(x_j) == c)) {
                        visit_candidate(i, j, x_i, x_j, h2);
                    }
                }
            }
        }
    }
}
#else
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
    let end = cell_start[last + 1u];
    for (var j = cell_start[first]; j < end; j++) {
        visit_candidate(i, j, x_i, sorted_position[j].xyz, h2);
    }
}

// A cell index range's cell, brought into the grid along periodic axes.
fn wrap_cell(c: vec3<i32>) -> vec3<i32> {
#if PERIODIC
    // One period at most past either end (the ranges are capped at one period); no `%` of a
    // negative number, whose sign GLSL leaves undefined.
    let dims = vec3<i32>(params.grid_dims);
    let below = select(c, c + dims, c < vec3<i32>(0));
    return select(below, below - dims, below >= dims);
#else
    return c;
#endif
}

// The first and last cell along x of a row whose sphere chord spans local_x +- reach.
fn run_cells(local_x: f32, reach: f32, dims_x: i32) -> vec2<i32> {
    let lo = i32(floor((local_x - reach) * params.inv_cell_size.x));
    let hi = i32(floor((local_x + reach) * params.inv_cell_size.x));
#if PERIODIC
    if (params.inv_period.x > 0.0) {
        // Runs past the grid's ends are wrapped where they are looked up; capped at one period
        // so that no cell is visited twice.
        return vec2<i32>(lo, min(hi, lo + dims_x - 1));
    }
#endif
    return clamp(vec2<i32>(lo, hi), vec2<i32>(0), vec2<i32>(dims_x - 1));
}

fn walk_grid(i: u32, x_i: vec3<f32>) {
    let h2 = params.h * params.h;
    let size = 1.0 / params.inv_cell_size;
    let local = x_i - params.domain_min;
    let dims = vec3<i32>(params.grid_dims);
    var lo = cell_of(x_i - vec3<f32>(params.h));
    var hi = cell_of(x_i + vec3<f32>(params.h));
#if PERIODIC
    // Along a periodic axis the range runs past the grid's ends, as run_cells does along x.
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
            let reach2 = h2 - gap_y * gap_y - gap_z * gap_z;
            if (reach2 <= 0.0) {
                continue;
            }
            // A neighbour in this row is within the sphere's chord through the row's nearest
            // point, which is shorter than 2h away from the sphere's middle: fewer candidates.
            let run = run_cells(local.x, sqrt(reach2), dims.x);
            let row = cell_key(wrap_cell(vec3<i32>(0, y, z)));
#if PERIODIC
            if (run.x < 0 || run.y >= dims.x) {
                // The run wraps: from its first cell to the row's end, then from the row's
                // start to its last cell.
                let first = wrap_cell(vec3<i32>(run.x, 0, 0)).x;
                let last = wrap_cell(vec3<i32>(run.y, 0, 0)).x;
                visit_run(i, x_i, row + u32(first), row + u32(dims.x - 1), h2);
                visit_run(i, x_i, row, row + u32(last), h2);
                continue;
            }
#endif
            visit_run(i, x_i, row + u32(run.x), row + u32(run.y), h2);
        }
    }
}
#endif
