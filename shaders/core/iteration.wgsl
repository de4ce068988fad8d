// An iteration loop decided on the GPU (src/sim/program/iteration.rs): the host records the
// loop's body max_iterations times, each body dispatch reading its workgroup counts from
// `loop_dispatch` (indirect), and after every iteration `end_iteration` reads the error the body
// reported (iteration_error.wgsl), decides whether the loop is done, and if so writes zero
// workgroup counts, so the iterations left cost an empty dispatch each and no CPU round trip.
//   begin_loop:    loop_state = 0 (but its running total and maximum), loop_dispatch = the body's
//                  full sizes
//   end_iteration: mean error = sum(loop_error) / error_items (summed in a fixed order, so the
//                  decision is deterministic); done when iterations >= min_iterations and the mean
//                  error <= tolerance (converged), or iterations = max_iterations
// in:  loop_control (host-written), loop_error (the body's per-workgroup partial sums);
//      population (OPEN_FLOW: composed after core/common)
// out: loop_state (iterations run, done, converged, the last mean error), loop_dispatch

const MAX_LOOP_DISPATCHES: u32 = 8u;

struct LoopControl {
    max_iterations: u32,
    min_iterations: u32,
    tolerance: f32,
    // the mean error is the partial sums' total over this many items
    error_items: u32,
    // how many of loop_error's entries the body writes (its workgroups)
    partial_count: u32,
    dispatch_count: u32,
    _pad0: u32,
    _pad1: u32,
    // the full workgroup counts (x, y, z) of the body's dispatches, in recording order, and (w)
    // the workgroup size of one that runs over the particles (0 for the others)
    sizes: array<vec4<u32>, MAX_LOOP_DISPATCHES>,
}

struct LoopState {
    iterations: u32,
    done: u32,
    converged: u32,
    error: f32,
    // iterations over every step since the program was built (statistics average it per step)
    total_iterations: u32,
    // the largest final error of any step since the statistics last read it (they reset it)
    max_error: f32,
}

@group(0) @binding(auto) var<uniform> loop_control: LoopControl;
@group(0) @binding(auto) var<storage, read_write> loop_state: LoopState;
@group(0) @binding(auto) var<storage, read_write> loop_dispatch: array<u32>;
@group(0) @binding(auto) var<storage, read> loop_error: array<f32>;

const LOOP_REDUCTION: u32 = 256u;

var<workgroup> error_sums: array<f32, LOOP_REDUCTION>;
var<workgroup> finished: u32;

// Dispatch d's full size: with open flow, a pass over the particles (sizes[d].w, its workgroup
// size, > 0) covers the live ones only.
fn body_size(d: u32) -> vec3<u32> {
#if OPEN_FLOW
    let per_particle = loop_control.sizes[d].w;
    if (per_particle > 0u) {
        return vec3<u32>(live_workgroups(population.alive, per_particle), 1u);
    }
#endif
    return loop_control.sizes[d].xyz;
}

// The error is the mean over this many items, reported by this many workgroups: with open flow
// the live particles and the workgroups over them.
fn error_items() -> u32 {
#if OPEN_FLOW
    return population.alive;
#else
    return loop_control.error_items;
#endif
}

fn error_partials() -> u32 {
#if OPEN_FLOW
    return population.groups;
#else
    return loop_control.partial_count;
#endif
}

// The body's dispatch sizes times `scale` (1: run, 0: skip).
fn write_dispatches(scale: u32) {
    for (var d = 0u; d < loop_control.dispatch_count; d++) {
        let size = body_size(d) * scale;
        loop_dispatch[3u * d] = size.x;
        loop_dispatch[3u * d + 1u] = size.y;
        loop_dispatch[3u * d + 2u] = size.z;
    }
}

@compute @workgroup_size(1)
fn begin_loop() {
    loop_state.iterations = 0u;
    loop_state.done = 0u;
    loop_state.converged = 0u;
    loop_state.error = 0.0;
    write_dispatches(1u);
}

@compute @workgroup_size(256)
fn end_iteration(@builtin(local_invocation_index) lid: u32) {
    // A finished loop's remaining iterations skip the reduction (and its barriers) entirely.
    if (lid == 0u) {
        finished = loop_state.done;
    }
    if (workgroupUniformLoad(&finished) != 0u) {
        return;
    }
    var own = 0.0;
    let partials = error_partials();
    for (var k = lid; k < partials; k += LOOP_REDUCTION) {
        own += loop_error[k];
    }
    error_sums[lid] = own;
    for (var stride = LOOP_REDUCTION / 2u; stride > 0u; stride = stride >> 1u) {
        workgroupBarrier();
        if (lid < stride) {
            error_sums[lid] += error_sums[lid + stride];
        }
    }
    workgroupBarrier();
    if (lid != 0u || loop_state.done != 0u) {
        return;
    }
    let iterations = loop_state.iterations + 1u;
    let error = error_sums[0] / f32(max(error_items(), 1u));
    let converged = iterations >= loop_control.min_iterations && error <= loop_control.tolerance;
    loop_state.iterations = iterations;
    loop_state.error = error;
    loop_state.total_iterations += 1u;
    if (converged || iterations >= loop_control.max_iterations) {
        loop_state.done = 1u;
        loop_state.max_error = max(loop_state.max_error, error);
        loop_state.converged = select(0u, 1u, converged);
        write_dispatches(0u);
    }
}
