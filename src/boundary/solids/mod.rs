//! The solids boundary model: the scene's obstacles and containers (`[[solids]]`: box, sphere,
//! cylinder, capsule, plane; `shape.rs`), behind the same seam as the box walls and with their
//! physics. A particle sees each solid as the plane wall tangent to the solid's surface point
//! nearest it: at distance d along the normal n̂ (into the fluid) it gets the box walls' mirrored
//! lattice from the shared wall table (src/boundary/box_walls.rs `WallTable`):
//! - density:   coverage Φ(d); over the solids 1 − Π_s (1 − Φ_s), so ρ = S / (1 − that);
//! - pressure:  a_i += ((p_i + p̄_i) / ρ_i) Γ(d) n̂ − (g · n̂) Π(d) n̂ − Σ(d) (g − (g · n̂) n̂), the
//!   mirrored particles at ρ_i with the fluid's Shepard pressure p̄_i extrapolated hydrostatically
//!   into the solid (Adami, Hu & Adams 2012), each solid's terms scaled by the other solids'
//!   (1 − Φ) (the product rule, as the box walls combine their axes);
//! - no-slip:   a_i −= (μ / ρ_i) Λ(d) v_i with the scene's `domain.no_slip`;
//! - leakage:   after integration a particle inside a solid is put back where its step entered it
//!   (bisection along the step, so a wall thinner than the kernel is never crossed), or out along
//!   the normal if it started inside, its inward velocity reflected with the walls' restitution
//!   and its tangential velocity reduced by their friction (shaders/boundary/solids_correct.wgsl).
//!
//! The tangent plane is exact on flat faces and, for a curved face of radius R, good to O(h/R).
//! A sphere has a table of its own (curved.rs): the plane's, each term scaled by the ratio of its
//! continuum integral over the ball to that over the half space, which takes a submerged sphere's
//! load on a rest lattice from 5-27 % over its Archimedes weight (R = 4 h to h) to within 2 %.
//! At an obstacle's convex edge or corner the solid fills less of the kernel than the tangent
//! plane does, so Φ is overstated there (at worst the plane's Φ at the edge's distance against a
//! quarter or an eighth of it); the fluid stands a little off sharp edges. This is what the
//! box-shaped obstacles of the report measure.
//!
//! The loads on each solid (force and torque, shaders/measure/solid_loads.wgsl) are the reaction
//! of the push's normal part and of the drag: F_s = −Σ_i m ((a_i^s · n̂) n̂ + drag_i^s), applied at
//! the surface point x_i − d n̂ for the torque. The push's tangential part (the extrapolation's
//! lateral moment) is the mirrored fluid's pressure gradient along the face, not a load: a
//! frictionless face takes none.

pub mod body;
pub mod curved;
pub mod mesh;
pub mod motion;
pub mod shape;

pub use body::{Body, BodyState};
pub use mesh::{MeshFrame, MeshSdf, MESH_CONTACTS};
pub use motion::{Keyframe, Kinematics, Motion, MAX_KEYFRAMES};
pub use shape::{box_corners, Solid, SolidShape, Surface};

use super::{BoundaryModel, BoundaryTable, DomainBoundary, Hook, HookSite, WallTable};
use crate::gpu::binding::{BufferKind, DataLayout};
use crate::gpu::shader::Flags;
use crate::kernel::KernelKind;
use bytemuck::{Pod, Zeroable};
use glam::DVec3;

/// Most `[[solids]]` a scene may have: the GPU uniform block has room for this many.
pub const MAX_SOLIDS: usize = 8;

/// The bodies' state buffer: written by the step, so a checkpoint holds it.
pub const BODY_STATE: &str = "body_state";
/// The impulses the particles' corrections give the bodies, applied in the next step
/// (shaders/boundary/body_impulses.wgsl): a checkpoint holds them too.
pub const BODY_IMPULSES: &str = "body_impulses";
/// The fixed-point unit of `BODY_IMPULSES`, per particle mass (m/s).
pub const BODY_IMPULSE_RESOLUTION: f64 = 1e-5;
/// Counts per body in `BODY_IMPULSES`: the impulse and its moment.
pub const BODY_IMPULSE_COUNTS: usize = 6;

