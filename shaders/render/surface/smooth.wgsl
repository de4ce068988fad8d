// Screen-space surface, passes 2 to 5: the depth image smoothed by a separable bilateral filter,
// along x (smooth_x: depth codes in, distances out), along y (smooth_y), and once more along each
// (smooth_x_again, smooth_y_again: a second round takes out what one round leaves of the
// spheres' bumps), so that the spheres blend into one surface while the silhouette against what
// lies behind it stays sharp. Each pixel's reach is `filter_radius` metres at its own depth, in
// image pixels (at most `max_filter_pixels`); a tap's weight is a Gaussian of its pixel distance times
// a Gaussian of its depth difference over `depth_falloff` (half that for taps behind the centre),
// and taps without fluid count not at
// all (so the filter never drags the surface towards the background). The first round also
// blurs the thickness by the spatial Gaussian alone (a sum of chords is patchy where spheres
// leave gaps).
// in:  frame, surface; surface_depth (codes) and surface_thickness (fixed point) for smooth_x,
//      then each pass the one before's output
// out: smooth_x: surface_smoothed_x (distances, 0 = no fluid) and surface_thickness_x (metres);
//      smooth_y: surface_smoothed and surface_smoothed_thickness; smooth_x_again:
//      surface_smoothed_x; smooth_y_again: surface_smoothed

@group(0) @binding(auto) var<storage, read> surface_depth: array<u32>;
@group(0) @binding(auto) var<storage, read> surface_thickness: array<u32>;
@group(0) @binding(auto) var<storage, read_write> surface_smoothed_x: array<f32>;
@group(0) @binding(auto) var<storage, read_write> surface_thickness_x: array<f32>;
@group(0) @binding(auto) var<storage, read_write> surface_smoothed: array<f32>;
@group(0) @binding(auto) var<storage, read_write> surface_smoothed_thickness: array<f32>;

const SMOOTH_WORKGROUP: u32 = 64u;

// Where a pass reads: the splat's images, the x pass's, or the y pass's.
const FROM_SPLAT: u32 = 0u;
const FROM_X: u32 = 1u;
const FROM_Y: u32 = 2u;

// The distance at `pixel` in the image `source`, 0 where there is no fluid.
fn read_distance(pixel: vec2<i32>, source: u32) -> f32 {
    let index = pixel_index(vec2<u32>(pixel));
    switch source {
        case FROM_SPLAT: {
            let code = surface_depth[index];
            return select(0.0, depth_of_code(code), code != 0u);
        }
        case FROM_X: { return surface_smoothed_x[index]; }
        default: { return surface_smoothed[index]; }
    }
}

// The thickness at `pixel` in metres: the splat's (fixed point) or the x pass's.
fn read_thickness(pixel: vec2<i32>, source: u32) -> f32 {
    let index = pixel_index(vec2<u32>(pixel));
    if (source == FROM_SPLAT) {
        return f32(surface_thickness[index]) / surface.thickness_scale;
    }
    return surface_thickness_x[index];
}

// Image pixels of `metres` at view distance `distance`.
fn pixels_of(metres: f32, distance: f32) -> f32 {
    return metres * frame.projection[1][1] * 0.5 * frame.viewport.y / (distance * f32(surface.scale));
}

// The smoothed (distance, thickness) at `pixel` along x or y from `source`; (0, 0) where there is
// no fluid. The thickness is only blurred where `with_thickness`.
fn bilateral(pixel: vec2<i32>, along_x: bool, source: u32, with_thickness: bool) -> vec2<f32> {
    let centre = read_distance(pixel, source);
    if (centre <= 0.0) {
        return vec2<f32>(0.0);
    }
    let reach = min(pixels_of(surface.filter_radius, centre), f32(surface.max_filter_pixels));
    let taps = i32(reach);
    let step = select(vec2<i32>(0, 1), vec2<i32>(1, 0), along_x);
    let limit = select(i32(surface.height), i32(surface.width), along_x) - 1;
    let along = select(pixel.y, pixel.x, along_x);
    let spatial = 1.0 / max(0.5 * reach * reach, 1e-6);
    let range = 1.0 / (surface.depth_falloff * surface.depth_falloff);
    var sum = 0.0;
    var weights = 0.0;
    var thickness = 0.0;
    var spatial_weights = 0.0;
    for (var k = -taps; k <= taps; k++) {
        if (along + k < 0 || along + k > limit) {
            continue;
        }
        let tap = pixel + k * step;
        let near = exp(-f32(k * k) * spatial);
        if (with_thickness) {
            thickness += near * read_thickness(tap, source);
            spatial_weights += near;
        }
        let d = read_distance(tap, source);
        if (d <= 0.0) {
            continue;
        }
        let difference = d - centre;
        // Taps behind the centre blend over half the range: a silhouette's spheres curve
        // away from the eye at their rims, and pulled in at full range they left streaks.
        let behind = select(1.0, 4.0, difference > 0.0);
        let w = near * exp(-difference * difference * range * behind);
        sum += w * d;
        weights += w;
    }
    return vec2<f32>(sum / weights, thickness / max(spatial_weights, 1e-6));
}

fn in_frame(id: vec3<u32>) -> bool {
    return id.x < surface.width && id.y < surface.height;
}

@compute @workgroup_size(SMOOTH_WORKGROUP, 1, 1)
fn smooth_x(@builtin(global_invocation_id) id: vec3<u32>) {
    if (!in_frame(id)) {
        return;
    }
    let smoothed = bilateral(vec2<i32>(id.xy), true, FROM_SPLAT, true);
    surface_smoothed_x[pixel_index(id.xy)] = smoothed.x;
    surface_thickness_x[pixel_index(id.xy)] = smoothed.y;
}

@compute @workgroup_size(SMOOTH_WORKGROUP, 1, 1)
fn smooth_y(@builtin(global_invocation_id) id: vec3<u32>) {
    if (!in_frame(id)) {
        return;
    }
    let smoothed = bilateral(vec2<i32>(id.xy), false, FROM_X, true);
    surface_smoothed[pixel_index(id.xy)] = smoothed.x;
    surface_smoothed_thickness[pixel_index(id.xy)] = smoothed.y;
}

@compute @workgroup_size(SMOOTH_WORKGROUP, 1, 1)
fn smooth_x_again(@builtin(global_invocation_id) id: vec3<u32>) {
    if (!in_frame(id)) {
        return;
    }
    surface_smoothed_x[pixel_index(id.xy)] = bilateral(vec2<i32>(id.xy), true, FROM_Y, false).x;
}

@compute @workgroup_size(SMOOTH_WORKGROUP, 1, 1)
fn smooth_y_again(@builtin(global_invocation_id) id: vec3<u32>) {
    if (!in_frame(id)) {
        return;
    }
    surface_smoothed[pixel_index(id.xy)] = bilateral(vec2<i32>(id.xy), false, FROM_X, false).x;
}
