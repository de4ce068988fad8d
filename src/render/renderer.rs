//! The particle renderer: sphere-impostor sprites read straight from the World's storage buffers,
//! plus the domain box, into any colour target of the format it was built for and a
//! `Depth32Float` depth target. The same renderer draws the window and offscreen frames.

use super::camera::OrbitCamera;
use super::colour::{ColourMode, ColourRange};
use super::target::DEPTH_FORMAT;
use crate::gpu::shader::{compose, Flags};
use crate::sim::World;
use glam::{Mat4, Vec3};

/// Sprite radius as a multiple of the particle spacing. 0.5 would make lattice neighbours just
/// touch and leave holes between them; 0.6 overlaps them slightly so a resting fluid reads as one
/// surface while single particles of a splash still read as drops.
pub const SPRITE_RADIUS_PER_SPACING: f64 = 0.6;

/// Background, sRGB: a dark blue-grey that every colour map stands out against.
pub const BACKGROUND_SRGB: [f64; 3] = [0.075, 0.085, 0.11];

/// Direction towards the light in the world: from above, in front and to the left of the default
/// camera, so the tops of the spheres are lit and their lower right sides fall into shade.
const LIGHT_FROM: Vec3 = Vec3::new(-0.35, 1.0, 0.55);

const SPRITE_MODULES: &[&str] = &["colour_maps", "render_frame", "sprite"];
const BOX_MODULES: &[&str] = &["colour_maps", "render_frame", "box_lines"];
/// Vertices per sprite (a triangle strip) and in the box's line list.
const SPRITE_VERTICES: u32 = 4;
const BOX_VERTICES: u32 = 24;

/// Host mirror of `RenderFrame` in shaders/render_frame.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view: [[f32; 4]; 4],
    pub projection: [[f32; 4]; 4],
    pub light_direction: [f32; 4],
    pub domain_min: [f32; 4],
    pub domain_max: [f32; 4],
    pub viewport: [f32; 2],
    pub sprite_radius: f32,
    pub colour_mode: u32,
    pub range_min: f32,
    pub range_max: f32,
    pub rest_density: f32,
    pub encode_srgb: u32,
}

pub struct ParticleRenderer {
    format: wgpu::TextureFormat,
    uniform_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    sprites: wgpu::RenderPipeline,
    box_lines: wgpu::RenderPipeline,
    particle_count: u32,
    /// The World's position buffer, to tell whether a world is the one this renderer reads.
    position: wgpu::Buffer,
    ranges: [ColourRange; 4],
    uniforms: FrameUniforms,
}

/// sRGB → linear light, for the clear colour (which wgpu takes in the target's linear space).
fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let storage = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let uniform = wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<FrameUniforms>() as u64),
        },
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("particle renderer"),
        entries: &[uniform, storage(1), storage(2), storage(3), storage(4)],
    })
}

struct PipelineSpec<'a> {
    label: &'a str,
    modules: &'a [&'a str],
    topology: wgpu::PrimitiveTopology,
}

fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    spec: PipelineSpec<'_>,
) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(spec.label),
        source: wgpu::ShaderSource::Wgsl(compose(spec.modules, &Flags::new()).into()),
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState { topology: spec.topology, cull_mode: None, ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl ParticleRenderer {
    /// Pipelines for colour targets of `format` (sRGB or not: a non-sRGB target gets the encoding
    /// in the shader) and a bind group over `world`'s buffers. Rebuild it when the World is rebuilt.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, world: &World) -> Self {
        let bind_layout = bind_group_layout(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("particle renderer"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let sprites = create_pipeline(
            device,
            &layout,
            format,
            PipelineSpec {
                label: "particle sprites",
                modules: SPRITE_MODULES,
                topology: wgpu::PrimitiveTopology::TriangleStrip,
            },
        );
        let box_lines = create_pipeline(
            device,
            &layout,
            format,
            PipelineSpec { label: "domain box", modules: BOX_MODULES, topology: wgpu::PrimitiveTopology::LineList },
        );
        let scene = world.scene();
        let uniforms = FrameUniforms {
            view: Mat4::IDENTITY.to_cols_array_2d(),
            projection: Mat4::IDENTITY.to_cols_array_2d(),
            light_direction: [0.0, 0.0, 1.0, 0.0],
            domain_min: scene.domain.min.as_vec3().extend(1.0).to_array(),
            domain_max: scene.domain.max.as_vec3().extend(1.0).to_array(),
            viewport: [1.0, 1.0],
            sprite_radius: (SPRITE_RADIUS_PER_SPACING * scene.fluid.spacing) as f32,
            colour_mode: ColourMode::Water.shader_code(),
            range_min: 0.0,
            range_max: 1.0,
            rest_density: scene.fluid.rest_density as f32,
            encode_srgb: u32::from(!format.is_srgb()),
        };
        let uniform_buffer = crate::gpu::compute::uniform_buffer(device, "render frame", &uniforms);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("particle renderer"),
            layout: &bind_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: world.position_buffer().as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: world.velocity_buffer().as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: world.density_buffer().as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: world.pressure_buffer().as_entire_binding() },
            ],
        });
        Self {
            format,
            uniform_buffer,
            bind_group,
            sprites,
            box_lines,
            particle_count: world.particle_count(),
            position: world.position_buffer().clone(),
            ranges: ColourMode::ALL.map(|mode| mode.range(scene)),
            uniforms,
        }
    }

    /// Writes the camera, viewport size (pixels) and colour mode for the next `draw`.
    pub fn update(&mut self, queue: &wgpu::Queue, camera: &OrbitCamera, viewport: (u32, u32), mode: ColourMode) {
        let (width, height) = (viewport.0.max(1) as f32, viewport.1.max(1) as f32);
        let view = camera.view();
        let light = view.transform_vector3(LIGHT_FROM.normalize()).normalize();
        let range = self.colour_range(mode);
        self.uniforms = FrameUniforms {
            view: view.to_cols_array_2d(),
            projection: camera.projection(width / height).to_cols_array_2d(),
            light_direction: light.extend(0.0).to_array(),
            viewport: [width, height],
            colour_mode: mode.shader_code(),
            range_min: range.min,
            range_max: range.max,
            ..self.uniforms
        };
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&self.uniforms));
    }

    /// Records one render pass: clears `colour` to the background and `depth` to the far plane,
    /// then draws the box and the particles. `colour` must have the format the renderer was built
    /// for; `depth` must be `Depth32Float` of the same size.
    pub fn draw(&self, encoder: &mut wgpu::CommandEncoder, colour: &wgpu::TextureView, depth: &wgpu::TextureView) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("particles"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: colour,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(self.clear_colour()), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.box_lines);
        pass.draw(0..BOX_VERTICES, 0..1);
        if self.particle_count > 0 {
            pass.set_pipeline(&self.sprites);
            pass.draw(0..SPRITE_VERTICES, 0..self.particle_count);
        }
    }

    /// The background as the target's clear value: linear for sRGB targets, encoded otherwise.
    fn clear_colour(&self) -> wgpu::Color {
        let c = if self.format.is_srgb() { BACKGROUND_SRGB.map(srgb_to_linear) } else { BACKGROUND_SRGB };
        wgpu::Color { r: c[0], g: c[1], b: c[2], a: 1.0 }
    }

    /// The colour format the pipelines were built for.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    pub fn particle_count(&self) -> u32 {
        self.particle_count
    }

    /// Sprite radius in metres (before the one-pixel floor the shader applies).
    pub fn sprite_radius(&self) -> f32 {
        self.uniforms.sprite_radius
    }

    /// The fixed range `mode` maps onto its colour map for this renderer's scene.
    pub fn colour_range(&self, mode: ColourMode) -> ColourRange {
        self.ranges[mode.shader_code() as usize]
    }

    /// Whether this renderer reads `world`'s buffers (false after the World was rebuilt).
    pub fn renders(&self, world: &World) -> bool {
        self.position == *world.position_buffer()
    }

    /// The uniforms the last `update` wrote.
    pub fn uniforms(&self) -> &FrameUniforms {
        &self.uniforms
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniforms_match_the_wgsl_layout() {
        // RenderFrame: two mat4 (128) + three vec4 (48) + vec2, 6 scalars (32) = 208 bytes.
        assert_eq!(std::mem::size_of::<FrameUniforms>(), 208);
        assert_eq!(std::mem::offset_of!(FrameUniforms, viewport), 176);
        assert_eq!(std::mem::offset_of!(FrameUniforms, encode_srgb), 204);
    }

    #[test]
    fn render_shaders_are_valid_wgsl() {
        use wgpu::naga;
        for modules in [SPRITE_MODULES, BOX_MODULES] {
            let source = compose(modules, &Flags::new());
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{modules:?}: {}", e.emit_to_string(&source)));
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
                .validate(&module)
                .unwrap_or_else(|e| panic!("{modules:?}: {}", e.emit_to_string(&source)));
        }
    }
}
