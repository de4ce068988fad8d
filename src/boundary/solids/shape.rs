//! The solids' geometry: each shape as a signed distance function with its gradient, in the
//! solid's own frame, and the solid placed in the scene (position, rotation, which side the fluid
//! is on). The boundary model reads a solid only through `Solid::surface` at a point: the
//! distance d from its surface (positive in the fluid) and the unit normal n̂ there, pointing
//! into the fluid. shaders/boundary/solid_shapes.wgsl is the same functions in f32; the f64 CPU
//! reference, the spawn (which keeps particles out of solids) and the renderer's ray march
//! use these or those.
//!
//! Distances are exact Euclidean distances outside every shape, so the gradient is a unit vector
//! there and rounds convex edges and corners smoothly (an obstacle's fluid is outside). Inside,
//! a box's distance is to its nearest face: a container's corners keep their sharp normals.

use super::body::Body;
use super::mesh::MeshSdf;
use super::motion::{Kinematics, Motion};
use glam::{DQuat, DVec2, DVec3};
use std::sync::Arc;

/// A shape in its own frame, centred on the origin (a mesh: in its file's coordinates, scaled).
#[derive(Clone, Debug, PartialEq)]
pub enum SolidShape {
    /// A box of these half sizes along the frame's axes.
    Box {
        half_size: DVec3,
    },
    Sphere {
        radius: f64,
    },
    /// A circular cylinder along the frame's y axis, flat ends at ±half_height.
    Cylinder {
        radius: f64,
        half_height: f64,
    },
    /// The segment from −half_height to +half_height along y, inflated by `radius` (hemispherical ends).
    Capsule {
        radius: f64,
        half_height: f64,
    },
    /// The half-space y < 0.
    Plane,
    /// A closed triangle mesh, through its signed distance grid (mesh.rs).
    Mesh(Arc<MeshSdf>),
}

/// Ids of the shapes on the GPU (`SOLID_*` in solid_shapes.wgsl).
pub const SHAPE_BOX: u32 = 0;
pub const SHAPE_SPHERE: u32 = 1;
pub const SHAPE_CYLINDER: u32 = 2;
pub const SHAPE_CAPSULE: u32 = 3;
pub const SHAPE_PLANE: u32 = 4;
pub const SHAPE_MESH: u32 = 5;

/// The eight corners of the box [−half_size, half_size], corner k at the signs of k's bits x, y,
/// z (bit 0 for x: the order of the bodies pass's contact points, shaders/boundary/bodies.wgsl).
pub fn box_corners(half_size: DVec3) -> [DVec3; 8] {
    std::array::from_fn(|k| {
        (DVec3::new((k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64) * 2.0 - DVec3::ONE) * half_size
    })
}

/// 1 with the sign of `x`, +1 at 0 (so a gradient is never zero).
fn sign(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The 2D box [−e, e] in the (radial, axial) half-plane: distance and gradient. Cylinders use it.
fn box_2d(p: DVec2, e: DVec2) -> (f64, DVec2) {
    let q = p.abs() - e;
    if q.x > 0.0 || q.y > 0.0 {
        let o = q.max(DVec2::ZERO);
        let length = o.length();
        (length, o / length * DVec2::new(sign(p.x), sign(p.y)))
    } else if q.x > q.y {
        (q.x, DVec2::new(sign(p.x), 0.0))
    } else {
        (q.y, DVec2::new(0.0, sign(p.y)))
    }
}

impl SolidShape {
    /// Its `shape` key in a scene file.
    pub fn name(&self) -> &'static str {
        match self {
            SolidShape::Box { .. } => "box",
            SolidShape::Sphere { .. } => "sphere",
            SolidShape::Cylinder { .. } => "cylinder",
            SolidShape::Capsule { .. } => "capsule",
            SolidShape::Plane => "plane",
            SolidShape::Mesh(_) => "mesh",
        }
    }

    /// The signed distance from the surface at `p` (positive outside) and its gradient (unit,
    /// pointing outward).
    pub fn distance(&self, p: DVec3) -> (f64, DVec3) {
        match *self {
            SolidShape::Box { half_size } => {
                let q = p.abs() - half_size;
                if q.max_element() > 0.0 {
                    let o = q.max(DVec3::ZERO);
                    let length = o.length();
                    (length, o / length * DVec3::new(sign(p.x), sign(p.y), sign(p.z)))
                } else {
                    let axis = if q.x >= q.y && q.x >= q.z {
                        0
                    } else if q.y >= q.z {
                        1
                    } else {
                        2
                    };
                    let mut normal = DVec3::ZERO;
                    normal[axis] = sign(p[axis]);
                    (q[axis], normal)
                }
            }
            SolidShape::Sphere { radius } => {
                let length = p.length();
                let normal = if length > 0.0 { p / length } else { DVec3::Y };
                (length - radius, normal)
            }
            SolidShape::Cylinder { radius, half_height } => {
                let radial = DVec2::new(p.x, p.z);
                let rho = radial.length();
                let direction = if rho > 0.0 { radial / rho } else { DVec2::X };
                let (d, g) = box_2d(DVec2::new(rho, p.y), DVec2::new(radius, half_height));
                (d, DVec3::new(g.x * direction.x, g.y, g.x * direction.y))
            }
            SolidShape::Capsule { radius, half_height } => {
                let offset = p - DVec3::new(0.0, p.y.clamp(-half_height, half_height), 0.0);
                let length = offset.length();
                let normal = if length > 0.0 { offset / length } else { DVec3::X };
                (length - radius, normal)
            }
            SolidShape::Plane => (p.y, DVec3::Y),
            SolidShape::Mesh(ref mesh) => mesh.distance(p),
        }
    }

    /// The radius of a sphere about the origin holding the shape (infinite for a plane).
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            SolidShape::Box { half_size } => half_size.length(),
            SolidShape::Sphere { radius } => radius,
            SolidShape::Cylinder { radius, half_height } => radius.hypot(half_height),
            SolidShape::Capsule { radius, half_height } => radius + half_height,
            SolidShape::Plane => f64::INFINITY,
            SolidShape::Mesh(ref mesh) => mesh.radius,
        }
    }

    /// The GPU's id and size vector (box: half sizes; round shapes: radius, half height; a mesh:
    /// its grid's first point, and in w its spacing).
    pub fn gpu(&self) -> (u32, [f32; 4]) {
        match *self {
            SolidShape::Box { half_size } => (SHAPE_BOX, half_size.as_vec3().extend(0.0).to_array()),
            SolidShape::Sphere { radius } => (SHAPE_SPHERE, [radius as f32, 0.0, 0.0, 0.0]),
            SolidShape::Cylinder { radius, half_height } => {
                (SHAPE_CYLINDER, [radius as f32, half_height as f32, 0.0, 0.0])
            }
            SolidShape::Capsule { radius, half_height } => {
                (SHAPE_CAPSULE, [radius as f32, half_height as f32, 0.0, 0.0])
            }
            SolidShape::Plane => (SHAPE_PLANE, [0.0; 4]),
            SolidShape::Mesh(ref mesh) => (SHAPE_MESH, mesh.origin.as_vec3().extend(mesh.cell as f32).to_array()),
        }
    }
}

