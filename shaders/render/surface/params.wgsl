// The screen-space surface's parameters and per-pixel buffers (src/render/views/surface/mod.rs
// `SurfaceParams`), shared by its splat, smoothing and composite passes. The surface's images
// are `width` × `height` pixels of `scale` × `scale` frame pixels each (2 for large frames: the
// smoothing then costs an eighth); image pixel (x, y), y down from the top as the framebuffer
// counts, is element x + y * width. The background copy is at the frame's own resolution, its
// rows `background_row` words apart (a texture copy pads rows to 256 bytes). Spray, the fast
// particles of thin fluid, is drawn as drops (spray.wgsl) rather than splatted into the surface.
// in:  surface; the World's velocity and density (for is_spray)

struct SurfaceParams {
    width: u32,
    height: u32,
    background_row: u32,
    // 0: no copy of the frame (the clear colour is the background), 1: RGBA8 sRGB, 2: BGRA8 sRGB
    background_layout: u32,
    // the background where there is no copy, linear light
    clear_colour: vec4<f32>,
    // metres: the spheres splatted, the smoothing's reach, the depth range it blends across
    sphere_radius: f32,
    filter_radius: f32,
    depth_falloff: f32,
    // metres: the fluid's size, the length that Beer-Lambert's coefficients are per
    fluid_size: f32,
    // thickness units per metre in the fixed-point thickness image
    thickness_scale: f32,
    max_filter_pixels: u32,
    scale: u32,
    // spray: density below this (kg/m^3) and speed above this (m/s); drawn as drops of this radius (m)
    spray_density: f32,
    spray_speed: f32,
    spray_radius: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(auto) var<uniform> surface: SurfaceParams;
@group(0) @binding(auto) var<storage, read> velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;

// A particle of spray: one with less than about half a kernel of fluid around it (an isolated
// particle's own share is a fifth) moving fast. Splatted into the surface, such particles make
// lumps and holes in thin sheets; they are drawn as drops instead.
fn is_spray(particle: u32) -> bool {
    return density[particle] < surface.spray_density && length(velocity[particle].xyz) > surface.spray_speed;
}

fn pixel_index(pixel: vec2<u32>) -> u32 {
    return pixel.x + pixel.y * surface.width;
}

// A view distance as the depth image stores it: the bitwise complement of its f32 bits. For
// positive floats the bits grow with the value, so the nearest sphere is the largest code, and
// a cleared (zero) pixel is no fluid at all.
fn depth_code(distance: f32) -> u32 {
    return ~bitcast<u32>(distance);
}

fn depth_of_code(code: u32) -> f32 {
    return bitcast<f32>(~code);
}