/// The WGSL every solids site needs: the meshes' grids (under SOLID_MESHES), the shapes, the
/// scripts (under MOVING_SOLIDS) and the parameter block.
pub const SHAPE_MODULES: &[&str] = &[
    "boundary/solid_mesh",
    "boundary/solid_shapes",
    "boundary/solid_motion",
    "boundary/bodies_state",
    "boundary/solids_params",
];

/// The WGSL of the solids' terms, composed after `SHAPE_MODULES`: the wall tables (the curved
/// faces' under CURVED_SOLIDS) and the terms.
pub const TERMS_MODULES: &[&str] = &["boundary/wall_table", "boundary/solid_curved_table", "boundary/solids"];

/// Host mirror of `Solid` in shaders/boundary/solid_shapes.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SolidGpu {
    pub position: [f32; 4],
    /// Unit quaternion (x, y, z, w): the solid's frame to the scene's.
    pub rotation: [f32; 4],
    pub size: [f32; 4],
    pub shape: u32,
    pub contains_fluid: u32,
    /// 1 + the index of its curved face's table in `solid_curved_table` (`SolidWalls`), 0 for
    /// the plane's.
    pub curved_table: u32,
    pub _pad: u32,
    /// A mesh's grid: points per axis, and its first value's index in `solid_mesh_sdf`.
    pub grid: [u32; 4],
}

impl SolidGpu {
    /// `solid` on the GPU, a mesh's grid starting at `offset` in the scene's `solid_mesh_sdf`.
    pub fn new(solid: &Solid, offset: u32) -> Self {
        let (shape, size) = solid.shape.gpu();
        let p = solid.position.as_vec3();
        let grid = match &solid.shape {
            SolidShape::Mesh(mesh) => [mesh.dims[0], mesh.dims[1], mesh.dims[2], offset],
            _ => [0; 4],
        };
        Self {
            position: [p.x, p.y, p.z, 0.0],
            rotation: solid.rotation.as_quat().to_array(),
            size,
            shape,
            contains_fluid: solid.contains_fluid as u32,
            curved_table: 0,
            _pad: 0,
            grid,
        }
    }

    /// Every solid of `solids` on the GPU, and the concatenated mesh grids they index.
    pub fn all(solids: &[Solid]) -> (Vec<SolidGpu>, Vec<f32>) {
        let mut grids: Vec<f32> = Vec::new();
        let gpu = solids
            .iter()
            .map(|solid| {
                let gpu = SolidGpu::new(solid, grids.len() as u32);
                if let SolidShape::Mesh(mesh) = &solid.shape {
                    grids.extend_from_slice(&mesh.values);
                }
                gpu
            })
            .collect();
        (gpu, grids)
    }
}

/// Host mirror of `SolidsParams` in shaders/boundary/solids_params.wgsl (the `solids` uniform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SolidsParams {
    pub count: u32,
    pub restitution: f32,
    pub friction: f32,
    pub gradient_calibration: f32,
    pub solids: [SolidGpu; MAX_SOLIDS],
}

impl SolidsParams {
    /// The block of `domain`'s solids, `gpu` being them as `SolidGpu::all` gives them.
    pub fn new(domain: &DomainBoundary, gpu: &[SolidGpu]) -> Self {
        let mut solids = [SolidGpu::default(); MAX_SOLIDS];
        for (slot, solid) in solids.iter_mut().zip(gpu) {
            *slot = *solid;
        }
        Self {
            count: domain.solids.len().min(MAX_SOLIDS) as u32,
            restitution: domain.restitution as f32,
            friction: domain.friction as f32,
            gradient_calibration: domain.gradient_calibration as f32,
            solids,
        }
    }
}

