// The scene's force fields (FORCE_FIELDS): uniform accelerations and linear damping inside
// axis-aligned regions (everywhere without one), and point attractors falling linearly to zero
// at their radius. The f64 twin is src/reference/mod.rs `field_acceleration`.
// in:  forces (forces/params.wgsl)
// out: field_acceleration(x, v), the sum over the fields

#if FORCE_FIELDS
fn in_region(field: ForceField, x: vec3<f32>) -> bool {
    let inside = all(x >= field.region_min.xyz) && all(x <= field.region_max.xyz);
    return field.region_max.w == 0.0 || inside;
}

fn field_acceleration(x: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    var a = vec3<f32>(0.0);
    for (var f = 0u; f < forces.field_count; f++) {
        let field = forces.fields[f];
        if (field.kind == FIELD_UNIFORM) {
            if (in_region(field, x)) {
                a += field.vector.xyz;
            }
        } else if (field.kind == FIELD_DAMPING) {
            if (in_region(field, x)) {
                a -= field.vector.w * v;
            }
        } else {
            let d = field.vector.xyz - x;
            let dist = length(d);
            let radius = field.region_min.w;
            if (dist < radius && dist > 1e-6 * radius) {
                a += field.vector.w * (1.0 - dist / radius) * d / dist;
            }
        }
    }
    return a;
}
#endif
