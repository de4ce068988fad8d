// The scene's solids, drawn shaded: a full-screen triangle whose fragments march their view ray
// against the solids' signed distances (boundary/solid_shapes.wgsl, the functions the simulation
// uses), writing the hit's depth so the fluid and the solids occlude each other correctly. An
// obstacle shows its outside; a container (the fluid inside it) shows the far side of its inside,
// a cutaway, so the fluid in it stays visible. Each ray is clipped to the solid's bounding sphere
// (a plane is intersected exactly), so pixels away from every solid cost a few operations.
// A moving solid (MOVING_SOLIDS) is drawn where its script has it at the simulation's time, read
// from the step's own state, and a body where the step left it, so the picture never lags the
// fluid.
// in:  frame (frame.wgsl), solids_view (src/render/overlays/solids.rs): the inverse view-
//      projection, the eye, the world-space light and the solids
//      (and solid_mesh_sdf under SOLID_MESHES; solid_motion and state under MOVING_SOLIDS;
//      body_params and body_state under DYNAMIC_BODIES)
// out: colour and frag_depth of the nearest hit; other fragments are discarded

struct SolidsView {
    inverse_view_projection: mat4x4<f32>,
    view_projection: mat4x4<f32>,
    eye: vec4<f32>,
    light: vec4<f32>,
    count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    solids: array<Solid, 8>,
    // x: the solid's bounding radius
    bounds: array<vec4<f32>, 8>,
}

@group(0) @binding(auto) var<uniform> solids_view: SolidsView;

#if MOVING_SOLIDS
// The step's state (StepState, core/common.wgsl) read as plain words: its clock only.
struct StepClock {
    dt: f32,
    time: f32,
    rest: array<u32, 18>,
}

@group(0) @binding(auto) var<storage, read> state: StepClock;
#endif

// Solid k where the fluid drawn meets it.
fn solid_shown(k: u32) -> Solid {
#if MOVING_SOLIDS
    return solid_where(solids_view.solids[k], k, state.time);
#else
    return solids_view.solids[k];
#endif
}

// A warm grey in sRGB, apart from the fluid's colour maps.
const SOLID_COLOUR_SRGB = vec3<f32>(0.66, 0.6, 0.52);
const MARCH_STEPS: i32 = 96;
// A hit is within this fraction of the ray's length so far.
const HIT_TOLERANCE: f32 = 2e-4;

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) ndc: vec2<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    let ndc = uv * 2.0 - vec2<f32>(1.0);
    return VertexOut(vec4<f32>(ndc, 0.0, 1.0), ndc);
}

struct Hit {
    t: f32,
    normal: vec3<f32>,
}

// The ray o + t d against solid k, within [t_min, t_max]: the nearest visible surface.
fn hit_solid(k: u32, o: vec3<f32>, d: vec3<f32>) -> Hit {
    let s = solid_shown(k);
    let miss = Hit(-1.0, vec3<f32>(0.0));
    if (s.shape == SOLID_PLANE) {
        let n = rotate(s.rotation, vec3<f32>(0.0, 1.0, 0.0));
        let height = dot(o - s.position.xyz, n);
        let rate = dot(d, n);
        if (height <= 0.0 || rate >= 0.0) {
            return miss;
        }
        return Hit(-height / rate, n);
    }
    // The bounding sphere's span of the ray.
    let r = solids_view.bounds[k].x * 1.01;
    let c = o - s.position.xyz;
    let b = dot(c, d);
    let disc = b * b - (dot(c, c) - r * r);
    if (disc <= 0.0) {
        return miss;
    }
    let root = sqrt(disc);
    var t = max(-b - root, 0.0);
    let t_end = -b + root;
    if (t_end <= 0.0) {
        return miss;
    }
    let container = s.contains_fluid != 0u;
    var inside = false;
    for (var i = 0; i < MARCH_STEPS; i++) {
        let surface = shape_surface(s, o + t * d);
        let tolerance = HIT_TOLERANCE * max(t, 1e-3);
        if (!container) {
            if (surface.x < tolerance) {
                return Hit(t, surface.yzw);
            }
            t += surface.x;
        } else if (!inside) {
            // Towards the shape, then through its inside to the far wall.
            if (surface.x < tolerance) {
                inside = true;
                t += tolerance;
            } else {
                t += surface.x;
            }
        } else {
            if (surface.x > -tolerance) {
                return Hit(t, -surface.yzw);
            }
            t += max(-surface.x, tolerance);
        }
        if (t > t_end) {
            break;
        }
    }
    return miss;
}

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    let near = solids_view.inverse_view_projection * vec4<f32>(in.ndc, 0.0, 1.0);
    let far = solids_view.inverse_view_projection * vec4<f32>(in.ndc, 1.0, 1.0);
    let o = near.xyz / near.w;
    let d = normalize(far.xyz / far.w - o);
    var best = Hit(3.0e38, vec3<f32>(0.0));
    for (var k = 0u; k < solids_view.count; k++) {
        let hit = hit_solid(k, o, d);
        if (hit.t >= 0.0 && hit.t < best.t) {
            best = hit;
        }
    }
    if (best.t >= 3.0e38) {
        discard;
    }
    let x = o + best.t * d;
    let clip = solids_view.view_projection * vec4<f32>(x, 1.0);
    let n = normalize(best.normal);
    let diffuse = max(dot(n, solids_view.light.xyz), 0.0);
    let colour = srgb_to_linear(SOLID_COLOUR_SRGB) * (0.3 + 0.7 * diffuse);
    return FragmentOut(target_colour(colour), clip.z / clip.w);
}