/// Host mirror of `SolidMotion` in shaders/boundary/solid_motion.wgsl: one solid's script.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SolidMotionGpu {
    /// xyz: constant velocity; w: constant angular speed.
    pub velocity: [f32; 4],
    /// xyz: the sinusoid's amplitude; w: its angle amplitude.
    pub amplitude: [f32; 4],
    /// xyz: the rotation axis; w: the sinusoid's angular frequency.
    pub axis: [f32; 4],
    /// xyz: the pivot's offset; w: the sinusoid's phase.
    pub pivot: [f32; 4],
    pub first_keyframe: u32,
    pub keyframe_count: u32,
    pub _pad: [u32; 2],
}

/// Host mirror of `Keyframe` in shaders/boundary/solid_motion.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct KeyframeGpu {
    /// xyz: offset; w: time.
    pub offset_time: [f32; 4],
    /// x: angle.
    pub angle: [f32; 4],
}

/// Host mirror of `SolidMotions` in shaders/boundary/solid_motion.wgsl (the `solid_motion`
/// uniform, in scenes whose solids move).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SolidMotions {
    pub motions: [SolidMotionGpu; MAX_SOLIDS],
    pub keyframes: [KeyframeGpu; MAX_KEYFRAMES],
}

/// Whether any of `solids` moves, by a script or as a body (the flag MOVING_SOLIDS).
pub fn any_moving(solids: &[Solid]) -> bool {
    solids.iter().any(|s| !s.motion.is_static() || s.body.is_some())
}

/// Whether any of `solids` is a dynamic body (the flag DYNAMIC_BODIES).
pub fn any_body(solids: &[Solid]) -> bool {
    solids.iter().any(|s| s.body.is_some())
}

impl SolidMotions {
    /// The scripts of `solids`, their keyframes one after another (a body's, or a resting solid's,
    /// all zero); `None` when none moves.
    pub fn new(solids: &[Solid]) -> Option<Self> {
        if !any_moving(solids) {
            return None;
        }
        let mut block: SolidMotions = Zeroable::zeroed();
        let mut next_keyframe = 0;
        for (slot, solid) in block.motions.iter_mut().zip(solids) {
            let m = &solid.motion;
            let four = |v: DVec3, w: f64| [v.x as f32, v.y as f32, v.z as f32, w as f32];
            *slot = SolidMotionGpu {
                velocity: four(m.velocity, m.angular_speed),
                amplitude: four(m.amplitude, m.angle_amplitude),
                axis: four(m.axis, m.frequency),
                pivot: four(m.pivot, m.phase),
                first_keyframe: next_keyframe as u32,
                keyframe_count: m.keyframes.len() as u32,
                _pad: [0; 2],
            };
            for key in &m.keyframes {
                block.keyframes[next_keyframe] =
                    KeyframeGpu { offset_time: four(key.offset, key.time), angle: [key.angle as f32, 0.0, 0.0, 0.0] };
                next_keyframe += 1;
            }
        }
        Some(block)
    }
}

/// Host mirror of `BodyParams` in shaders/boundary/bodies_state.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BodyParamsGpu {
    /// xyz: 1 / the principal moments; w: 1 / the mass.
    pub inverse_inertia: [f32; 4],
    /// x: the reach from the centre; y: 1 for a body; z: its contacts' Coulomb friction.
    pub reach: [f32; 4],
}

/// Host mirror of `Bodies` in shaders/boundary/bodies_state.wgsl (the `body_params` uniform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct BodiesGpu {
    pub bodies: [BodyParamsGpu; MAX_SOLIDS],
    /// x: the unit of `BODY_IMPULSES` (N s).
    pub impulse_unit: [f32; 4],
}

