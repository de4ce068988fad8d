// The dynamic bodies' constants and state (src/boundary/solids/body.rs), under DYNAMIC_BODIES:
// `body_params`, a uniform of each solid's inverse mass and inverse principal moments (0 for a
// solid that is not a body), and `body_state`, each body's pose and velocities, which the bodies
// pass (boundary/bodies.wgsl, BODIES_PASS) writes once a step and every other pass reads: the
// current pose is where the step's forces see the body (its start, until the bodies pass has run)
// and, after that pass, where the step ends; the previous pose is where the step started.
// in: body_params, body_state

#if DYNAMIC_BODIES
struct BodyParams {
    // xyz: 1 / the principal moments in the body's frame (1/(kg m^2)); w: 1 / its mass (1/kg)
    inverse_inertia: vec4<f32>,
    // x: the body's reach from its centre, for the time step and the contacts (m); y: 1 for a
    // body; z: its Coulomb friction coefficient in contacts; w: the coupling's added-mass ratio
    // beta (boundary/bodies.wgsl)
    reach: vec4<f32>,
}

struct Bodies {
    bodies: array<BodyParams, 8>,
    // x: the unit of the corrections' impulses (N s; boundary/body_impulses.wgsl)
    impulse_unit: vec4<f32>,
}

struct BodyState {
    position: vec4<f32>,
    // unit quaternion (x, y, z, w)
    rotation: vec4<f32>,
    velocity: vec4<f32>,
    angular_velocity: vec4<f32>,
    previous_position: vec4<f32>,
    previous_rotation: vec4<f32>,
    // the last step's velocity changes over dt (before the contacts): the wall's acceleration in
    // the extrapolation, and what the coupling's relaxation carries
    acceleration: vec4<f32>,
    angular_acceleration: vec4<f32>,
    // xyz: the velocity the relaxation holds in transit, sum dt (F / M + g - a') (boundary/bodies.wgsl)
    transit: vec4<f32>,
    // xyz: the velocity and the spin that steps shortened to land on a time (and PBF's steps of
    // dt = 0 after a projection) held back of their loads, given in the next whole step
    // (SOLVED_PRESSURE: boundary/bodies.wgsl)
    held: vec4<f32>,
    held_spin: vec4<f32>,
}

@group(0) @binding(auto) var<uniform> body_params: Bodies;
#if BODIES_PASS
@group(0) @binding(auto) var<storage, read_write> body_state: array<BodyState>;
#else
@group(0) @binding(auto) var<storage, read> body_state: array<BodyState>;
#endif

fn is_body(k: u32) -> bool {
    return body_params.bodies[k].reach.y != 0.0;
}

// Solid s (body k's shape) at the body's current pose, or, with `previous`, at the step's start.
fn body_solid(s: Solid, k: u32, previous: bool) -> Solid {
    let body = body_state[k];
    var posed = s;
    posed.position = vec4<f32>(select(body.position.xyz, body.previous_position.xyz, previous), s.position.w);
    posed.rotation = select(body.rotation, body.previous_rotation, previous);
    return posed;
}

// Body k at the fraction f of the step from its previous pose to its current one.
fn body_solid_between(s: Solid, k: u32, f: f32) -> Solid {
    let body = body_state[k];
    var posed = s;
    posed.position = vec4<f32>(mix(body.previous_position.xyz, body.position.xyz, f), s.position.w);
    // The shorter way round: q and -q are the same turn.
    let start = body.previous_rotation;
    let end = select(body.rotation, -body.rotation, dot(start, body.rotation) < 0.0);
    posed.rotation = normalize(mix(start, end, f));
    return posed;
}

// How body k's points move now (its centre is the pivot).
fn body_kinematics(k: u32) -> SolidKinematics {
    let body = body_state[k];
    return SolidKinematics(
        body.position.xyz,
        body.velocity.xyz,
        body.angular_velocity.xyz,
        body.acceleration.xyz,
        body.angular_acceleration.xyz,
    );
}

// The fastest any body's point moves now: the time step's CFL condition takes it as a flow speed.
fn bodies_speed_bound() -> f32 {
    var fastest = 0.0;
    for (var k = 0u; k < arrayLength(&body_state); k++) {
        if (is_body(k)) {
            let body = body_state[k];
            let reach = body_params.bodies[k].reach.x;
            fastest = max(fastest, length(body.velocity.xyz) + length(body.angular_velocity.xyz) * reach);
        }
    }
    return fastest;
}
#endif
