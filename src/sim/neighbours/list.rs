//! The step's neighbour list, for a solver that visits the same neighbours many times over
//! positions that do not move in between: DFSPH's density pass walks the grid and records each
//! particle's neighbours (shaders/neighbours/record.wgsl); its accelerations and every iteration
//! of its two solves read them back (shaders/neighbours/listed.wgsl) instead of searching the
//! cells again, in the same order, so their sums are bit for bit the walk's. PBF moves its
//! positions every iteration and the state-equation solvers visit twice a step: they walk.
//!
//! The list holds `capacity` neighbours a particle, neighbour k of particle i at word
//! k · N + i (a workgroup's invocations read consecutive words). The capacity is 1.5 times the
//! neighbours a particle has at rest in the bulk, (4/3) π (h / spacing)³, rounded up to a multiple
//! of 4; a particle compressed past that walks the grid in the reading passes, so no neighbour is
//! ever lost, only the saving.
//!
//! own: `neighbour_list`, `neighbour_count` (working space: every step records them anew)

use super::visiting_by;
use crate::scene::Scene;
use crate::sim::buffers::{BufferSpec, Extent};

/// The modules of a pass that walks the grid and records the list (NEIGHBOUR_LOOP's order).
pub const RECORDING_LOOP: [&str; 7] = visiting_by("neighbours/record");
/// The modules of a pass that reads the list.
pub const LISTED_LOOP: [&str; 7] = visiting_by("neighbours/listed");

/// The list's headroom over the rest count: impacts compress single particles by 20-30 %.
const HEADROOM: f64 = 1.5;

pub struct NeighbourList {
    capacity: u32,
}

impl NeighbourList {
    /// The list for `scene`'s support radius.
    pub fn new(scene: &Scene) -> Self {
        Self { capacity: capacity_for_support(scene.solver.support) }
    }

    /// Neighbours a particle the list holds.
    pub fn capacity(&self) -> u32 {
        self.capacity
    }

    /// Its buffers for `particles` particles.
    pub fn buffers(&self, particles: u32) -> Vec<BufferSpec> {
        let words = particles as u64 * self.capacity as u64;
        vec![
            BufferSpec::array("neighbour_list", 4, words, Extent::Particles).working(),
            BufferSpec::per_particle("neighbour_count", 4, particles).working(),
        ]
    }
}

/// The capacity for a support radius of `support` spacings.
fn capacity_for_support(support: f64) -> u32 {
    let at_rest = 4.0 / 3.0 * std::f64::consts::PI * support.powi(3);
    ((HEADROOM * at_rest / 4.0).ceil() as u32) * 4
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_capacity_has_headroom_over_the_rest_count() {
        // 33.5 neighbours at rest for h = 2 spacings.
        assert_eq!(capacity_for_support(2.0), 52);
        for support in [1.2, 1.5, 2.0, 2.5, 3.0] {
            let at_rest = 4.0 / 3.0 * std::f64::consts::PI * support * support * support;
            let capacity = capacity_for_support(support) as f64;
            assert!(capacity >= HEADROOM * at_rest && capacity < HEADROOM * at_rest + 4.0, "{support}");
        }
    }
}