/// Host mirror of `BodyState` in shaders/boundary/bodies_state.wgsl (`body_state`, one per solid).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BodyStateGpu {
    pub position: [f32; 4],
    pub rotation: [f32; 4],
    pub velocity: [f32; 4],
    pub angular_velocity: [f32; 4],
    pub previous_position: [f32; 4],
    pub previous_rotation: [f32; 4],
    pub acceleration: [f32; 4],
    pub angular_acceleration: [f32; 4],
    pub transit: [f32; 4],
    pub held: [f32; 4],
    pub held_spin: [f32; 4],
}

impl BodyStateGpu {
    /// A body at its scene pose with its initial velocities (and anything else at rest there).
    pub fn initial(solid: &Solid) -> Self {
        let position = solid.position.as_vec3().extend(0.0).to_array();
        let rotation = solid.rotation.as_quat().to_array();
        let (velocity, angular_velocity) =
            solid.body.map_or((DVec3::ZERO, DVec3::ZERO), |b| (b.velocity, b.angular_velocity));
        Self {
            position,
            rotation,
            velocity: velocity.as_vec3().extend(0.0).to_array(),
            angular_velocity: angular_velocity.as_vec3().extend(0.0).to_array(),
            previous_position: position,
            previous_rotation: rotation,
            ..Self::default()
        }
    }

    pub fn state(&self) -> BodyState {
        let v = |a: [f32; 4]| DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64);
        let r = self.rotation.map(|c| c as f64);
        BodyState {
            position: v(self.position),
            rotation: glam::DQuat::from_xyzw(r[0], r[1], r[2], r[3]),
            velocity: v(self.velocity),
            angular_velocity: v(self.angular_velocity),
            acceleration: v(self.acceleration),
            angular_acceleration: v(self.angular_acceleration),
            transit: v(self.transit),
            impulse: DVec3::ZERO,
            impulse_moment: DVec3::ZERO,
            held: v(self.held),
            held_spin: v(self.held_spin),
        }
    }
}

/// The bodies' constants and initial states of the domain's solids; `None` without a body.
fn bodies_gpu(domain: &DomainBoundary) -> Option<(BodiesGpu, Vec<BodyStateGpu>)> {
    let solids = &domain.solids;
    if !any_body(solids) {
        return None;
    }
    let unit = (domain.particle_mass * BODY_IMPULSE_RESOLUTION) as f32;
    let mut params = BodiesGpu { bodies: [BodyParamsGpu::default(); MAX_SOLIDS], impulse_unit: [unit, 0.0, 0.0, 0.0] };
    let mut states = vec![BodyStateGpu::default(); MAX_SOLIDS];
    for (k, solid) in solids.iter().enumerate().take(MAX_SOLIDS) {
        states[k] = BodyStateGpu::initial(solid);
        if let Some(body) = solid.body {
            let inverse = body.inertia.recip().as_vec3();
            params.bodies[k] = BodyParamsGpu {
                inverse_inertia: [inverse.x, inverse.y, inverse.z, (1.0 / body.mass) as f32],
                reach: [
                    solid.shape.bounding_radius() as f32,
                    1.0,
                    body.friction as f32,
                    body::added_mass_ratio(&solid.shape, &body, domain.rest_density, domain.h) as f32,
                ],
            };
        }
    }
    Some((params, states))
}

/// The model, present when the scene has solids.
pub struct Solids {
    walls: SolidWalls,
    params: SolidsParams,
    no_slip: bool,
    /// The meshes' distance grids, concatenated (empty without meshes).
    mesh_grids: Vec<f32>,
    /// The scripts, when a solid moves.
    motions: Option<SolidMotions>,
    /// The bodies' constants and initial states, when a solid is a body.
    bodies: Option<(BodiesGpu, Vec<BodyStateGpu>)>,
    /// The mesh bodies' support vertices, `MESH_CONTACTS` slots per solid (w = 1 where used),
    /// when the scene has bodies and meshes.
    mesh_contacts: Option<Vec<[f32; 4]>>,
}

