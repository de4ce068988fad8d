// The adaptive time step, on one thread, from this step's maxima:
//   bound = min(cfl h / (c0 + v_max) (c0 = 0 for DFSPH), 0.125 (h/2)^2 / nu, 0.25 sqrt(h / a_max)) * dt_scale
// with v_max no lower than the fastest scripted solid's point (params.solid_speed).
// The viscous bound is the explicit diffusion limit on the smoothing length h/2 (h is the
// support radius): on h itself, a Poiseuille channel grows a checkerboard velocity mode.
//   dt = clamp(bound, dt_min, dt_max)   (or the scene's fixed dt times dt_scale)
// dt_scale is halved after a step whose speed is above limits.max_mach c0 (a smaller dt cannot
// make such a flow weakly compressible again, so this ends at dt_min unless the flow slows), or
// whose density error is above limits.max_density_error and still growing (an impact that peaks
// and relaxes costs a few halvings, a blow-up keeps halving until dt_min); it is held while the
// density error is above its limit but falling, and recovers by 10% per step within the
// limits. A bound below dt_min, or any fault, stops the run: dt is 0 from then on, so the state
// stays the last good one. dt is shortened so the step ends exactly at params.target_time; once
// the target is reached dt is 0 and the remaining steps of a batch change nothing.
// in:     params, forces.kinematic_viscosity (forces/params.wgsl)
// in/out: state (reads and resets the maxima; advances dt, time, steps; may record a fault)

// The smallest of the stability conditions, and which one it was.
fn stability_bound(v_max: f32, a_max: f32) -> vec2<f32> {
    let h = params.h;
    // DFSPH has no sound speed: at rest its CFL bound is unlimited (the clamp to dt_max decides).
    var bound = params.cfl * h / max(params.sound_speed + v_max, 1e-30);
    var limit = LIMIT_CFL;
    let viscous = 0.03125 * h * h / forces.kinematic_viscosity;
    if (forces.kinematic_viscosity > 0.0 && viscous < bound) {
        bound = viscous;
        limit = LIMIT_VISCOUS;
    }
    if (a_max > 0.0 && 0.25 * sqrt(h / a_max) < bound) {
        bound = 0.25 * sqrt(h / a_max);
        limit = LIMIT_FORCE;
    }
    return vec2<f32>(bound, f32(limit));
}

@compute @workgroup_size(1)
fn main() {
    let v_max = bitcast<f32>(atomicLoad(&state.max_speed_bits));
    let a_max = bitcast<f32>(atomicLoad(&state.max_acceleration_bits));
    let density_error = bitcast<f32>(atomicLoad(&state.max_density_error_bits));
    atomicStore(&state.max_speed_bits, 0u);
    atomicStore(&state.max_acceleration_bits, 0u);
    atomicStore(&state.max_density_error_bits, 0u);
    let remaining = params.target_time - state.time;
    let target_reached = remaining <= 1e-7 * max(1.0, abs(params.target_time));
    if (has_fault() || target_reached) {
        state.dt = 0.0;
        return;
    }
    // The cut responds to the step just evaluated, once per step that advances time; last_max_*
    // still hold the previous step's maxima here.
    let density_over = density_error > params.max_density_error;
    let speed_over = v_max > params.speed_bound;
    let density_growing = density_over && density_error > state.last_max_density_error;
    if (density_growing || speed_over) {
        state.dt_scale *= 0.5;
        state.dt_cuts += 1u;
        state.last_cut = select(LIMIT_SPEED_CUT, LIMIT_DENSITY_CUT, density_growing);
    } else if (!density_over && !speed_over) {
        state.dt_scale = min(1.0, state.dt_scale * 1.1);
    }
    // A scripted solid moves the fluid it meets at its own speed within the step.
    var solid_speed = params.solid_speed;
#if DYNAMIC_BODIES
    solid_speed = max(solid_speed, bodies_speed_bound());
#endif
    let stability = stability_bound(max(v_max, solid_speed), a_max);
    // The cuts are what limits dt only while the uncut bound would still be acceptable.
    var limit = u32(stability.y);
    if (state.dt_scale < 1.0 && stability.x >= params.dt_min) {
        limit = state.last_cut;
    }
    var bound = stability.x * state.dt_scale;
    var dt = bound;
    if (params.dt_fixed > 0.0) {
        dt = params.dt_fixed * state.dt_scale;
        bound = dt;
        if (state.dt_scale >= 1.0) {
            limit = LIMIT_FIXED;
        }
    } else if (dt > params.dt_max) {
        dt = params.dt_max;
        limit = LIMIT_DT_MAX;
    }
    state.last_max_speed = v_max;
    state.last_max_acceleration = a_max;
    state.last_max_density_error = density_error;
    state.last_dt_bound = bound;
    state.dt_limit = limit;
    if (bound < params.dt_min) {
        record_fault(limit, FAULT_DT_BELOW_MIN, state.steps + 1u);
        state.dt = 0.0;
        return;
    }
    // The diagnostics describe the last step that advanced time, so they stay consistent with
    // last_step_dt when the steps after a reached target change nothing.
    state.last_step_dt = dt;
    dt = min(dt, remaining);
    state.dt = dt;
    let y = dt - state.time_compensation;
    let t = state.time + y;
    state.time_compensation = (t - state.time) - y;
    state.time = t;
    state.steps += 1u;
}
