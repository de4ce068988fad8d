// One digit pass of the stable counting sort: moves every (key, value) to its slot. The slot is
// the scanned histogram entry of its (digit, block) plus its rank among the earlier keys of its
// block with the same digit, so equal digits keep their input order: the sort is stable and the
// result deterministic (no atomics decide the order, they only count).
// The rank is found in two levels, so no invocation compares against all 255 others: the block is
// cut into chunks of 32 keys, each chunk's digit counts are gathered with workgroup atomics, and a
// key's rank is the same-digit count of the chunks before its own plus the same-digit keys before
// it within its chunk.
// in:  cfg, keys_in, values_in, digit_histogram (exclusive-scanned)
// out: keys_out, values_out

@group(0) @binding(0) var<uniform> cfg: SortConfig;
@group(0) @binding(1) var<storage, read> keys_in: array<u32>;
@group(0) @binding(2) var<storage, read> values_in: array<u32>;
@group(0) @binding(3) var<storage, read> digit_histogram: array<u32>;
@group(0) @binding(4) var<storage, read_write> keys_out: array<u32>;
@group(0) @binding(5) var<storage, read_write> values_out: array<u32>;

const NO_DIGIT: u32 = 0xffffffffu;
const CHUNK: u32 = 32u;
const CHUNKS: u32 = 8u;

var<workgroup> block_digits: array<u32, 256>;
// chunk_counts[chunk * 256 + digit]: keys of that digit in that chunk
var<workgroup> chunk_counts: array<atomic<u32>, 2048>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    if (block >= cfg.num_blocks) {
        return;
    }
    let i = block * 256u + lid;
    let valid = i < cfg.n;
    var key = 0u;
    var digit = NO_DIGIT;
    if (valid) {
        key = keys_in[i];
        digit = (key >> cfg.shift) & 255u;
    }
    block_digits[lid] = digit;
    for (var c = 0u; c < CHUNKS; c++) {
        atomicStore(&chunk_counts[c * 256u + lid], 0u);
    }
    workgroupBarrier();
    let chunk = lid / CHUNK;
    if (valid) {
        atomicAdd(&chunk_counts[chunk * 256u + digit], 1u);
    }
    workgroupBarrier();
    if (!valid) {
        return;
    }
    var rank = 0u;
    for (var c = 0u; c < chunk; c++) {
        rank += atomicLoad(&chunk_counts[c * 256u + digit]);
    }
    for (var s = chunk * CHUNK; s < lid; s++) {
        rank += u32(block_digits[s] == digit);
    }
    let slot = digit_histogram[digit * cfg.num_blocks + block] + rank;
    keys_out[slot] = key;
    values_out[slot] = values_in[i];
}