/// `body_mesh_contacts` (shaders/boundary/bodies.wgsl): each mesh body's support vertices in its
/// frame, `MESH_CONTACTS` slots per solid.
fn mesh_contacts_gpu(solids: &[Solid]) -> Vec<[f32; 4]> {
    let mut slots = vec![[0.0; 4]; MAX_SOLIDS * MESH_CONTACTS];
    for (k, solid) in solids.iter().enumerate().take(MAX_SOLIDS) {
        if let (SolidShape::Mesh(mesh), Some(_)) = (&solid.shape, solid.body) {
            for (slot, point) in slots[k * MESH_CONTACTS..].iter_mut().zip(&mesh.contacts) {
                *slot = point.as_vec3().extend(1.0).to_array();
            }
        }
    }
    slots
}

impl Solids {
    pub fn new(domain: &DomainBoundary) -> Self {
        let (mut gpu, mesh_grids) = SolidGpu::all(&domain.solids);
        let walls = SolidWalls::new(domain.kernel, domain.h, domain.spacing, &domain.solids);
        walls.number_tables(&mut gpu);
        Self {
            params: SolidsParams::new(domain, &gpu),
            walls,
            no_slip: domain.no_slip,
            motions: SolidMotions::new(&domain.solids),
            bodies: bodies_gpu(domain),
            mesh_contacts: (any_body(&domain.solids) && !mesh_grids.is_empty())
                .then(|| mesh_contacts_gpu(&domain.solids)),
            mesh_grids,
        }
    }
}

impl BoundaryModel for Solids {
    fn name(&self) -> &'static str {
        "solids"
    }

    fn hooks(&self) -> Vec<Hook> {
        let mut hooks = super::mirrored_fluid_hooks(self.no_slip);
        if self.motions.is_some() {
            hooks.push(Hook::Flux);
        }
        hooks
    }

    fn modules(&self, site: HookSite) -> Vec<&'static str> {
        let terms = [SHAPE_MODULES, TERMS_MODULES].concat();
        match site {
            HookSite::Density => terms,
            HookSite::Forces if self.no_slip => [&terms[..], &["boundary/solids_drag"]].concat(),
            HookSite::Forces => terms,
            HookSite::Integrate => [SHAPE_MODULES, &["boundary/body_impulses", "boundary/solids_correct"]].concat(),
        }
    }

    fn flags(&self, flags: &mut Flags) {
        flags.set("SOLID_MESHES", !self.mesh_grids.is_empty());
        flags.set("MOVING_SOLIDS", self.motions.is_some());
        flags.set("DYNAMIC_BODIES", self.bodies.is_some());
        flags.set("CURVED_SOLIDS", self.walls.any_curved());
    }

    fn tables(&self) -> Vec<BoundaryTable> {
        let mut tables = vec![
            self.walls.plane.boundary_table(),
            BoundaryTable {
                name: "solids",
                kind: BufferKind::Uniform,
                layout: DataLayout::Value { size: std::mem::size_of::<SolidsParams>() as u32 },
                contents: bytemuck::bytes_of(&self.params).to_vec(),
            },
        ];
        if self.walls.any_curved() {
            tables.push(self.walls.curved_table());
        }
        if !self.mesh_grids.is_empty() {
            tables.push(BoundaryTable {
                name: "solid_mesh_sdf",
                kind: BufferKind::Storage,
                layout: DataLayout::Array { stride: 4 },
                contents: bytemuck::cast_slice(&self.mesh_grids).to_vec(),
            });
        }
        if let Some(motions) = &self.motions {
            tables.push(BoundaryTable {
                name: "solid_motion",
                kind: BufferKind::Uniform,
                layout: DataLayout::Value { size: std::mem::size_of::<SolidMotions>() as u32 },
                contents: bytemuck::bytes_of(motions).to_vec(),
            });
        }
        if let Some((params, states)) = &self.bodies {
            tables.push(BoundaryTable {
                name: "body_params",
                kind: BufferKind::Uniform,
                layout: DataLayout::Value { size: std::mem::size_of::<BodiesGpu>() as u32 },
                contents: bytemuck::bytes_of(params).to_vec(),
            });
            tables.push(BoundaryTable {
                name: BODY_STATE,
                kind: BufferKind::Storage,
                layout: DataLayout::Array { stride: std::mem::size_of::<BodyStateGpu>() as u32 },
                contents: bytemuck::cast_slice(states).to_vec(),
            });
            tables.push(BoundaryTable {
                name: BODY_IMPULSES,
                kind: BufferKind::Storage,
                layout: DataLayout::Array { stride: 4 },
                contents: vec![0; 4 * BODY_IMPULSE_COUNTS * MAX_SOLIDS],
            });
        }
        if let Some(contacts) = &self.mesh_contacts {
            tables.push(BoundaryTable {
                name: "body_mesh_contacts",
                kind: BufferKind::Storage,
                layout: DataLayout::Array { stride: 16 },
                contents: bytemuck::cast_slice(contacts).to_vec(),
            });
        }
        tables
    }
}

