//! Closed triangle meshes as solids (`shape = "mesh"`): an OBJ file read with tobj, checked to be
//! closed and consistently oriented (every edge shared by exactly two triangles that run along
//! it in opposite directions), then turned once into a signed distance grid over its bounding
//! box and a margin (mesh_to_sdf: exact point-triangle distances through a BVH, signs by ray
//! parity, which a closed mesh makes unambiguous). Between grid points the distance is trilinear
//! and the normal its gradient; beyond the grid, the distance at the nearest grid point plus the
//! way to it. The grid is exact outside the mesh and near its surface; deep inside (where no
//! fluid goes) only its sign is certain. The GPU samples the same grid
//! (shaders/boundary/solid_mesh.wgsl).
//!
//! A mesh that is a body also needs its mass properties (`mass_properties`, at unit density):
//! the triangles and the origin make signed tetrahedra, whose sums give the volume V, the first
//! moment and the second moment C = ∫ x xᵀ dV (a tetrahedron of edges a, b, c from the origin,
//! det = a · (b × c), adds det/6, det/24 (a + b + c) and det/120 (a aᵀ + b bᵀ + c cᵀ + s sᵀ),
//! s = a + b + c). About the centre c = ∫ x dV / V the second moment is C − V c cᵀ and the
//! inertia tensor tr(C) 1 − C; its eigenvectors (nalgebra's symmetric eigen-solver) are the
//! principal axes. Such a mesh's grid is built in its principal frame (`MeshFrame::Principal`:
//! the centre at the origin, the axes along x, y and z), the frame the bodies pass integrates
//! in, and the scene places that frame where the file's would have put it. Its contact points
//! against the walls are its support vertices, the farthest along each of `MESH_CONTACTS`
//! directions spread over the sphere (a box mesh's eight corners; any convex mesh to within
//! the directions' spread).

use glam::{DMat3, DQuat, DVec3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Grid points along the mesh's longest side, by default.
pub const DEFAULT_RESOLUTION: u32 = 48;
/// Most triangles a mesh may have (a fluid solid needs no more; it keeps loading fast).
pub const MAX_TRIANGLES: usize = 200_000;
/// Most points of one mesh's grid (16 MiB of f32).
const MAX_GRID_POINTS: u32 = 1 << 22;
/// The grid reaches at least this fraction of the mesh's longest side beyond its bounding box.
const MARGIN: f64 = 0.15;

/// The directions a mesh body's support vertices are found along, and so the most contact
/// points it has (shaders/boundary/bodies.wgsl has the same constant).
pub const MESH_CONTACTS: usize = 64;

/// The frame a mesh's grid is built in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFrame {
    /// The file's coordinates times `scale` (a solid that stands still or moves by a script).
    File,
    /// Its principal frame: centred on its centre of mass, its principal axes along x, y, z (a body).
    Principal,
}

/// A closed mesh's mass properties at unit density, in the frame of the vertices they came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// V (m³).
    pub volume: f64,
    /// The surface area (m²).
    pub area: f64,
    /// The centre of mass of a uniform body, ∫ x dV / V.
    pub centre: DVec3,
    /// The principal frame's turn into this frame (its columns the principal axes, right-handed).
    pub axes: DQuat,
    /// The principal moments of inertia about the centre per unit density (m⁵), along the axes.
    pub moments: DVec3,
}

/// A mesh's signed distance grid, in the frame `frame` names.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSdf {
    /// The OBJ file it came from.
    pub file: PathBuf,
    pub triangles: usize,
    /// The first grid point.
    pub origin: DVec3,
    /// The spacing of the grid points.
    pub cell: f64,
    /// Grid points per axis.
    pub dims: [u32; 3],
    /// Signed distances (positive outside), x slowest and z fastest.
    pub values: Vec<f32>,
    /// The largest distance of a vertex from the frame's origin.
    pub radius: f64,
    /// The frame the grid is in.
    pub frame: MeshFrame,
    /// The mass properties in the grid's frame (in the principal frame: centred and unturned).
    pub mass: MassProperties,
    /// Where the grid's frame is in the file's (scaled) coordinates: its origin and its turn.
    pub placement: (DVec3, DQuat),
    /// The support vertices in the grid's frame (at most `MESH_CONTACTS`, no two the same).
    pub contacts: Vec<DVec3>,
}

