//! Stable counting sort of (cell key, particle index) pairs on the GPU: least-significant-digit
//! radix sort with 8-bit digits, each digit pass a counting sort (workgroup-atomic histogram per
//! block of 256, one multi-level exclusive scan of the digit-major histogram, and a scatter that
//! ranks equal digits by input position). Only as many digit passes run as the key range needs
//! (a 2^18-cell grid needs 3). Stability makes the particle order, and so every run, deterministic.

use super::scan::PrefixScan;
use crate::gpu::compute::{storage_buffer, uniform_buffer};
use crate::gpu::readback::read_pod;
use crate::gpu::shader::{compose, Flags};
use crate::gpu::{ComputeKernel, GpuContext, Workgroups};
use bytemuck::{Pod, Zeroable};

const BLOCK: u32 = 256;
const DIGIT_BITS: u32 = 8;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct SortConfig {
    n: u32,
    shift: u32,
    num_blocks: u32,
    _pad: u32,
}

struct DigitPass {
    histogram_group: wgpu::BindGroup,
    scatter_group: wgpu::BindGroup,
    _config: wgpu::Buffer,
}

pub struct CountingSort {
    n: u32,
    blocks: u32,
    /// keys[0] / values[0] are the input; the result is in index `passes.len() % 2`.
    keys: [wgpu::Buffer; 2],
    values: [wgpu::Buffer; 2],
    histogram_kernel: ComputeKernel,
    scatter_kernel: ComputeKernel,
    scan: PrefixScan,
    passes: Vec<DigitPass>,
    _digit_histogram: wgpu::Buffer,
}

/// Bits needed to represent every key below `key_count`.
fn key_bits(key_count: u32) -> u32 {
    32 - key_count.saturating_sub(1).leading_zeros()
}

impl CountingSort {
    /// A sort of `n` keys, each below `key_count`.
    pub fn new(device: &wgpu::Device, n: u32, key_count: u32) -> Self {
        let blocks = n.div_ceil(BLOCK);
        let keys = [0, 1].map(|_| storage_buffer(device, "sort keys", n as u64 * 4));
        let values = [0, 1].map(|_| storage_buffer(device, "sort values", n as u64 * 4));
        let histogram_len = blocks * (1 << DIGIT_BITS);
        let digit_histogram = storage_buffer(device, "digit histogram", histogram_len as u64 * 4);
        let histogram_kernel = ComputeKernel::new(
            device,
            "radix histogram",
            &compose(&["common", "radix_histogram"], &Flags::new()),
            "main",
        );
        let scatter_kernel =
            ComputeKernel::new(device, "radix scatter", &compose(&["common", "radix_scatter"], &Flags::new()), "main");
        let scan = PrefixScan::new(device, &digit_histogram, histogram_len);
        let pass_count = key_bits(key_count).div_ceil(DIGIT_BITS);
        let passes = (0..pass_count)
            .map(|p| {
                let (src, dst) = ((p % 2) as usize, ((p + 1) % 2) as usize);
                let config = uniform_buffer(
                    device,
                    "sort config",
                    &SortConfig { n, shift: p * DIGIT_BITS, num_blocks: blocks, _pad: 0 },
                );
                let histogram_group = histogram_kernel.bind(device, &[&config, &keys[src], &digit_histogram]);
                let scatter_group = scatter_kernel
                    .bind(device, &[&config, &keys[src], &values[src], &digit_histogram, &keys[dst], &values[dst]]);
                DigitPass { histogram_group, scatter_group, _config: config }
            })
            .collect();
        Self {
            n,
            blocks,
            keys,
            values,
            histogram_kernel,
            scatter_kernel,
            scan,
            passes,
            _digit_histogram: digit_histogram,
        }
    }

    pub fn input_keys(&self) -> &wgpu::Buffer {
        &self.keys[0]
    }

    pub fn input_values(&self) -> &wgpu::Buffer {
        &self.values[0]
    }

    pub fn sorted_keys(&self) -> &wgpu::Buffer {
        &self.keys[self.passes.len() % 2]
    }

    pub fn sorted_values(&self) -> &wgpu::Buffer {
        &self.values[self.passes.len() % 2]
    }

    pub fn digit_passes(&self) -> usize {
        self.passes.len()
    }

    pub fn dispatch_count(&self) -> usize {
        self.passes.len() * (2 + self.scan.dispatch_count())
    }

    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        if self.n == 0 {
            return;
        }
        let size = Workgroups::linear(self.blocks);
        for digit in &self.passes {
            self.histogram_kernel.dispatch(pass, &digit.histogram_group, size);
            self.scan.encode(pass);
            self.scatter_kernel.dispatch(pass, &digit.scatter_group, size);
        }
    }
}

/// Sorts `keys` (each below `key_count`) on the GPU and returns the sorted keys and, for each
/// sorted position, the input index it came from. Standalone use of the step's sort, for tests.
pub fn sort_on_gpu(ctx: &GpuContext, keys: &[u32], key_count: u32) -> (Vec<u32>, Vec<u32>) {
    let n = keys.len() as u32;
    let sort = CountingSort::new(&ctx.device, n, key_count);
    let identity: Vec<u32> = (0..n).collect();
    ctx.queue.write_buffer(sort.input_keys(), 0, bytemuck::cast_slice(keys));
    ctx.queue.write_buffer(sort.input_values(), 0, bytemuck::cast_slice(&identity));
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        sort.encode(&mut pass);
    }
    ctx.queue.submit([encoder.finish()]);
    let sorted_keys = read_pod(&ctx.device, &ctx.queue, sort.sorted_keys(), keys.len());
    let order = read_pod(&ctx.device, &ctx.queue, sort.sorted_values(), keys.len());
    (sorted_keys, order)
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

#[cfg(test)]
mod tests {
    use super::key_bits;

    #[test]
    fn key_bits_cover_the_key_range() {
        assert_eq!(key_bits(0), 0);
        assert_eq!(key_bits(1), 0);
        assert_eq!(key_bits(2), 1);
        assert_eq!(key_bits(256), 8);
        assert_eq!(key_bits(257), 9);
        assert_eq!(key_bits(1 << 24), 24);
    }
}