/// What one solid, or all of them, add at a point (the f64 twin of `SolidTerms` in solids.wgsl).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolidTerms {
    /// Fraction of the kernel's lattice sum inside the solid(s).
    pub missing: f64,
    /// Γ n̂ (1/m, into the fluid).
    pub push: DVec3,
    /// Λ (1/m²), the no-slip drag weight.
    pub drag: f64,
    /// The hydrostatic extrapolation's acceleration under the scene's gravity (less a moving
    /// wall's acceleration).
    pub hydrostatic: DVec3,
    /// Λ u, the drag weight times the wall's velocity (zero at rest).
    pub dragged: DVec3,
    /// Γ n̂ · u, the push times the wall's velocity (zero at rest).
    pub flux: f64,
}

impl SolidTerms {
    /// The pressure push on a particle of pressure p and density ρ, the fluid's Shepard pressure
    /// at it being p_wall.
    pub fn push_acceleration(&self, p: f64, p_wall: f64, rho: f64) -> DVec3 {
        self.push * ((p + p_wall) / rho) + self.hydrostatic
    }

    /// These terms scaled by `left`, what other solids leave of the kernel.
    pub fn scaled(&self, left: f64) -> Self {
        Self {
            missing: self.missing,
            push: self.push * left,
            drag: self.drag * left,
            hydrostatic: self.hydrostatic * left,
            dragged: self.dragged * left,
            flux: self.flux * left,
        }
    }
}

impl WallTable {
    /// One solid's terms at `x`, alone, as solids.wgsl computes them: `solid` posed where the
    /// step sees it (`Solid::at`), its wall moving with its points' velocity there.
    pub fn solid_terms(&self, solid: &Solid, x: DVec3, h: f64, g: DVec3) -> SolidTerms {
        let surface = solid.surface(x);
        let [phi, gamma, lambda, lift, shear] = self.sample(surface.distance, h);
        let n = surface.normal;
        let wall = x - n * surface.distance;
        let g = g - solid.kinematics.acceleration_at(wall);
        let u = solid.velocity_at(wall);
        let g_normal = g.dot(n);
        let (push, drag) = (n * (gamma / h), lambda / (h * h));
        SolidTerms {
            missing: phi,
            push,
            drag,
            hydrostatic: -n * (g_normal * lift) - (g - n * g_normal) * shear,
            dragged: u * drag,
            flux: push.dot(u),
        }
    }
}

/// The wall tables the solids read, the f64 twin of `wall_table` and `solid_curved_table`: the
/// plane's, for the faces the tangent plane holds, and a sphere's own, for its curved face
/// (curved.rs says how it is made and what it corrects).
#[derive(Clone, Debug, PartialEq)]
pub struct SolidWalls {
    pub plane: WallTable,
    /// The curved faces' tables, one per distinct sphere (a radius and a side).
    pub curved: Vec<WallTable>,
    /// Per solid, the index in `curved` of its face's table, where it has one (a sphere).
    pub curved_of: Vec<Option<usize>>,
}