impl MeshSdf {
    /// Reads `path`, scales it, checks it is closed and builds its grid of `resolution` points
    /// along its longest side, reaching at least `reach` beyond the mesh (the kernel's support, so
    /// every particle a solid acts on is inside the grid), in `frame`. The error says what is wrong.
    pub fn load(path: &Path, scale: f64, resolution: u32, reach: f64, frame: MeshFrame) -> Result<Self, String> {
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _) = tobj::load_obj(path, &options).map_err(|e| format!("cannot read it as OBJ: {e}"))?;
        let mut vertices: Vec<DVec3> = Vec::new();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        for model in &models {
            let base = vertices.len() as u32;
            let mesh = &model.mesh;
            vertices.extend(
                mesh.positions.chunks_exact(3).map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * scale),
            );
            triangles.extend(mesh.indices.chunks_exact(3).map(|t| [t[0] + base, t[1] + base, t[2] + base]));
        }
        if triangles.is_empty() {
            return Err("it has no faces".into());
        }
        if triangles.len() > MAX_TRIANGLES {
            return Err(format!("it has {} triangles: at most {MAX_TRIANGLES} are allowed", triangles.len()));
        }
        if let Some(v) = vertices.iter().find(|v| !v.is_finite()) {
            return Err(format!("a vertex is not finite: {v}"));
        }
        let mut vertices = weld(&vertices, &mut triangles);
        check_closed(&triangles)?;
        let mut mass = mass_properties(&vertices, &triangles);
        if mass.volume <= 0.0 {
            return Err(format!(
                "its faces wind inward (enclosed volume {:.3e} m³): turn them so their normals point out",
                mass.volume
            ));
        }
        let placement = match frame {
            MeshFrame::File => (DVec3::ZERO, DQuat::IDENTITY),
            MeshFrame::Principal => {
                let placement = (mass.centre, mass.axes);
                for v in &mut vertices {
                    *v = placement.1.inverse() * (*v - placement.0);
                }
                mass = MassProperties { centre: DVec3::ZERO, axes: DQuat::IDENTITY, ..mass };
                placement
            }
        };
        let (origin, cell, dims, values) = distance_grid(&vertices, &triangles, resolution, reach)?;
        Ok(Self {
            file: path.to_owned(),
            triangles: triangles.len(),
            origin,
            cell,
            dims,
            values,
            radius: vertices.iter().map(|v| v.length()).fold(0.0, f64::max),
            frame,
            mass,
            placement,
            contacts: support_vertices(&vertices),
        })
    }

    fn value(&self, i: [u32; 3]) -> f64 {
        let [_, ny, nz] = self.dims;
        self.values[((i[0] * ny + i[1]) * nz + i[2]) as usize] as f64
    }

    /// The signed distance at `p` (positive outside) and its unit gradient, as the GPU samples it.
    pub fn distance(&self, p: DVec3) -> (f64, DVec3) {
        let last = (glam::UVec3::from_array(self.dims) - 1).as_dvec3();
        let t = (p - self.origin) / self.cell;
        let inside = t.clamp(DVec3::ZERO, last);
        let k = inside.floor().min(last - 1.0).max(DVec3::ZERO);
        let f = inside - k;
        let k = k.as_uvec3().to_array();
        let corner = |dx: u32, dy: u32, dz: u32| self.value([k[0] + dx, k[1] + dy, k[2] + dz]);
        let (c000, c100, c010, c110) = (corner(0, 0, 0), corner(1, 0, 0), corner(0, 1, 0), corner(1, 1, 0));
        let (c001, c101, c011, c111) = (corner(0, 0, 1), corner(1, 0, 1), corner(0, 1, 1), corner(1, 1, 1));
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let x00 = lerp(c000, c100, f.x);
        let x10 = lerp(c010, c110, f.x);
        let x01 = lerp(c001, c101, f.x);
        let x11 = lerp(c011, c111, f.x);
        let y0 = lerp(x00, x10, f.y);
        let y1 = lerp(x01, x11, f.y);
        let d = lerp(y0, y1, f.z);
        let gx = lerp(lerp(c100 - c000, c110 - c010, f.y), lerp(c101 - c001, c111 - c011, f.y), f.z);
        let gy = lerp(x10 - x00, x11 - x01, f.z);
        let gz = y1 - y0;
        let gradient = DVec3::new(gx, gy, gz);
        let outside = (t - inside) * self.cell;
        if outside.length() > 0.0 {
            return (d + outside.length(), outside.normalize());
        }
        let length = gradient.length();
        (d, if length > 0.0 { gradient / length } else { DVec3::Y })
    }
}