/// A solid of the scene (`[[solids]]`): a shape placed with a position and a rotation (its own
/// frame to the scene's), the fluid outside it (an obstacle) or inside it (a container).
#[derive(Clone, Debug, PartialEq)]
pub struct Solid {
    /// Its name in the loads' columns and the report.
    pub name: String,
    pub shape: SolidShape,
    pub position: DVec3,
    pub rotation: DQuat,
    /// The fluid is inside the shape (a container): the solid is everything outside it.
    pub contains_fluid: bool,
    /// Its script (`[solids.motion]`; at rest by default), from the pose above at t = 0.
    pub motion: Motion,
    /// How its points move at the pose it holds: zero for the scene's solid, set by `at`.
    pub kinematics: Kinematics,
    /// A dynamic body (`[solids.body]`): moved by the fluid's loads and gravity, not a script.
    pub body: Option<Body>,
}

/// A solid's surface seen from a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Distance from the surface, positive on the fluid's side.
    pub distance: f64,
    /// Unit normal of the surface nearest the point, into the fluid.
    pub normal: DVec3,
}

impl Solid {
    /// This solid where its script has it at time `t`, with its points' motion then: a snapshot,
    /// whose own script is empty (a solid at rest is returned as it is).
    pub fn at(&self, t: f64) -> Solid {
        if self.motion.is_static() {
            return self.clone();
        }
        let (position, rotation, kinematics) = self.motion.pose(self.position, self.rotation, t);
        Solid { position, rotation, kinematics, motion: Motion::default(), ..self.clone() }
    }

    /// The poses a scene's checks sample: at rest, the solid itself; moving, the solid at 33
    /// times evenly over [0, `until`] and at its keyframes' times within it.
    pub fn poses_until(&self, until: f64) -> Vec<Solid> {
        if self.motion.is_static() {
            return vec![self.clone()];
        }
        let even = (0..=32).map(|k| until * k as f64 / 32.0);
        let keys = self.motion.keyframes.iter().map(|k| k.time).filter(|&t| t <= until);
        even.chain(keys).map(|t| self.at(t)).collect()
    }

    /// The velocity of the solid's point at `x` (zero unless posed by `at` on a script).
    pub fn velocity_at(&self, x: DVec3) -> DVec3 {
        self.kinematics.velocity_at(x)
    }

