// Sphere impostors, shared by the views that draw particles as spheres (render/sprites.wgsl, the
// surface's render/surface/splat.wgsl): a camera-facing quad around the sphere, and the pixel's
// view ray cast against the true sphere.
// in:  view-space centres and radii
// out: the quad's corners; where the ray enters the sphere and how far inside it passes

// A sphere off the view axis projects to an ellipse that overhangs a quad of its own radius
// (by 1/cos of the angle off-axis, 1.12 at the corners of a 45° view); 1.3 leaves margin.
const QUAD_MARGIN: f32 = 1.3;

// A clip position outside the view volume: a quad whose corners all go there draws nothing.
const OUTSIDE_VIEW: vec4<f32> = vec4<f32>(2.0, 2.0, 2.0, 1.0);

// Corner `corner` (0..3, a triangle strip) of the quad around the sphere, in view space.
fn impostor_corner(centre: vec3<f32>, radius: f32, corner: u32) -> vec3<f32> {
    let offset = vec2<f32>(f32(corner & 1u), f32(corner >> 1u)) * 2.0 - 1.0;
    return centre + vec3<f32>(offset * (QUAD_MARGIN * radius), 0.0);
}

struct RayHit {
    // the unit ray from the eye through the quad point
    ray: vec3<f32>,
    // distance along the ray to where it enters the sphere
    entry: f32,
    // the squared half chord: negative where the ray misses
    half_chord_sq: f32,
}

// The view ray through `quad_point` against the sphere. The half chord is measured from the
// point of the ray nearest the centre, which avoids the cancellation of |c|² − r².
fn cast_ray(quad_point: vec3<f32>, centre: vec3<f32>, radius: f32) -> RayHit {
    let ray = normalize(quad_point);
    let along = dot(ray, centre);
    let miss = centre - along * ray;
    let half_chord_sq = radius * radius - dot(miss, miss);
    return RayHit(ray, along - sqrt(max(half_chord_sq, 0.0)), half_chord_sq);
}
