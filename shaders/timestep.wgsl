// The adaptive time step, on one thread, from this step's maxima:
//   dt = min(cfl h / (c0 + v_max), 0.125 h^2 / nu, 0.25 sqrt(h / a_max)), clamped to [dt_min, dt_max]
// (or the scene's fixed dt), shortened so the step ends exactly at params.target_time; once the
// target is reached dt is 0 and the remaining steps of a batch change nothing.
// in/out: state (reads and resets the maxima; advances dt, time, steps)

@group(0) @binding(0) var<uniform> params: SimParams;
@group(0) @binding(1) var<storage, read_write> state: StepState;

@compute @workgroup_size(1)
fn main() {
    let v_max = bitcast<f32>(atomicLoad(&state.max_speed_bits));
    let a_max = bitcast<f32>(atomicLoad(&state.max_acceleration_bits));
    atomicStore(&state.max_speed_bits, 0u);
    atomicStore(&state.max_acceleration_bits, 0u);
    let h = params.h;
    var bound = params.cfl * h / (params.sound_speed + v_max);
    if (params.kinematic_viscosity > 0.0) {
        bound = min(bound, 0.125 * h * h / params.kinematic_viscosity);
    }
    if (a_max > 0.0) {
        bound = min(bound, 0.25 * sqrt(h / a_max));
    }
    var dt = clamp(bound, params.dt_min, params.dt_max);
    let below_dt_min = bound < params.dt_min;
    if (params.dt_fixed > 0.0) {
        dt = params.dt_fixed;
    }
    let controller_dt = dt;
    let remaining = params.target_time - state.time;
    if (remaining <= 1e-7 * max(1.0, abs(params.target_time))) {
        dt = 0.0;
    } else {
        dt = min(dt, remaining);
    }
    state.dt = dt;
    // The diagnostics describe the last step that advanced time, so they stay consistent with
    // last_step_dt when the steps after a reached target change nothing.
    if (dt > 0.0) {
        state.last_max_speed = v_max;
        state.last_max_acceleration = a_max;
        state.last_dt_bound = bound;
        let y = dt - state.time_compensation;
        let t = state.time + y;
        state.time_compensation = (t - state.time) - y;
        state.time = t;
        state.steps += 1u;
        state.last_step_dt = controller_dt;
        state.steps_below_dt_min += u32(below_dt_min);
    }
}
