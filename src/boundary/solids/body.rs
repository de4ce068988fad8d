//! Dynamic rigid bodies (`[solids.body]`): solids the fluid pushes and that push back. Each step
//! the loads pass sums the fluid's force F and torque τ on each body on the GPU (the reaction of
//! the solids boundary's push and drag, shaders/measure/solid_loads.wgsl), and the bodies pass
//! (shaders/boundary/bodies.wgsl) integrates it, semi-implicitly as the particles are:
//!
//! ```text
//! a' = (F / M + g + β a) / (1 + β),           v' = v + dt a',   x' = x + dt v'
//! α' = (I⁻¹ (τ − ω × I ω) + β α) / (1 + β),   ω' = ω + dt α',   q' = normalize(q + (dt/2) (ω', 0) q)
//! ```
//!
//! with I = R I_body Rᵀ the inertia of the body's shape about its centre (its `position`, the
//! centre of mass of a uniform body) turned with it, and a, α the last step's accelerations. The β
//! terms are the coupling's relaxation, against the added-mass instability of an
//! explicit coupling: the loads of a step answer the body's motion of the step before, and part of
//! them is the fluid the body must push aside, F = F' − M_f a (M_f the fluid mass that moves with
//! it). Without them (β = 0) an error in a grows by M_f / M a step, so a body lighter than the
//! fluid it moves, or as heavy (a neutrally buoyant sphere's load swung every step between
//! −1.7 and +3.8 times its weight), is unstable. With them the body answers as if it had an added
//! mass M_a = β M on both sides, (M + M_a) a' = F + M g + M_a a: the growth is (M_a − M_f) / (M + M_a),
//! below one in size for any M_f < M + 2 M_a. β = ρ0 S h / M (`added_mass_ratio`), M_a the fluid
//! within one support radius of the surface S, the most the boundary's push reaches in one step.
//! At rest and at constant acceleration the β terms cancel. The body's velocity changes by
//! dt a' where the loads gave dt (F / M + g); the difference is summed as the velocity in transit
//! T' = T + dt (F / M + g − a') (= β dt a at a constant step), and fluid and body keep the momentum
//! P_fluid + M (v + T) together exactly (`BodyState::momentum`). The relaxation is of the rate, not
//! of the impulse: relaxing β dt a over the next step's dt would release it all as one huge
//! acceleration in a step shortened to land on a time, which the boundary's extrapolation
//! (g − a_wall) turns into a pressure spike (measured: 195 N on a sphere weighing 1.1 N).
//!
//! Under DFSPH and PBF the pressure loads are the exact reaction of the solver's pushes (DFSPH's
//! stiffness totals; the velocity PBF's projection gave each particle with the body's push,
//! shaders/measure/solid_loads.wgsl), and those push with velocity changes: in a step shortened to
//! land on a target time they are a whole step's impulse, or a share of it, given over a fraction
//! of its dt, a rate that the relaxation's a would carry into the next, whole step many times
//! over. Such a step moves the body with its last accelerations (a' = a, α' = α) and holds the
//! rest, H' = H + dt (F / M + g − a) (and the spin likewise); the next whole step adds H / dt to
//! its F / M + g. PBF projects before the time step, so the step of dt = 0 after a target is
//! reached has pushed too: it holds H' = H + span F_p / M (F_p the pressure load alone, a force
//! over the last step's dt, span; the viscous load acts over no time). The momentum M (v + T + H)
//! counts it.
//!
//! A particle that the correction after a step puts back out of a body (shaders/boundary/
//! solids_correct.wgsl) changes its momentum by m Δv; the body takes −m Δv at that point
//! (summed in integer atomics, shaders/boundary/body_impulses.wgsl), applied to its velocities
//! at the start of the next step. Between the two, `BodyState::impulse` holds it.
//!
//! Then the pass keeps the bodies in the domain and
//! apart: a box's corners, a capsule's or a cylinder's ends and a sphere's lowest point against
//! each wall plane (eight sweeps of sequential impulses), and two bodies' bounding spheres
//! against each other; an overlap is removed along its normal (the lighter body moving more), the
//! velocity into it reflected with the walls' restitution, and at a wall the sliding taken by
//! Coulomb friction (`friction` times the normal impulse at most). The new pose and velocities
//! move the body's boundary in the next step, as a scripted solid's script does. `integrate` is
//! the f64 twin of the pass's integration; the f64 reference's steps do not move bodies (a body
//! stands at its scene pose there).

