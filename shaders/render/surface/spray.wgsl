// The surface view's spray (src/render/views/surface/mod.rs): the particles `is_spray` picks
// (params.wgsl), left out of the splat, drawn as small shaded drops of foam white by
// sprite_spheres.wgsl over the composited surface, depth tested against it. The definitions
// sprite_spheres.wgsl asks of the module that chooses what it draws.
// in:  surface (params.wgsl), position
// out: is_drawn, sphere_radius, albedo_of

@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;

// Foam: a slightly blue white, linear light.
const FOAM: vec3<f32> = vec3<f32>(0.82, 0.88, 0.92);

fn is_drawn(particle: u32) -> bool {
    return is_spray(particle);
}

fn sphere_radius() -> f32 {
    return surface.spray_radius;
}

fn albedo_of(particle: u32) -> vec3<f32> {
    return FOAM;
}
