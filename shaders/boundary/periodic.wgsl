// The periodic boundary model (src/boundary/periodic.rs): along a periodic axis the two faces of
// the box are joined, so distances are to the nearest image and what leaves through one face
// enters through the other. params.inv_period is 1 / period along such an axis and 0 along a
// wall axis, so the same arithmetic leaves wall axes alone.
//   nearest_image:    used by the neighbour visit (neighbours/visit.wgsl) under PERIODIC
//   periodic_correct: the integration hook (boundary_correct), before the walls'
// in:  params

// x_i - x_j to the nearest image of j (the period is more than 2h, so at most one is within h).
fn nearest_image(x_ij: vec3<f32>) -> vec3<f32> {
    return x_ij - (params.domain_max - params.domain_min) * round(x_ij * params.inv_period);
}

// A particle that left through a periodic face comes back in through the opposite one. Wrapping
// is not a correction: it returns false.
fn periodic_correct(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    *x = *x - (params.domain_max - params.domain_min) * floor((*x - params.domain_min) * params.inv_period);
    return false;
}