use super::mesh::MeshFrame;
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
    /// The last step's accelerations a and α (before the contacts).
    pub acceleration: DVec3,
    pub angular_acceleration: DVec3,
    /// The velocity the coupling's relaxation holds in transit, T (the module's doc).
    pub transit: DVec3,
    /// The impulse (N s) and its moment about the centre (N m s) that the last step's particle
    /// collisions gave the body, which the next step applies first (the module's doc).
    pub impulse: DVec3,
    pub impulse_moment: DVec3,
    /// The velocity and spin that steps shortened to land on a time (and PBF's steps of dt = 0
    /// after a projection) held back of their loads (DFSPH, PBF: the module's doc), which the
    /// next whole step gives.
    pub held: DVec3,
    pub held_spin: DVec3,
}

impl BodyState {
    /// At rest at the origin, unturned.
    pub const REST: Self = Self {
        position: DVec3::ZERO,
        rotation: DQuat::IDENTITY,
        velocity: DVec3::ZERO,
        angular_velocity: DVec3::ZERO,
        acceleration: DVec3::ZERO,
        angular_acceleration: DVec3::ZERO,
        transit: DVec3::ZERO,
        impulse: DVec3::ZERO,
        impulse_moment: DVec3::ZERO,
        held: DVec3::ZERO,
        held_spin: DVec3::ZERO,
    };

    /// The momentum the body holds in the coupling, M (v + T + H) + J: with the relaxation's
    /// velocity in transit, the velocity held for the next whole step and the collisions' impulse
    /// not yet applied, what fluid and body together conserve (the module's doc).
    pub fn momentum(&self, mass: f64) -> DVec3 {
        mass * (self.velocity + self.transit + self.held) + self.impulse
    }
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
            SolidShape::Mesh(ref mesh) => Some(mesh.mass.volume),
            SolidShape::Plane => None,
        }
    }

    /// The shape's surface area (m²), for a shape a body may have.
    pub fn area(&self) -> Option<f64> {
        let pi = std::f64::consts::PI;
        match *self {
            SolidShape::Box { half_size: e } => Some(8.0 * (e.x * e.y + e.y * e.z + e.z * e.x)),
            SolidShape::Sphere { radius } => Some(4.0 * pi * radius * radius),
            SolidShape::Cylinder { radius, half_height } => Some(2.0 * pi * radius * (radius + 2.0 * half_height)),
            SolidShape::Capsule { radius, half_height } => Some(4.0 * pi * radius * (radius + half_height)),
            SolidShape::Mesh(ref mesh) => Some(mesh.mass.area),
            SolidShape::Plane => None,
        }
    }

    /// The principal moments of inertia of a uniform body of this shape and mass `mass` about its
    /// centre, in its own frame (axes as the shape's: a cylinder's and a capsule's along y; a
    /// mesh's when its grid is in its principal frame).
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
            // Only in its principal frame are a mesh's moments those along the shape's axes.
            SolidShape::Mesh(ref mesh) if mesh.frame == MeshFrame::Principal => {
                Some(mesh.mass.moments * (mass / mesh.mass.volume))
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

/// β = ρ0 S h / M: the coupling's added mass, the fluid within one support radius `h` of the
/// surface of `shape`, over the body's mass (the module's doc).
pub fn added_mass_ratio(shape: &SolidShape, body: &Body, rest_density: f64, h: f64) -> f64 {
    shape.area().map_or(0.0, |area| rest_density * area * h / body.mass)
}

/// The step a body is integrated over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyStep {
    pub dt: f64,
    /// Whether the step holds its loads for the next whole step (DFSPH's or PBF's step shortened
    /// to land on a time, PBF's step of dt = 0 after its projection: the module's doc).
    pub holds: bool,
    /// In a step of dt = 0 that holds: the span its loads are a force over (the last step's dt).
    pub span: f64,
}

impl BodyStep {
    /// A step that gives the body its loads.
    pub fn whole(dt: f64) -> Self {
        Self { dt, holds: false, span: 0.0 }
    }

    /// A step shortened to land on a time, under a solver that pushes with velocity changes.
    pub fn shortened(dt: f64) -> Self {
        Self { dt, holds: true, span: 0.0 }
    }

