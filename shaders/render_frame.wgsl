// Per-frame constants of the particle renderer, shared by the sprite and box passes. Mirrors
// `FrameUniforms` in src/render/renderer.rs field by field.
// in:  the uniform at group 0, binding 0 (written by ParticleRenderer::update)
// out: the helpers below: colour-mode codes, output encoding

const MODE_WATER: u32 = 0u;
const MODE_SPEED: u32 = 1u;
const MODE_DENSITY_ERROR: u32 = 2u;
const MODE_PRESSURE: u32 = 3u;

struct RenderFrame {
    view: mat4x4<f32>,
    projection: mat4x4<f32>,
    // unit vector towards the light, in view space (the light is fixed in the world)
    light_direction: vec4<f32>,
    domain_min: vec4<f32>,
    domain_max: vec4<f32>,
    viewport: vec2<f32>,
    sprite_radius: f32,
    colour_mode: u32,
    // the quantity that maps to the two ends of the colour map
    range_min: f32,
    range_max: f32,
    rest_density: f32,
    // 1 when the target stores what the shader writes (a non-sRGB format), so the shader must
    // apply the sRGB encoding itself; 0 when the hardware encodes on store
    encode_srgb: u32,
}

@group(0) @binding(0) var<uniform> frame: RenderFrame;

// Linear-light colour as the target expects it.
fn target_colour(linear: vec3<f32>) -> vec4<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    if (frame.encode_srgb != 0u) {
        return vec4<f32>(linear_to_srgb(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}
