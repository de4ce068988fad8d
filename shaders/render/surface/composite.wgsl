// Screen-space surface, pass 6: the liquid shaded over the frame drawn so far, one full-screen
// triangle. Per pixel with fluid: the view-space point from the smoothed distance, its normal
// from the neighbouring points (the nearer of the two differences on each axis, so a silhouette
// does not bend the normal), and the colour
//   c = (1 − F) (B(x + δ) T + W (1 − T) S) + F R(r) + specular,
// with F Schlick's Fresnel term (F0 = 0.02, water's reflectance head-on; at most 0.6), B the background
// behind the fluid (a copy of the frame, or the clear colour) sampled at an offset δ along the
// normal that grows with thickness (refraction, approximated as screen-space displacement),
// T = exp(−σ t) Beer-Lambert's transmittance through the thickness t with σ per colour channel
// (red absorbed most), W the water's colour scattered back (lit by S), R a sky gradient
// reflected along r, and a Blinn highlight of the light. frag_depth is the smoothed point's, so
// solids in front hide the fluid and the domain box is depth tested against it.
// in:  frame, surface, surface_smoothed, surface_smoothed_thickness, surface_background
// out: the shaded colour and depth of every pixel with fluid (others discarded)

@group(0) @binding(auto) var<storage, read> surface_smoothed: array<f32>;
@group(0) @binding(auto) var<storage, read> surface_smoothed_thickness: array<f32>;
@group(0) @binding(auto) var<storage, read> surface_background: array<u32>;

const F0: f32 = 0.02;
// Optical depth over one fluid_size of thickness, per channel (red, green, blue).
const ABSORPTION: vec3<f32> = vec3<f32>(3.0, 1.1, 0.55);
// The colour the water scatters back, linear light.
const SCATTERED: vec3<f32> = vec3<f32>(0.04, 0.26, 0.50);
// Screen-space refraction offset, as a share of the frame height, at a thickness of fluid_size.
const REFRACTION: f32 = 0.04;
const SKY_ZENITH: vec3<f32> = vec3<f32>(0.10, 0.22, 0.48);
const SKY_HORIZON: vec3<f32> = vec3<f32>(0.34, 0.44, 0.56);
// Fresnel's term goes to 1 at a silhouette; held below it so edges read as water, not as sky.
const MAX_REFLECTANCE: f32 = 0.6;
const GROUND: vec3<f32> = vec3<f32>(0.10, 0.10, 0.11);
const SHININESS: f32 = 400.0;
const HIGHLIGHT: f32 = 1.6;

@vertex
fn vs_main(@builtin(vertex_index) corner: u32) -> @builtin(position) vec4<f32> {
    // One triangle covering the viewport: (-1, -1), (3, -1), (-1, 3).
    let xy = vec2<f32>(f32((corner << 1u) & 2u), f32(corner & 2u)) * 2.0 - 1.0;
    return vec4<f32>(xy, 0.5, 1.0);
}

// The view-space point at pixel centre `pixel` at view distance `distance` along -z.
fn view_point(pixel: vec2<f32>, distance: f32) -> vec3<f32> {
    let ndc = vec2<f32>(2.0 * pixel.x / frame.viewport.x - 1.0, 1.0 - 2.0 * pixel.y / frame.viewport.y);
    return vec3<f32>(ndc.x / frame.projection[0][0], ndc.y / frame.projection[1][1], -1.0) * distance;
}

// The frame position of image pixel `image`'s centre.
fn frame_position(image: vec2<i32>) -> vec2<f32> {
    return (vec2<f32>(image) + 0.5) * f32(surface.scale);
}

fn smoothed_at(pixel: vec2<i32>) -> f32 {
    let inside = all(pixel >= vec2<i32>(0)) && pixel.x < i32(surface.width) && pixel.y < i32(surface.height);
    return select(0.0, surface_smoothed[pixel_index(vec2<u32>(max(pixel, vec2<i32>(0))))], inside);
}