/// The signed distance grid of the closed surface `triangles` over `vertices` (the module's doc):
/// `resolution` points along its longest side, reaching at least `reach` past it. Its first point,
/// spacing, points per axis and values (x slowest, z fastest), the same in every run.
fn distance_grid(
    vertices: &[DVec3],
    triangles: &[[u32; 3]],
    resolution: u32,
    reach: f64,
) -> Result<(DVec3, f64, [u32; 3], Vec<f32>), String> {
    let (lo, hi) = vertices
        .iter()
        .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
    let longest = (hi - lo).max_element();
    let cell = longest / (resolution.max(2) - 1) as f64;
    let margin = (MARGIN * longest).max(reach) + cell;
    let mut cell = cell;
    let mut dims = ((hi - lo + 2.0 * margin) / cell).ceil().as_uvec3() + 1;
    let points = dims.as_dvec3().element_product();
    if points > MAX_GRID_POINTS as f64 {
        // A reach much larger than the mesh: coarser points, the same box.
        cell *= (points / MAX_GRID_POINTS as f64).cbrt();
        dims = ((hi - lo + 2.0 * margin) / cell).ceil().as_uvec3() + 1;
    }
    // Off the mesh's symmetry planes by irrational fractions of a cell: a grid point on one
    // (a cube's centre) casts its sign rays exactly along triangle edges, which miscounts.
    let origin = lo - DVec3::splat(margin) + DVec3::new(0.0137, 0.0291, 0.0419) * cell;
    let points: Vec<[f32; 3]> = vertices.iter().map(|v| v.as_vec3().to_array()).collect();
    let indices: Vec<u32> = triangles.iter().flatten().copied().collect();
    // mesh_to_sdf's grid takes cell boxes: its cell centres are our grid points.
    let half = DVec3::splat(0.5 * cell);
    let counts = [dims.x as usize, dims.y as usize, dims.z as usize];
    let last = origin + (dims - 1).as_dvec3() * cell;
    let grid = mesh_to_sdf::Grid::from_bounding_box(
        &(origin - half).as_vec3().to_array(),
        &(last + half).as_vec3().to_array(),
        counts,
    );
    // mesh_to_sdf shares its propagation out over as many heaps as its rayon pool has threads,
    // and which heap reaches a grid point first decides that point's last digits: in a pool of
    // one the grid is the same in every run (a scene's tables, and so its checkpoints'
    // fingerprint, cover it), and a mesh scene's checkpoint resumes in another process.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| format!("its distance grid needs a worker thread: {e}"))?;
    let values = pool.install(|| {
        mesh_to_sdf::generate_grid_sdf(
            &points,
            mesh_to_sdf::Topology::TriangleList(Some(&indices)),
            &grid,
            mesh_to_sdf::SignMethod::Raycast,
        )
    });
    Ok((origin, cell, dims.to_array(), values))
}

/// The mass properties at unit density of the closed, outward-wound surface `triangles` over
/// `vertices` (the module's doc: signed tetrahedra from the vertices' mean, which keeps the sums'
/// round-off at the mesh's own size).
pub fn mass_properties(vertices: &[DVec3], triangles: &[[u32; 3]]) -> MassProperties {
    let origin = vertices.iter().copied().sum::<DVec3>() / vertices.len().max(1) as f64;
    let (mut volume, mut area, mut first, mut second) = (0.0, 0.0, DVec3::ZERO, DMat3::ZERO);
    let outer = |u: DVec3, w: DVec3| DMat3::from_cols(u * w.x, u * w.y, u * w.z);
    for t in triangles {
        let [a, b, c] = t.map(|i| vertices[i as usize] - origin);
        let det = a.dot(b.cross(c));
        let s = a + b + c;
        volume += det / 6.0;
        area += 0.5 * (b - a).cross(c - a).length();
        first += s * (det / 24.0);
        second += (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s)) * (det / 120.0);
    }
    let centre = first / volume;
    let about_centre = second - outer(centre, centre) * volume;
    let trace = about_centre.x_axis.x + about_centre.y_axis.y + about_centre.z_axis.z;
    let mut inertia = DMat3::from_diagonal(DVec3::splat(trace)) - about_centre;
    // Products of inertia at round-off (a mesh already along its axes, or a cube's equal moments)
    // are zero: otherwise the solver may return any turn of a degenerate eigenspace.
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if inertia.col(i)[j].abs() <= 1e-12 * trace.abs() {
            inertia.col_mut(i)[j] = 0.0;
            inertia.col_mut(j)[i] = 0.0;
        }
    }
    let (axes, moments) = principal_axes(&inertia);
    MassProperties { volume, area, centre: centre + origin, axes, moments }
}

