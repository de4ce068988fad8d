// The particle views' shared part (src/render/views/sprites.rs): their parameters, the World's
// buffers they read, and the colour a particle gets from the colour mode over its fixed range.
// The shapes are separate modules composed after this one: sprite_spheres.wgsl (shaded sphere
// impostors) and sprite_points.wgsl (one flat point per particle).
// in:  sprites (`SpriteParams`), and the World's position, velocity (xyz; w unused), density,
//      pressure — all N long and indexed alike, in whatever order the last step left them — and
//      vorticity ((omega, |omega|), src/sim/vorticity.rs, indexed alike; read only in the
//      vorticity mode, and bound to a stand-in by renderers that never show it)
// out: albedo_of(particle), the particle's linear-light colour; sphere_radius() and
//      is_drawn(particle) (every particle) for sprite_spheres.wgsl

const MODE_WATER: u32 = 0u;
const MODE_SPEED: u32 = 1u;
const MODE_DENSITY_ERROR: u32 = 2u;
const MODE_PRESSURE: u32 = 3u;
const MODE_VORTICITY: u32 = 4u;

struct SpriteParams {
    // metres, before the one-pixel floor below
    sprite_radius: f32,
    colour_mode: u32,
    // the quantity that maps to the two ends of the colour map
    range_min: f32,
    range_max: f32,
    rest_density: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(auto) var<uniform> sprites: SpriteParams;
@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> velocity: array<vec4<f32>>;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read> pressure: array<f32>;
@group(0) @binding(auto) var<storage, read> vorticity: array<vec4<f32>>;

// The quantity the colour mode shows, normalised to the mode's fixed range.
fn shown_fraction(particle: u32) -> f32 {
    var value = 0.0;
    switch sprites.colour_mode {
        case MODE_SPEED: { value = length(velocity[particle].xyz); }
        case MODE_DENSITY_ERROR: { value = density[particle] / sprites.rest_density - 1.0; }
        case MODE_PRESSURE: { value = pressure[particle]; }
        case MODE_VORTICITY: { value = vorticity[particle].w; }
        default: { return 0.0; }
    }
    return (value - sprites.range_min) / (sprites.range_max - sprites.range_min);
}

fn sphere_radius() -> f32 {
    return sprites.sprite_radius;
}

fn is_drawn(particle: u32) -> bool {
    return true;
}

fn albedo_of(particle: u32) -> vec3<f32> {
    let t = shown_fraction(particle);
    var encoded = unpack_rgb(WATER[0]);
    switch sprites.colour_mode {
        case MODE_SPEED, MODE_PRESSURE, MODE_VORTICITY: { encoded = viridis(t); }
        case MODE_DENSITY_ERROR: { encoded = cool_warm(t); }
        default: {}
    }
    return srgb_to_linear(encoded);
}

