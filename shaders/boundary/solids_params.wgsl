// The solids' parameter block (src/boundary/solids/mod.rs `SolidsParams`, the `solids` uniform):
// the scene's solids (boundary/solid_shapes.wgsl) and what their hooks share, and each solid
// where the passes see it and how its points move: by its script under MOVING_SOLIDS
// (boundary/solid_motion.wgsl), as a body under DYNAMIC_BODIES (boundary/bodies_state.wgsl).
// Composed after solid_shapes.wgsl.
// in: solids, state.time (and state.dt in a pass after the time step)

const MAX_SOLIDS: u32 = 8u;

struct SolidsParams {
    count: u32,
    // the integration correction's (solids_correct.wgsl)
    restitution: f32,
    friction: f32,
    // the forces pass's factor on every pressure acceleration (Scene::gradient_calibration):
    // the loads readout applies it too
    gradient_calibration: f32,
    solids: array<Solid, 8>,
}

@group(0) @binding(auto) var<uniform> solids: SolidsParams;

#if DYNAMIC_BODIES
// PBF's slot of particle i and solid k in `pbf_body_kick`, solids.count slots a particle (in the
// step's sorted order): the velocity this step's projection gave the particle with the solid's
// push (xyz), summed over its iterations (solver/pbf/project.wgsl) from zero at its start
// (solver/pbf/positions.wgsl `begin`); a body's pressure load is its reaction
// (measure/solid_loads.wgsl).
fn body_kick_slot(i: u32, k: u32) -> u32 {
    return i * solids.count + k;
}
#endif

#if MOVING_SOLIDS
// The time the step's forces see the solids at, its start: state.time in the passes before the
// time step advances it, state.time - state.dt in a pass after it (AFTER_TIME_STEP: the loads).
fn solids_time() -> f32 {
#if AFTER_TIME_STEP
    return state.time - state.dt;
#else
    return state.time;
#endif
}

// How solid k's points move at t (a body: as the bodies pass last left it).
fn solid_moving(k: u32, t: f32) -> SolidKinematics {
#if DYNAMIC_BODIES
    if (is_body(k)) {
        return body_kinematics(k);
    }
#endif
    return solid_kinematics(solids.solids[k], k, t);
}
#endif

// Solid k where the step's forces see it.
fn solid_at(k: u32) -> Solid {
#if MOVING_SOLIDS
    return solid_where(solids.solids[k], k, solids_time());
#else
    return solids.solids[k];
#endif
}
