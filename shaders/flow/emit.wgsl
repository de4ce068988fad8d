// The nozzles, first in the step of a scene with emitters (src/sim/flow.rs; src/flow/mod.rs has
// the rules), at the step's start time t:
//   drive: a live particle in an active nozzle's barrel (within radius + s/2 of its axis, from
//          one spacing s behind its plane to two ahead) moves at the jet's velocity, speed d, so
//          a nozzle under the surface pushes the fluid out of its way as a real one does;
//   emit:  one workgroup. For each nozzle, each layer k due since the last step (the newest
//          MAX_LAYERS_PER_STEP; older ones are left out, counted blocked): its points
//          p = c + x u + y v + speed (t - t_k) d, those nearer than the clearance to a particle
//          already there left out (blocked). The rest are appended at slots alive.. in point order
//          (a workgroup prefix sum gives each its slot, so the order, and every run, is
//          deterministic), with velocity speed d and the next ids. A layer that would not fit in
//          the slots is left out whole (refused).
// The overlap test walks the grid the last step sorted (cell_start, sorted_position) but reads
// the particles where they are now (position): none moved more than cfl h since, so the cells
// within h of a point hold every particle within the clearance of it for cfl <= 0.6.
// Only thread 0 reads and writes `population`; the others get what they need through workgroup
// memory, loaded uniformly so the barriers stay in uniform control flow.
// in:  params, state.time, flow, nozzle_points, cell_start, sorted_position (visit.wgsl)
// in/out: position, velocity, particle_id, population, live_dispatch; dfsph_carried
//         (FLOW_WARM_START: zeroed, an emitted particle has no warm start)

const EMIT_THREADS: u32 = 256u;
// Most layers one nozzle emits in a step: the CFL condition keeps a step far shorter than this
// many layer intervals (it moves the jet by at most cfl h, a spacing or two at the defaults).
const MAX_LAYERS_PER_STEP: u32 = 4u;

@group(0) @binding(auto) var<storage, read_write> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> particle_id: array<u32>;
@group(0) @binding(auto) var<storage, read> nozzle_points: array<vec2<f32>>;
#if FLOW_WARM_START
@group(0) @binding(auto) var<storage, read_write> dfsph_carried: array<vec2<f32>>;
#endif

var<workgroup> scan: array<u32, EMIT_THREADS>;
// thread 0's decisions, for every thread: (first layer, layers due), (fits, first slot, next id)
var<workgroup> layer_span: vec2<u32>;
var<workgroup> placement: vec3<u32>;
var<private> candidate: vec3<f32>;
var<private> crowded: bool;
// bit c: this invocation's point of chunk c of the layer is clear (clear_points found it; a
// layer has at most 1024 points, 4 chunks), so place_layer does not walk the grid again
var<private> clear_chunks: u32;

@compute @workgroup_size(WORKGROUP_SIZE)
fn drive(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
         @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    let t = state.time;
    let x = position[i].xyz;
    for (var e = 0u; e < flow.nozzle_count; e++) {
        let n = flow.nozzles[e];
        if (t < n.start || t >= n.stop) {
            continue;
        }
        let along = dot(x - n.centre, n.direction);
        let across = length(x - n.centre - along * n.direction);
        if (along >= -flow.spacing && along < 2.0 * flow.spacing && across <= n.radius + 0.5 * flow.spacing) {
            velocity[i] = vec4<f32>(n.speed * n.direction, 0.0);
        }
    }
}

// Layers with t_k = start + k interval <= t and t_k < stop.
fn layers_due(n: Nozzle, t: f32) -> u32 {
    if (t < n.start) {
        return 0u;
    }
    var due = u32(floor((t - n.start) / n.interval)) + 1u;
    if (n.stop < 3.0e38) {
        due = min(due, u32(ceil((n.stop - n.start) / n.interval - 1e-6)));
    }
    return due;
}

fn interact(i: u32, j: u32, x_ij: vec3<f32>, r2: f32) {
    var d = candidate - position[j].xyz;
#if PERIODIC
    d = nearest_image(d);
#endif
    crowded = crowded || dot(d, d) < flow.clearance2;
}

// Point `index` of nozzle n's layer, `shift` along the jet.
fn layer_point(n: Nozzle, index: u32, shift: f32) -> vec3<f32> {
    let o = nozzle_points[n.first_point + index];
    return n.centre + o.x * n.u + o.y * n.v + shift * n.direction;
}

