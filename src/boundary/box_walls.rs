//! The box-walls boundary model: the domain box's faces that are not periodic, as a continuation
//! of the fluid lattice. For a plane wall at distance d from a
//! particle, the particles missing beyond the wall are replaced by a virtual lattice of the
//! scene's spacing continuing past the wall (layers at d + (k + ½)·spacing beyond the particle,
//! mirroring the cell-centred spawn lattice), summed once per scene into a table over q = d/h:
//! - density:   ρ_i += ρ0 Φ(d),  Φ(d) = Σ_virtual W / Σ_full lattice W (the calibrated mass
//!   m = ρ0 / Σ_full lattice W makes each virtual particle worth m / ρ0 of volume);
//! - pressure:  a_i += (p_i ρ0 / ρ_i²) Γ(d) n̂ with Γ(d) = |Σ_virtual ∇W| / Σ_full W = −dΦ/dd and n̂
//!   pointing into the fluid: the gradient of the walls' share ρ0 Φ of the density, so the walls
//!   give back the energy they store. A push that is not this gradient heats a tank at rest;
//! - no-slip:   a_i −= (μ / ρ_i) Λ(d) v_i, the Laplacian viscosity of seed eq. (6) with each virtual
//!   particle moving at the particle's velocity mirrored through the wall, v_B = −(d_B / d) v_i
//!   (Morris, Fox & Zhu 1997), so the velocity extrapolates linearly to zero on the wall plane:
//!   Λ(d) = Σ_virtual β L(r) / Σ_full W with β = 1 + d_B / max(d, s/2). Morris et al. cap β at
//!   1.5 instead; on the lattice, whose first layer sits s/2 from the wall, that cap undoes the
//!   extrapolation (β is 2 to 4 there) and leaves a slip that made a Poiseuille profile converge
//!   at first order only; the floor on d bounds β just the same for a particle pressed closer.
//!
//! So a lattice at rest next to a wall has exactly rest density, and Γ is what the missing fluid's
//! share of Σ ∇W would have been.
//! Where walls meet, the regions beyond them overlap; treating the axes as independent, the
//! missing fraction is 1 − Π_axes (1 − Φ_axis) and each axis' push and drag are scaled by the
//! other axes' (1 − Φ). A periodic axis has no walls. The table is interpolated linearly, on the
//! GPU and in the CPU reference alike.
//!
//! The model's GPU half: shaders/boundary/box_walls.wgsl (the table, the density and pressure
//! hooks), box_walls_drag.wgsl (the no-slip drag hook) and box_walls_correct.wgsl (integration:
//! a particle past a wall is put back on it with restitution and friction). Its tables: the
//! `box_walls_table` samples and the `box_walls` parameter block. Its f64 half: `WallTable`, which
//! the reference uses. Its WGSL names all start with `box_walls`: modules share one namespace.

use super::{BoundaryModel, BoundaryTable, DomainBoundary, Hook, HookSite};
use crate::gpu::binding::{BufferKind, DataLayout};
use crate::gpu::shader::Flags;
use crate::kernel::KernelKind;
use bytemuck::{Pod, Zeroable};
use glam::DVec3;

/// Host mirror of `BoxWallParams` in shaders/boundary/box_walls_correct.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BoxWallParams {
    /// Fraction of the normal velocity kept (reversed) when a particle is put back on a wall.
    pub restitution: f32,
    /// Fraction of the tangential velocity removed there.
    pub friction: f32,
    pub _pad: [u32; 2],
}

/// The model, present when any axis is a wall.
pub struct BoxWalls {
    table: WallTable,
    params: BoxWallParams,
    no_slip: bool,
}

impl BoxWalls {
    pub fn new(domain: &DomainBoundary) -> Self {
        Self {
            table: WallTable::new(domain.kernel, domain.h, domain.spacing),
            params: BoxWallParams {
                restitution: domain.restitution as f32,
                friction: domain.friction as f32,
                _pad: [0; 2],
            },
            no_slip: domain.no_slip,
        }
    }
}

