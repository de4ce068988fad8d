// Particles as sphere impostors: one camera-facing quad per particle (instance_index = particle
// index, 4 vertices as a triangle strip), and a fragment stage that casts the pixel's view ray
// against the true sphere. Pixels whose ray misses the sphere are discarded, the normal comes
// from the hit point, and frag_depth is the hit point's depth, so neighbouring spheres intersect
// where real spheres would.
// in:  frame (frame.wgsl), impostor.wgsl, and a module saying which particles are drawn, how
//      large and in what colour (`is_drawn`, `sphere_radius`, `albedo_of`): sprites.wgsl (every
//      particle, coloured by the colour mode) or surface/spray.wgsl (the spray over the surface)
// out: a shaded colour per covered pixel and its depth

// Spheres are kept at least this many pixels in radius, so distant particles never vanish
// between pixel centres.
const MIN_RADIUS_PIXELS: f32 = 0.75;

const AMBIENT: f32 = 0.28;
const DIFFUSE: f32 = 0.72;
const SPECULAR: f32 = 0.35;
const SHININESS: f32 = 48.0;

struct SpriteVertex {
    @builtin(position) clip: vec4<f32>,
    // the quad's point in view space: the fragment's ray from the eye passes through it
    @location(0) quad_point: vec3<f32>,
    @location(1) @interpolate(flat) centre: vec3<f32>,
    @location(2) @interpolate(flat) radius: f32,
    // linear-light surface colour
    @location(3) @interpolate(flat) albedo: vec3<f32>,
}

struct SpriteFragment {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

// World size of one pixel at view depth z (z < 0 in front of the eye).
fn pixel_size_at(z: f32) -> f32 {
    return 2.0 * -z / (frame.projection[1][1] * frame.viewport.y);
}

@vertex
fn vs_main(@builtin(vertex_index) corner: u32, @builtin(instance_index) particle: u32) -> SpriteVertex {
    let centre = (frame.view * vec4<f32>(position[particle].xyz, 1.0)).xyz;
    let radius = max(sphere_radius(), MIN_RADIUS_PIXELS * pixel_size_at(centre.z));
    let quad_point = impostor_corner(centre, radius, corner);
    var out: SpriteVertex;
    out.clip = select(OUTSIDE_VIEW, frame.projection * vec4<f32>(quad_point, 1.0), is_drawn(particle));
    out.quad_point = quad_point;
    out.centre = centre;
    out.radius = radius;
    out.albedo = albedo_of(particle);
    return out;
}

// Ambient + Lambert diffuse + Blinn specular from the fixed light, in linear light.
fn shade(albedo: vec3<f32>, normal: vec3<f32>, towards_eye: vec3<f32>) -> vec3<f32> {
    let light = frame.light_direction.xyz;
    let facing = dot(normal, light);
    let halfway = normalize(light + towards_eye);
    // A side turned away from the light gets no highlight, even where the half vector would.
    let highlight = select(0.0, SPECULAR * pow(max(dot(normal, halfway), 0.0), SHININESS), facing > 0.0);
    let diffuse = max(facing, 0.0);
    return albedo * (AMBIENT + DIFFUSE * diffuse) + vec3<f32>(highlight);
}

@fragment
fn fs_main(v: SpriteVertex) -> SpriteFragment {
    let hit = cast_ray(v.quad_point, v.centre, v.radius);
    let ray = hit.ray;
    if (hit.half_chord_sq < 0.0 || hit.entry <= 0.0) {
        discard;
    }
    let surface = hit.entry * ray;
    let normal = (surface - v.centre) / v.radius;
    let clip = frame.projection * vec4<f32>(surface, 1.0);
    var out: SpriteFragment;
    out.colour = target_colour(shade(v.albedo, normal, -ray));
    out.depth = clip.z / clip.w;
    return out;
}