    /// PBF's step of dt = 0 whose projection pushed with loads that are a force over `span`.
    pub fn projected(span: f64) -> Self {
        Self { dt: 0.0, holds: true, span }
    }
}

/// One step of a body: the last step's collision impulse applied, then the fluid's force and
/// torque and gravity with the coupling's relaxation `added_mass_ratio` β, before the pass keeps
/// it in the domain (the pass's integration, in f64). A step of dt = 0 applies the impulse only,
/// and if it holds (PBF's, after a projection; then `force` and `torque` are the pressure load's
/// alone) it holds span (F / M, I⁻¹ τ); a step that holds moves the body with its last
/// accelerations and holds the rest of its loads, which the next whole step adds to its own.
pub fn integrate(
    state: &BodyState,
    body: &Body,
    added_mass_ratio: f64,
    force: DVec3,
    torque: DVec3,
    gravity: DVec3,
    step: BodyStep,
) -> BodyState {
    let dt = step.dt;
    let inertia = world_inertia(state.rotation, body.inertia);
    let state = &BodyState {
        velocity: state.velocity + state.impulse / body.mass,
        angular_velocity: state.angular_velocity + inertia.inverse() * state.impulse_moment,
        impulse: DVec3::ZERO,
        impulse_moment: DVec3::ZERO,
        ..*state
    };
    if dt <= 0.0 {
        if !step.holds {
            return *state;
        }
        return BodyState {
            held: state.held + force / body.mass * step.span,
            held_spin: state.held_spin + inertia.inverse() * torque * step.span,
            ..*state
        };
    }
    let beta = added_mass_ratio;
    let w = state.angular_velocity;
    let mut unrelaxed = force / body.mass + gravity;
    let mut turning = inertia.inverse() * (torque - w.cross(inertia * w));
    let (mut held, mut held_spin) = (state.held, state.held_spin);
    if !step.holds {
        unrelaxed += held / dt;
        turning += held_spin / dt;
        (held, held_spin) = (DVec3::ZERO, DVec3::ZERO);
    }
    let mut acceleration = (unrelaxed + beta * state.acceleration) / (1.0 + beta);
    let mut angular_acceleration = (turning + beta * state.angular_acceleration) / (1.0 + beta);
    let mut transit = state.transit;
    if step.holds {
        (acceleration, angular_acceleration) = (state.acceleration, state.angular_acceleration);
        held += (unrelaxed - acceleration) * dt;
        held_spin += (turning - angular_acceleration) * dt;
    } else {
        transit += (unrelaxed - acceleration) * dt;
    }
    let velocity = state.velocity + acceleration * dt;
    let angular_velocity = w + angular_acceleration * dt;
    let spin = DQuat::from_xyzw(angular_velocity.x, angular_velocity.y, angular_velocity.z, 0.0) * state.rotation;
    let rotation = state.rotation + spin * (0.5 * dt);
    BodyState {
        position: state.position + velocity * dt,
        rotation: rotation.normalize(),
        velocity,
        angular_velocity,
        acceleration,
        angular_acceleration,
        transit,
        impulse: DVec3::ZERO,
        impulse_moment: DVec3::ZERO,
        held,
        held_spin,
    }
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

    fn ball(mass: f64) -> Body {
        Body { mass, inertia: DVec3::splat(0.1), velocity: DVec3::ZERO, angular_velocity: DVec3::ZERO, friction: 0.0 }
    }

    /// An explicit coupling's model: a body in fluid whose load answers the body's acceleration of
    /// the step before, F = F0 − M_f a (M_f = 2 M: a body lighter than the fluid it moves). Plain
    /// integration (β = 0) doubles an error in a each step; with β = 1.5 (M + 2 M_a = 4 M > M_f)
    /// the body settles on the right answer a = (F0 + M g) / (M + M_f), which β does not change.
    #[test]
    fn the_relaxation_stabilises_a_light_body_and_keeps_its_answer() {
        let (mass, fluid_mass, dt) = (1.0, 2.0, 1e-3);
        let (gravity, lift) = (DVec3::new(0.0, -9.81, 0.0), DVec3::new(0.0, 12.0, 0.0));
        let exact = (lift + mass * gravity) / (mass + fluid_mass);
        let run = |beta: f64| {
            let mut state = BodyState::REST;
            for _ in 0..60 {
                let force = lift - fluid_mass * state.acceleration;
                state = integrate(&state, &ball(mass), beta, force, DVec3::ZERO, gravity, BodyStep::whole(dt));
            }
            state.acceleration
        };
        let plain = run(0.0);
        assert!((plain - exact).length() > 1e6 * exact.length(), "plain coupling grew only to {plain}");
        let relaxed = run(1.5);
        assert!((relaxed - exact).length() < 1e-9 * exact.length(), "{relaxed} against {exact}");
    }

    /// Whatever the loads and the steps, what the fluid gives (−Σ dt F) and the body's momentum
    /// with the velocity in transit, the velocity held and a pending collision impulse add up to
    /// what they started with.
    #[test]
    fn fluid_and_relaxed_body_keep_their_momentum() {
        let body = ball(0.7);
        let beta = 2.3;
        // A collision's impulse pending from the step before, too.
        let mut state =
            BodyState { velocity: DVec3::new(0.2, 0.1, 0.0), impulse: DVec3::new(0.01, 0.0, -0.02), ..BodyState::REST };
        let start = state.momentum(body.mass);
        let mut fluid = DVec3::ZERO;
        for k in 0..200 {
            let t = k as f64;
            let force = DVec3::new(t.sin(), (0.3 * t).cos(), 0.1 * t.sin() * t.cos());
            let dt = 1e-3 * (1.0 + 0.5 * (0.7 * t).sin());
            // Every seventh step is one shortened to land on a time, with a solve's impulse-like
            // load, and every eleventh one of PBF's of dt = 0 after a projection.
            let step = if k % 7 == 3 {
                BodyStep::shortened(0.03 * dt)
            } else if k % 11 == 5 {
                BodyStep::projected(dt)
            } else {
                BodyStep::whole(dt)
            };
            let force = if step.holds { 20.0 * force } else { force };
            fluid -= step.dt.max(step.span) * force;
            state = integrate(&state, &body, beta, force, DVec3::ZERO, DVec3::ZERO, step);
        }
        let total = fluid + state.momentum(body.mass);
        assert!((total - start).length() < 1e-14, "{total} against {start}");
        assert!((state.velocity * body.mass - start).length() > 1e-3, "the loads moved the body");
    }

    #[test]
    fn areas_are_the_shapes_own() {
        let pi = std::f64::consts::PI;
        let area = |shape: SolidShape| shape.area().unwrap();
        assert!((area(SolidShape::Box { half_size: DVec3::new(1.0, 2.0, 3.0) }) - 88.0).abs() < 1e-12);
        assert!((area(SolidShape::Sphere { radius: 2.0 }) - 16.0 * pi).abs() < 1e-12);
        // r = 1, height 4: the side 8 pi and two discs.
        assert!((area(SolidShape::Cylinder { radius: 1.0, half_height: 2.0 }) - 10.0 * pi).abs() < 1e-12);
        // r = 1, height 4: the side 8 pi and a sphere.
        assert!((area(SolidShape::Capsule { radius: 1.0, half_height: 2.0 }) - 12.0 * pi).abs() < 1e-12);
        let body = ball(2.0);
        let sphere = SolidShape::Sphere { radius: 0.1 };
        let ratio = added_mass_ratio(&sphere, &body, 1000.0, 0.02);
        assert!((ratio - 1000.0 * 0.04 * pi * 0.02 / 2.0).abs() < 1e-12);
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
        let mut state =
            BodyState { velocity: DVec3::X, angular_velocity: DVec3::new(0.3, 2.0, 0.1), ..BodyState::REST };
        let momentum = |s: &BodyState| world_inertia(s.rotation, body.inertia) * s.angular_velocity;
        let start = momentum(&state);
        let dt = 1e-4;
        for _ in 0..1000 {
            state = integrate(&state, &body, 0.0, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, BodyStep::whole(dt));
        }
        assert!((momentum(&state) - start).length() < 1e-2 * start.length(), "{} against {start}", momentum(&state));
        assert!((state.position - DVec3::new(0.1, 0.0, 0.0)).length() < 1e-12);
        assert!((state.rotation.length() - 1.0).abs() < 1e-12);
    }
}
