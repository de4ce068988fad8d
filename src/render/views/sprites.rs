//! The particle views: every particle read straight from the World's buffers (`position`,
//! `velocity`, `density`, `pressure`, bound by name) and coloured by the colour mode over its
//! fixed range for the scene (shaders/render/sprites.wgsl), in one of two shapes: a camera-facing
//! quad ray-cast against the true sphere (sprite_spheres.wgsl), or one flat point per particle
//! for counts where spheres would be smaller than a pixel (sprite_points.wgsl).

use crate::gpu::binding::{BindingError, NamedBuffer};
use crate::gpu::shader::Flags;
use crate::render::colour::{ColourMode, ColourRange};
use crate::render::frame::uniform;
use crate::render::layer::{DrawTarget, Layer, ViewState};
use crate::render::pipeline::{render_pipeline, Output, PipelineSpec};
use crate::render::views::live_draw::{LiveDraw, PerParticle};
use crate::sim::World;

/// Sprite radius as a multiple of the particle spacing. 0.5 would make lattice neighbours just
/// touch and leave holes between them; 0.6 overlaps them slightly so a resting fluid reads as one
/// surface while single particles of a splash still read as drops.
pub const SPRITE_RADIUS_PER_SPACING: f64 = 0.6;

/// Vertices per sphere sprite (a triangle strip).
const SPRITE_VERTICES: u32 = 4;

const SPHERE_MODULES: &[&str] =
    &["render/colour_maps", "render/frame", "render/impostor", "render/sprites", "render/sprite_spheres"];
const POINT_MODULES: &[&str] = &["render/colour_maps", "render/frame", "render/sprites", "render/sprite_points"];

/// How each particle is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A shaded sphere of `SPRITE_RADIUS_PER_SPACING` spacings.
    Spheres,
    /// One unshaded pixel.
    Points,
}

/// Host mirror of `SpriteParams` in shaders/render/sprites.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SpriteParams {
    pub sprite_radius: f32,
    pub colour_mode: u32,
    pub range_min: f32,
    pub range_max: f32,
    pub rest_density: f32,
    pub _pad: [u32; 3],
}

pub struct Sprites {
    uniform: wgpu::Buffer,
    params: SpriteParams,
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    particles: LiveDraw,
    ranges: [ColourRange; ColourMode::ALL.len()],
    shape: Shape,
    /// Whether `vorticity` is bound to the World's vorticity (not the stand-in).
    has_vorticity: bool,
}

impl Sprites {
    /// `world`'s particles as `shape` for targets of `format`, reading the scene renderer's
    /// `frame` uniform, and `vorticity` (src/sim/vorticity.rs) in the vorticity mode: without it
    /// that mode cannot be shown. Rebuild them when the World is rebuilt.
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        world: &World,
        vorticity: Option<NamedBuffer<'_>>,
        shape: Shape,
    ) -> Result<Self, BindingError> {
        let scene = world.scene();
        let params = SpriteParams {
            sprite_radius: (SPRITE_RADIUS_PER_SPACING * scene.fluid.spacing) as f32,
            colour_mode: ColourMode::Water.shader_code(),
            range_min: 0.0,
            range_max: 1.0,
            rest_density: scene.fluid.rest_density as f32,
            _pad: [0; 3],
        };
        let own = crate::gpu::compute::uniform_buffer(device, "sprite params", &params);
        let spec = PipelineSpec {
            label: shape.label(),
            modules: match shape {
                Shape::Spheres => SPHERE_MODULES,
                Shape::Points => POINT_MODULES,
            },
            topology: match shape {
                Shape::Spheres => wgpu::PrimitiveTopology::TriangleStrip,
                Shape::Points => wgpu::PrimitiveTopology::PointList,
            },
            flags: Flags::new(),
            output: Output::Shaded,
        };
        let (pipeline, group) = render_pipeline(device, format, spec, |name| match name {
            "frame" => Some(uniform::<crate::render::frame::FrameUniforms>(frame)),
            "sprites" => Some(uniform::<SpriteParams>(&own)),
            // The velocity, of the same shape, stands in where the vorticity is not computed:
            // the shader reads the binding only in the vorticity mode, which `update` refuses then.
            "vorticity" => vorticity.or_else(|| world.named_buffer("velocity")),
            other => world.named_buffer(other),
        })?;
        Ok(Self {
            uniform: own,
            params,
            pipeline,
            group,
            particles: LiveDraw::new(
                device,
                world,
                match shape {
                    Shape::Spheres => PerParticle::Instance { vertices: SPRITE_VERTICES },
                    Shape::Points => PerParticle::Vertex,
                },
            ),
            ranges: ColourMode::ALL.map(|mode| mode.range(scene)),
            shape,
            has_vorticity: vorticity.is_some(),
        })
    }

    /// Sprite radius in metres (before the one-pixel floor the shader applies).
    pub fn sprite_radius(&self) -> f32 {
        self.params.sprite_radius
    }

    /// The fixed range `mode` maps onto its colour map for this scene.
    pub fn colour_range(&self, mode: ColourMode) -> ColourRange {
        self.ranges[mode.shader_code() as usize]
    }
}

impl Shape {
    fn label(self) -> &'static str {
        match self {
            Shape::Spheres => "particle sprites",
            Shape::Points => "particle points",
        }
    }
}

impl Layer for Sprites {
    fn label(&self) -> &str {
        self.shape.label()
    }

    fn update(&mut self, queue: &wgpu::Queue, view: &ViewState<'_>) {
        assert!(!view.colour.needs_vorticity() || self.has_vorticity, "the sprites were built without the vorticity");
        let range = self.colour_range(view.colour);
        self.params = SpriteParams {
            colour_mode: view.colour.shader_code(),
            range_min: range.min,
            range_max: range.max,
            ..self.params
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.params));
    }

    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        self.particles.prepare(encoder);
        let mut pass = target.begin(encoder, self.label());
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        self.particles.draw(&mut pass);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameters_match_the_wgsl() {
        let layout = host_layout!(SpriteParams { sprite_radius, colour_mode, range_min, range_max, rest_density });
        assert_layout(SPHERE_MODULES, "SpriteParams", layout);
        assert_layout(
            POINT_MODULES,
            "SpriteParams",
            host_layout!(SpriteParams { sprite_radius, colour_mode, range_min, range_max, rest_density }),
        );
    }
}