/// The principal axes of the symmetric tensor `inertia` as the turn whose columns they are (the
/// third flipped if need be, so that the basis is right-handed), and the moments along them.
fn principal_axes(inertia: &DMat3) -> (DQuat, DVec3) {
    let m = nalgebra::Matrix3::from_fn(|i, j| inertia.col(j)[i]);
    let eigen = m.symmetric_eigen();
    let column =
        |k: usize| DVec3::new(eigen.eigenvectors[(0, k)], eigen.eigenvectors[(1, k)], eigen.eigenvectors[(2, k)]);
    let (x, y) = (column(0).normalize(), column(1).normalize());
    let z = x.cross(y);
    let axes = DQuat::from_mat3(&DMat3::from_cols(x, y, z)).normalize();
    (axes, DVec3::new(eigen.eigenvalues[0], eigen.eigenvalues[1], eigen.eigenvalues[2]))
}

/// The vertices farthest along each of `MESH_CONTACTS` directions spread evenly over the sphere
/// (a Fibonacci lattice), each once, in the order first found.
fn support_vertices(vertices: &[DVec3]) -> Vec<DVec3> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut chosen: Vec<usize> = Vec::new();
    for i in 0..MESH_CONTACTS {
        let z = 1.0 - (2 * i + 1) as f64 / MESH_CONTACTS as f64;
        let (sin, cos) = (golden * i as f64).sin_cos();
        let direction = DVec3::new(cos, sin, 0.0) * (1.0 - z * z).sqrt() + DVec3::Z * z;
        let farthest = (0..vertices.len())
            .max_by(|&a, &b| vertices[a].dot(direction).total_cmp(&vertices[b].dot(direction)))
            .expect("a mesh has vertices");
        if !chosen.contains(&farthest) {
            chosen.push(farthest);
        }
    }
    chosen.into_iter().map(|k| vertices[k]).collect()
}

/// Merges vertices at the same position (OBJ files often repeat them per face), renumbering the
/// triangles, so that shared edges are found.
fn weld(vertices: &[DVec3], triangles: &mut [[u32; 3]]) -> Vec<DVec3> {
    let mut index: HashMap<[u64; 3], u32> = HashMap::new();
    let mut welded = Vec::new();
    let remap: Vec<u32> = vertices
        .iter()
        .map(|v| {
            let key = v.to_array().map(|c| (c + 0.0).to_bits());
            *index.entry(key).or_insert_with(|| {
                welded.push(*v);
                welded.len() as u32 - 1
            })
        })
        .collect();
    for t in triangles.iter_mut() {
        *t = t.map(|i| remap[i as usize]);
    }
    welded
}

