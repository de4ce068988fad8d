//! Stable counting sort of particles by cell key on the GPU, which also yields every cell's
//! first sorted position (`cell_start`, exact for empty cells too, so the neighbour loops read
//! a run's bounds instead of searching for them). Five dispatches plus the scan's:
//! clear the counts → count each key (atomics; a particle's arrival rank in its cell) →
//! exclusive prefix scan (counts → starts) → place each particle in its cell's range by arrival →
//! order each cell by input index. The last pass makes the result independent of the atomics'
//! order, so the particle order, and every run, is deterministic (see sort_place.wgsl for the
//! bound on the work of a crowded cell).

use super::scan::PrefixScan;
use crate::gpu::compute::{storage_buffer, uniform_buffer, BoundPass};
use crate::gpu::readback::read_pod;
use crate::gpu::shader::{compose, Flags};
use crate::gpu::{ComputeKernel, GpuContext, Workgroups};
use bytemuck::{Pod, Zeroable};

/// Invocations per workgroup of the sort's passes (sort_count.wgsl, sort_place.wgsl).
const SORT_WORKGROUP: u32 = 256;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SortConfig {
    n: u32,
    key_count: u32,
    _pad: [u32; 2],
}

pub struct CountingSort {
    n: u32,
    keys: wgpu::Buffer,
    cell_start: wgpu::Buffer,
    sorted_order: wgpu::Buffer,
    clear: BoundPass,
    count: BoundPass,
    place: BoundPass,
    order: BoundPass,
    scan: PrefixScan,
    // Kept alive for the bind groups.
    _config: wgpu::Buffer,
    _arrival: wgpu::Buffer,
    _slots: wgpu::Buffer,
}

/// Per-particle bytes of the sort's buffers: keys, arrival ranks, slots and the sorted order.
pub const SORT_BYTES_PER_PARTICLE: u64 = 4 * 4;

impl CountingSort {
    /// A sort of `n` keys, each below `key_count`.
    pub fn new(device: &wgpu::Device, n: u32, key_count: u32) -> Self {
        let per_particle = |label| storage_buffer(device, label, n as u64 * 4);
        let (keys, arrival, slots, sorted_order) =
            (per_particle("sort keys"), per_particle("arrival"), per_particle("slots"), per_particle("sorted order"));
        let cell_start = storage_buffer(device, "cell start", (key_count as u64 + 1) * 4);
        let config = uniform_buffer(device, "sort config", &SortConfig { n, key_count, _pad: [0; 2] });
        let counting = compose(&["common", "sort_count"], &Flags::new());
        let placing = compose(&["common", "sort_place"], &Flags::new());
        let particles = Workgroups::for_items(n, SORT_WORKGROUP);
        let cells = Workgroups::for_items(key_count + 1, SORT_WORKGROUP);
        let pass = |label: &str, source: &str, entry: &str, buffers: &[&wgpu::Buffer], size| {
            let kernel = ComputeKernel::new(device, label, source, entry);
            let group = kernel.bind(device, buffers);
            BoundPass { kernel, group, size }
        };
        let clear = pass("clear cell counts", &counting, "clear_counts", &[&config, &cell_start], cells);
        let count_buffers = [&config, &cell_start, &keys, &arrival];
        let count = pass("count cell keys", &counting, "count_keys", &count_buffers, particles);
        let place_buffers = [&config, &cell_start, &keys, &arrival, &slots, &sorted_order];
        let place = pass("place in cells", &placing, "place_in_cells", &place_buffers[..5], particles);
        let order = pass("order in cells", &placing, "order_in_cells", &place_buffers, particles);
        let scan = PrefixScan::new(device, &cell_start, key_count + 1);
        Self {
            n,
            keys,
            cell_start,
            sorted_order,
            clear,
            count,
            place,
            order,
            scan,
            _config: config,
            _arrival: arrival,
            _slots: slots,
        }
    }

    /// Where the keys to sort are written (one u32 per particle, each below `key_count`).
    pub fn input_keys(&self) -> &wgpu::Buffer {
        &self.keys
    }

    /// For each sorted position, the input index of the particle there.
    pub fn sorted_order(&self) -> &wgpu::Buffer {
        &self.sorted_order
    }

    /// `cell_start[k]`: the first sorted position of key k (or of the next occupied key when k
    /// has none); `cell_start[key_count]` = n. Cell k's particles are cell_start[k]..cell_start[k+1].
    pub fn cell_start(&self) -> &wgpu::Buffer {
        &self.cell_start
    }

    pub fn dispatch_count(&self) -> usize {
        4 + self.scan.dispatch_count()
    }

    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        if self.n == 0 {
            return;
        }
        self.clear.encode(pass);
        self.count.encode(pass);
        self.scan.encode(pass);
        self.place.encode(pass);
        self.order.encode(pass);
    }
}

/// Sorts `keys` (each below `key_count`) on the GPU and returns, for each sorted position, the
/// input index it came from, and the cell starts (`key_count + 1` entries). Standalone use of the
/// step's sort, for tests.
pub fn sort_on_gpu(ctx: &GpuContext, keys: &[u32], key_count: u32) -> (Vec<u32>, Vec<u32>) {
    let sort = CountingSort::new(&ctx.device, keys.len() as u32, key_count);
    ctx.queue.write_buffer(sort.input_keys(), 0, bytemuck::cast_slice(keys));
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        sort.encode(&mut pass);
    }
    ctx.queue.submit([encoder.finish()]);
    let order = read_pod(&ctx.device, &ctx.queue, sort.sorted_order(), keys.len());
    let cell_start = read_pod(&ctx.device, &ctx.queue, sort.cell_start(), key_count as usize + 1);
    (order, cell_start)
}

/// Exclusive prefix sum of `data` on the GPU (the scan the sort uses), for tests.
pub fn scan_on_gpu(ctx: &GpuContext, data: &[u32]) -> Vec<u32> {
    let buffer = storage_buffer(&ctx.device, "scan test data", data.len() as u64 * 4);
    ctx.queue.write_buffer(&buffer, 0, bytemuck::cast_slice(data));
    let scan = PrefixScan::new(&ctx.device, &buffer, data.len() as u32);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        scan.encode(&mut pass);
    }
    ctx.queue.submit([encoder.finish()]);
    read_pod(&ctx.device, &ctx.queue, &buffer, data.len())
}
