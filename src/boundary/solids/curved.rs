//! A sphere's wall table (`SolidWalls`, shaders/boundary/solid_curved_table.wgsl): the plane's
//! lattice table (src/boundary/box_walls.rs `WallTable`) with each term scaled by what the
//! sphere's curvature does to it in the continuum.
//!
//! The tangent plane counts, beyond a convex face of radius R, solid that the ball does not
//! have: at R = 1.2 h (a sphere of 2.4 spacings at h = 2 spacings) its coverage at the surface is
//! 0.49 where the ball's is 0.40, and summed over a rest lattice of fluid in a hydrostatic
//! field its push lifts the sphere 22 % more than its Archimedes weight (13 % at R = 2 h, 5 % at
//! 4 h; `a_sphere_on_a_rest_lattice_feels_its_archimedes_weight` below). A concave face (a
//! spherical container) the other way. So each term T of the table [Φ, h Γ, h² Λ, Π, Σ] at
//! q = d/h becomes
//!   T_sphere(q) = T_plane(q) · C_sphere(q) / C_plane(q),
//! C the same term's integral over the continuum of solid beyond the face: the kernel's support
//! around a point at distance d from the surface, cut by the ball (by the half space behind the
//! tangent plane for C_plane). The plane's lattice sums stay what they are (they hold the first
//! layer at a flat wall exactly), and only their ratio to the continuum's is carried over; the
//! ratio keeps every term's sign and goes to 1 as R/h grows. Where C_plane is zero (q near 1,
//! where the lattice's terms vanish too) the plane's term is kept. On the rest lattice the
//! sphere's load is then its weight to 1-2 % from R = h to 4 h.
//!
//! The integrals are over the support in shells of radius r about the particle: the solid's part
//! of a shell is a cap, the directions within an angle θ0 of the normal into the solid (cos θ0 =
//! d/r for the plane, from the law of cosines for the ball), and every term's integral over the
//! cap is closed-form in cos θ0; the shells are summed by the midpoint rule.

use super::super::WallTable;
use crate::kernel::{KernelKind, SmoothingKernel};
use std::f64::consts::PI;

/// Shells of the continuum's quadrature in r.
const SHELLS: usize = 4096;

/// The solid beyond a face, as the continuum sees it from a particle at distance d.
#[derive(Clone, Copy, Debug)]
enum Beyond {
    /// The half space behind the tangent plane.
    Plane,
    /// A ball of this radius (the fluid outside it).
    Ball(f64),
    /// Everything outside a ball of this radius (the fluid inside it).
    Hollow(f64),
}

/// The tables of spheres, each of a radius and a side (true: the fluid inside it), made from
/// `plane`, the plane's table for this kernel, h and spacing: the plane's continuum integrals
/// are worked out once for them all.
pub fn sphere_tables(
    kind: KernelKind,
    h: f64,
    spacing: f64,
    plane: &WallTable,
    spheres: &[(f64, bool)],
) -> Vec<WallTable> {
    // Without a sphere (most scenes with solids, and the f64 reference's without any) the
    // continuum sums would be start-up work for nothing.
    if spheres.is_empty() {
        return Vec::new();
    }
    let shells = Shells::new(kind.with_support(h).as_ref(), h);
    let last = (plane.samples.len() - 1) as f64;
    let distance = |k: usize| h * k as f64 / last;
    let flat: Vec<[f64; 5]> =
        (0..plane.samples.len()).map(|k| shells.continuum_terms(h, spacing, distance(k), Beyond::Plane)).collect();
    spheres
        .iter()
        .map(|&(radius, contains_fluid)| {
            let sphere = if contains_fluid { Beyond::Hollow(radius) } else { Beyond::Ball(radius) };
            let mut table = plane.clone();
            for (k, sample) in table.samples.iter_mut().enumerate() {
                let curved = shells.continuum_terms(h, spacing, distance(k), sphere);
                for term in 0..5 {
                    if flat[k][term].abs() > 1e-12 {
                        sample[term] = (sample[term] as f64 * curved[term] / flat[k][term]) as f32;
                    }
                }
            }
            table
        })
        .collect()
}

/// The table of one sphere (`sphere_tables`).
pub fn sphere_table(kind: KernelKind, h: f64, spacing: f64, radius: f64, contains_fluid: bool) -> WallTable {
    sphere_tables(kind, h, spacing, &WallTable::new(kind, h, spacing), &[(radius, contains_fluid)]).remove(0)
}

