// Exclusive prefix sum of a u32 array of any length, in levels: `scan_blocks` scans tiles of
// 2048 elements in place and writes each tile's total to `block_sums`; the block sums are scanned
// the same way (the next level), and `add_block_offsets` adds each tile's scanned offset back.
// Each invocation sums 8 consecutive elements serially and only the 256 per-invocation sums are
// scanned across the workgroup: few workgroup barriers per element, which is what a scan costs
// on a CPU adapter, and few passes over memory on a GPU.
// in/out: data (length cfg.n); out: block_sums (length ceil(n / 2048)); in for add: block_sums.

const PER_INVOCATION: u32 = 8u;
const TILE: u32 = 2048u;

@group(0) @binding(0) var<uniform> cfg: ScanConfig;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> block_sums: array<u32>;

var<workgroup> sums: array<u32, 256>;

fn element(index: u32) -> u32 {
    return select(0u, data[min(index, cfg.n - 1u)], index < cfg.n);
}

@compute @workgroup_size(256)
fn scan_blocks(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
               @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    let tiles = (cfg.n + TILE - 1u) / TILE;
    if (block >= tiles) {
        return;
    }
    let base = block * TILE + lid * PER_INVOCATION;
    var own = 0u;
    for (var k = 0u; k < PER_INVOCATION; k++) {
        own += element(base + k);
    }
    // Hillis-Steele inclusive scan of the invocations' sums.
    sums[lid] = own;
    for (var offset = 1u; offset < 256u; offset = offset << 1u) {
        workgroupBarrier();
        let earlier = select(0u, sums[lid - min(offset, lid)], lid >= offset);
        workgroupBarrier();
        sums[lid] += earlier;
    }
    workgroupBarrier();
    if (lid == 255u) {
        block_sums[block] = sums[255];
    }
    var running = sums[lid] - own;
    for (var k = 0u; k < PER_INVOCATION; k++) {
        let index = base + k;
        if (index < cfg.n) {
            let value = data[index];
            data[index] = running;
            running += value;
        }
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
    for (var k = 0u; k < PER_INVOCATION; k++) {
        let index = base + lid + k * 256u;
        if (index < cfg.n) {
            data[index] += offset;
        }
    }
}
