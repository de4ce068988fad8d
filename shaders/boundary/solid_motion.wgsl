// The solids' scripts (src/boundary/solids/motion.rs, the f64 twin, has the equations), under
// MOVING_SOLIDS: each solid's pose and its points' velocity and acceleration at a time t, from
// its script in the `solid_motion` uniform (src/boundary/solids/mod.rs `SolidMotions`), so the
// step needs no upload as the solids move. A translation T and an angle theta about the axis
// through the pivot, each v t + A sin(Omega t + phi) + keyframes:
//   position = x0 + T + p - R p,  rotation = R q0,  u(x) = T' + omega x (x - pivot),
//   a(x) = T'' + alpha x (x - pivot) + omega x (omega x (x - pivot))
// The simulation's solids (solids_params.wgsl) and the renderer's both compose it after
// solid_shapes.wgsl.
// in: solid_motion

#if MOVING_SOLIDS
const MAX_KEYFRAMES: u32 = 32u;

struct SolidMotion {
    // xyz: constant velocity v (m/s); w: constant angular speed (rad/s)
    velocity: vec4<f32>,
    // xyz: the sinusoid's amplitude A (m); w: its angle amplitude (rad)
    amplitude: vec4<f32>,
    // xyz: unit rotation axis (0 when the solid does not turn); w: the sinusoid's Omega (rad/s)
    axis: vec4<f32>,
    // xyz: pivot p relative to the solid's scene position (m); w: the sinusoid's phase (rad)
    pivot: vec4<f32>,
    first_keyframe: u32,
    keyframe_count: u32,
    _pad0: u32,
    _pad1: u32,
}

struct Keyframe {
    // xyz: offset (m), w: time (s)
    offset_time: vec4<f32>,
    // x: angle about the axis (rad)
    angle: vec4<f32>,
}

struct SolidMotions {
    motions: array<SolidMotion, 8>,
    keyframes: array<Keyframe, 32>,
}

@group(0) @binding(auto) var<uniform> solid_motion: SolidMotions;

// A script's translation and angle at a time, with their rates.
struct MotionPath {
    offset: vec3<f32>,
    angle: f32,
    velocity: vec3<f32>,
    angular_speed: f32,
    acceleration: vec3<f32>,
    angular_acceleration: f32,
}

// The keyframes' part of solid k's path at t (held before the first and after the last).
fn add_keyframes(m: SolidMotion, t: f32, path: ptr<function, MotionPath>) {
    if (m.keyframe_count == 0u) {
        return;
    }
    let first = solid_motion.keyframes[m.first_keyframe];
    var offset = first.offset_time.xyz;
    var angle = first.angle.x;
    for (var k = 1u; k < m.keyframe_count; k++) {
        let b = solid_motion.keyframes[m.first_keyframe + k];
        let a = solid_motion.keyframes[m.first_keyframe + k - 1u];
        offset = b.offset_time.xyz;
        angle = b.angle.x;
        if (t < b.offset_time.w) {
            let span = b.offset_time.w - a.offset_time.w;
            let f = clamp((t - a.offset_time.w) / span, 0.0, 1.0);
            // Past the first keyframe (an earlier key's time was passed for k > 1).
            if (k > 1u || t > a.offset_time.w) {
                (*path).velocity += (b.offset_time.xyz - a.offset_time.xyz) / span;
                (*path).angular_speed += (b.angle.x - a.angle.x) / span;
            }
            offset = mix(a.offset_time.xyz, b.offset_time.xyz, f);
            angle = mix(a.angle.x, b.angle.x, f);
            break;
        }
    }
    (*path).offset += offset;
    (*path).angle += angle;
}

fn motion_path(k: u32, t: f32) -> MotionPath {
    let m = solid_motion.motions[k];
    let omega = m.axis.w;
    let wave = omega * t + m.pivot.w;
    let s = sin(wave);
    let c = cos(wave);
    var path = MotionPath(
        m.velocity.xyz * t + m.amplitude.xyz * s,
        m.velocity.w * t + m.amplitude.w * s,
        m.velocity.xyz + m.amplitude.xyz * (omega * c),
        m.velocity.w + m.amplitude.w * omega * c,
        -m.amplitude.xyz * (omega * omega * s),
        -m.amplitude.w * omega * omega * s,
    );
    add_keyframes(m, t, &path);
    return path;
}

// The unit quaternion turning by `angle` about the unit `axis` (the identity for a zero axis).
fn axis_turn(axis: vec3<f32>, angle: f32) -> vec4<f32> {
    let half = 0.5 * angle;
    return vec4<f32>(axis * sin(half), cos(half));
}

// The product a b of two quaternions (b first, then a).
fn quaternion_product(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

// Solid s (solid k's scene placement) where its script has it at t.
fn posed_solid(s: Solid, k: u32, t: f32) -> Solid {
    let m = solid_motion.motions[k];
    let path = motion_path(k, t);
    let turn = axis_turn(m.axis.xyz, path.angle);
    var posed = s;
    let pivot = s.position.xyz + path.offset + m.pivot.xyz;
    posed.position = vec4<f32>(pivot - rotate(turn, m.pivot.xyz), s.position.w);
    posed.rotation = quaternion_product(turn, s.rotation);
    return posed;
}

// How solid k's points move at t.
struct SolidKinematics {
    pivot: vec3<f32>,
    velocity: vec3<f32>,
    angular_velocity: vec3<f32>,
    acceleration: vec3<f32>,
    angular_acceleration: vec3<f32>,
}

fn solid_kinematics(s: Solid, k: u32, t: f32) -> SolidKinematics {
    let m = solid_motion.motions[k];
    let path = motion_path(k, t);
    let axis = m.axis.xyz;
    return SolidKinematics(
        s.position.xyz + path.offset + m.pivot.xyz,
        path.velocity,
        axis * path.angular_speed,
        path.acceleration,
        axis * path.angular_acceleration,
    );
}

fn point_velocity(motion: SolidKinematics, x: vec3<f32>) -> vec3<f32> {
    return motion.velocity + cross(motion.angular_velocity, x - motion.pivot);
}

fn point_acceleration(motion: SolidKinematics, x: vec3<f32>) -> vec3<f32> {
    let r = x - motion.pivot;
    let w = motion.angular_velocity;
    return motion.acceleration + cross(motion.angular_acceleration, r) + cross(w, cross(w, r));
}

// Solid s (solid k's scene placement) where it is at t: a body where the bodies pass last left
// it (boundary/bodies_state.wgsl), any other solid where its script has it.
fn solid_where(s: Solid, k: u32, t: f32) -> Solid {
#if DYNAMIC_BODIES
    if (is_body(k)) {
        return body_solid(s, k, false);
    }
#endif
    return posed_solid(s, k, t);
}
#endif
