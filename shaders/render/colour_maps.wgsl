// Colour maps for the particle renderer, shared by every pass that colours by a quantity.
// in:  a quantity already normalised to t in [0, 1] (values outside are clamped)
// out: an sRGB-encoded colour (each channel 0..1), the way the tables are published; callers
//      convert to linear light before shading (srgb_to_linear) because the render targets are sRGB.
// The tables are the single source of the maps: src/render/colour.rs reads them from this file
// for its CPU mirror, so keep each table a plain list of 0xRRGGBBu literals.

// Viridis (van der Walt & Smith, matplotlib): 10 evenly spaced samples; lightness rises
// monotonically, so magnitudes (speed, pressure) read correctly in grey scale and for
// colour-blind viewers.
const VIRIDIS = array<u32, 10>(
    0x440154u, 0x482878u, 0x3e4989u, 0x31688eu, 0x26828eu,
    0x1f9e89u, 0x35b779u, 0x6ece58u, 0xb5de2bu, 0xfde725u,
);

// Moreland's cool-warm diverging map reduced to its two ends and a light neutral middle: signed
// quantities (density error) show their sign as hue and their size as distance from grey.
const COOL_WARM = array<u32, 3>(0x3b4cc0u, 0xddddddu, 0xb40426u);

// The Water mode's uniform surface colour: a clear mid blue that keeps the shading readable.
const WATER = array<u32, 1>(0x3b8ed0u);

fn unpack_rgb(hex: u32) -> vec3<f32> {
    return vec3<f32>(f32((hex >> 16u) & 0xffu), f32((hex >> 8u) & 0xffu), f32(hex & 0xffu)) / 255.0;
}

// Position of t between samples: the lower sample's index and the fraction towards the next.
fn table_segment(t: f32, samples: u32) -> vec2<f32> {
    let x = clamp(t, 0.0, 1.0) * f32(samples - 1u);
    let lower = min(floor(x), f32(samples - 2u));
    return vec2<f32>(lower, x - lower);
}

fn viridis(t: f32) -> vec3<f32> {
    let table = VIRIDIS;
    let s = table_segment(t, 10u);
    let i = u32(s.x);
    return mix(unpack_rgb(table[i]), unpack_rgb(table[i + 1u]), s.y);
}

fn cool_warm(t: f32) -> vec3<f32> {
    let table = COOL_WARM;
    let s = table_segment(t, 3u);
    let i = u32(s.x);
    return mix(unpack_rgb(table[i]), unpack_rgb(table[i + 1u]), s.y);
}

// The sRGB transfer function (IEC 61966-2-1), both ways: shading happens in linear light.
fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}