impl SolidWalls {
    pub fn new(kind: KernelKind, h: f64, spacing: f64, solids: &[Solid]) -> Self {
        let sphere = |solid: &Solid| match solid.shape {
            SolidShape::Sphere { radius } => Some((radius, solid.contains_fluid)),
            _ => None,
        };
        // One table per distinct sphere, shared by the solids that are that sphere.
        let mut distinct: Vec<(f64, bool)> = Vec::new();
        for key in solids.iter().filter_map(sphere) {
            if !distinct.contains(&key) {
                distinct.push(key);
            }
        }
        let plane = WallTable::new(kind, h, spacing);
        let curved = curved::sphere_tables(kind, h, spacing, &plane, &distinct);
        let curved_of =
            solids.iter().map(|solid| sphere(solid).and_then(|key| distinct.iter().position(|d| *d == key))).collect();
        Self { plane, curved, curved_of }
    }

    /// Whether any solid has a curved face's table (the CURVED_SOLIDS flag).
    pub fn any_curved(&self) -> bool {
        !self.curved.is_empty()
    }

    /// Solid k's table.
    pub fn table(&self, k: usize) -> &WallTable {
        self.curved_of.get(k).copied().flatten().map_or(&self.plane, |t| &self.curved[t])
    }

    /// The solids' `curved_table` numbers: 1 + their table's place in `curved_table`, 0 for the
    /// plane's.
    fn number_tables(&self, gpu: &mut [SolidGpu]) {
        for (solid, table) in gpu.iter_mut().zip(&self.curved_of) {
            solid.curved_table = table.map_or(0, |t| 1 + t as u32);
        }
    }

    /// `solid_curved_table` (boundary/solid_curved_table.wgsl): the distinct curved faces' tables,
    /// one after another; equal spheres share theirs.
    fn curved_table(&self) -> BoundaryTable {
        let samples: Vec<[f32; 8]> = self.curved.iter().flat_map(|t| t.samples.iter().copied()).collect();
        BoundaryTable {
            name: "solid_curved_table",
            kind: BufferKind::Storage,
            layout: DataLayout::Array { stride: 32 },
            contents: bytemuck::cast_slice(&samples).to_vec(),
        }
    }

    /// Every solid's terms at `x` by the product rule; and each solid's own share of the push and
    /// drag (scaled by the others' 1 − Φ), which is what the loads sum.
    pub fn solids_terms(&self, solids: &[Solid], x: DVec3, h: f64, g: DVec3) -> (SolidTerms, Vec<SolidTerms>) {
        let alone: Vec<SolidTerms> =
            solids.iter().enumerate().map(|(k, s)| self.table(k).solid_terms(s, x, h, g)).collect();
        let left: f64 = alone.iter().map(|t| 1.0 - t.missing).product();
        let shares: Vec<SolidTerms> = alone
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let others: f64 =
                    alone.iter().enumerate().filter(|(l, _)| *l != k).map(|(_, o)| 1.0 - o.missing).product();
                t.scaled(others)
            })
            .collect();
        let mut total = SolidTerms { missing: 1.0 - left, ..SolidTerms::default() };
        for share in &shares {
            total.push += share.push;
            total.drag += share.drag;
            total.hydrostatic += share.hydrostatic;
            total.dragged += share.dragged;
            total.flux += share.flux;
        }
        (total, shares)
    }
}

/// The force and torque the fluid exerts on one solid.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolidLoad {
    /// From the pressure push (N).
    pub pressure_force: DVec3,
    /// From the no-slip drag (N).
    pub viscous_force: DVec3,
    /// Of both about the solid's position (N m).
    pub torque: DVec3,
}

