// Exclusive prefix sum of a u32 array of any length, in levels: `scan_blocks` scans tiles of
// 2048 elements in place and writes each tile's total to `scan_sums`; the block sums are scanned
// the same way (the next level), and `add_block_offsets` adds each tile's scanned offset back.
// Each invocation sums 8 consecutive elements serially and only the 256 per-invocation sums are
// scanned across the workgroup: few workgroup barriers per element, which is what a scan costs
// on a CPU adapter, and few passes over memory on a GPU.
// in/out: scan_data (length scan_config.n); out: scan_sums (length ceil(n / 2048)); in for add:
// scan_sums. Each level binds its own buffers under these names (the step program's aliases).

const PER_INVOCATION: u32 = 8u;
const TILE: u32 = 2048u;

// One level of the scan (src/sim/neighbours/scan.rs `ScanConfig`).
struct ScanConfig {
    n: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(auto) var<uniform> scan_config: ScanConfig;
@group(0) @binding(auto) var<storage, read_write> scan_data: array<u32>;
@group(0) @binding(auto) var<storage, read_write> scan_sums: array<u32>;

var<workgroup> sums: array<u32, 256>;

fn element(index: u32) -> u32 {
    return select(0u, scan_data[min(index, scan_config.n - 1u)], index < scan_config.n);
}

@compute @workgroup_size(256)
fn scan_blocks(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
               @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    let tiles = (scan_config.n + TILE - 1u) / TILE;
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
        scan_sums[block] = sums[255];
    }
    var running = sums[lid] - own;
    for (var k = 0u; k < PER_INVOCATION; k++) {
        let index = base + k;
        if (index < scan_config.n) {
            let value = scan_data[index];
            scan_data[index] = running;
            running += value;
        }
    }
}

@compute @workgroup_size(256)
fn add_block_offsets(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
                     @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    let base = block * TILE;
    if (base >= scan_config.n) {
        return;
    }
    let offset = scan_sums[block];
    for (var k = 0u; k < PER_INVOCATION; k++) {
        let index = base + lid + k * 256u;
        if (index < scan_config.n) {
            scan_data[index] += offset;
        }
    }
}