    /// The surface as seen from `x` (scene coordinates).
    pub fn surface(&self, x: DVec3) -> Surface {
        let local = self.rotation.inverse() * (x - self.position);
        let (distance, gradient) = self.shape.distance(local);
        let normal = self.rotation * gradient;
        if self.contains_fluid {
            Surface { distance: -distance, normal: -normal }
        } else {
            Surface { distance, normal }
        }
    }

    /// Whether `x` is farther than `reach` from an obstacle's bounding sphere, so no point of the
    /// solid is within `reach` (never for a container or a plane).
    pub fn is_far_from(&self, x: DVec3, reach: f64) -> bool {
        !self.contains_fluid && (x - self.position).length() > self.shape.bounding_radius() + reach
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHAPES: [SolidShape; 5] = [
        SolidShape::Box { half_size: DVec3::new(0.3, 0.2, 0.1) },
        SolidShape::Sphere { radius: 0.25 },
        SolidShape::Cylinder { radius: 0.2, half_height: 0.3 },
        SolidShape::Capsule { radius: 0.15, half_height: 0.2 },
        SolidShape::Plane,
    ];

    fn points() -> impl Iterator<Item = DVec3> {
        (0..2000).map(|k| {
            let f = |a: f64| ((k as f64 * a).sin() * 43758.5453).fract();
            DVec3::new(f(12.9898), f(78.233), f(37.719)) * 0.8
        })
    }

    /// The gradient is the distance's numerical derivative, and a unit vector.
    #[test]
    fn the_normal_is_the_gradient_of_the_distance() {
        let e = 1e-6;
        for shape in SHAPES {
            for p in points() {
                let (d, n) = shape.distance(p);
                assert!((n.length() - 1.0).abs() < 1e-12, "{shape:?} at {p}: |n| = {}", n.length());
                let numeric = DVec3::new(
                    shape.distance(p + DVec3::X * e).0 - shape.distance(p - DVec3::X * e).0,
                    shape.distance(p + DVec3::Y * e).0 - shape.distance(p - DVec3::Y * e).0,
                    shape.distance(p + DVec3::Z * e).0 - shape.distance(p - DVec3::Z * e).0,
                ) / (2.0 * e);
                // Away from the inside's medial surfaces, where the nearest face switches.
                if (numeric.length() - 1.0).abs() < 1e-4 {
                    assert!((numeric - n).length() < 1e-4, "{shape:?} at {p} (d {d}): {n} against {numeric}");
                }
            }
        }
    }

    /// Outside, the distance is the distance to the nearest of many surface points.
    #[test]
    fn the_distance_outside_is_euclidean() {
        for shape in SHAPES.into_iter().filter(|s| *s != SolidShape::Plane) {
            // Surface points: project samples onto the surface along the gradient.
            let surface: Vec<DVec3> = points()
                .chain(points().map(|p| -p))
                .map(|p| {
                    let (d, n) = shape.distance(p);
                    p - d * n
                })
                .collect();
            for p in points().map(|p| p * 1.5) {
                let (d, _) = shape.distance(p);
                assert!(
                    shape.distance(p - d * shape.distance(p).1).0.abs() < 1e-9,
                    "{shape:?}: projection on the surface"
                );
                if d > 0.0 {
                    let nearest = surface.iter().map(|s| s.distance(p)).fold(f64::INFINITY, f64::min);
                    assert!(d <= nearest + 1e-9, "{shape:?} at {p}: {d} beyond a surface point at {nearest}");
                }
            }
        }
    }

    #[test]
    fn a_container_turns_the_distance_and_normal_around() {
        let rotation = DQuat::from_rotation_z(0.5);
        let mut solid = Solid {
            name: "a".into(),
            shape: SolidShape::Sphere { radius: 1.0 },
            position: DVec3::new(1.0, 2.0, 3.0),
            rotation,
            contains_fluid: false,
            motion: Motion::default(),
            kinematics: Kinematics::default(),
            body: None,
        };
        let outside = solid.surface(DVec3::new(1.0, 4.0, 3.0));
        assert!((outside.distance - 1.0).abs() < 1e-12 && (outside.normal - DVec3::Y).length() < 1e-12);
        solid.contains_fluid = true;
        let inside = solid.surface(DVec3::new(1.0, 2.5, 3.0));
        assert!((inside.distance - 0.5).abs() < 1e-12 && (inside.normal + DVec3::Y).length() < 1e-12);
        let plane = Solid {
            shape: SolidShape::Plane,
            rotation: DQuat::from_rotation_z(-0.5 * std::f64::consts::PI),
            contains_fluid: false,
            ..solid
        };
        // Its own +y (the fluid side) turned onto +x.
        let s = plane.surface(DVec3::new(3.0, 0.0, 0.0));
        assert!((s.distance - 2.0).abs() < 1e-12 && (s.normal - DVec3::X).length() < 1e-12, "{s:?}");
    }
}
