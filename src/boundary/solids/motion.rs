//! Scripted (kinematic) motion of a solid (`[solids.motion]`): a translation T(t) and a turn by
//! the angle θ(t) about a fixed axis â through a pivot, each the sum of
//! - a constant rate:     T = v t,                θ = w t
//! - a sinusoid:          T = A sin(Ω t + φ),      θ = Θ sin(Ω t + φ),   Ω = 2π / period
//! - piecewise-linear keyframes (time, offset, angle), held before the first and after the last.
//!
//! With the solid's scene position x0, rotation q0 and pivot offset p (from x0), its pose is
//!   position(t) = x0 + T + p − R_θ p,   rotation(t) = R_θ q0,   pivot(t) = x0 + T + p
//! (R_θ the turn by θ about â), and a point x of the solid moves with
//!   u(x) = Ṫ + ω × (x − pivot),   a(x) = T̈ + α × (x − pivot) + ω × (ω × (x − pivot)),
//! ω = θ̇ â, α = θ̈ â (a keyframe's kink is an impulse the acceleration leaves out). The boundary
//! model gives the fluid u as the wall's velocity (no-slip drag, the divergence rate, the
//! correction) and a in the hydrostatic extrapolation (g − a). shaders/boundary/solid_motion.wgsl
//! is the same in f32, evaluated at the step's time, so the motion costs no per-step upload.

use glam::{DQuat, DVec3};

/// Most keyframes all of a scene's solids may have together (the GPU block has room for this many).
pub const MAX_KEYFRAMES: usize = 32;

/// One keyframe: the solid's offset from its scene position, and its angle about the axis, at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    pub time: f64,
    /// Offset of the translation (m).
    pub offset: DVec3,
    /// Angle about the axis (rad).
    pub angle: f64,
}

/// A solid's script; the default is a solid at rest.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motion {
    /// Constant translation velocity v (m/s).
    pub velocity: DVec3,
    /// Unit rotation axis â (zero when the solid does not turn).
    pub axis: DVec3,
    /// Constant angular speed w about the axis (rad/s).
    pub angular_speed: f64,
    /// The sinusoid's translation amplitude A (m).
    pub amplitude: DVec3,
    /// The sinusoid's angle amplitude Θ (rad).
    pub angle_amplitude: f64,
    /// The sinusoid's angular frequency Ω = 2π / period (rad/s; 0 without one).
    pub frequency: f64,
    /// The sinusoid's phase φ (rad).
    pub phase: f64,
    /// Time-ordered keyframes (none, or at least two).
    pub keyframes: Vec<Keyframe>,
    /// The point the solid turns about, relative to its scene position (m).
    pub pivot: DVec3,
}

/// The translation and angle of a script at one time, with their first two derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Trajectory {
    pub offset: DVec3,
    pub velocity: DVec3,
    pub acceleration: DVec3,
    pub angle: f64,
    pub angular_speed: f64,
    pub angular_acceleration: f64,
}

/// How a solid's points move at the instant its pose is for (zero for a solid at rest).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinematics {
    /// Velocity of the pivot (m/s).
    pub velocity: DVec3,
    /// Angular velocity ω (rad/s).
    pub angular_velocity: DVec3,
    /// Acceleration of the pivot (m/s²).
    pub acceleration: DVec3,
    /// Angular acceleration α (rad/s²).
    pub angular_acceleration: DVec3,
    /// Where the pivot is (scene coordinates).
    pub pivot: DVec3,
}

impl Kinematics {
    /// The velocity of the solid's point at `x`.
    pub fn velocity_at(&self, x: DVec3) -> DVec3 {
        self.velocity + self.angular_velocity.cross(x - self.pivot)
    }

    /// The acceleration of the solid's point at `x`.
    pub fn acceleration_at(&self, x: DVec3) -> DVec3 {
        let r = x - self.pivot;
        let w = self.angular_velocity;
        self.acceleration + self.angular_acceleration.cross(r) + w.cross(w.cross(r))
    }
}

impl Motion {
    pub fn is_static(&self) -> bool {
        *self == Motion::default()
    }

    /// The script's translation and angle at time `t`.
    pub fn at(&self, t: f64) -> Trajectory {
        let (sin, cos) = (self.frequency * t + self.phase).sin_cos();
        let omega = self.frequency;
        let mut path = Trajectory {
            offset: self.velocity * t + self.amplitude * sin,
            velocity: self.velocity + self.amplitude * (omega * cos),
            acceleration: -self.amplitude * (omega * omega * sin),
            angle: self.angular_speed * t + self.angle_amplitude * sin,
            angular_speed: self.angular_speed + self.angle_amplitude * omega * cos,
            angular_acceleration: -self.angle_amplitude * omega * omega * sin,
        };
        if let Some((offset, angle, rate, angular_rate)) = self.keyframed(t) {
            path.offset += offset;
            path.angle += angle;
            path.velocity += rate;
            path.angular_speed += angular_rate;
        }
        path
    }

    /// The keyframes' offset, angle and their rates at `t`, held outside their span.
    fn keyframed(&self, t: f64) -> Option<(DVec3, f64, DVec3, f64)> {
        let (first, last) = (self.keyframes.first()?, self.keyframes.last()?);
        if t <= first.time {
            return Some((first.offset, first.angle, DVec3::ZERO, 0.0));
        }
        if t >= last.time {
            return Some((last.offset, last.angle, DVec3::ZERO, 0.0));
        }
        let k = self.keyframes.windows(2).position(|pair| t < pair[1].time)?;
        let (a, b) = (self.keyframes[k], self.keyframes[k + 1]);
        let span = b.time - a.time;
        let f = (t - a.time) / span;
        Some((
            a.offset.lerp(b.offset, f),
            a.angle + (b.angle - a.angle) * f,
            (b.offset - a.offset) / span,
            (b.angle - a.angle) / span,
        ))
    }

