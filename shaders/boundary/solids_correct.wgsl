// The solids' position and velocity correction after a displacement (src/boundary/solids/mod.rs):
// a particle that ends it inside a solid is put back where it entered the solid (found by
// bisection along the displacement, so a thin wall is never crossed to its far side), or, if it
// started inside, moved out along the normal; then, as at the box walls, its velocity into the
// solid is reversed and scaled by the restitution and its tangential velocity reduced by the
// friction. A moving solid (MOVING_SOLIDS) is met where it is: the displacement spans `span`
// seconds up to state.time (the step's dt at integration, 0 within a projection), the bisection
// tests each point of it against the solid's pose at that point's time, a particle put back is
// carried with the solid from the entry to the end, and the velocity is reflected relative to
// the wall's. A body takes the particle's change of momentum, reversed (DYNAMIC_BODIES:
// boundary/body_impulses.wgsl): within a projection, m times the correction over projection_dt.
// The integration hook (boundary_correct); returns whether the particle had to be put back.
// in:  params, state.time, solids (boundary/solids_params.wgsl)

// Halvings of the step that find where it entered the solid: to 1/4096 of the step.
const SOLID_ENTRY_BISECTIONS: i32 = 12;
// A particle moved out along the normal ends this fraction of h outside.
const SOLID_CLEARANCE: f32 = 1e-4;

// Solid k at the fraction f of a displacement spanning `span` seconds up to state.time (a body:
// between its pose at the step's start and its new one; within a projection, where it is).
fn solid_during(k: u32, span: f32, f: f32) -> Solid {
#if DYNAMIC_BODIES
    if (is_body(k)) {
        if (span > 0.0) {
            return body_solid_between(solids.solids[k], k, f);
        }
        return body_solid(solids.solids[k], k, false);
    }
#endif
#if MOVING_SOLIDS
    return posed_solid(solids.solids[k], k, state.time - (1.0 - f) * span);
#else
    return solids.solids[k];
#endif
}


fn solids_correct(moved: vec3<f32>, span: f32, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    var corrected = false;
    for (var k = 0u; k < solids.count; k++) {
        let s = solid_during(k, span, 1.0);
        let surface = solid_surface(s, *x);
        if (surface.x >= 0.0) {
            continue;
        }
        corrected = true;
#if DYNAMIC_BODIES
#if POSITION_BASED
        let uncorrected = *x;
#endif
#endif
        var normal = surface.yzw;
        let start = *x - moved;
        if (solid_surface(solid_during(k, span, 0.0), start).x >= 0.0) {
            var outside = 0.0;
            var inside = 1.0;
            for (var i = 0; i < SOLID_ENTRY_BISECTIONS; i++) {
                let middle = 0.5 * (outside + inside);
                if (solid_surface(solid_during(k, span, middle), start + middle * moved).x >= 0.0) {
                    outside = middle;
                } else {
                    inside = middle;
                }
            }
            *x = start + outside * moved;
#if MOVING_SOLIDS
            // Carried with the solid from where it entered to where the solid ends (within a
            // projection, which takes no time, it is there already).
            if (span > 0.0) {
                let entered = solid_during(k, span, outside);
                let local = rotate(vec4<f32>(-entered.rotation.xyz, entered.rotation.w), *x - entered.position.xyz);
                *x = s.position.xyz + rotate(s.rotation, local);
            }
#endif
            normal = solid_surface(s, *x).yzw;
        } else {
            *x += (SOLID_CLEARANCE * params.h - surface.x) * normal;
        }
#if DYNAMIC_BODIES
        let before = *v;
#endif
#if MOVING_SOLIDS
        // Where the displacement ends.
        let wall = point_velocity(solid_moving(k, state.time), *x);
        *v -= wall;
#endif
        let normal_speed = dot(*v, normal);
        let tangential = (*v - normal_speed * normal) * (1.0 - solids.friction);
        *v = tangential + select(normal_speed, -solids.restitution * normal_speed, normal_speed < 0.0) * normal;
#if MOVING_SOLIDS
        *v += wall;
#endif
#if DYNAMIC_BODIES
        // The body takes what the particle's velocity lost (boundary/body_impulses.wgsl). Within
        // a projection (span 0: PBF) the velocity is not the particle's, which follows its
        // positions over the projection's dt: the body takes the reaction of that.
        if (is_body(k) && span > 0.0) {
            add_body_impulse(k, params.mass * (before - *v), *x);
        }
#if POSITION_BASED
        if (is_body(k) && span == 0.0) {
            add_body_impulse(k, params.mass * (uncorrected - *x) / projection_dt(), *x);
        }
#endif
#endif
    }
    return corrected;
}
