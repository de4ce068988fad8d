// The bodies pass (src/boundary/solids/body.rs has the equations; src/sim/bodies.rs places it),
// one workgroup, once a step after the loads pass and before integration: for each body, the
// fluid's force and torque summed over the loads' workgroup partials (in a fixed order), then
//   a' = (F / M + g + beta a) / (1 + beta),                v' = v + dt a',  x' = x + dt v',
//   alpha' = (I^-1 (tau - w x I w) + beta alpha) / (1 + beta),   w' = w + dt alpha',
//   q' = normalize(q + dt/2 (w', 0) q),   I = R I_body R^T,
// a, alpha the last step's, beta the coupling's added-mass relaxation (the body
// answers as if the fluid within h of it moved with it, rho0 S h = beta M; without it a body as
// light as the fluid it moves is unstable: src/boundary/solids/body.rs) and the velocity it holds
// in transit summed (fluid and body keep their momentum with it), the old pose kept as the
// previous one (the particles' correction meets the body between the
// two); then the contacts: each body's contact points against every wall plane (a box's
// corners, a capsule's or cylinder's ends, a sphere's lowest point) and each pair's
// bounding spheres, an overlap removed along its normal and the velocity into it reflected with
// the walls' restitution and the sliding stopped by Coulomb friction (impulses at the contact
// point, so a box tips); a mesh meets the walls with its support vertices (under SOLID_MESHES,
// body_mesh_contacts); along a periodic axis
// the body wraps. A step with dt = 0 (a reached target, a fault) leaves the bodies where they are.
// Before all that, the impulses the last step's particle collisions gave it (boundary/
// body_impulses.wgsl) change its velocities at once. Under SOLVED_PRESSURE (DFSPH, PBF) a step
// shortened to land on a time holds its loads for the next whole step, and under POSITION_BASED
// (PBF) so does a step of dt = 0 after its projection (integrate_body).
// in:  params, state.dt, solids, body_params, solid_load_partials, body_grab (body_mesh_contacts
//      under SOLID_MESHES)
// in/out: body_state, body_impulses

@group(0) @binding(auto) var<storage, read> solid_load_partials: array<vec4<f32>>;

#if SOLID_MESHES
// Each mesh body's support vertices in its frame (src/boundary/solids/mesh.rs), MESH_CONTACTS
// slots per solid: xyz the point, w 1 for a used slot (the used ones come first).
@group(0) @binding(auto) var<storage, read> body_mesh_contacts: array<vec4<f32>>;
const MESH_CONTACTS: u32 = 64u;
#endif

// The mouse's grab (src/sim/bodies.rs `GrabParams`): a spring per unit mass pulling one point of
// one body to a target.
struct BodyGrab {
    // xyz: the target; w: 1 while grabbing
    goal: vec4<f32>,
    // xyz: the grabbed point in the body's frame; w: the body's index
    anchor: vec4<f32>,
    // x: stiffness k (1/s^2); y: damping c (1/s)
    gains: vec4<f32>,
}

@group(0) @binding(auto) var<uniform> body_grab: BodyGrab;