impl SolidLoad {
    pub fn force(&self) -> DVec3 {
        self.pressure_force + self.viscous_force
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;
    use glam::DQuat;

    fn plane(position: DVec3, normal: DVec3) -> Solid {
        Solid {
            name: "floor".into(),
            shape: SolidShape::Plane,
            position,
            rotation: DQuat::from_rotation_arc(DVec3::Y, normal),
            contains_fluid: false,
            motion: Default::default(),
            kinematics: Default::default(),
            body: None,
        }
    }

    #[test]
    fn the_scripts_match_the_wgsl() {
        use crate::gpu::binding::{assert_layout_with, host_layout};
        let mut flags = Flags::new();
        flags.set("SOLID_MESHES", false).set("MOVING_SOLIDS", true).set("DYNAMIC_BODIES", false);
        let modules = ["boundary/solid_shapes", "boundary/solid_motion"];
        let motion = host_layout!(SolidMotionGpu { velocity, amplitude, axis, pivot, first_keyframe, keyframe_count });
        assert_layout_with(&modules, &flags, "SolidMotion", motion);
        assert_layout_with(&modules, &flags, "Keyframe", host_layout!(KeyframeGpu { offset_time, angle }));
        assert_layout_with(&modules, &flags, "SolidMotions", host_layout!(SolidMotions { motions, keyframes }));
    }

    /// A plane solid at the floor is the box walls' floor: the same coverage, push, drag and
    /// hydrostatic extrapolation, for every kernel.
    #[test]
    fn a_plane_is_the_box_walls_floor() {
        let (h, g) = (0.1, DVec3::new(0.3, -9.81, 0.2));
        let floor = plane(DVec3::ZERO, DVec3::Y);
        for kind in KernelKind::ALL {
            let table = WallTable::new(kind, h, 0.05);
            for y in [0.0, 0.01, 0.025, 0.05, 0.08, 0.099, 0.15] {
                let x = DVec3::new(0.5, y, 0.5);
                let walls = table.box_terms(x, DVec3::new(0.0, 0.0, -9.0), DVec3::splat(9.0), h, [true, false, true]);
                let solid = table.solid_terms(&floor, x, h, g);
                assert!((solid.missing - walls.missing).abs() < 1e-12, "{kind:?} y {y}");
                assert!(
                    (solid.push - walls.push).length() < 1e-9,
                    "{kind:?} y {y}: {} against {}",
                    solid.push,
                    walls.push
                );
                assert!((solid.drag - walls.drag).abs() < 1e-9 * walls.drag.max(1.0));
                let hydrostatic = walls.hydrostatic(g);
                assert!(
                    (solid.hydrostatic - hydrostatic).length() < 1e-9,
                    "{kind:?} y {y}: {} against {hydrostatic}",
                    solid.hydrostatic
                );
            }
        }
    }

    /// Two solids combine by the product rule: the coverage is 1 − Π (1 − Φ), and each one's push
    /// is scaled by what the other leaves.
    #[test]
    fn solids_combine_by_the_product_rule() {
        let (h, g) = (0.1, DVec3::new(0.0, -9.81, 0.0));
        let solids = [plane(DVec3::ZERO, DVec3::Y), plane(DVec3::ZERO, DVec3::X)];
        let walls = SolidWalls::new(KernelKind::WendlandC2, h, 0.05, &solids);
        let table = &walls.plane;
        let x = DVec3::new(0.03, 0.02, 0.0);
        let (total, shares) = walls.solids_terms(&solids, x, h, g);
        let [a, b] = [0, 1].map(|k| table.solid_terms(&solids[k], x, h, g));
        assert!((total.missing - (1.0 - (1.0 - a.missing) * (1.0 - b.missing))).abs() < 1e-12);
        assert!((shares[0].push - a.push * (1.0 - b.missing)).length() < 1e-12);
        assert!((total.push - (a.push * (1.0 - b.missing) + b.push * (1.0 - a.missing))).length() < 1e-9);
        assert!(total.push.x > 0.0 && total.push.y > 0.0, "out of the corner: {}", total.push);
    }
}
