// The solids' shapes as signed distance functions with their gradients (src/boundary/solids/
// shape.rs is the f64 twin, and says why the distances are exact outside): solid_surface(s, x)
// is (d, n) with d the distance from the solid's surface, positive on the fluid's side, and n the
// unit normal into the fluid. No bindings of its own (a mesh's grid is in boundary/solid_mesh.wgsl,
// composed before it under SOLID_MESHES): the solids boundary model and the renderer's ray march
// both compose it.

const SOLID_BOX: u32 = 0u;
const SOLID_SPHERE: u32 = 1u;
const SOLID_CYLINDER: u32 = 2u;
const SOLID_CAPSULE: u32 = 3u;
const SOLID_PLANE: u32 = 4u;
const SOLID_MESH: u32 = 5u;

struct Solid {
    // xyz: the solid's centre (relative to the domain's lower corner)
    position: vec4<f32>,
    // unit quaternion (x, y, z, w): the solid's frame to the scene's
    rotation: vec4<f32>,
    // box: half sizes; sphere: radius in x; cylinder, capsule: radius, half height (along y);
    // mesh: its grid's first point (xyz) and spacing (w)
    size: vec4<f32>,
    shape: u32,
    // 1: a container, the fluid inside the shape
    contains_fluid: u32,
    // 1 + its curved face's table in solid_curved_table (a sphere's), 0: the plane's
    curved_table: u32,
    _pad: u32,
    // mesh: grid points per axis, first value's index in solid_mesh_sdf
    grid: vec4<u32>,
}

// v turned by the unit quaternion q.
fn rotate(q: vec4<f32>, v: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// 1 with the sign of x, +1 at 0 (a gradient is never zero).
fn sign_of(x: f32) -> f32 {
    return select(1.0, -1.0, x < 0.0);
}

// The 2D box [-e, e] in the (radial, axial) half-plane: (distance, gradient).
fn box_2d(p: vec2<f32>, e: vec2<f32>) -> vec3<f32> {
    let q = abs(p) - e;
    if (q.x > 0.0 || q.y > 0.0) {
        let o = max(q, vec2<f32>(0.0));
        let length_o = length(o);
        return vec3<f32>(length_o, o / length_o * vec2<f32>(sign_of(p.x), sign_of(p.y)));
    }
    if (q.x > q.y) {
        return vec3<f32>(q.x, sign_of(p.x), 0.0);
    }
    return vec3<f32>(q.y, 0.0, sign_of(p.y));
}

// The shape's signed distance at p in its own frame (positive outside) and its outward gradient.
fn shape_distance(s: Solid, p: vec3<f32>) -> vec4<f32> {
    let size = s.size.xyz;
    switch s.shape {
        case SOLID_BOX: {
            let q = abs(p) - size;
            let signs = vec3<f32>(sign_of(p.x), sign_of(p.y), sign_of(p.z));
            if (max(q.x, max(q.y, q.z)) > 0.0) {
                let o = max(q, vec3<f32>(0.0));
                let length_o = length(o);
                return vec4<f32>(length_o, o / length_o * signs);
            }
            if (q.x >= q.y && q.x >= q.z) {
                return vec4<f32>(q.x, signs.x, 0.0, 0.0);
            }
            if (q.y >= q.z) {
                return vec4<f32>(q.y, 0.0, signs.y, 0.0);
            }
            return vec4<f32>(q.z, 0.0, 0.0, signs.z);
        }
        case SOLID_SPHERE: {
            let length_p = length(p);
            let normal = select(vec3<f32>(0.0, 1.0, 0.0), p / length_p, length_p > 0.0);
            return vec4<f32>(length_p - size.x, normal);
        }
        case SOLID_CYLINDER: {
            let rho = length(p.xz);
            let direction = select(vec2<f32>(1.0, 0.0), p.xz / rho, rho > 0.0);
            let d = box_2d(vec2<f32>(rho, p.y), size.xy);
            return vec4<f32>(d.x, d.y * direction.x, d.z, d.y * direction.y);
        }
        case SOLID_CAPSULE: {
            let offset = p - vec3<f32>(0.0, clamp(p.y, -size.y, size.y), 0.0);
            let length_o = length(offset);
            let normal = select(vec3<f32>(1.0, 0.0, 0.0), offset / length_o, length_o > 0.0);
            return vec4<f32>(length_o - size.x, normal);
        }
#if SOLID_MESHES
        case SOLID_MESH: {
            return mesh_distance(s.grid, s.size, p);
        }
#endif
        default: {
            return vec4<f32>(p.y, 0.0, 1.0, 0.0);
        }
    }
}

// The shape's own signed distance at x (positive outside the shape) and its outward gradient, in
// the scene's frame.
fn shape_surface(s: Solid, x: vec3<f32>) -> vec4<f32> {
    let q = s.rotation;
    let local = rotate(vec4<f32>(-q.xyz, q.w), x - s.position.xyz);
    let d = shape_distance(s, local);
    return vec4<f32>(d.x, rotate(q, d.yzw));
}

// (d, n): the distance from the solid's surface at x, positive in the fluid, and the unit normal
// into the fluid.
fn solid_surface(s: Solid, x: vec3<f32>) -> vec4<f32> {
    let surface = shape_surface(s, x);
    return select(surface, -surface, s.contains_fluid != 0u);
}