// The grab's force on body k and its point of application from the centre.
fn grab_on(k: u32, body: BodyState) -> array<vec3<f32>, 2> {
    if (body_grab.goal.w == 0.0 || u32(body_grab.anchor.w) != k) {
        return array<vec3<f32>, 2>(vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let r = rotate(body.rotation, body_grab.anchor.xyz);
    let point_velocity = body.velocity.xyz + cross(body.angular_velocity.xyz, r);
    let pull = body_grab.gains.x * (body_grab.goal.xyz - body.position.xyz - r) - body_grab.gains.y * point_velocity;
    return array<vec3<f32>, 2>(pull / body_params.bodies[k].inverse_inertia.w, r);
}

const BODY_THREADS: u32 = 64u;
// Sweeps over a body's contact points per wall.
const CONTACT_SWEEPS: u32 = 8u;

var<workgroup> load_sums: array<array<vec4<f32>, 3>, 64>;

fn conjugate(q: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(-q.xyz, q.w);
}

// I^-1 x for body k at rotation q: R (I_body^-1 (R^T x)).
fn inverse_inertia_times(k: u32, q: vec4<f32>, x: vec3<f32>) -> vec3<f32> {
    return rotate(q, body_params.bodies[k].inverse_inertia.xyz * rotate(conjugate(q), x));
}

// I w for body k at rotation q.
fn inertia_times(k: u32, q: vec4<f32>, w: vec3<f32>) -> vec3<f32> {
    return rotate(q, rotate(conjugate(q), w) / body_params.bodies[k].inverse_inertia.xyz);
}

// Body k's step from the fluid's loads on it (measure/solid_loads.wgsl: xyz the pressure force,
// the viscous force, their torque; w the pressure force's torque).
fn integrate_body(k: u32, fluid: array<vec4<f32>, 3>) {
    var fluid_force = fluid[0].xyz + fluid[1].xyz;
    var fluid_torque = fluid[2].xyz;
    var body = body_state[k];
    // The last step's collisions with particles, at once (even in a step of dt = 0).
    let collisions = take_body_impulse(k);
    body.velocity = vec4<f32>(body.velocity.xyz + collisions[0] * body_params.bodies[k].inverse_inertia.w, 0.0);
    let spin = inverse_inertia_times(k, body.rotation, collisions[1]);
    body.angular_velocity = vec4<f32>(body.angular_velocity.xyz + spin, 0.0);
    let dt = state.dt;
    let q = body.rotation;
#if POSITION_BASED
    // PBF's pressure load F_p is the impulse its projection gave the fluid, over the dt the
    // controller chose (kick_span): a step shortened to land on a time gives the
    // body F_p span too (and holds it, below). The projection runs before the time step, so in
    // the step of dt = 0 after a reached target it has pushed as well: the body holds F_p span
    // and its torque for the next whole step (no time passed, so the viscous load acted on
    // nothing).
    let span = kick_span();
    let pressure_torque = vec3<f32>(fluid[0].w, fluid[1].w, fluid[2].w);
    if (dt <= 0.0) {
        body.held = vec4<f32>(body.held.xyz + span * fluid[0].xyz * body_params.bodies[k].inverse_inertia.w, 0.0);
        body.held_spin = vec4<f32>(body.held_spin.xyz + span * inverse_inertia_times(k, q, pressure_torque), 0.0);
    } else if (dt < span) {
        let stretch = span / dt - 1.0;
        fluid_force += stretch * fluid[0].xyz;
        fluid_torque += stretch * pressure_torque;
    }
#endif
    let grab = grab_on(k, body);
    let force = fluid_force + grab[0];
    let torque = fluid_torque + cross(grab[1], grab[0]);
    body.previous_position = body.position;
    body.previous_rotation = body.rotation;
    if (dt <= 0.0) {
        body_state[k] = body;
        return;
    }
    let beta = body_params.bodies[k].reach.w;
    var unrelaxed = force * body_params.bodies[k].inverse_inertia.w + params.gravity;
    let w = body.angular_velocity.xyz;
    var turning = inverse_inertia_times(k, q, torque - cross(w, inertia_times(k, q, w)));
    var holds = false;
#if SOLVED_PRESSURE
    // DFSPH's solves and PBF's projection push with velocity changes: in a step shortened to
    // land on a time their loads are a whole step's impulse, or a share of it, over a fraction
    // of its dt, a rate the relaxation would carry on into the next step many times over. Such a
    // step moves the body with its last accelerations and holds what its loads would have added
    // to them; the next whole step gives it (fluid and body keep their momentum, with the held
    // velocity).
    holds = dt < state.last_step_dt;
    if (!holds) {
        unrelaxed += body.held.xyz / dt;
        turning += body.held_spin.xyz / dt;
        body.held = vec4<f32>(0.0);
        body.held_spin = vec4<f32>(0.0);
    }
#endif
    var a = (unrelaxed + beta * body.acceleration.xyz) / (1.0 + beta);
    var alpha = (turning + beta * body.angular_acceleration.xyz) / (1.0 + beta);
    if (holds) {
        a = body.acceleration.xyz;
        alpha = body.angular_acceleration.xyz;
        body.held = vec4<f32>(body.held.xyz + dt * (unrelaxed - a), 0.0);
        body.held_spin = vec4<f32>(body.held_spin.xyz + dt * (turning - alpha), 0.0);
    } else {
        body.transit = vec4<f32>(body.transit.xyz + dt * (unrelaxed - a), 0.0);
    }
    let v = body.velocity.xyz + dt * a;
    let w_next = w + dt * alpha;
    body.position = vec4<f32>(body.position.xyz + dt * v, 0.0);
    body.rotation = normalize(q + 0.5 * dt * quaternion_product(vec4<f32>(w_next, 0.0), q));
    body.velocity = vec4<f32>(v, 0.0);
    body.angular_velocity = vec4<f32>(w_next, 0.0);
    body.acceleration = vec4<f32>(a, 0.0);
    body.angular_acceleration = vec4<f32>(alpha, 0.0);
    body_state[k] = body;
}

// How many points body k meets a wall with: a box its corners, a capsule's and a cylinder's two
// ends, a sphere one, a mesh its support vertices.
fn contact_point_count(k: u32) -> u32 {
    switch solids.solids[k].shape {
        case SOLID_BOX: {
            return 8u;
        }
#if SOLID_MESHES
        case SOLID_MESH: {
            var used = 0u;
            while (used < MESH_CONTACTS && body_mesh_contacts[k * MESH_CONTACTS + used].w > 0.0) {
                used++;
            }
            return used;
        }
#endif
        case SOLID_CAPSULE, SOLID_CYLINDER: {
            return 2u;
        }
        default: {
            return 1u;
        }
    }
}

// Contact point i of body k (at its current pose) against a wall of normal n: a box's corner i;
// the lowest point along n of a capsule's or a cylinder's end i; a mesh's support vertex i; a
// sphere's lowest point.
fn contact_point(k: u32, i: u32, n: vec3<f32>) -> vec3<f32> {
    let s = solids.solids[k];
    let body = body_state[k];
    let c = body.position.xyz;
    let q = body.rotation;
    let size = s.size.xyz;
    switch s.shape {
        case SOLID_BOX: {
            let corner = vec3<f32>(f32(i & 1u), f32((i >> 1u) & 1u), f32((i >> 2u) & 1u)) * 2.0 - vec3<f32>(1.0);
            return c + rotate(q, corner * size);
        }
        case SOLID_CAPSULE, SOLID_CYLINDER: {
            let axis = rotate(q, vec3<f32>(0.0, 1.0, 0.0));
            let end = c + (2.0 * f32(i) - 1.0) * size.y * axis;
            if (s.shape == SOLID_CAPSULE) {
                return end - size.x * n;
            }
            let across = n - dot(n, axis) * axis;
            let length_across = length(across);
            return select(end, end - size.x * across / length_across, length_across > 1e-6);
        }
#if SOLID_MESHES
        case SOLID_MESH: {
            return c + rotate(q, body_mesh_contacts[k * MESH_CONTACTS + i].xyz);
        }
#endif
        default: {
            return c - size.x * n;
        }
    }
}

// The impulse along the unit vector d at body k's point r (from its centre) that changes that
// point's speed along d by `speed_change`.
fn impulse_for(k: u32, q: vec4<f32>, r: vec3<f32>, d: vec3<f32>, speed_change: f32) -> f32 {
    let turn = inverse_inertia_times(k, q, cross(r, d));
    return speed_change / (body_params.bodies[k].inverse_inertia.w + dot(d, cross(turn, r)));
}

// Applies the impulse j d at body k's point r.
fn apply_impulse(k: u32, body: ptr<function, BodyState>, r: vec3<f32>, d: vec3<f32>, j: f32) {
    let q = (*body).rotation;
    (*body).velocity = vec4<f32>((*body).velocity.xyz + j * body_params.bodies[k].inverse_inertia.w * d, 0.0);
    (*body).angular_velocity = vec4<f32>((*body).angular_velocity.xyz + j * inverse_inertia_times(k, q, cross(r, d)), 0.0);
}

// Removes body k's overlap `depth` along n at its point p, reflects its velocity into the wall
// there with the restitution, and takes its sliding velocity there by Coulomb friction (at most
// the body's friction coefficient times the normal impulse).
fn resolve_contact(k: u32, n: vec3<f32>, p: vec3<f32>, depth: f32) {
    var body = body_state[k];
    body.position = vec4<f32>(body.position.xyz + depth * n, 0.0);
    let r = p + depth * n - body.position.xyz;
    let point_velocity = body.velocity.xyz + cross(body.angular_velocity.xyz, r);
    let normal_speed = dot(point_velocity, n);
    if (normal_speed < 0.0) {
        let q = body.rotation;
        let normal = impulse_for(k, q, r, n, -(1.0 + solids.restitution) * normal_speed);
        apply_impulse(k, &body, r, n, normal);
        let sliding = body.velocity.xyz + cross(body.angular_velocity.xyz, r);
        let tangential = sliding - dot(sliding, n) * n;
        let slip = length(tangential);
        if (slip > 0.0) {
            let t = tangential / slip;
            let friction = min(impulse_for(k, q, r, t, slip), body_params.bodies[k].reach.z * normal);
            apply_impulse(k, &body, r, t, -friction);
        }
    }
    body_state[k] = body;
}

// Body k against the domain's walls, and wrapped along its periodic axes.
fn keep_in_domain(k: u32) {
    for (var axis = 0u; axis < 3u; axis++) {
        var e = vec3<f32>(0.0);
        e[axis] = 1.0;
        if (params.inv_period[axis] > 0.0) {
            let period = params.domain_max[axis] - params.domain_min[axis];
            var body = body_state[k];
            let shift = -floor((body.position[axis] - params.domain_min[axis]) / period) * period;
            body.position[axis] += shift;
            body.previous_position[axis] += shift;
            body_state[k] = body;
            continue;
        }
        // Each contact point in turn, from the pose and velocity the ones before it left, over
        // several sweeps (sequential impulses: a box flat on the floor stops on all four corners).
        let points = contact_point_count(k);
        for (var sweep = 0u; sweep < CONTACT_SWEEPS; sweep++) {
            for (var i = 0u; i < points; i++) {
                let low = contact_point(k, i, e);
                if (low[axis] < params.domain_min[axis]) {
                    resolve_contact(k, e, low, params.domain_min[axis] - low[axis]);
                }
                let high = contact_point(k, i, -e);
                if (high[axis] > params.domain_max[axis]) {
                    resolve_contact(k, -e, high, high[axis] - params.domain_max[axis]);
                }
            }
        }
    }
}

// Bodies k and l as their bounding spheres: pushed apart, their approach reflected.
fn keep_apart(k: u32, l: u32) {
    var a = body_state[k];
    var b = body_state[l];
    let gap = b.position.xyz - a.position.xyz;
    let distance = length(gap);
    let overlap = body_params.bodies[k].reach.x + body_params.bodies[l].reach.x - distance;
    if (overlap <= 0.0 || distance <= 0.0) {
        return;
    }
    let n = gap / distance;
    let inverse_a = body_params.bodies[k].inverse_inertia.w;
    let inverse_b = body_params.bodies[l].inverse_inertia.w;
    let share = inverse_a / (inverse_a + inverse_b);
    a.position = vec4<f32>(a.position.xyz - overlap * share * n, 0.0);
    b.position = vec4<f32>(b.position.xyz + overlap * (1.0 - share) * n, 0.0);
    let approach = dot(b.velocity.xyz - a.velocity.xyz, n);
    if (approach < 0.0) {
        let impulse = -(1.0 + solids.restitution) * approach / (inverse_a + inverse_b);
        a.velocity = vec4<f32>(a.velocity.xyz - impulse * inverse_a * n, 0.0);
        b.velocity = vec4<f32>(b.velocity.xyz + impulse * inverse_b * n, 0.0);
    }
    body_state[k] = a;
    body_state[l] = b;
}

@compute @workgroup_size(64)
fn main(@builtin(local_invocation_index) lid: u32) {
#if OPEN_FLOW
    // The loads pass ran over the live particles: the blocks past its workgroups are older.
    let blocks = population.groups;
#else
    let blocks = arrayLength(&solid_load_partials) / (3u * MAX_SOLIDS);
#endif
    for (var k = 0u; k < MAX_SOLIDS; k++) {
        if (!is_body(k)) {
            continue;
        }
        var load = array<vec4<f32>, 3>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
        for (var w = lid; w < blocks; w += BODY_THREADS) {
            for (var c = 0u; c < 3u; c++) {
                load[c] += solid_load_partials[3u * (MAX_SOLIDS * w + k) + c];
            }
        }
        load_sums[lid] = load;
        for (var stride = BODY_THREADS / 2u; stride > 0u; stride = stride >> 1u) {
            workgroupBarrier();
            if (lid < stride) {
                for (var c = 0; c < 3; c++) {
                    load_sums[lid][c] += load_sums[lid + stride][c];
                }
            }
        }
        workgroupBarrier();
        if (lid == 0u) {
            integrate_body(k, load_sums[0]);
        }
        workgroupBarrier();
    }
    if (lid == 0u && state.dt > 0.0) {
        for (var k = 0u; k < MAX_SOLIDS; k++) {
            for (var l = k + 1u; l < MAX_SOLIDS; l++) {
                if (is_body(k) && is_body(l)) {
                    keep_apart(k, l);
                }
            }
        }
        for (var k = 0u; k < MAX_SOLIDS; k++) {
            if (is_body(k)) {
                keep_in_domain(k);
            }
        }
    }
}
