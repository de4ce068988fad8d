// Neighbour visiting by the grid walk alone (visit.wgsl), the passes' default: every pass that
// calls visit_neighbours searches the cells again.
// in:  what visit.wgsl reads

fn note_neighbour(i: u32, j: u32) {}

fn visit_neighbours(i: u32, x_i: vec3<f32>) {
    walk_grid(i, x_i);
}
