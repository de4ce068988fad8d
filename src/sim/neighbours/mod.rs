//! The neighbour search, the first three entries of every step: each particle's cell key on the
//! grid (dense cells of h/2 over the domain box, or a spatial hash of cells of edge h), a stable
//! counting sort by key that also yields every cell's first sorted position (`sort.rs`, with the
//! prefix scan of `scan.rs`), and the reorder of positions, velocities and ids into that cell
//! order, where the solver's neighbour loops (shaders/neighbours/visit.wgsl) read them.
//!
//! in:  position, velocity, particle_id (the order the last step left)
//! out: sorted_position, sorted_velocity, sorted_id; cell_start
//!
//! `list.rs` is the neighbour list a solver with several neighbour passes over unmoved positions
//! (DFSPH) records in its first pass and reads in the others.

pub mod list;
pub mod scan;
pub mod sort;

use crate::gpu::shader::{Flags, ShaderError};
use crate::scene::{GridKind, Scene};
use crate::sim::buffers::BufferSpec;
use crate::sim::params::key_count;
use crate::sim::program::{Composer, Dispatch, Part, ProgramEntry, Stage, StepProgram};
use sort::CountingSort;

/// The WGSL modules every pass that visits neighbours is built from (its `interact` and entry point
/// follow): the core declarations, the guards, the kernels, the periodic separation, the grid and
/// its walk, and how the pass visits (by the walk; `list.rs` has the other two ways).
pub const NEIGHBOUR_LOOP: [&str; 7] = visiting_by("neighbours/walk");

/// NEIGHBOUR_LOOP with the visit of module `visit` (shaders/neighbours/walk, record or listed).
pub const fn visiting_by(visit: &'static str) -> [&'static str; 7] {
    ["core/common", "core/guards", "core/kernels", "core/separation", "neighbours/grid", "neighbours/visit", visit]
}

/// The flag of the grid the scene uses (GRID_HASH).
pub fn flags(scene: &Scene, flags: &mut Flags) {
    flags.set("GRID_HASH", scene.domain.grid == GridKind::Hash);
}

/// Adds the search's buffers and its three entries (cell_key, counting sort, reorder), with the
/// drains' count after the sort in a scene with drains (src/sim/flow.rs).
pub fn add_to(
    program: &mut StepProgram,
    composer: &Composer<'_>,
    scene: &Scene,
    particles: u32,
) -> Result<(), ShaderError> {
    let sort = CountingSort::new(particles, crate::sim::flow::sort_keys(scene, key_count(scene, particles)));
    program.add_buffers([
        BufferSpec::per_particle("sorted_position", 16, particles),
        BufferSpec::per_particle("sorted_velocity", 16, particles),
        BufferSpec::per_particle("sorted_id", 4, particles),
    ]);
    program.add_buffers(sort.buffers());
    let each = Dispatch::Particles(particles);
    let cell_key = composer.compose(&["core/common", "flow/params", "neighbours/grid", "neighbours/cell_key"])?;
    program.add_entry(ProgramEntry::once(
        "cell_key",
        Part::Search,
        vec![Stage::new("cell_key", cell_key, "main", each)],
    ));
    program.add_entry(sort.entry(composer)?);
    if let Some(drains) = crate::sim::flow::drain_entry(composer, scene)? {
        program.add_entry(drains);
    }
    let reorder = composer.compose(&["core/common", "neighbours/reorder"])?;
    program.add_entry(ProgramEntry::once("reorder", Part::Search, vec![Stage::new("reorder", reorder, "main", each)]));
    Ok(())
}
