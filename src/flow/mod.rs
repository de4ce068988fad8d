//! Open flow: emitters that add fluid through a nozzle and drains that take it away, so that a
//! scene's particle count changes while it runs. This is the scene's side, in f64: what a nozzle
//! and a drain are, the layer of particles a nozzle emits and when. The GPU side (the live count,
//! the emission and drain passes) is src/sim/flow.rs and shaders/flow/.
//!
//! - An emitter is a disc nozzle: a centre c, a unit direction d, a radius r. It emits *layers*:
//!   the points of a square lattice of the rest spacing s in the disc's plane, centred on c, that
//!   lie within r. A layer is due every Δt = s / u (u the nozzle speed), so consecutive layers
//!   leave s apart and the jet is fluid at rest spacing; layer k is due at t_k = start + k Δt and
//!   is placed where it would be had it left on time, c + d u (t − t_k).
//! - Given a volume rate Q instead of a speed, u = Q / (n s²) with n the layer's points: each
//!   layer carries n s³ of fluid, so the rate is exact for the lattice (not for the disc's area).
//! - A drain is an axis-aligned box; a domain face with outflow is the box of depth `depth` (one
//!   support radius by default) inside that face. A particle inside a drain at the start of a
//!   step is removed.
//!
//! Counts are kept exactly: alive = initial + emitted − drained, every step.

use glam::{DVec2, DVec3};

/// Most `[[flow.emitters]]` (the GPU uniform block has room for this many).
pub const MAX_EMITTERS: usize = 8;
/// Most `[[flow.drains]]`.
pub const MAX_DRAINS: usize = 8;
/// Most points in one emitted layer (a nozzle of about 36 spacings across at most).
pub const MAX_LAYER_POINTS: usize = 1024;

/// The scene's open flow (`[flow]`): none in a closed scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Flow {
    /// Most particles alive at once (`flow.capacity`): the buffers are allocated for this many.
    /// `None` in a closed scene, whose buffers hold its initial particles.
    pub capacity: Option<usize>,
    pub emitters: Vec<Emitter>,
    pub drains: Vec<Drain>,
}

impl Flow {
    /// Whether particles can be added or removed while the scene runs.
    pub fn is_open(&self) -> bool {
        !self.emitters.is_empty() || !self.drains.is_empty()
    }
}

/// How fast a nozzle emits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EmissionRate {
    /// The jet's speed (m/s).
    Speed(f64),
    /// The volume per second (m³/s).
    Volume(f64),
}

/// A disc nozzle (`[[flow.emitters]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Emitter {
    pub position: DVec3,
    /// Unit vector the jet leaves along.
    pub direction: DVec3,
    pub radius: f64,
    pub rate: EmissionRate,
    /// It emits from this time (s)…
    pub start: f64,
    /// …until this one (s; infinity: to the end).
    pub stop: f64,
}

impl Emitter {
    /// Two unit vectors spanning the nozzle's plane, with the direction a right-handed frame.
    pub fn basis(&self) -> (DVec3, DVec3) {
        let d = self.direction;
        // The axis least aligned with d gives the best-conditioned cross product.
        let helper = if d.x.abs() <= d.y.abs() && d.x.abs() <= d.z.abs() {
            DVec3::X
        } else if d.y.abs() <= d.z.abs() {
            DVec3::Y
        } else {
            DVec3::Z
        };
        let u = d.cross(helper).normalize();
        (u, d.cross(u))
    }

    /// The layer's lattice points in the plane (coordinates along `basis`), centre first, then
    /// row by row: every (i s, j s) within the radius.
    pub fn layer_offsets(&self, spacing: f64) -> Vec<DVec2> {
        let reach = (self.radius / spacing).floor() as i64;
        // A point on the rim counts (to rounding): a radius of whole spacings keeps its axis points.
        let r2 = self.radius * self.radius * (1.0 + 1e-9);
        let mut offsets = vec![DVec2::ZERO];
        for j in -reach..=reach {
            for i in -reach..=reach {
                let p = DVec2::new(i as f64, j as f64) * spacing;
                if (i, j) != (0, 0) && p.length_squared() <= r2 {
                    offsets.push(p);
                }
            }
        }
        offsets
    }

    /// The layer's points in space, at the nozzle.
    pub fn layer_points(&self, spacing: f64) -> Vec<DVec3> {
        let (u, v) = self.basis();
        self.layer_offsets(spacing).iter().map(|o| self.position + o.x * u + o.y * v).collect()
    }

    /// The jet's speed u (m/s).
    pub fn speed(&self, spacing: f64) -> f64 {
        match self.rate {
            EmissionRate::Speed(speed) => speed,
            EmissionRate::Volume(rate) => rate / (self.layer_offsets(spacing).len() as f64 * spacing * spacing),
        }
    }

    /// Time between layers, s / u.
    pub fn layer_interval(&self, spacing: f64) -> f64 {
        spacing / self.speed(spacing)
    }

