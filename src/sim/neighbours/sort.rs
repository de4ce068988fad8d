//! Stable counting sort of particles by cell key on the GPU, which also yields every cell's
//! first sorted position (`cell_start`, exact for empty cells too, so the neighbour loops read
//! a run's bounds instead of searching for them). Five dispatches plus the scan's:
//! clear the counts → count each key (atomics; a particle's arrival rank in its cell) →
//! exclusive prefix scan (counts → starts) → place each particle in its cell's range by arrival →
//! order each cell by input index. The last pass makes the result independent of the atomics'
//! order, so the particle order, and every run, is deterministic (see sort_place.wgsl for the
//! bound on the work of a crowded cell).
//!
//! in:  `sort_key` (one key per particle, each below `key_count`)
//! out: `sorted_order` (the input index of the particle at each sorted position), `cell_start`
//!      (`key_count + 1` entries: cell k's particles are cell_start[k]..cell_start[k+1])
//! own: `arrival`, `slots`, `sort_config` and the scan's buffers

use super::scan::PrefixScan;
use crate::boundary::BoundarySet;
use crate::gpu::readback::read_pod;
use crate::gpu::shader::{Flags, ShaderError};
use crate::gpu::GpuContext;
use crate::sim::buffers::{BufferSpec, BufferTable, Extent};
use crate::sim::program::{CompiledProgram, Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use bytemuck::{Pod, Zeroable};

/// Host mirror of `SortConfig` in shaders/neighbours/sort_config.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SortConfig {
    pub n: u32,
    pub key_count: u32,
    pub _pad: [u32; 2],
}

/// The sort of `n` keys, each below `key_count`.
pub struct CountingSort {
    n: u32,
    key_count: u32,
    scan: PrefixScan,
}

impl CountingSort {
    pub fn new(n: u32, key_count: u32) -> Self {
        Self { n, key_count, scan: PrefixScan::new("cell_start", key_count + 1, "cell_scan") }
    }

    /// Its inputs, outputs and working buffers.
    pub fn buffers(&self) -> Vec<BufferSpec> {
        let mut buffers = vec![
            BufferSpec::uniform("sort_config", &SortConfig { n: self.n, key_count: self.key_count, _pad: [0; 2] }),
            BufferSpec::per_particle("sort_key", 4, self.n).working(),
            // The atomics' arrival order differs from run to run; the last pass removes it.
            BufferSpec::per_particle("arrival", 4, self.n).working(),
            BufferSpec::per_particle("slots", 4, self.n).working(),
            BufferSpec::per_particle("sorted_order", 4, self.n),
            BufferSpec::array("cell_start", 4, self.key_count as u64 + 1, Extent::Cells),
        ];
        buffers.extend(self.scan.buffers());
        buffers
    }

    /// The sort as one entry of the step, named `counting sort`.
    pub fn entry(&self, composer: &Composer<'_>) -> Result<ProgramEntry, ShaderError> {
        let counting = composer.compose(&["core/common", "neighbours/sort_config", "neighbours/sort_count"])?;
        let placing = composer.compose(&["core/common", "neighbours/sort_config", "neighbours/sort_place"])?;
        let particles = Dispatch::Particles(self.n);
        let mut stages = vec![
            Stage::new("clear cell counts", counting.clone(), "clear_counts", Dispatch::Items(self.key_count + 1)),
            Stage::new("count cell keys", counting, "count_keys", particles),
        ];
        stages.extend(self.scan.stages(composer)?);
        stages.push(Stage::new("place in cells", placing.clone(), "place_in_cells", particles));
        stages.push(Stage::new("order in cells", placing, "order_in_cells", particles));
        Ok(ProgramEntry::once("counting sort", Part::Search, stages))
    }
}

/// A program of the sort or scan alone, run once, for the standalone helpers below.
fn run_alone(ctx: &GpuContext, program: &StepProgram, upload: (&str, &[u8])) -> BufferTable {
    let table = BufferTable::allocate(&ctx.device, &program.buffers);
    ctx.queue.write_buffer(table.buffer(upload.0), 0, upload.1);
    let compiled = CompiledProgram::build(&ctx.device, &ctx.queue, program, &table).expect("the sort's program builds");
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        compiled.encode(&mut pass, |_| true);
    }
    ctx.queue.submit([encoder.finish()]);
    table
}

/// The sort alone calls no boundary model.
fn no_boundaries() -> BoundarySet {
    BoundarySet::empty()
}

/// Sorts `keys` (each below `key_count`) on the GPU and returns, for each sorted position, the
/// input index it came from, and the cell starts (`key_count + 1` entries). Standalone use of the
/// step's sort, for tests.
pub fn sort_on_gpu(ctx: &GpuContext, keys: &[u32], key_count: u32) -> (Vec<u32>, Vec<u32>) {
    let sort = CountingSort::new(keys.len() as u32, key_count);
    let boundaries = no_boundaries();
    let composer = Composer::new(crate::sim::flow::closed(&mut Flags::new()).clone(), &boundaries);
    let mut program = StepProgram::new(ctx.workgroup_size);
    program.add_buffers(sort.buffers());
    program.add_entry(sort.entry(&composer).expect("the sort's WGSL composes"));
    let table = run_alone(ctx, &program, ("sort_key", bytemuck::cast_slice(keys)));
    let order = read_pod(&ctx.device, &ctx.queue, table.buffer("sorted_order"), keys.len());
    let cell_start = read_pod(&ctx.device, &ctx.queue, table.buffer("cell_start"), key_count as usize + 1);
    (order, cell_start)
}

/// Exclusive prefix sum of `data` on the GPU (the scan the sort uses), for tests.
pub fn scan_on_gpu(ctx: &GpuContext, data: &[u32]) -> Vec<u32> {
    let scan = PrefixScan::new("scan_input", data.len() as u32, "test_scan");
    let boundaries = no_boundaries();
    let composer = Composer::new(crate::sim::flow::closed(&mut Flags::new()).clone(), &boundaries);
    let mut program = StepProgram::new(ctx.workgroup_size);
    program.add_buffer(BufferSpec::array("scan_input", 4, data.len() as u64, Extent::Fixed));
    program.add_buffers(scan.buffers());
    program.add_entry(ProgramEntry::once("scan", Part::Search, scan.stages(&composer).expect("the scan composes")));
    let table = run_alone(ctx, &program, ("scan_input", bytemuck::cast_slice(data)));
    read_pod(&ctx.device, &ctx.queue, table.buffer("scan_input"), data.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_configs_match_the_wgsl() {
        let sort = host_layout!(SortConfig { n, key_count });
        assert_layout(&["neighbours/sort_config"], "SortConfig", sort);
    }

    #[test]
    fn the_sort_program_checks_on_the_cpu() {
        let sort = CountingSort::new(5000, 70_000);
        let boundaries = no_boundaries();
        let composer = Composer::new(crate::sim::flow::closed(&mut Flags::new()).clone(), &boundaries);
        let mut program = StepProgram::new(256);
        program.add_buffers(sort.buffers());
        program.add_entry(sort.entry(&composer).unwrap());
        program.check().unwrap();
        let stages: Vec<&str> = program.entries[0].stages.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(
            stages,
            [
                "clear cell counts",
                "count cell keys",
                "scan blocks",
                "scan blocks",
                "add block offsets",
                "place in cells",
                "order in cells"
            ]
        );
    }
}
