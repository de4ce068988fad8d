// Exclusive prefix sum of a u32 array of any length, in levels: `scan_blocks` scans tiles of
// 512 elements in place and writes each tile's total to `block_sums`; the block sums are scanned
// the same way (the next level), and `add_block_offsets` adds each tile's scanned offset back.
// in/out: data (length cfg.n); out: block_sums (length ceil(n / 512)); in for add: block_sums.

const TILE: u32 = 512u;

@group(0) @binding(0) var<uniform> cfg: ScanConfig;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> block_sums: array<u32>;

var<workgroup> tile: array<u32, 512>;

// Blelloch's work-efficient scan of one tile held in workgroup memory: an up-sweep builds partial
// sums in a tree, the root is replaced by 0, and a down-sweep turns the tree into exclusive sums.
@compute @workgroup_size(256)
fn scan_blocks(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
               @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    let tiles = (cfg.n + TILE - 1u) / TILE;
    if (block >= tiles) {
        return;
    }
    let base = block * TILE;
    let a = base + 2u * lid;
    let b = a + 1u;
    tile[2u * lid] = select(0u, data[min(a, cfg.n - 1u)], a < cfg.n);
    tile[2u * lid + 1u] = select(0u, data[min(b, cfg.n - 1u)], b < cfg.n);

    var offset = 1u;
    for (var d = TILE / 2u; d > 0u; d = d >> 1u) {
        workgroupBarrier();
        if (lid < d) {
            let ai = offset * (2u * lid + 1u) - 1u;
            let bi = offset * (2u * lid + 2u) - 1u;
            tile[bi] += tile[ai];
        }
        offset = offset << 1u;
    }
    workgroupBarrier();
    let total = tile[TILE - 1u];
    workgroupBarrier();
    if (lid == 0u) {
        block_sums[block] = total;
        tile[TILE - 1u] = 0u;
    }
    for (var d = 1u; d < TILE; d = d << 1u) {
        offset = offset >> 1u;
        workgroupBarrier();
        if (lid < d) {
            let ai = offset * (2u * lid + 1u) - 1u;
            let bi = offset * (2u * lid + 2u) - 1u;
            let t = tile[ai];
            tile[ai] = tile[bi];
            tile[bi] += t;
        }
    }
    workgroupBarrier();
    if (a < cfg.n) {
        data[a] = tile[2u * lid];
    }
    if (b < cfg.n) {
        data[b] = tile[2u * lid + 1u];
    }
}

@compute @workgroup_size(256)
fn add_block_offsets(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                     @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    let base = block * TILE;
    if (base >= cfg.n) {
        return;
    }
    let offset = block_sums[block];
    for (var k = 0u; k < 2u; k++) {
        let idx = base + lid + k * 256u;
        if (idx < cfg.n) {
            data[idx] += offset;
        }
    }
}