    /// The pose of a solid at scene position `position` and rotation `rotation` at time `t`, and
    /// how its points move then.
    pub fn pose(&self, position: DVec3, rotation: DQuat, t: f64) -> (DVec3, DQuat, Kinematics) {
        let path = self.at(t);
        let turn =
            if self.axis == DVec3::ZERO { DQuat::IDENTITY } else { DQuat::from_axis_angle(self.axis, path.angle) };
        let pivot = position + path.offset + self.pivot;
        let kinematics = Kinematics {
            velocity: path.velocity,
            angular_velocity: self.axis * path.angular_speed,
            acceleration: path.acceleration,
            angular_acceleration: self.axis * path.angular_acceleration,
            pivot,
        };
        (pivot - turn * self.pivot, turn * rotation, kinematics)
    }

    /// The largest speed any point within `reach` of the pivot can have, an upper bound over
    /// time: for the time step's CFL condition.
    pub fn speed_bound(&self, reach: f64) -> f64 {
        let omega = self.frequency;
        let keyframe_rates = self.keyframes.windows(2).map(|pair| {
            let span = pair[1].time - pair[0].time;
            ((pair[1].offset - pair[0].offset).length() / span, (pair[1].angle - pair[0].angle).abs() / span)
        });
        let (key_speed, key_turn) = keyframe_rates.fold((0.0f64, 0.0f64), |(s, w), (a, b)| (s.max(a), w.max(b)));
        let speed = self.velocity.length() + self.amplitude.length() * omega + key_speed;
        let turn = self.angular_speed.abs() + self.angle_amplitude.abs() * omega + key_turn;
        speed + turn * reach
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scripted() -> Motion {
        Motion {
            velocity: DVec3::new(0.1, 0.0, -0.05),
            axis: DVec3::new(0.0, 0.6, 0.8),
            angular_speed: 0.7,
            amplitude: DVec3::new(0.02, 0.03, 0.0),
            angle_amplitude: 0.3,
            frequency: 5.0,
            phase: 0.4,
            keyframes: vec![
                Keyframe { time: 0.1, offset: DVec3::ZERO, angle: 0.0 },
                Keyframe { time: 0.5, offset: DVec3::new(0.2, 0.0, 0.1), angle: 0.5 },
                Keyframe { time: 0.9, offset: DVec3::new(0.2, -0.1, 0.1), angle: -0.2 },
            ],
            pivot: DVec3::new(0.0, -0.2, 0.1),
        }
    }

    /// Every solid point's velocity is the derivative of where the pose carries it, and its
    /// acceleration that of the velocity (away from the keyframes' kinks).
    #[test]
    fn point_velocities_are_the_poses_derivatives() {
        let motion = scripted();
        let (x0, q0) = (DVec3::new(1.0, 0.5, 0.3), DQuat::from_rotation_x(0.3));
        let local = DVec3::new(0.1, -0.05, 0.2);
        let at = |t: f64| {
            let (position, rotation, kinematics) = motion.pose(x0, q0, t);
            (position + rotation * local, kinematics)
        };
        let e = 1e-6;
        for t in [0.0, 0.05, 0.3, 0.7, 1.2] {
            let (x, kinematics) = at(t);
            let numeric = (at(t + e).0 - at(t - e).0) / (2.0 * e);
            let u = kinematics.velocity_at(x);
            assert!((numeric - u).length() < 1e-6, "t {t}: {u} against {numeric}");
            let numeric_acceleration =
                (at(t + e).1.velocity_at(at(t + e).0) - at(t - e).1.velocity_at(at(t - e).0)) / (2.0 * e);
            let a = kinematics.acceleration_at(x);
            assert!((numeric_acceleration - a).length() < 1e-4, "t {t}: {a} against {numeric_acceleration}");
            assert!(u.length() <= motion.speed_bound(local.length() + motion.pivot.length()) + 1e-12);
        }
    }

    #[test]
    fn keyframes_interpolate_and_hold() {
        let motion = Motion {
            keyframes: vec![
                Keyframe { time: 1.0, offset: DVec3::X, angle: 0.0 },
                Keyframe { time: 3.0, offset: DVec3::new(3.0, 0.0, 0.0), angle: 1.0 },
            ],
            ..Motion::default()
        };
        assert_eq!(motion.at(0.0).offset, DVec3::X);
        assert_eq!(motion.at(0.0).velocity, DVec3::ZERO);
        assert!((motion.at(2.0).offset - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-12);
        assert!((motion.at(2.0).velocity - DVec3::X).length() < 1e-12);
        assert!((motion.at(2.0).angular_speed - 0.5).abs() < 1e-12);
        assert_eq!(motion.at(5.0).offset, DVec3::new(3.0, 0.0, 0.0));
        assert_eq!(motion.at(5.0).angle, 1.0);
    }

    /// A script at rest leaves the pose exactly as the scene gives it.
    #[test]
    fn a_solid_at_rest_keeps_its_pose() {
        let (x0, q0) = (DVec3::new(0.3, 0.2, 0.1), DQuat::from_rotation_y(1.1));
        let (x, q, kinematics) = Motion::default().pose(x0, q0, 2.5);
        assert_eq!((x, q, kinematics.velocity_at(DVec3::ONE)), (x0, q0, DVec3::ZERO));
        assert!(Motion::default().is_static());
    }
}