// The difference towards the nearer of the two image neighbours along `step` (one side if the
// other has no fluid), oriented along +step; `point` is image pixel `pixel`'s. w is 0 where
// neither neighbour has fluid (a lone pixel of spray, whose slope is unknown), else 1.
fn tangent(pixel: vec2<i32>, point: vec3<f32>, step: vec2<i32>) -> vec4<f32> {
    let ahead = smoothed_at(pixel + step);
    let behind = smoothed_at(pixel - step);
    let d_ahead = view_point(frame_position(pixel + step), ahead) - point;
    let d_behind = point - view_point(frame_position(pixel - step), behind);
    if (ahead <= 0.0 && behind <= 0.0) {
        return vec4<f32>(vec2<f32>(step), 0.0, 0.0);
    }
    if (behind <= 0.0 || (ahead > 0.0 && abs(d_ahead.z) < abs(d_behind.z))) {
        return vec4<f32>(d_ahead, 1.0);
    }
    return vec4<f32>(d_behind, 1.0);
}

fn background_at(pixel: vec2<i32>) -> vec3<f32> {
    if (surface.background_layout == 0u) {
        return surface.clear_colour.rgb;
    }
    let p = clamp(pixel, vec2<i32>(0), vec2<i32>(frame.viewport) - 1);
    let word = surface_background[u32(p.x) + u32(p.y) * surface.background_row];
    var rgb = vec3<f32>(f32(word & 0xffu), f32((word >> 8u) & 0xffu), f32((word >> 16u) & 0xffu)) / 255.0;
    if (surface.background_layout == 2u) {
        rgb = rgb.bgr;
    }
    return srgb_to_linear(rgb);
}

// The sky along world direction `d`: zenith to horizon above, a dark ground below.
fn sky(d: vec3<f32>) -> vec3<f32> {
    if (d.y < 0.0) {
        return mix(SKY_HORIZON * 0.5, GROUND, min(-d.y * 4.0, 1.0));
    }
    return mix(SKY_HORIZON, SKY_ZENITH, sqrt(d.y));
}

struct SurfaceFragment {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(@builtin(position) at: vec4<f32>) -> SurfaceFragment {
    let pixel = vec2<i32>(at.xy / f32(surface.scale));
    let distance = smoothed_at(pixel);
    if (distance <= 0.0) {
        discard;
    }
    let point = view_point(at.xy, distance);
    // Screen y grows downwards, view y upwards: the y tangent is flipped to keep the normal out.
    let centre = view_point(frame_position(pixel), distance);
    let along_x = tangent(pixel, centre, vec2<i32>(1, 0));
    let along_y = tangent(pixel, centre, vec2<i32>(0, 1));
    let normal = normalize(cross(along_x.xyz, -along_y.xyz));
    // A lone pixel's made-up normal faces the eye: no highlight there.
    let known_slope = along_x.w * along_y.w;
    let towards_eye = normalize(-point);
    let n = select(normal, -normal, dot(normal, towards_eye) < 0.0);
    let cosine = max(dot(n, towards_eye), 0.0);
    let fresnel = min(F0 + (1.0 - F0) * pow(1.0 - cosine, 5.0), MAX_REFLECTANCE);

    let thickness = surface_smoothed_thickness[pixel_index(vec2<u32>(pixel))];
    let optical = thickness / surface.fluid_size;
    let transmitted = exp(-ABSORPTION * optical);
    let shift = n.xy * vec2<f32>(1.0, -1.0) * REFRACTION * frame.viewport.y * min(optical, 1.0);
    let behind = background_at(vec2<i32>(at.xy + shift));
    let light = frame.light_direction.xyz;
    let lit = 0.35 + 0.65 * max(dot(n, light), 0.0);
    let refracted = behind * transmitted + SCATTERED * lit * (vec3<f32>(1.0) - transmitted);

    // View-space directions to the world: the view matrix's rotation is orthonormal.
    let rotation = mat3x3<f32>(frame.view[0].xyz, frame.view[1].xyz, frame.view[2].xyz);
    let reflected = transpose(rotation) * reflect(-towards_eye, n);
    let halfway = normalize(light + towards_eye);
    let highlight = known_slope * HIGHLIGHT * pow(max(dot(n, halfway), 0.0), SHININESS);
    let colour = mix(refracted, sky(reflected), fresnel) + vec3<f32>(highlight);

    let clip = frame.projection * vec4<f32>(point, 1.0);
    var out: SurfaceFragment;
    out.colour = target_colour(colour);
    out.depth = clip.z / clip.w;
    return out;
}
