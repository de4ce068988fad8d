//! Periodic axes: the two faces of such an axis are joined, so what leaves through one enters
//! through the other and distances along it are to the nearest image. The GPU does the same in
//! shaders/neighbours.wgsl (minimum image) and shaders/integrate.wgsl (wrapping).

use glam::DVec3;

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