/// Every edge is used by exactly two triangles, once in each direction (a closed, consistently
/// oriented surface), and no triangle repeats a vertex.
fn check_closed(triangles: &[[u32; 3]]) -> Result<(), String> {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for (k, t) in triangles.iter().enumerate() {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(format!("triangle {} is degenerate (it repeats a vertex)", k + 1));
        }
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if directed.insert((a, b), k).is_some() {
                return Err(format!(
                    "the edge from vertex {} to vertex {} is run along the same way by two triangles: \
                     the faces are not consistently oriented, or more than two meet there",
                    a + 1,
                    b + 1
                ));
            }
        }
    }
    if let Some(&(a, b)) = directed.keys().find(|&&(a, b)| !directed.contains_key(&(b, a))) {
        let k = directed[&(a, b)];
        return Err(format!(
            "it is not closed: the edge from vertex {} to vertex {} (of triangle {}) borders only one triangle",
            a + 1,
            b + 1,
            k + 1
        ));
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::SolidShape;
    use super::*;

    /// A unit cube's OBJ (vertices at ±half, faces wound outward), optionally with a face missing
    /// or one turned around.
    pub fn cube_obj(half: f64, drop_face: bool, flip_face: bool) -> String {
        let mut text = String::new();
        for z in [-half, half] {
            for y in [-half, half] {
                for x in [-half, half] {
                    text.push_str(&format!("v {x} {y} {z}\n"));
                }
            }
        }
        // Vertex k = 1 + x + 2y + 4z (1-based); quads wound counter-clockwise seen from outside.
        let mut faces = vec![[1, 3, 4, 2], [5, 6, 8, 7], [1, 2, 6, 5], [3, 7, 8, 4], [1, 5, 7, 3], [2, 4, 8, 6]];
        if drop_face {
            faces.pop();
        }
        if flip_face {
            faces[0].reverse();
        }
        for f in faces {
            text.push_str(&format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]));
        }
        text
    }

    fn write(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tamshy-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn a_cube_mesh_is_the_box_shape() {
        let path = write("cube.obj", &cube_obj(0.5, false, false));
        let mesh = MeshSdf::load(&path, 0.2, 40, 0.2, MeshFrame::File).unwrap();
        assert_eq!(mesh.triangles, 12);
        assert!((mesh.mass.volume - 0.008).abs() < 1e-12, "{}", mesh.mass.volume);
        let cube = SolidShape::Box { half_size: DVec3::splat(0.1) };
        for k in 0..500 {
            let f = |a: f64| ((k as f64 * a).sin() * 43758.5453).fract();
            let p = DVec3::new(f(12.9898), f(78.233), f(37.719)) * 0.25;
            let (d, n) = mesh.distance(p);
            let (exact, normal) = cube.distance(p);
            // Trilinear between grid points 0.2/39 apart: within a grid cell of the exact distance
            // outside and near the surface; deep inside (where no fluid is) only the sign is
            // certain, since mesh_to_sdf's propagation can miss the exact value at medial points.
            if exact > -0.02 {
                assert!((d - exact).abs() < mesh.cell, "{p}: {d} against {exact}");
            } else {
                assert!(d < 0.0, "{p}: {d} against {exact}");
            }
            if exact > 2.0 * mesh.cell && exact < 0.05 {
                assert!(n.dot(normal) > 0.9, "{p}: normal {n} against {normal}");
            }
        }
    }

    /// A box of half sizes `half`, turned by `turn` and moved by `shift`, as OBJ text.
    fn box_obj(half: DVec3, turn: DQuat, shift: DVec3) -> String {
        let cube = cube_obj(0.5, false, false);
        cube.lines()
            .map(|line| match line.strip_prefix("v ") {
                Some(v) => {
                    let c: Vec<f64> = v.split(' ').map(|c| c.parse().unwrap()).collect();
                    let p = turn * (DVec3::new(c[0], c[1], c[2]) * 2.0 * half) + shift;
                    format!("v {} {} {}\n", p.x, p.y, p.z)
                }
                None => format!("{line}\n"),
            })
            .collect()
    }

    fn sorted(v: DVec3) -> [f64; 3] {
        let mut a = v.to_array();
        a.sort_by(f64::total_cmp);
        a
    }

    #[test]
    fn a_turned_and_moved_box_mesh_has_the_box_s_mass_properties() {
        let (half, turn, shift) = (
            DVec3::new(0.1, 0.2, 0.3),
            DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
            DVec3::new(0.4, -0.2, 0.9),
        );
        let path = write("box.obj", &box_obj(half, turn, shift));
        let mesh = MeshSdf::load(&path, 1.0, 32, 0.05, MeshFrame::File).unwrap();
        let m = mesh.mass;
        // tobj reads the vertices as f32: the figures hold to its round-off.
        assert!((m.volume / (8.0 * half.element_product()) - 1.0).abs() < 1e-6, "{}", m.volume);
        assert!((m.area / (8.0 * (half.x * half.y + half.y * half.z + half.z * half.x)) - 1.0).abs() < 1e-6);
        assert!(m.centre.distance(shift) < 1e-7, "{}", m.centre);
        let boxed = SolidShape::Box { half_size: half }.inertia(m.volume).unwrap();
        for (a, b) in sorted(m.moments).iter().zip(sorted(boxed)) {
            assert!((a - b).abs() < 1e-5 * b, "{:?} against {boxed}", m.moments);
        }
        // Each principal axis is one of the turned box's, the one of the same moment.
        for k in 0..3 {
            let axis = DMat3::from_quat(m.axes).col(k);
            let matching = (0..3).find(|&j| (boxed[j] - m.moments[k]).abs() < 1e-5 * boxed[j]).unwrap();
            assert!(axis.dot(DMat3::from_quat(turn).col(matching)).abs() > 1.0 - 1e-6, "axis {k}: {axis}");
        }
        // Its eight corners are its contact points.
        assert_eq!(mesh.contacts.len(), 8, "{:?}", mesh.contacts);
    }

    #[test]
    fn a_tetrahedron_s_inertia_is_the_textbook_one() {
        // The corner tetrahedron of the unit cube: V = 1/6, centre (1/4, 1/4, 1/4), and about it
        // the moments 1/60 along (1, 1, 1) and 1/96 twice across it (per unit density).
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
        let path = write("tetrahedron.obj", obj);
        let m = MeshSdf::load(&path, 1.0, 16, 0.1, MeshFrame::File).unwrap().mass;
        assert!((m.volume - 1.0 / 6.0).abs() < 1e-15);
        assert!(m.centre.distance(DVec3::splat(0.25)) < 1e-15, "{}", m.centre);
        let [a, b, c] = sorted(m.moments);
        assert!((a - 1.0 / 96.0).abs() < 1e-15 && (b - 1.0 / 96.0).abs() < 1e-15 && (c - 1.0 / 60.0).abs() < 1e-15);
        let along = (0..3).max_by(|&i, &j| m.moments[i].total_cmp(&m.moments[j])).unwrap();
        let axis = DMat3::from_quat(m.axes).col(along);
        assert!(axis.dot(DVec3::ONE.normalize()).abs() > 1.0 - 1e-12, "{axis}");
    }

    #[test]
    fn a_mesh_in_its_principal_frame_is_placed_where_the_file_has_it() {
        // The box's grid in its principal frame, placed back by `placement`, is the box where
        // the file put it: the same distances at the same points of the file's frame.
        let (half, turn, shift) = (
            DVec3::new(0.1, 0.15, 0.25),
            DQuat::from_euler(glam::EulerRot::XYZ, -0.4, 0.2, 0.9),
            DVec3::new(0.3, 0.1, 0.2),
        );
        let path = write("placed.obj", &box_obj(half, turn, shift));
        let mesh = MeshSdf::load(&path, 1.0, 48, 0.05, MeshFrame::Principal).unwrap();
        assert!(mesh.mass.centre.length() < 1e-12 && mesh.mass.axes.angle_between(DQuat::IDENTITY) < 1e-12);
        assert_eq!(
            SolidShape::Mesh(std::sync::Arc::new(mesh.clone())).inertia(2.0).unwrap(),
            mesh.mass.moments * (2.0 / mesh.mass.volume)
        );
        let (origin, axes) = mesh.placement;
        assert!(origin.distance(shift) < 1e-7, "{origin}");
        let exact = SolidShape::Box { half_size: half };
        for k in 0..300 {
            let f = |a: f64| ((k as f64 * a).sin() * 43758.5453).fract();
            let file = shift + (DVec3::new(f(12.9898), f(78.233), f(37.719)) - 0.5) * 0.6;
            let (d, _) = mesh.distance(axes.inverse() * (file - origin));
            let (e, _) = exact.distance(turn.inverse() * (file - shift));
            // Where the grid is exact: outside the box within its reach, and near its surface.
            if e > -0.02 && e < 0.04 {
                assert!((d - e).abs() < mesh.cell, "{file}: {d} against {e}");
            }
        }
        // A body's frame: in File it has no principal moments to give.
        let file_frame = MeshSdf::load(&path, 1.0, 16, 0.05, MeshFrame::File).unwrap();
        assert!(SolidShape::Mesh(std::sync::Arc::new(file_frame)).inertia(1.0).is_none());
    }

    /// The grid is the same every time it is built (its values are a scene's table, which a
    /// checkpoint's fingerprint covers: until 22 December they differed from run to run, and a
    /// mesh scene's checkpoint would not resume in another process), and away from the surface
    /// it is the torus's own distance outside, to within what the 48 x 24 polygon's inscribed
    /// faces lose.
    #[test]
    fn the_ring_s_grid_is_the_same_every_time_and_the_torus_s_distance() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meshes/ring.obj");
        let load = || MeshSdf::load(&path, 0.1, 48, 0.05, MeshFrame::File).unwrap();
        let (first, second) = (load(), load());
        assert!(first.values == second.values, "the grid changed between two builds");
        let (big, small) = (0.1, 0.03);
        // Outside, where the fluid is, and off the distance's ridges (the tube's centre line, the
        // ring's axis), which the trilinear grid rounds off.
        let outside = [
            DVec3::new(0.17, 0.0, 0.05),
            DVec3::new(0.0, 0.07, 0.12),
            DVec3::new(-0.15, 0.0, 0.02),
            DVec3::new(0.09, 0.04, 0.0),
        ];
        for p in outside {
            let exact = (DVec3::new(p.x, 0.0, p.z).length() - big).hypot(p.y) - small;
            let (d, _) = first.distance(p);
            assert!((d - exact).abs() < 2e-3, "at {p}: {d} against the torus's {exact}");
        }
    }

    #[test]
    fn the_shipped_ring_has_a_torus_s_mass_properties() {
        // A solid torus of radii R about y and r round its tube: V = 2 pi^2 R r^2, and per unit
        // mass (R^2 + 3 r^2 / 4) about its axis, (R^2 / 2 + 5 r^2 / 8) across it. The 48 x 24
        // polygon's inscribed faces fall short of it by about 1.4 % in volume.
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/meshes/ring.obj");
        let (big, small) = (0.1, 0.03);
        let mesh = MeshSdf::load(&path, 0.1, 48, 0.05, MeshFrame::Principal).unwrap();
        let m = mesh.mass;
        let pi = std::f64::consts::PI;
        let volume = 2.0 * pi * pi * big * small * small;
        assert!((m.volume / volume - 1.0).abs() < 0.02, "{} against {volume}", m.volume);
        let per_mass = m.moments / m.volume;
        let (along, across) = (big * big + 0.75 * small * small, 0.5 * big * big + 0.625 * small * small);
        let axis = (0..3).max_by(|&i, &j| per_mass[i].total_cmp(&per_mass[j])).unwrap();
        for k in 0..3 {
            let expected = if k == axis { along } else { across };
            assert!((per_mass[k] / expected - 1.0).abs() < 0.02, "{per_mass} against {along}, {across}");
        }
        assert!(DMat3::from_quat(mesh.placement.1).col(axis).y.abs() > 1.0 - 1e-6, "its axis is the file's y");
        assert!(mesh.placement.0.length() < 1e-6, "centred on the file's origin: {}", mesh.placement.0);
        // Its hole is no fluid's concern but its own: the grid is outside there.
        assert!(mesh.distance(DVec3::ZERO).0 > 0.05);
    }

    #[test]
    fn the_wgsl_has_the_contacts_per_body() {
        let wgsl = include_str!("../../../shaders/boundary/bodies.wgsl");
        assert!(wgsl.contains(&format!("const MESH_CONTACTS: u32 = {MESH_CONTACTS}u;")));
    }

    #[test]
    fn open_or_inconsistent_meshes_are_refused_with_the_reason() {
        let open = write("open.obj", &cube_obj(0.5, true, false));
        let e = MeshSdf::load(&open, 1.0, 16, 0.1, MeshFrame::File).unwrap_err();
        assert!(e.contains("not closed") && e.contains("borders only one triangle"), "{e}");
        let flipped = write("flipped.obj", &cube_obj(0.5, false, true));
        let e = MeshSdf::load(&flipped, 1.0, 16, 0.1, MeshFrame::File).unwrap_err();
        assert!(e.contains("consistently oriented"), "{e}");
        let inward = write(
            "inward.obj",
            &cube_obj(0.5, false, false)
                .replace("f 1 3 4 2", "f 2 4 3 1")
                .replace("f 5 6 8 7", "f 7 8 6 5")
                .replace("f 1 2 6 5", "f 5 6 2 1")
                .replace("f 3 7 8 4", "f 4 8 7 3")
                .replace("f 1 5 7 3", "f 3 7 5 1")
                .replace("f 2 4 8 6", "f 6 8 4 2"),
        );
        let e = MeshSdf::load(&inward, 1.0, 16, 0.1, MeshFrame::File).unwrap_err();
        assert!(e.contains("wind inward"), "{e}");
        let empty = write("empty.obj", "v 0 0 0\n");
        assert!(MeshSdf::load(&empty, 1.0, 16, 0.1, MeshFrame::File).unwrap_err().contains("no faces"));
        let missing = std::env::temp_dir().join("tamshy-no-such-mesh.obj");
        assert!(MeshSdf::load(&missing, 1.0, 16, 0.1, MeshFrame::File).unwrap_err().contains("cannot read it"));
    }
}
