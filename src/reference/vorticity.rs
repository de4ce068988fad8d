//! The vorticity ω = ∇ × v at each particle, the f64 twin of shaders/measure/vorticity.wgsl
//! (the vorticity colour mode's field, src/sim/vorticity.rs, and PBF's confinement):
//!
//! ```text
//! ω_i = γ V Σ_j (v_i − v_j) × ∇W_ij,   V = m/ρ0,  γ the gradient calibration
//! ```
//!
//! over the pairs within h, those closer than 1e-6 h skipped.

use super::{Evaluator, NeighbourList, ReferenceParams, MIN_PAIR_DISTANCE};
use crate::kernel::SmoothingKernel;
use glam::DVec3;

impl<K: SmoothingKernel> Evaluator<'_, K> {
    /// The pairs of i within h at x (closer than 1e-6 h skipped), as (j, ∇W_ij).
    pub(super) fn gradients<'a>(
        &'a self,
        neighbours: &'a NeighbourList,
        x: &'a [DVec3],
        i: usize,
    ) -> impl Iterator<Item = (usize, DVec3)> + 'a {
        let periodic = self.params.periodic_box();
        let h = self.params.h;
        neighbours.of(i).iter().filter_map(move |&j| {
            let j = j as usize;
            let x_ij = periodic.separation(x[i], x[j]);
            let r = x_ij.length();
            (r >= MIN_PAIR_DISTANCE * h).then(|| (j, x_ij * (self.kernel.dw(r) / r)))
        })
    }

    /// ω_i for every particle at positions x and velocities v.
    pub(super) fn vorticity(&self, neighbours: &NeighbourList, x: &[DVec3], v: &[DVec3]) -> Vec<DVec3> {
        let p = self.params;
        let scale = p.gradient_calibration * (p.mass / p.rest_density);
        (0..x.len())
            .map(|i| self.gradients(neighbours, x, i).map(|(j, grad)| (v[i] - v[j]).cross(grad)).sum::<DVec3>() * scale)
            .collect()
    }
}

/// ω at every particle of `positions` moving at `velocities`, with the neighbours searched here.
pub fn vorticity(params: &ReferenceParams, positions: &[DVec3], velocities: &[DVec3]) -> Vec<DVec3> {
    assert_eq!(positions.len(), velocities.len(), "one velocity per position");
    let neighbours = NeighbourList::build_periodic(positions, params.h, &params.periodic_box());
    with_kernel!(params, |evaluator| evaluator.vorticity(&neighbours, positions, velocities))
}
