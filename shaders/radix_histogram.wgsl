// One digit pass of the stable counting sort by cell key (LSD radix sort, 8-bit digits): counts
// the digit of every key of a block of 256 keys with workgroup atomics.
// in:  cfg (n, digit shift, block count), keys
// out: digit_histogram[digit * num_blocks + block] (digit-major, so one exclusive scan over the
//      whole array gives every (digit, block) pair its first output slot in stable order)

@group(0) @binding(0) var<uniform> cfg: SortConfig;
@group(0) @binding(1) var<storage, read> keys: array<u32>;
@group(0) @binding(2) var<storage, read_write> digit_histogram: array<u32>;

var<workgroup> counts: array<atomic<u32>, 256>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let block = workgroup_index(wid, nwg);
    if (block >= cfg.num_blocks) {
        return;
    }
    let i = block * 256u + lid;
    if (i < cfg.n) {
        atomicAdd(&counts[(keys[i] >> cfg.shift) & 255u], 1u);
    }
    workgroupBarrier();
    digit_histogram[lid * cfg.num_blocks + block] = atomicLoad(&counts[lid]);
}
