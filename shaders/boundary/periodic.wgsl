// The periodic boundary model (src/boundary/periodic.rs): along a periodic axis the two faces of
// the box are joined, so what leaves through one face enters through the other. params.inv_period
// is 1 / period along such an axis and 0 along a wall axis, so the same arithmetic leaves wall
// axes alone. The neighbour search does the rest of what a periodic axis means: minimum-image
// distances and wrapped cell ranges (neighbours/visit.wgsl, under PERIODIC).
//   periodic_correct: the integration hook (boundary_correct), run before the walls'
// in:  params

// A particle that left through a periodic face comes back in through the opposite one. Wrapping
// is not a correction: it returns false.
fn periodic_correct(moved: vec3<f32>, span: f32, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    *x = *x - (params.domain_max - params.domain_min) * floor((*x - params.domain_min) * params.inv_period);
    return false;
}