// Whether point `index` of nozzle n's layer, `shift` along the jet, is emitted: a point of the
// layer, inside the domain, clear of the fluid.
fn is_clear(n: Nozzle, index: u32, shift: f32) -> bool {
    if (index >= n.point_count) {
        return false;
    }
    candidate = layer_point(n, index, shift);
    if (any(candidate < params.domain_min) || any(candidate > params.domain_max)) {
        return false;
    }
    crowded = false;
    walk_grid(0u, candidate);
    return !crowded;
}

// Inclusive prefix sum of `flag` over the workgroup (Hillis-Steele); the chunk's total is then
// scan[EMIT_THREADS - 1].
fn prefix_sum(lid: u32, flag: u32) -> u32 {
    workgroupBarrier();
    scan[lid] = flag;
    for (var offset = 1u; offset < EMIT_THREADS; offset = offset << 1u) {
        workgroupBarrier();
        let add = select(0u, scan[lid - offset], lid >= offset);
        workgroupBarrier();
        scan[lid] += add;
    }
    workgroupBarrier();
    return scan[lid];
}

// How many points of the layer `shift` along nozzle n's jet are clear (the same on every
// thread); each invocation keeps which of its own are in clear_chunks.
fn clear_points(n: Nozzle, shift: f32, lid: u32) -> u32 {
    var total = 0u;
    clear_chunks = 0u;
    let chunks = (n.point_count + EMIT_THREADS - 1u) / EMIT_THREADS;
    for (var c = 0u; c < chunks; c++) {
        let clear = is_clear(n, c * EMIT_THREADS + lid, shift);
        clear_chunks |= select(0u, 1u << c, clear);
        prefix_sum(lid, select(0u, 1u, clear));
        total += scan[EMIT_THREADS - 1u];
    }
    return total;
}

// Appends the points clear_points found clear at slots first.., ids from `id`.
fn place_layer(n: Nozzle, shift: f32, lid: u32, first: u32, id: u32) {
    var base = first;
    let chunks = (n.point_count + EMIT_THREADS - 1u) / EMIT_THREADS;
    for (var c = 0u; c < chunks; c++) {
        let clear = ((clear_chunks >> c) & 1u) == 1u;
        let rank = prefix_sum(lid, select(0u, 1u, clear));
        if (clear) {
            let slot = base + rank - 1u;
            position[slot] = vec4<f32>(layer_point(n, c * EMIT_THREADS + lid, shift), 1.0);
            velocity[slot] = vec4<f32>(n.speed * n.direction, 0.0);
            particle_id[slot] = id + (slot - first);
#if FLOW_WARM_START
            dfsph_carried[slot] = vec2<f32>(0.0);
#endif
        }
        base += scan[EMIT_THREADS - 1u];
    }
}

@compute @workgroup_size(256)
fn emit(@builtin(local_invocation_index) lid: u32) {
    let t = state.time;
    for (var e = 0u; e < flow.nozzle_count; e++) {
        let n = flow.nozzles[e];
        if (lid == 0u) {
            let due = layers_due(n, t);
            let first = max(population.layers[e], due - min(due, MAX_LAYERS_PER_STEP));
            population.blocked += (first - min(first, population.layers[e])) * n.point_count;
            population.layers[e] = due;
            layer_span = vec2<u32>(first, due);
        }
        let span = workgroupUniformLoad(&layer_span);
        for (var k = span.x; k < span.y; k++) {
            let shift = n.speed * (t - (n.start + f32(k) * n.interval));
            let clear = clear_points(n, shift, lid);
            if (lid == 0u) {
                let fits = population.alive + clear <= params.particle_count;
                placement = vec3<u32>(select(0u, 1u, fits), population.alive, population.next_id);
                population.blocked += n.point_count - clear;
                if (fits) {
                    set_live(population.alive + clear);
                    population.emitted += clear;
                    population.next_id += clear;
                } else {
                    population.refused += clear;
                }
            }
            let placed = workgroupUniformLoad(&placement);
            if (placed.x == 1u) {
                place_layer(n, shift, lid, placed.y, placed.z);
            }
        }
        // Thread 0 writes layer_span for the next nozzle only once every thread has read it.
        workgroupBarrier();
    }
}
