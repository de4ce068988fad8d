// Neighbour visiting from the list an earlier pass of the step recorded (record.wgsl): the same
// neighbours in the same order as the grid walk, each separation computed as the walk computes
// it (visit_candidate), so a pass's sums are bit for bit those of the walk, without searching the
// cells or testing the candidates outside h. A particle whose neighbours overflowed the list
// walks the grid.
// in:  what visit.wgsl reads, neighbour_list, neighbour_count

@group(0) @binding(auto) var<storage, read> neighbour_list: array<u32>;
@group(0) @binding(auto) var<storage, read> neighbour_count: array<u32>;

fn note_neighbour(i: u32, j: u32) {}

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    let count = neighbour_count[i];
    let stride = params.particle_count;
    if (count > arrayLength(&neighbour_list) / stride) {
        walk_grid(i, x_i);
        return;
    }
    let h2 = params.h * params.h;
    for (var k = 0u; k < count; k++) {
        let j = neighbour_list[k * stride + i];
        visit_candidate(i, j, x_i, sorted_position[j].xyz, h2);
    }
}
