// The domain box as its 12 edges, a line list of 24 vertices generated from vertex_index (no
// vertex buffer), depth tested against the particles so the walls read as a container around
// the fluid rather than an overlay.
// in:  frame (frame.wgsl): view, projection; domain_box (src/render/overlays/domain_box.rs)
// out: a constant line colour

struct DomainBox {
    domain_min: vec4<f32>,
    domain_max: vec4<f32>,
}

@group(0) @binding(auto) var<uniform> domain_box: DomainBox;

// Light grey in sRGB: visible on the dark background without competing with the fluid.
const EDGE_COLOUR_SRGB = vec3<f32>(0.62, 0.66, 0.72);

// Corner of edge `edge` (0..11) at its end `end` (0 or 1), in units of the box: edges 4a..4a+3
// run along axis a, and the two bits of edge % 4 pick which side of the other two axes they lie on.
fn edge_corner(edge: u32, end: u32) -> vec3<f32> {
    let axis = edge / 4u;
    let sides = edge % 4u;
    var unit = vec3<f32>(0.0);
    unit[axis] = f32(end);
    unit[(axis + 1u) % 3u] = f32(sides & 1u);
    unit[(axis + 2u) % 3u] = f32(sides >> 1u);
    return unit;
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let corner = mix(domain_box.domain_min.xyz, domain_box.domain_max.xyz, edge_corner(index / 2u, index % 2u));
    return frame.projection * frame.view * vec4<f32>(corner, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return target_colour(srgb_to_linear(EDGE_COLOUR_SRGB));
}