impl Beyond {
    /// On the shell of radius r about a particle at distance d: cos θ0, where the solid's cap
    /// begins (μ = cos θ from the normal into the solid, the cap μ > μ0), and the integral over
    /// the cap, ∫ dμ, of the depth in the solid.
    fn cap(self, d: f64, r: f64) -> (f64, f64) {
        match self {
            Beyond::Plane => {
                let start = (d / r).clamp(-1.0, 1.0);
                (start, 0.5 * r * (1.0 - start * start) - d * (1.0 - start))
            }
            // The distance² from the centre is a + b μ: the centre d + R ahead (a ball), or R − d
            // behind (a hollow).
            Beyond::Ball(radius) => {
                let (a, b) = ((radius + d).powi(2) + r * r, -2.0 * (radius + d) * r);
                let start = ((radius * radius - a) / b).clamp(-1.0, 1.0);
                (start, radius * (1.0 - start) - rise(a, b, start))
            }
            Beyond::Hollow(radius) => {
                let centre = radius - d;
                let (a, b) = (centre * centre + r * r, 2.0 * centre * r);
                if b.abs() < 1e-300 {
                    let inside = a > radius * radius;
                    return if inside { (-1.0, 2.0 * (a.sqrt() - radius)) } else { (1.0, 0.0) };
                }
                let start = ((radius * radius - a) / b).clamp(-1.0, 1.0);
                (start, rise(a, b, start) - radius * (1.0 - start))
            }
        }
    }
}

/// ∫ from μ0 to 1 of √(a + b μ) dμ.
fn rise(a: f64, b: f64, start: f64) -> f64 {
    let cube = |mu: f64| (a + b * mu).max(0.0).powf(1.5);
    2.0 / (3.0 * b) * (cube(1.0) - cube(start))
}

/// The kernel on the quadrature's shells in r, at their midpoints: every distance and every
/// side of every sphere sums over the same shells.
struct Shells {
    /// Per shell: r, the shell's 2π r² dr (its area over the two hemispheres' μ range), W(r),
    /// −W'(r) and the kernel's Laplacian L(r).
    shell: Vec<[f64; 5]>,
    /// The kernel's full integral by the same rule, the terms' normalisation.
    full: f64,
}

impl Shells {
    fn new(kernel: &dyn SmoothingKernel, h: f64) -> Shells {
        let dr = h / SHELLS as f64;
        let shell: Vec<[f64; 5]> = (0..SHELLS)
            .map(|k| {
                let r = (k as f64 + 0.5) * dr;
                [r, 2.0 * PI * r * r * dr, kernel.w(r), -kernel.dw(r), kernel.laplacian(r)]
            })
            .collect();
        let full = shell.iter().fold(0.0, |full, &[_, area, w, _, _]| full + 2.0 * area * w);
        Shells { shell, full }
    }

    /// The continuum's [Φ, h Γ, h² Λ, Π, Σ] at distance `d` from a face with `beyond` behind
    /// it, as the lattice table sums them (box_walls.rs `WallTable::new`: W, −∇W·n̂, β L,
    /// δ (−∇W·n̂) and t_x (−∇W·t̂_x), β = 1 + d_B / max(d, s/2) with d_B the depth in the
    /// solid), each over the kernel's full integral. Over the cap μ > μ0 of a shell, with δ = r μ
    /// and t_x² averaging r² (1 − μ²) / 2: ∫ dμ = 1 − μ0, ∫ μ = (1 − μ0²)/2, ∫ μ² = (1 − μ0³)/3.
    fn continuum_terms(&self, h: f64, spacing: f64, d: f64, beyond: Beyond) -> [f64; 5] {
        let mut terms = [0.0; 5];
        for &[r, area, w, push, laplacian] in &self.shell {
            let (start, depth_integral) = beyond.cap(d, r);
            let (m0, m1, m2) = (1.0 - start, 0.5 * (1.0 - start * start), (1.0 - start.powi(3)) / 3.0);
            terms[0] += area * w * m0;
            terms[1] += area * push * m1;
            terms[2] += area * laplacian * (m0 + depth_integral / d.max(0.5 * spacing));
            terms[3] += area * push * r * m2;
            terms[4] += area * push * r * 0.5 * (m0 - m2);
        }
        let full = self.full;
        [terms[0] / full, terms[1] * h / full, terms[2] * h * h / full, terms[3] / full, terms[4] / full]
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Solid, SolidShape, SolidWalls};
    use super::*;
    use glam::{DQuat, DVec3};

    fn sphere(radius: f64, position: DVec3) -> Solid {
        Solid {
            name: "ball".into(),
            shape: SolidShape::Sphere { radius },
            position,
            rotation: DQuat::IDENTITY,
            contains_fluid: false,
            motion: Default::default(),
            kinematics: Default::default(),
            body: None,
        }
    }

