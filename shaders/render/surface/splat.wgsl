// Screen-space surface, pass 1: every particle as a sphere impostor (render/impostor.wgsl, as
// the sprites), whose fragments write no colour: they keep the
// nearest sphere's view distance per pixel (an atomic max of its depth code) and add the ray's
// chord through the sphere to the pixel's thickness (fixed point, so the sum does not depend on
// the order fragments arrive in). Both images are cleared before the pass. Spray is left out
// (its quads collapse to a point outside the view): spray.wgsl draws it.
// in:  frame, impostor.wgsl, surface (with is_spray), position
// out: surface_depth (atomic depth codes), surface_thickness (atomic fixed-point metres)

@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read_write> surface_depth: array<atomic<u32>>;
@group(0) @binding(auto) var<storage, read_write> surface_thickness: array<atomic<u32>>;

struct SplatVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) quad_point: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @builtin(instance_index) particle: u32) -> SplatVertex {
    let centre = (frame.view * vec4<f32>(position[particle].xyz, 1.0)).xyz;
    let quad_point = impostor_corner(centre, surface.sphere_radius, corner);
    var out: SplatVertex;
    out.clip = select(frame.projection * vec4<f32>(quad_point, 1.0), OUTSIDE_VIEW, is_spray(particle));
    out.quad_point = quad_point;
    out.centre = centre;
    return out;
}

@fragment
fn fs_main(v: SplatVertex) {
    let hit = cast_ray(v.quad_point, v.centre, surface.sphere_radius);
    let pixel = vec2<u32>(v.clip.xy / f32(surface.scale));
    if (hit.half_chord_sq <= 0.0 || hit.entry <= 0.0 || pixel.x >= surface.width || pixel.y >= surface.height) {
        return;
    }
    let index = pixel_index(pixel);
    atomicMax(&surface_depth[index], depth_code(hit.entry));
    let chord = 2.0 * sqrt(hit.half_chord_sq);
    atomicAdd(&surface_thickness[index], u32(chord * surface.thickness_scale + 0.5));
}
