// The separation of two particles: a - b, along a periodic axis to b's nearest image (the period
// is more than 2h, so at most one image is within h). params.inv_period is 0 along a wall axis,
// which nearest_image leaves alone.
// in: params

#if PERIODIC
fn nearest_image(x_ij: vec3<f32>) -> vec3<f32> {
    return x_ij - (params.domain_max - params.domain_min) * round(x_ij * params.inv_period);
}
#endif

fn separation(a: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
#if PERIODIC
    return nearest_image(a - b);
#else
    return a - b;
#endif
}
