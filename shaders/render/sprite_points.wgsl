// Particles as flat points: one point per particle (vertex_index = particle index, a point list:
// a pixel each, whatever the distance), unshaded, in the colour mode's colour. For counts where
// spheres would be smaller than a pixel anyway, at a fraction of their cost.
// in:  frame (frame.wgsl), sprites.wgsl (the parameters, buffers and colours)
// out: the particle's colour and depth at its pixel

struct PointVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) albedo: vec3<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) particle: u32) -> PointVertex {
    var out: PointVertex;
    out.clip = frame.projection * frame.view * vec4<f32>(position[particle].xyz, 1.0);
    out.albedo = albedo_of(particle);
    return out;
}

@fragment
fn fs_main(v: PointVertex) -> @location(0) vec4<f32> {
    return target_colour(v.albedo);
}
