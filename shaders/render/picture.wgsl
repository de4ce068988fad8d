// An overlay picture (a legend, a caption) drawn over the frame: one quad covering its pixel
// rectangle, each fragment reading its pixel from the picture (src/render/overlays/picture.rs)
// and blended by the picture's alpha. No depth: overlays are in front of everything.
// in:  frame, overlay (origin and size in frame pixels, the picture's row length), overlay_pixels
//      (RGBA8, sRGB-encoded, straight alpha, one u32 per pixel, rows top to bottom)
// out: the picture's colour with its alpha, for the target's alpha blending

struct OverlayPicture {
    origin: vec2<u32>,
    size: vec2<u32>,
}

@group(0) @binding(auto) var<uniform> overlay: OverlayPicture;
@group(0) @binding(auto) var<storage, read> overlay_pixels: array<u32>;

@vertex
fn vs_main(@builtin(vertex_index) corner: u32) -> @builtin(position) vec4<f32> {
    let unit = vec2<f32>(f32(corner & 1u), f32(corner >> 1u));
    let pixel = vec2<f32>(overlay.origin) + unit * vec2<f32>(overlay.size);
    return vec4<f32>(2.0 * pixel.x / frame.viewport.x - 1.0, 1.0 - 2.0 * pixel.y / frame.viewport.y, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(at.xy) - overlay.origin;
    if (any(pixel >= overlay.size)) {
        discard;
    }
    let word = overlay_pixels[pixel.x + pixel.y * overlay.size.x];
    let encoded = vec3<f32>(f32(word & 0xffu), f32((word >> 8u) & 0xffu), f32((word >> 16u) & 0xffu)) / 255.0;
    let alpha = f32(word >> 24u) / 255.0;
    return vec4<f32>(target_colour(srgb_to_linear(encoded)).rgb, alpha);
}
