//! Dynamic rigid bodies (`[solids.body]`): solids the fluid pushes and that push back. Each step
//! the loads pass sums the fluid's force F and torque τ on each body on the GPU (the reaction of
//! the solids boundary's push and drag, shaders/measure/solid_loads.wgsl), and the bodies pass
//! (shaders/boundary/bodies.wgsl) integrates it, semi-implicitly as the particles are:
//!
//! ```text
//! v' = v + dt (F / M + g),              x' = x + dt v'
//! ω' = ω + dt I⁻¹ (τ − ω × I ω),        q' = normalize(q + (dt/2) (ω', 0) q)
//! ```
//!
//! with I = R I_body Rᵀ the inertia of the body's shape about its centre (its `position`, the
//! centre of mass of a uniform body) turned with it. Then it keeps the bodies in the domain and
//! apart: a box's corners, a capsule's or a cylinder's ends and a sphere's lowest point against
//! each wall plane (eight sweeps of sequential impulses), and two bodies' bounding spheres
//! against each other; an overlap is removed along its normal (the lighter body moving more), the
//! velocity into it reflected with the walls' restitution, and at a wall the sliding taken by
//! Coulomb friction (`friction` times the normal impulse at most). The new pose and velocities
//! move the body's boundary in the next step, as a scripted solid's script does. `integrate` is
//! the f64 twin of the pass's integration; the f64 reference's steps do not move bodies (a body
//! stands at its scene pose there).

use super::shape::SolidShape;
use glam::{DMat3, DQuat, DVec3};

/// A body's constants and the velocities it starts with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// M (kg).
    pub mass: f64,
    /// The principal moments of inertia in the body's own frame (kg m²).
    pub inertia: DVec3,
    /// Initial velocity (m/s).
    pub velocity: DVec3,
    /// Initial angular velocity (rad/s).
    pub angular_velocity: DVec3,
    /// Coulomb friction coefficient of its contacts.
    pub friction: f64,
}

/// Where a body is and how it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    pub position: DVec3,
    pub rotation: DQuat,
    pub velocity: DVec3,
    pub angular_velocity: DVec3,
}

impl SolidShape {
    /// The shape's volume (m³), for a shape a body may have.
    pub fn volume(&self) -> Option<f64> {
        let pi = std::f64::consts::PI;
        match *self {
            SolidShape::Box { half_size } => Some(8.0 * half_size.x * half_size.y * half_size.z),
            SolidShape::Sphere { radius } => Some(4.0 / 3.0 * pi * radius.powi(3)),
            SolidShape::Cylinder { radius, half_height } => Some(pi * radius * radius * 2.0 * half_height),
            SolidShape::Capsule { radius, half_height } => {
                Some(pi * radius * radius * (2.0 * half_height + 4.0 / 3.0 * radius))
            }
            SolidShape::Plane | SolidShape::Mesh(_) => None,
        }
    }

    /// The principal moments of inertia of a uniform body of this shape and mass `mass` about its
    /// centre, in its own frame (axes as the shape's: a cylinder's and a capsule's along y).
    pub fn inertia(&self, mass: f64) -> Option<DVec3> {
        match *self {
            SolidShape::Box { half_size } => {
                let s = half_size * 2.0;
                let (x, y, z) = (s.x * s.x, s.y * s.y, s.z * s.z);
                Some(DVec3::new(y + z, x + z, x + y) * (mass / 12.0))
            }
            SolidShape::Sphere { radius } => Some(DVec3::splat(0.4 * mass * radius * radius)),
            SolidShape::Cylinder { radius, half_height } => {
                let h = 2.0 * half_height;
                let across = mass * (3.0 * radius * radius + h * h) / 12.0;
                Some(DVec3::new(across, 0.5 * mass * radius * radius, across))
            }
            SolidShape::Capsule { radius, half_height } => {
                // The cylinder and the two hemispheres, each by its share of the volume.
                let h = 2.0 * half_height;
                let (cylinder, caps) = (h, 4.0 / 3.0 * radius);
                let (m_c, m_s) = (mass * cylinder / (cylinder + caps), mass * caps / (cylinder + caps));
                let r2 = radius * radius;
                let along = 0.5 * m_c * r2 + 0.4 * m_s * r2;
                let across = m_c * (h * h / 12.0 + r2 / 4.0) + m_s * (0.4 * r2 + h * h / 4.0 + 3.0 * h * radius / 8.0);
                Some(DVec3::new(across, along, across))
            }
            SolidShape::Plane | SolidShape::Mesh(_) => None,
        }
    }
}

