//! The periodic boundary model: along a periodic axis the two faces of the box are joined, so
//! what leaves through one enters through the other and distances along it are to the nearest
//! image. Its GPU half is the integration hook that wraps positions
//! (shaders/boundary/periodic.wgsl); its flag PERIODIC has the neighbour search take
//! minimum-image distances and wrap its cell ranges (shaders/neighbours/visit.wgsl). It has no
//! tables: the periods are core constants (`SimParams::inv_period`). `PeriodicBox` is its f64
//! half, which the reference uses.

use super::{BoundaryModel, BoundaryTable, Hook, HookSite};
use crate::gpu::shader::Flags;
use glam::DVec3;

/// The model, present when any axis is periodic.
pub struct Periodic;

impl BoundaryModel for Periodic {
    fn name(&self) -> &'static str {
        "periodic"
    }

    fn hooks(&self) -> Vec<Hook> {
        vec![Hook::Correct]
    }

    fn modules(&self, site: HookSite) -> Vec<&'static str> {
        match site {
            HookSite::Integrate => vec!["boundary/periodic"],
            HookSite::Density | HookSite::Forces => Vec::new(),
        }
    }

    fn flags(&self, flags: &mut Flags) {
        flags.set("PERIODIC", true);
    }

    fn tables(&self) -> Vec<BoundaryTable> {
        Vec::new()
    }
}

/// The domain box and which of its axes are periodic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicBox {
    pub min: DVec3,
    pub size: DVec3,
    pub axes: [bool; 3],
}

impl PeriodicBox {
    /// x_a − x_b to the nearest image of b.
    pub fn separation(&self, a: DVec3, b: DVec3) -> DVec3 {
        let mut d = a - b;
        for axis in (0..3).filter(|&axis| self.axes[axis]) {
            d[axis] -= self.size[axis] * (d[axis] / self.size[axis]).round();
        }
        d
    }

    /// `x` brought back into the box along the periodic axes.
    pub fn wrap(&self, mut x: DVec3) -> DVec3 {
        for axis in (0..3).filter(|&axis| self.axes[axis]) {
            x[axis] -= self.size[axis] * ((x[axis] - self.min[axis]) / self.size[axis]).floor();
        }
        x
    }

    /// The shifts to the images of `x` that lie within `h` of the box (x itself excluded).
    pub fn image_shifts(&self, x: DVec3, h: f64) -> Vec<DVec3> {
        let mut shifts = vec![DVec3::ZERO];
        for axis in (0..3).filter(|&axis| self.axes[axis]) {
            let mut step = DVec3::ZERO;
            if x[axis] - self.min[axis] < h {
                step[axis] = self.size[axis];
            } else if self.min[axis] + self.size[axis] - x[axis] < h {
                step[axis] = -self.size[axis];
            } else {
                continue;
            }
            let count = shifts.len();
            shifts.extend_from_within(..count);
            shifts[count..].iter_mut().for_each(|shift| *shift += step);
        }
        shifts.remove(0);
        shifts
    }
}
