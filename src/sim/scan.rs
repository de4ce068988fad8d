//! Exclusive prefix sum over a u32 buffer of any length on the GPU (shaders/prefix_scan.wgsl):
//! tiles of 2048 are scanned by one workgroup each, their totals scanned as the next level, and
//! the offsets added back. Two levels cover 2^22 elements, three 2^33; the level count grows as
//! needed.

use crate::gpu::compute::{storage_buffer, uniform_buffer};
use crate::gpu::shader::{compose, Flags};
use crate::gpu::{ComputeKernel, Workgroups};
use bytemuck::{Pod, Zeroable};

const TILE: u32 = 2048;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct ScanConfig {
    n: u32,
    _pad: [u32; 3],
}

struct ScanLevel {
    tiles: u32,
    scan_group: wgpu::BindGroup,
    add_group: wgpu::BindGroup,
    // Kept alive for the bind groups; the last level's sums are the grand total.
    _config: wgpu::Buffer,
    _block_sums: wgpu::Buffer,
}

pub struct PrefixScan {
    scan_kernel: ComputeKernel,
    add_kernel: ComputeKernel,
    levels: Vec<ScanLevel>,
}

impl PrefixScan {
    /// A scan of the first `n` elements of `data`, in place.
    pub fn new(device: &wgpu::Device, data: &wgpu::Buffer, n: u32) -> Self {
        let source = compose(&["common", "prefix_scan"], &Flags::new());
        let scan_kernel = ComputeKernel::new(device, "scan blocks", &source, "scan_blocks");
        let add_kernel = ComputeKernel::new(device, "add block offsets", &source, "add_block_offsets");
        let mut levels = Vec::new();
        let mut level_data = data.clone();
        let mut level_n = n;
        while level_n > 0 {
            let tiles = level_n.div_ceil(TILE);
            let config = uniform_buffer(device, "scan config", &ScanConfig { n: level_n, _pad: [0; 3] });
            let block_sums = storage_buffer(device, "scan block sums", tiles as u64 * 4);
            let scan_group = scan_kernel.bind(device, &[&config, &level_data, &block_sums]);
            let add_group = add_kernel.bind(device, &[&config, &level_data, &block_sums]);
            levels.push(ScanLevel { tiles, scan_group, add_group, _config: config, _block_sums: block_sums.clone() });
            if tiles == 1 {
                break;
            }
            level_data = block_sums;
            level_n = tiles;
        }
        Self { scan_kernel, add_kernel, levels }
    }

    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        for level in &self.levels {
            self.scan_kernel.dispatch(pass, &level.scan_group, Workgroups::linear(level.tiles));
        }
        // Level k's tile offsets are level k+1's scanned data, so offsets flow back down.
        for level in self.levels.iter().rev().skip(1) {
            self.add_kernel.dispatch(pass, &level.add_group, Workgroups::linear(level.tiles));
        }
    }

    pub fn dispatch_count(&self) -> usize {
        (2 * self.levels.len()).saturating_sub(1)
    }
}
