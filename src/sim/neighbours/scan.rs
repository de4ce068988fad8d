//! Exclusive prefix sum over a u32 buffer of any length on the GPU (shaders/neighbours/
//! prefix_scan.wgsl): tiles of 2048 are scanned by one workgroup each, their totals scanned as
//! the next level, and the offsets added back. Two levels cover 2^22 elements, three 2^33; the
//! level count grows as needed. Each level has its own configuration and block sums, bound under
//! the shader's names `scan_config`, `scan_data`, `scan_sums` through the stages' aliases.

use crate::gpu::shader::ShaderError;
use crate::sim::buffers::{BufferSpec, Extent};
use crate::sim::program::{Composer, Dispatch, Stage};
use bytemuck::{Pod, Zeroable};

const TILE: u32 = 2048;

/// Host mirror of `ScanConfig` in shaders/neighbours/prefix_scan.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ScanConfig {
    pub n: u32,
    pub _pad: [u32; 3],
}

/// A scan of the first `n` elements of the buffer `data`, in place; its own buffers are named
/// `{prefix}_config_{level}` and `{prefix}_sums_{level}`.
pub struct PrefixScan {
    data: String,
    prefix: String,
    /// Elements per level: the data, then each level's tile totals.
    levels: Vec<u32>,
}

impl PrefixScan {
    pub fn new(data: &str, n: u32, prefix: &str) -> Self {
        let mut levels = Vec::new();
        let mut level_n = n;
        while level_n > 0 {
            levels.push(level_n);
            let tiles = level_n.div_ceil(TILE);
            if tiles == 1 {
                break;
            }
            level_n = tiles;
        }
        Self { data: data.to_owned(), prefix: prefix.to_owned(), levels }
    }

    fn config(&self, level: usize) -> String {
        format!("{}_config_{level}", self.prefix)
    }

    fn sums(&self, level: usize) -> String {
        format!("{}_sums_{level}", self.prefix)
    }

    /// The buffer scanned at `level`: the data, then the previous level's sums.
    fn level_data(&self, level: usize) -> String {
        if level == 0 {
            self.data.clone()
        } else {
            self.sums(level - 1)
        }
    }

    /// Each level's configuration and tile totals (the last level's is the grand total).
    pub fn buffers(&self) -> Vec<BufferSpec> {
        self.levels
            .iter()
            .enumerate()
            .flat_map(|(level, &n)| {
                [
                    BufferSpec::uniform(self.config(level), &ScanConfig { n, _pad: [0; 3] }),
                    BufferSpec::array(self.sums(level), 4, n.div_ceil(TILE) as u64, Extent::Cells).working(),
                ]
            })
            .collect()
    }

    /// Every level's tile scan, then the offsets added back from the top level down.
    pub fn stages(&self, composer: &Composer<'_>) -> Result<Vec<Stage>, ShaderError> {
        let source = composer.compose(&["core/common", "neighbours/prefix_scan"])?;
        let bound = |stage: Stage, level: usize| {
            stage
                .alias("scan_config", self.config(level))
                .alias("scan_data", self.level_data(level))
                .alias("scan_sums", self.sums(level))
        };
        let mut stages = Vec::new();
        for (level, &n) in self.levels.iter().enumerate() {
            let tiles = Dispatch::Workgroups(n.div_ceil(TILE));
            stages.push(bound(Stage::new("scan blocks", source.clone(), "scan_blocks", tiles), level));
        }
        // Level k's tile offsets are level k+1's scanned data, so offsets flow back down.
        for (level, &n) in self.levels.iter().enumerate().rev().skip(1) {
            let tiles = Dispatch::Workgroups(n.div_ceil(TILE));
            stages.push(bound(Stage::new("add block offsets", source.clone(), "add_block_offsets", tiles), level));
        }
        Ok(stages)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_grow_with_the_length() {
        assert_eq!(PrefixScan::new("d", 2048, "s").levels, [2048]);
        assert_eq!(PrefixScan::new("d", 2049, "s").levels, [2049, 2]);
        assert_eq!(PrefixScan::new("d", (1 << 22) + 1, "s").levels, [(1 << 22) + 1, 2049, 2]);
        assert!(PrefixScan::new("d", 0, "s").levels.is_empty());
    }

    #[test]
    fn the_layout_matches_the_wgsl() {
        use crate::gpu::binding::{assert_layout, host_layout};
        assert_layout(&["core/common", "neighbours/prefix_scan"], "ScanConfig", host_layout!(ScanConfig { n }));
    }
}