impl BoundaryModel for BoxWalls {
    fn name(&self) -> &'static str {
        "box_walls"
    }

    fn hooks(&self) -> Vec<Hook> {
        let mut hooks = vec![Hook::Density, Hook::PressureAcceleration, Hook::Correct];
        if self.no_slip {
            hooks.push(Hook::Drag);
        }
        hooks
    }

    fn modules(&self, site: HookSite) -> Vec<&'static str> {
        match site {
            HookSite::Density => vec!["boundary/box_walls"],
            HookSite::Forces if self.no_slip => vec!["boundary/box_walls", "boundary/box_walls_drag"],
            HookSite::Forces => vec!["boundary/box_walls"],
            HookSite::Integrate => vec!["boundary/box_walls_correct"],
        }
    }

    fn flags(&self, _flags: &mut Flags) {}

    fn tables(&self) -> Vec<BoundaryTable> {
        vec![
            BoundaryTable {
                name: "box_walls_table",
                kind: BufferKind::Storage,
                layout: DataLayout::Array { stride: 16 },
                contents: bytemuck::cast_slice(&self.table.samples).to_vec(),
            },
            BoundaryTable {
                name: "box_walls",
                kind: BufferKind::Uniform,
                layout: DataLayout::Value { size: std::mem::size_of::<BoxWallParams>() as u32 },
                contents: bytemuck::bytes_of(&self.params).to_vec(),
            },
        ]
    }
}

/// Samples of q = d/h over [0, 1], endpoints included.
pub const WALL_TABLE_SIZE: usize = 256;

/// The mirrored velocity's factor β = 1 + d_B / d takes d at least this many spacings.
const NO_SLIP_MIN_DISTANCE: f64 = 0.5;

#[derive(Clone, Debug, PartialEq)]
pub struct WallTable {
    /// Per sample: [Φ(q), h Γ(q), h² Λ(q), 0] (dimensionless; the 0 pads the GPU's vec4).
    pub samples: Vec<[f32; 4]>,
}

/// What the walls of a box add at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallTerms {
    /// Fraction of the kernel's lattice sum lying beyond the walls.
    pub missing: f64,
    /// Σ Γ n̂ (1/m, into the box).
    pub push: DVec3,
    /// Σ Λ (1/m²), the no-slip drag weight.
    pub drag: f64,
}

impl WallTable {
    /// The table for a kernel of support `h` and a particle lattice of `spacing`.
    pub fn new(kind: KernelKind, h: f64, spacing: f64) -> Self {
        let kernel = kind.with_support(h);
        let reach = (h / spacing).ceil() as i32 + 1;
        let lateral = || (-reach..=reach).flat_map(|i| (-reach..=reach).map(move |j| (i, j)));
        let full: f64 = lateral()
            .flat_map(|(i, j)| (-reach..=reach).map(move |k| (i, j, k)))
            .map(|(i, j, k)| kernel.w(spacing * ((i * i + j * j + k * k) as f64).sqrt()))
            .sum();
        let samples = (0..WALL_TABLE_SIZE)
            .map(|sample| {
                let d = h * sample as f64 / (WALL_TABLE_SIZE - 1) as f64;
                let (mut phi, mut gamma, mut lambda) = (0.0, 0.0, 0.0);
                for (i, j) in lateral() {
                    for k in 0..=reach {
                        let depth = d + (k as f64 + 0.5) * spacing;
                        let r = (spacing * spacing * (i * i + j * j) as f64 + depth * depth).sqrt();
                        if r < h {
                            phi += kernel.w(r);
                            gamma += -kernel.dw(r) * depth / r;
                            let beta = 1.0 + (depth - d) / d.max(NO_SLIP_MIN_DISTANCE * spacing);
                            lambda += beta * kernel.laplacian(r);
                        }
                    }
                }
                [(phi / full) as f32, (gamma * h / full) as f32, (lambda * h * h / full) as f32, 0.0]
            })
            .collect();
        Self { samples }
    }

    /// [Φ, h Γ, h² Λ] at distance `d` from a wall, interpolated as the GPU does.
    pub fn sample(&self, d: f64, h: f64) -> [f64; 3] {
        let q = d / h;
        if q >= 1.0 {
            return [0.0; 3];
        }
        let last = (WALL_TABLE_SIZE - 1) as f64;
        let t = q.max(0.0) * last;
        let k = (t.floor() as usize).min(WALL_TABLE_SIZE - 2);
        let f = t - k as f64;
        let (a, b) = (self.samples[k], self.samples[k + 1]);
        [0, 1, 2].map(|c| a[c] as f64 + (b[c] as f64 - a[c] as f64) * f)
    }

