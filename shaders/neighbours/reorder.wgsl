// Reorders every particle attribute into cell order (coherent memory for the neighbour passes).
// in:  params, sorted_order (old index of the particle now at i), position, velocity,
//      particle_id (all in the old order)
// out: sorted_position, sorted_velocity, sorted_id

@group(0) @binding(auto) var<storage, read> sorted_order: array<u32>;
@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> particle_id: array<u32>;
@group(0) @binding(auto) var<storage, read_write> sorted_position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> sorted_velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> sorted_id: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i >= live_count()) {
        return;
    }
    let source = sorted_order[i];
    sorted_position[i] = position[source];
    sorted_velocity[i] = velocity[source];
    sorted_id[i] = particle_id[source];
}