/// The inertia tensor of principal moments `inertia` (body frame) turned by `rotation`.
pub fn world_inertia(rotation: DQuat, inertia: DVec3) -> DMat3 {
    let r = DMat3::from_quat(rotation);
    r * DMat3::from_diagonal(inertia) * r.transpose()
}

/// One step of a body under the fluid's force and torque and gravity, before the pass keeps it
/// in the domain (the pass's integration, in f64).
pub fn integrate(state: &BodyState, body: &Body, force: DVec3, torque: DVec3, gravity: DVec3, dt: f64) -> BodyState {
    let velocity = state.velocity + (force / body.mass + gravity) * dt;
    let inertia = world_inertia(state.rotation, body.inertia);
    let w = state.angular_velocity;
    let angular_velocity = w + inertia.inverse() * (torque - w.cross(inertia * w)) * dt;
    let spin = DQuat::from_xyzw(angular_velocity.x, angular_velocity.y, angular_velocity.z, 0.0) * state.rotation;
    let rotation = state.rotation + spin * (0.5 * dt);
    BodyState { position: state.position + velocity * dt, rotation: rotation.normalize(), velocity, angular_velocity }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The volume and moments against sums over a lattice of point masses filling each shape (to
    /// the lattice's resolution of the shapes' faces: a few per cent; a wrong formula is off by tens).
    #[test]
    fn inertia_is_the_shapes_own() {
        let shapes = [
            SolidShape::Box { half_size: DVec3::new(0.3, 0.2, 0.1) },
            SolidShape::Sphere { radius: 0.25 },
            SolidShape::Cylinder { radius: 0.2, half_height: 0.3 },
            SolidShape::Capsule { radius: 0.15, half_height: 0.2 },
        ];
        let n = 100;
        for shape in shapes {
            let r = shape.bounding_radius();
            let cell = 2.0 * r / n as f64;
            let (mut count, mut moments) = (0usize, DVec3::ZERO);
            for i in 0..n {
                for j in 0..n {
                    for k in 0..n {
                        let p = DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * cell - DVec3::splat(r);
                        if shape.distance(p).0 < 0.0 {
                            count += 1;
                            moments += DVec3::new(p.y * p.y + p.z * p.z, p.x * p.x + p.z * p.z, p.x * p.x + p.y * p.y);
                        }
                    }
                }
            }
            let volume = count as f64 * cell.powi(3);
            let expected = shape.volume().unwrap();
            assert!((volume - expected).abs() < 0.03 * expected, "{shape:?}: volume {volume} against {expected}");
            let lattice = moments / count as f64;
            let inertia = shape.inertia(1.0).unwrap();
            assert!((lattice - inertia).length() < 0.02 * inertia.length(), "{shape:?}: {lattice} against {inertia}");
        }
    }

    /// A free body spinning about a principal axis keeps spinning about it; a torque-free tumbling
    /// body keeps its angular momentum to first order in dt.
    #[test]
    fn a_free_body_keeps_its_angular_momentum() {
        let body = Body {
            mass: 2.0,
            inertia: DVec3::new(0.1, 0.2, 0.3),
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            friction: 0.0,
        };
        let mut state = BodyState {
            position: DVec3::ZERO,
            rotation: DQuat::IDENTITY,
            velocity: DVec3::X,
            angular_velocity: DVec3::new(0.3, 2.0, 0.1),
        };
        let momentum = |s: &BodyState| world_inertia(s.rotation, body.inertia) * s.angular_velocity;
        let start = momentum(&state);
        let dt = 1e-4;
        for _ in 0..1000 {
            state = integrate(&state, &body, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, dt);
        }
        assert!((momentum(&state) - start).length() < 1e-2 * start.length(), "{} against {start}", momentum(&state));
        assert!((state.position - DVec3::new(0.1, 0.0, 0.0)).length() < 1e-12);
        assert!((state.rotation.length() - 1.0).abs() < 1e-12);
    }
}
