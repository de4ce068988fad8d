//! A World's state as plain bytes, to continue a run later bit for bit (`tamshy run --resume`).
//!
//! What a step reads from earlier steps lives in three places: the per-particle buffers
//! (positions, velocities, ids, and what the solvers carry between steps, such as DFSPH's warm
//! start or PBF's predicted positions), the step state (time, dt, counters, the fault word) and
//! the iteration loops' states. What the readouts (probes, loads) and the vorticity read between
//! steps is the last step's sorted state and the grid it was sorted into, so the per-cell buffers
//! (`cell_start`, the cell ranges) belong to the state too: without them the first readout after a
//! restore searched the restored particles with the grid of the World's spawn. Everything else is
//! recomputed by every step before it is read (the sort's keys, ranks and scan sums, the partial
//! sums: working space) or fixed by the scene (uniforms, tables). A checkpoint holds these, each
//! under its buffer's name, in the buffers' own (storage) order, with a fingerprint of the fixed
//! part, which a restore checks so that a state is never continued under another scene.

use super::buffers::{BufferSpec, Extent};

/// The state of one World, as [`crate::sim::World::checkpoint`] reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// [`fingerprint`] of the program that wrote it.
    pub fingerprint: u64,
    pub buffers: Vec<SavedBuffer>,
}

/// One buffer's bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedBuffer {
    pub name: String,
    /// Bytes per element (a particle, or the whole value).
    pub element_bytes: u32,
    pub bytes: Vec<u8>,
}

/// Whether a checkpoint holds `spec`: every per-particle and per-cell buffer but working space,
/// the step state and the loops' states (`loop_states`).
pub fn is_saved(spec: &BufferSpec, loop_states: &[String]) -> bool {
    let grows = matches!(spec.extent, Extent::Particles | Extent::Cells);
    (grows && !spec.working)
        || spec.name == "state"
        || spec.name == crate::sim::flow::POPULATION
        || spec.name == crate::sim::flow::LIVE_DISPATCH
        || spec.name == crate::boundary::solids::BODY_STATE
        || spec.name == crate::boundary::solids::BODY_IMPULSES
        || loop_states.contains(&spec.name)
}

/// FNV-1a (64 bit) over what fixes a program's meaning: the particle count, every buffer's name
/// and size, and the initial bytes of those a checkpoint does not hold (the scene's parameters
/// and tables). Buffers sized by workgroups are left out, so a run may resume under another
/// workgroup size (or adapter). It is then bit for bit the run that size gives, which for the
/// particles is the same except where an iterative solver's mean error, summed per workgroup and
/// so different in its last bit, lands on its tolerance (seen: the error differs, the particles
/// not).
pub fn fingerprint(specs: &[BufferSpec], particles: u32, loop_states: &[String]) -> u64 {
    let mut hash = Fnv1a::default();
    hash.write(&particles.to_le_bytes());
    for spec in specs.iter().filter(|s| s.extent != Extent::Workgroups) {
        hash.write(spec.name.as_bytes());
        hash.write(&spec.bytes().to_le_bytes());
        if let (Some(contents), false) = (&spec.contents, is_saved(spec, loop_states)) {
            hash.write(contents);
        }
    }
    hash.0
}

struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    fn write(&mut self, bytes: &[u8]) {
        for &byte in bytes {
            self.0 = (self.0 ^ byte as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{BufferKind, DataLayout};

    fn program(table: u8, partials: u64) -> Vec<BufferSpec> {
        vec![
            BufferSpec::per_particle("position", 16, 100),
            BufferSpec::per_particle("arrival", 4, 100).working(),
            BufferSpec::storage_value("state", &[0u32; 4]),
            BufferSpec::array("cell_start", 4, 50, Extent::Cells),
            BufferSpec::array("cell_scan_sums_0", 4, 2, Extent::Cells).working(),
            BufferSpec::table("table", BufferKind::Storage, DataLayout::Array { stride: 4 }, vec![table; 8]),
            BufferSpec::array("statistics_partials", 4, partials, Extent::Workgroups),
        ]
    }

    #[test]
    fn the_fingerprint_follows_the_scene_not_the_state_or_the_workgroup_size() {
        let base = fingerprint(&program(1, 4), 100, &[]);
        assert_eq!(base, fingerprint(&program(1, 16), 100, &[]), "workgroup-sized buffers are left out");
        assert_ne!(base, fingerprint(&program(2, 4), 100, &[]), "a table's contents count");
        assert_ne!(base, fingerprint(&program(1, 4), 101, &[]), "the particle count counts");
        let mut state = program(1, 4);
        state[2] = BufferSpec::storage_value("state", &[7u32; 4]);
        assert_eq!(base, fingerprint(&state, 100, &[]), "the saved state's initial bytes do not");
        let saved: Vec<bool> = state.iter().map(|spec| is_saved(spec, &[])).collect();
        assert_eq!(
            saved,
            [true, false, true, true, false, false, false],
            "position, state and the cell ranges; not working space or tables"
        );
    }
}
