// The uniform grid: a particle's cell and the cell's key in the counting sort.
//   dense (default): cells of edge h/2 over the domain box, numbered x-fastest; positions are
//              clamped into the box
//   GRID_HASH: cells of edge h with unbounded coordinates, hashed into a power-of-two table
//              (Teschner et al. 2003); several cells can share a key, which the neighbour loop
//              resolves
// in:  params (grid_dims, inv_cell_size, hash_mask, domain_min)

fn cell_of(x: vec3<f32>) -> vec3<i32> {
#if GRID_HASH
    return vec3<i32>(floor(x * params.inv_cell_size));
#else
    let c = vec3<i32>(floor((x - params.domain_min) * params.inv_cell_size));
    return clamp(c, vec3<i32>(0), vec3<i32>(params.grid_dims) - vec3<i32>(1));
#endif
}

fn cell_key(c: vec3<i32>) -> u32 {
#if GRID_HASH
    // Teschner et al. 2003 spatial hash
    let u = bitcast<vec3<u32>>(c);
    return ((u.x * 73856093u) ^ (u.y * 19349663u) ^ (u.z * 83492791u)) & params.hash_mask;
#else
    let u = vec3<u32>(c);
    return u.x + params.grid_dims.x * (u.y + params.grid_dims.y * u.z);
#endif
}

