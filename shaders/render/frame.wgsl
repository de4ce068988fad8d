// The frame every render layer draws into (src/render/frame.rs `FrameUniforms`, the `frame`
// uniform, written once per frame by the scene renderer): the camera, the viewport and the
// output encoding, and the helper every fragment stage ends with.
// in:  frame
// out: target_colour(linear): the colour as the target expects it

struct RenderFrame {
    view: mat4x4<f32>,
    projection: mat4x4<f32>,
    // unit vector towards the light, in view space (the light is fixed in the world)
    light_direction: vec4<f32>,
    viewport: vec2<f32>,
    // 1 when the target stores what the shader writes (a non-sRGB format), so the shader must
    // apply the sRGB encoding itself; 0 when the hardware encodes on store
    encode_srgb: u32,
    _pad0: u32,
}

@group(0) @binding(auto) var<uniform> frame: RenderFrame;

// Linear-light colour as the target expects it.
fn target_colour(linear: vec3<f32>) -> vec4<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    if (frame.encode_srgb != 0u) {
        return vec4<f32>(linear_to_srgb(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}