    /// The terms of the walls of the box [min, max] at `x`; `periodic` axes have none.
    pub fn box_terms(&self, x: DVec3, min: DVec3, max: DVec3, h: f64, periodic: [bool; 3]) -> WallTerms {
        let mut fraction = [0.0; 3];
        let mut push = [0.0; 3];
        let mut drag = [0.0; 3];
        for axis in (0..3).filter(|&axis| !periodic[axis]) {
            let low = self.sample(x[axis] - min[axis], h);
            let high = self.sample(max[axis] - x[axis], h);
            fraction[axis] = low[0] + high[0];
            push[axis] = (low[1] - high[1]) / h;
            drag[axis] = (low[2] + high[2]) / (h * h);
        }
        let inside = fraction.map(|f| 1.0 - f);
        let others = DVec3::new(inside[1] * inside[2], inside[0] * inside[2], inside[0] * inside[1]);
        WallTerms {
            missing: 1.0 - inside[0] * inside[1] * inside[2],
            push: DVec3::from_array(push) * others,
            drag: DVec3::from_array(drag).dot(others),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn about_half_the_kernel_lies_beyond_a_wall_touching_the_particle() {
        for kind in KernelKind::ALL {
            let table = WallTable::new(kind, 0.1, 0.05);
            assert!((table.samples[0][0] - 0.5).abs() < 0.05, "{kind:?}: Φ(0) = {}", table.samples[0][0]);
            assert_eq!(table.samples[WALL_TABLE_SIZE - 1], [0.0; 4]);
            assert!(table.samples.windows(2).all(|w| w[1][0] <= w[0][0] && w[1][1] <= w[0][1]), "{kind:?} monotone");
        }
    }

    #[test]
    fn a_lattice_next_to_a_wall_has_rest_density_and_no_net_pressure_force() {
        // The first fluid layer sits spacing/2 from the wall: fluid half + virtual half = full.
        for kind in KernelKind::ALL {
            let (h, spacing) = (0.1, 0.05);
            let kernel = kind.with_support(h);
            let table = WallTable::new(kind, h, spacing);
            let (mut fluid_w, mut fluid_grad, mut full_w) = (0.0, 0.0, 0.0);
            for i in -3i32..=3 {
                for j in -3i32..=3 {
                    for k in -3i32..=3 {
                        let offset = DVec3::new(i as f64, k as f64, j as f64) * spacing;
                        let r = offset.length();
                        full_w += kernel.w(r);
                        if k >= 0 {
                            fluid_w += kernel.w(r);
                            if r > 0.0 {
                                fluid_grad += kernel.dw(r) * -offset.y / r;
                            }
                        }
                    }
                }
            }
            let x = DVec3::new(0.5, 0.5 * spacing, 0.5);
            let WallTerms { missing, push, .. } = table.box_terms(x, DVec3::ZERO, DVec3::ONE, h, [false; 3]);
            assert!(
                (fluid_w / full_w + missing - 1.0).abs() < 1e-5,
                "{kind:?}: density {}",
                fluid_w / full_w + missing
            );
            // The fluid's pressure term −(p/ρ) Σ_fluid V ∇W and the wall's (p/ρ) push cancel.
            assert!(
                (fluid_grad / full_w - push.y).abs() < 1e-4 * push.y,
                "{kind:?}: {} vs {}",
                fluid_grad / full_w,
                push.y
            );
        }
    }

    #[test]
    fn the_wall_pushes_into_the_box() {
        let table = WallTable::new(KernelKind::WendlandC2, 0.1, 0.05);
        let near_floor = table.box_terms(DVec3::new(0.5, 0.02, 0.5), DVec3::ZERO, DVec3::ONE, 0.1, [false; 3]);
        assert!(near_floor.missing > 0.0 && near_floor.missing < 0.5);
        assert!(near_floor.push.y > 0.0 && near_floor.push.x == 0.0 && near_floor.push.z == 0.0);
        assert!(near_floor.drag > 0.0);
        let centre = table.box_terms(DVec3::splat(0.5), DVec3::ZERO, DVec3::ONE, 0.1, [false; 3]);
        assert_eq!(centre, WallTerms { missing: 0.0, push: DVec3::ZERO, drag: 0.0 });
        // A periodic y axis has no floor.
        let periodic = table.box_terms(DVec3::new(0.5, 0.02, 0.5), DVec3::ZERO, DVec3::ONE, 0.1, [false, true, false]);
        assert_eq!(periodic, WallTerms { missing: 0.0, push: DVec3::ZERO, drag: 0.0 });
    }
}
