//! Grabbing a body with the mouse: the cursor's ray picks the nearest dynamic body it hits (a
//! sphere trace of the bodies' signed distances where the step left them), the point hit is held
//! in the body's frame, and while the button is down a spring pulls that point to where the ray
//! is now at the depth it was picked (`GrabForce`, applied on the GPU by the bodies pass). A press
//! that hits no body stirs as before. `CursorTool` is what the window and the scripted cursors
//! share: press, drag, release.

use super::stir::StirSettings;
use crate::boundary::Solid;
use crate::render::Ray;
use crate::sim::bodies::GrabForce;
use crate::sim::World;
use glam::Vec3;

/// The spring's period: fast enough to follow a hand, slow enough for the step (s).
const GRAB_PERIOD: f32 = 0.3;
/// Most steps of the sphere trace along the ray.
const TRACE_STEPS: usize = 128;

/// Where `ray` first meets one of the bodies among `solids` (posed where they are now): the
/// body's index and the distance along the ray.
pub fn pick(solids: &[Solid], ray: Ray) -> Option<(usize, f64)> {
    let origin = ray.origin.as_dvec3();
    let direction = ray.direction.as_dvec3().normalize();
    let hit = |solid: &Solid| -> Option<f64> {
        // The bounding sphere's span of the ray, then a sphere trace within it.
        let centre = origin - solid.position;
        let b = centre.dot(direction);
        let r = solid.shape.bounding_radius() * 1.01;
        let disc = b * b - (centre.length_squared() - r * r);
        if disc <= 0.0 {
            return None;
        }
        let (mut t, end) = ((-b - disc.sqrt()).max(0.0), -b + disc.sqrt());
        for _ in 0..TRACE_STEPS {
            let d = solid.surface(origin + direction * t).distance;
            if d < 1e-5 * r {
                return Some(t);
            }
            t += d;
            if t > end {
                return None;
            }
        }
        None
    };
    solids
        .iter()
        .enumerate()
        .filter(|(_, s)| s.body.is_some())
        .filter_map(|(k, s)| hit(s).map(|t| (k, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// A body held by the cursor: which, the point held in its own frame, and how far along the ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grab {
    pub body: usize,
    pub anchor: Vec3,
    pub depth: f32,
}

impl Grab {
    /// The body `ray` picks in `world` now, if any.
    pub fn start(world: &World, ray: Ray) -> Option<Grab> {
        let time = world.read_state().time as f64;
        let solids = world.solids_now(time);
        let (body, t) = pick(&solids, ray)?;
        let solid = &solids[body];
        let hit = ray.origin.as_dvec3() + ray.direction.as_dvec3().normalize() * t;
        let anchor = solid.rotation.inverse() * (hit - solid.position);
        Some(Grab { body, anchor: anchor.as_vec3(), depth: (t as f32) })
    }

    /// The spring towards where `ray` is at the grab's depth.
    pub fn force(&self, ray: Ray) -> GrabForce {
        let k = (2.0 * std::f32::consts::PI / GRAB_PERIOD).powi(2);
        GrabForce {
            body: self.body,
            anchor: self.anchor,
            target: ray.origin + ray.direction.normalize() * self.depth,
            stiffness: k,
            damping: 2.0 * k.sqrt(),
        }
    }
}

/// The cursor's button: a press that picks a body grabs it until release; any other press stirs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CursorTool {
    pressed: bool,
    grab: Option<Grab>,
}

impl CursorTool {
    /// Applies the cursor to `world` for the coming steps: `ray` while the button is down,
    /// `None` while it is up.
    pub fn apply(&mut self, world: &mut World, ray: Option<Ray>, stir: &StirSettings) {
        let just_pressed = ray.is_some() && !self.pressed;
        self.pressed = ray.is_some();
        let Some(ray) = ray else {
            self.grab = None;
            world.set_grab(None);
            world.set_stir(None);
            return;
        };
        if just_pressed {
            self.grab = Grab::start(world, ray);
        }
        match self.grab {
            Some(grab) => {
                world.set_grab(Some(&grab.force(ray)));
                world.set_stir(None);
            }
            None => world.set_stir(Some(&stir.along(ray).force())),
        }
    }

    /// The body held now, if any.
    pub fn grabbed(&self) -> Option<usize> {
        self.grab.map(|g| g.body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::solids::{Body, SolidShape};
    use glam::{DQuat, DVec3};

    fn ball(position: DVec3, body: bool) -> Solid {
        Solid {
            name: "ball".into(),
            shape: SolidShape::Sphere { radius: 0.1 },
            position,
            rotation: DQuat::IDENTITY,
            contains_fluid: false,
            motion: Default::default(),
            kinematics: Default::default(),
            body: body.then_some(Body {
                mass: 1.0,
                inertia: DVec3::ONE,
                velocity: DVec3::ZERO,
                angular_velocity: DVec3::ZERO,
                friction: 0.5,
            }),
        }
    }

    #[test]
    fn the_ray_picks_the_nearest_body_it_hits() {
        let solids = [
            ball(DVec3::new(0.0, 0.0, -2.0), true),
            ball(DVec3::new(0.0, 0.0, -1.0), false),
            ball(DVec3::new(0.05, 0.0, -3.0), true),
        ];
        let ray = Ray { origin: Vec3::ZERO, direction: Vec3::new(0.0, 0.0, -1.0) };
        let (k, t) = pick(&solids, ray).expect("a hit");
        assert_eq!(k, 0, "the nearer body; the solid in front is not a body");
        assert!((t - 1.9).abs() < 1e-4, "{t}");
        let miss = Ray { origin: Vec3::new(1.0, 0.0, 0.0), direction: Vec3::new(0.0, 0.0, -1.0) };
        assert_eq!(pick(&solids, miss), None);
    }
}