    /// How many layers are due by time `t`: those with t_k = start + k Δt ≤ t and t_k < stop.
    pub fn layers_due(&self, t: f64, spacing: f64) -> u64 {
        if t < self.start {
            return 0;
        }
        let interval = self.layer_interval(spacing);
        let by_now = ((t - self.start) / interval).floor() as u64 + 1;
        // The layer due at the stop itself is not emitted (to rounding: 0.3 / 0.1 is 3, not 3 + ε).
        let before_stop =
            if self.stop.is_finite() { ((self.stop - self.start) / interval - 1e-9).ceil() as u64 } else { u64::MAX };
        by_now.min(before_stop)
    }
}

/// A region that removes the fluid entering it (`[[flow.drains]]`), as an axis-aligned box.
#[derive(Clone, Debug, PartialEq)]
pub struct Drain {
    pub min: DVec3,
    pub max: DVec3,
    /// The domain face it was given as (`face = "+x"`), for messages.
    pub face: Option<String>,
}

impl Drain {
    pub fn contains(&self, x: DVec3) -> bool {
        x.cmpge(self.min).all() && x.cmple(self.max).all()
    }
}

/// The domain faces a drain may be given as, with their axis and side (+1: the upper face).
pub const FACES: [(&str, usize, f64); 6] =
    [("-x", 0, -1.0), ("+x", 0, 1.0), ("-y", 1, -1.0), ("+y", 1, 1.0), ("-z", 2, -1.0), ("+z", 2, 1.0)];

/// The box of depth `depth` inside the face `(axis, side)` of the domain [min, max].
pub fn face_region(min: DVec3, max: DVec3, axis: usize, side: f64, depth: f64) -> (DVec3, DVec3) {
    let (mut lo, mut hi) = (min, max);
    if side > 0.0 {
        lo[axis] = max[axis] - depth;
    } else {
        hi[axis] = min[axis] + depth;
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nozzle(radius: f64, rate: EmissionRate) -> Emitter {
        Emitter {
            position: DVec3::new(1.0, 2.0, 3.0),
            direction: DVec3::new(0.0, 0.6, 0.8),
            radius,
            rate,
            start: 0.5,
            stop: f64::INFINITY,
        }
    }

    #[test]
    fn a_layer_is_the_lattice_in_the_disc_at_the_spacing() {
        let e = nozzle(0.1, EmissionRate::Speed(2.0));
        let points = e.layer_points(0.05);
        // (i, j) with i² + j² ≤ 4: 13 points.
        assert_eq!(points.len(), 13);
        assert_eq!(points[0], e.position);
        for p in &points {
            assert!((p - e.position).dot(e.direction).abs() < 1e-12, "in the nozzle's plane");
            assert!(p.distance(e.position) <= 0.1 + 1e-12);
        }
        let nearest = points[1..].iter().map(|p| p.distance(points[0])).fold(f64::INFINITY, f64::min);
        assert!((nearest - 0.05).abs() < 1e-12, "neighbours one spacing apart: {nearest}");
        let (u, v) = e.basis();
        assert!(
            u.dot(v).abs() < 1e-12 && u.dot(e.direction).abs() < 1e-12 && (u.cross(v) - e.direction).length() < 1e-12
        );
        assert_eq!(
            nozzle(0.01, EmissionRate::Speed(1.0)).layer_points(0.05).len(),
            1,
            "a narrow nozzle emits its centre"
        );
    }

    #[test]
    fn a_volume_rate_is_exact_for_the_lattice_and_layers_fall_due_on_time() {
        let e = nozzle(0.1, EmissionRate::Volume(13.0 * 0.05 * 0.05 * 0.5));
        assert!((e.speed(0.05) - 0.5).abs() < 1e-12);
        assert!((e.layer_interval(0.05) - 0.1).abs() < 1e-12);
        assert_eq!(e.layers_due(0.49, 0.05), 0);
        assert_eq!(e.layers_due(0.5, 0.05), 1);
        assert_eq!(e.layers_due(0.75, 0.05), 3);
        let stopping = Emitter { stop: 0.8, ..e };
        // Layers at 0.5, 0.6, 0.7 (0.8 is not before the stop).
        assert_eq!(stopping.layers_due(10.0, 0.05), 3);
    }

    #[test]
    fn a_face_drain_is_the_slab_inside_that_face() {
        let (lo, hi) = face_region(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0), 0, 1.0, 0.1);
        assert_eq!((lo, hi), (DVec3::new(1.9, 0.0, 0.0), DVec3::new(2.0, 1.0, 1.0)));
        let drain = Drain { min: lo, max: hi, face: Some("+x".into()) };
        assert!(drain.contains(DVec3::new(1.95, 0.5, 0.5)) && !drain.contains(DVec3::new(1.85, 0.5, 0.5)));
    }
}
