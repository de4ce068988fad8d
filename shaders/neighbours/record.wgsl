// Neighbour visiting that also keeps each particle's neighbours for the passes after it
// (listed.wgsl; src/sim/neighbours/list.rs): the grid walk (visit.wgsl), with neighbour j of i
// stored at neighbour_list[k * particle_count + i] in the walk's order, k its rank (so a
// workgroup's invocations read consecutive words), and their number at neighbour_count[i]. The
// list holds `capacity` = len(neighbour_list) / particle_count neighbours a particle; one with
// more keeps its full count and its first `capacity`, and listed.wgsl walks the grid for it.
// Valid while the sorted positions stay as they were (within one DFSPH step).
// in:  what visit.wgsl reads
// out: neighbour_list, neighbour_count

@group(0) @binding(auto) var<storage, read_write> neighbour_list: array<u32>;
@group(0) @binding(auto) var<storage, read_write> neighbour_count: array<u32>;

var<private> neighbours_noted: u32;
var<private> list_capacity: u32;

fn note_neighbour(i: u32, j: u32) {
    if (neighbours_noted < list_capacity) {
        neighbour_list[neighbours_noted * params.particle_count + i] = j;
    }
    neighbours_noted++;
}

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    neighbours_noted = 0u;
    list_capacity = arrayLength(&neighbour_list) / params.particle_count;
    walk_grid(i, x_i);
    neighbour_count[i] = neighbours_noted;
}