    /// Far from a sphere's curvature (R = 200 h) its table is the plane's, and a small one's
    /// coverage at its surface is the continuum's ball's share of the plane's.
    #[test]
    fn a_large_sphere_is_a_plane_and_a_small_one_covers_less() {
        let (h, spacing) = (0.1, 0.05);
        for kind in KernelKind::ALL {
            let plane = WallTable::new(kind, h, spacing);
            let large = sphere_table(kind, h, spacing, 2000.0 * h, false);
            for (p, l) in plane.samples.iter().zip(&large.samples) {
                for term in 0..5 {
                    assert!(
                        (p[term] - l[term]).abs() <= 2e-3 * p[term].abs().max(1e-3),
                        "{kind:?}: {p:?} against {l:?}"
                    );
                }
            }
            let small = sphere_table(kind, h, spacing, 1.2 * h, false);
            let container = sphere_table(kind, h, spacing, 1.2 * h, true);
            let [covered, ..] = small.sample(0.0, h);
            let [plane_covered, ..] = plane.sample(0.0, h);
            let [contained, ..] = container.sample(0.0, h);
            assert!(
                covered < 0.9 * plane_covered && covered > 0.7 * plane_covered,
                "{kind:?}: {covered} against {plane_covered}"
            );
            assert!(contained > 1.05 * plane_covered, "{kind:?}: a container covers {contained}");
            assert!(small.samples.iter().all(|s| s[0] >= 0.0 && s[1] >= 0.0), "{kind:?}: a term changed sign");
        }
    }

    /// A sphere of radius `ratio` h held in water at rest on the particle lattice, its centre at
    /// 27 offsets across a cell, the pressure hydrostatic from a surface above it or, `half`, at the
    /// lattice face nearest its centre; each particle's push and extrapolation as the step gives
    /// them. The load the fluid's reaction gives it over its Archimedes weight, less 1: with the
    /// sphere's table and with the tangent plane's.
    fn lattice_load(ratio: f64, half: bool) -> [f64; 2] {
        let (h, spacing, rho0, g) = (0.025, 0.0125, 1000.0, 9.81);
        let radius = ratio * h;
        let walls = SolidWalls::new(KernelKind::WendlandC2, h, spacing, &[sphere(radius, DVec3::ZERO)]);
        let reach = ((radius + h) / spacing).ceil() as i32 + 1;
        let (mut loads, mut weight) = ([0.0; 2], 0.0);
        for offset in 0..27 {
            let centre = DVec3::new((offset % 3) as f64, (offset / 3 % 3) as f64, (offset / 9) as f64)
                * (spacing / 3.0)
                + DVec3::splat(1e-4);
            let surface = if half { (centre.y / spacing).round() * spacing } else { 0.0625 };
            let under = (surface - (centre.y - radius)).clamp(0.0, 2.0 * radius);
            weight += rho0 * g * PI * under * under * (3.0 * radius - under) / 3.0;
            let ball = sphere(radius, centre);
            for i in -reach..=reach {
                for j in -reach..=reach {
                    for k in -reach..=reach {
                        let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * spacing;
                        let near = ball.surface(x);
                        if x.y > surface || near.distance <= 0.0 || near.distance >= h {
                            continue;
                        }
                        let p = rho0 * g * (surface - x.y);
                        for (load, table) in loads.iter_mut().zip([walls.table(0), &walls.plane]) {
                            let push = table.solid_terms(&ball, x, h, DVec3::new(0.0, -g, 0.0));
                            let a = push.push_acceleration(p, p, rho0);
                            *load -= rho0 * spacing.powi(3) * a.dot(near.normal) * near.normal.y;
                        }
                    }
                }
            }
        }
        loads.map(|load| load / weight - 1.0)
    }

    /// Held in water at rest on the lattice, submerged and half submerged, a sphere feels its
    /// Archimedes weight to within 2 % from R = h to 4 h with its table. The tangent plane's lifts it
    /// 27 %, 22 %, 13 % and 5 % too much at R = 1, 1.2, 2 and 4 h (measured, submerged; half
    /// submerged 24 %, 13 % and 5 % at 1.2, 2 and 4 h).
    #[test]
    fn a_sphere_on_a_rest_lattice_feels_its_archimedes_weight() {
        for (ratio, plane_error) in [(1.0, 0.27), (1.2, 0.21), (2.0, 0.12), (4.0, 0.05)] {
            for half in [false, true] {
                let [curved, plane] = lattice_load(ratio, half);
                let under = if half { "half submerged" } else { "submerged" };
                assert!(
                    curved.abs() < 0.02,
                    "R = {ratio} h, {under}: the sphere's table lifts it {:+.1} %",
                    100.0 * curved
                );
                assert!(
                    plane > plane_error - 0.01,
                    "R = {ratio} h, {under}: the tangent plane's lifts it {:+.1} %",
                    100.0 * plane
                );
            }
        }
    }
}
