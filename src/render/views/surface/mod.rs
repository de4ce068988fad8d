//! The screen-space liquid surface, as real-time engines draw fluids: three stages per frame over
//! per-pixel buffers (images.rs), each its own WGSL in shaders/render/surface/.
//!
//! - splat: every particle as a sphere, keeping per pixel the nearest sphere's view distance and
//!   the summed thickness of fluid along the ray (splat.wgsl);
//! - smooth: a separable bilateral filter of the distances, two rounds of x then y (smooth.wgsl,
//!   four dispatches), so the spheres blend into one surface and its silhouette stays sharp, and
//!   a blur of the thickness;
//! - composite: normals from the smoothed distances, Fresnel reflection of a sky, Beer-Lambert
//!   absorption through the thickness, and refraction of the frame drawn before it (the domain
//!   box, the solids), approximated as a screen-space offset (composite.wgsl);
//! - spray: the particles with less than half a kernel of fluid around them that move faster
//!   than a fifth of the scene's v_max (`is_spray` in params.wgsl) are left out of the splat, where
//!   they made lumps, and drawn over the surface as small foam-white drops, by the sprites'
//!   sphere impostors (spray.wgsl with sprite_spheres.wgsl).
//!
//! The background is a copy of the frame so far where the target can be copied (the offscreen
//! frames, and window surfaces that allow it); otherwise the clear colour stands in. The layer
//! is built only when the surface view is chosen, and allocates its images at the first resize.

mod images;

use crate::gpu::binding::{BindingError, BufferShape, NamedBuffer};
use crate::gpu::compute::{ComputeKernel, Workgroups};
use crate::gpu::shader::{compose, Flags};
use crate::render::frame::{uniform, FrameUniforms};
use crate::render::layer::{DrawTarget, Layer, ViewState};
use crate::render::pipeline::{LayerPipeline, Output, PipelineSpec};
use crate::render::target::padded_bytes_per_row;
use crate::render::views::live_draw::{LiveDraw, PerParticle};
use crate::sim::World;
use images::Images;

/// Sphere radius of the splat as a multiple of the particle spacing: neighbours overlap by
/// their radius, so a silhouette is a row of shallow caps rather than separate bumps (at 0.6, as
/// the sprites, the smoothed edge kept a ridge per particle); the fluid looks half a spacing
/// thicker than it is.
const SPHERE_RADIUS_PER_SPACING: f64 = 1.0;
/// The smoothing's reach in particle spacings, and the depth difference (in spacings) it still
/// blends: wide enough to flatten the spheres' bumps (at 2 and 1.5 they showed), narrow enough to
/// keep a sheet of fluid in front of another apart. Taps behind a pixel blend over half the depth
/// range (smooth.wgsl): at the full range the rims of a silhouette's spheres hung streaks down it.
const FILTER_RADIUS_PER_SPACING: f64 = 5.0;
const DEPTH_FALLOFF_PER_SPACING: f64 = 4.0;
/// The smoothing's reach in pixels at most (its cost grows linearly with it).
const MAX_FILTER_PIXELS: u32 = 40;
/// Fixed-point thickness units per spacing (the sum of a million chords still fits a u32).
const THICKNESS_UNITS_PER_SPACING: f64 = 256.0;
/// Frames of more pixels than this get half-resolution images (the smoothing, whose cost grows
/// with pixels times reach in pixels, then costs an eighth: 1280×720 drew at 5.8 frames/s on
/// lavapipe at full resolution).
const FULL_RESOLUTION_PIXELS: u32 = 640 * 480;

/// Spray: density below this fraction of ρ0 (an isolated particle has about 0.2, one on a flat
/// free surface 0.6 and more), speed above this fraction of the colour modes' v_max (so slow
/// drops resting on the floor stay part of the surface), drops of this radius in spacings.
const SPRAY_DENSITY_FRACTION: f64 = 0.5;
const SPRAY_SPEED_FRACTION: f64 = 0.2;
const SPRAY_RADIUS_PER_SPACING: f64 = 0.35;

/// Whether a particle of `scene` with `density` (kg/m³) and `speed` (m/s) is drawn as spray: the
/// CPU mirror of `is_spray` in shaders/render/surface/params.wgsl.
pub fn is_spray(scene: &crate::scene::Scene, density: f32, speed: f32) -> bool {
    let (limit_density, limit_speed) = spray_limits(scene);
    density < limit_density && speed > limit_speed
}

/// The spray's density and speed limits for `scene`, as the shader receives them.
fn spray_limits(scene: &crate::scene::Scene) -> (f32, f32) {
    (
        (SPRAY_DENSITY_FRACTION * scene.fluid.rest_density) as f32,
        (SPRAY_SPEED_FRACTION * crate::render::colour::speed_scale(scene)) as f32,
    )
}

/// The images' size for a frame of `frame` pixels, and their scale (frame pixels per image
/// pixel along each axis).
fn image_size(frame: (u32, u32)) -> ((u32, u32), u32) {
    let (width, height) = (frame.0.max(1), frame.1.max(1));
    let scale = if width.saturating_mul(height) > FULL_RESOLUTION_PIXELS { 2 } else { 1 };
    ((width.div_ceil(scale), height.div_ceil(scale)), scale)
}

/// Invocations per workgroup of the smoothing passes (`SMOOTH_WORKGROUP` in smooth.wgsl).
const SMOOTH_WORKGROUP: u32 = 64;
/// The smoothing's entry points in order.
const SMOOTHING_PASSES: [&str; 4] = ["smooth_x", "smooth_y", "smooth_x_again", "smooth_y_again"];
const SPLAT_VERTICES: u32 = 4;
const COMPOSITE_VERTICES: u32 = 3;

const SPLAT_MODULES: &[&str] =
    &["render/colour_maps", "render/frame", "render/impostor", "render/surface/params", "render/surface/splat"];
const SMOOTH_MODULES: &[&str] =
    &["render/colour_maps", "render/frame", "render/surface/params", "render/surface/smooth"];
const COMPOSITE_MODULES: &[&str] =
    &["render/colour_maps", "render/frame", "render/surface/params", "render/surface/composite"];
/// The World's buffers the surface passes read: the splat the positions, the spray also the
/// velocities and densities.
const WORLD_BUFFERS: [&str; 3] = ["position", "velocity", "density"];
const SPRAY_MODULES: &[&str] = &[
    "render/colour_maps",
    "render/frame",
    "render/impostor",
    "render/surface/params",
    "render/surface/spray",
    "render/sprite_spheres",
];

/// Host mirror of `SurfaceParams` in shaders/render/surface/params.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SurfaceParams {
    pub width: u32,
    pub height: u32,
    pub background_row: u32,
    pub background_layout: u32,
    pub clear_colour: [f32; 4],
    pub sphere_radius: f32,
    pub filter_radius: f32,
    pub depth_falloff: f32,
    pub fluid_size: f32,
    pub thickness_scale: f32,
    pub max_filter_pixels: u32,
    pub scale: u32,
    pub spray_density: f32,
    pub spray_speed: f32,
    pub spray_radius: f32,
    pub _pad: [u32; 2],
}

/// How the background copy's bytes are laid out, as `background_layout` says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BackgroundLayout {
    /// Not an 8-bit RGBA or BGRA target: the clear colour is the background.
    None = 0,
    Rgba = 1,
    Bgra = 2,
}

impl BackgroundLayout {
    fn of(format: wgpu::TextureFormat) -> Self {
        use wgpu::TextureFormat as F;
        match format {
            F::Rgba8Unorm | F::Rgba8UnormSrgb => Self::Rgba,
            F::Bgra8Unorm | F::Bgra8UnormSrgb => Self::Bgra,
            _ => Self::None,
        }
    }

    /// The sRGB-encoded colour `srgb` as one pixel of this layout.
    fn word(self, srgb: [f64; 3]) -> u32 {
        let [r, g, b] = srgb.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u32);
        match self {
            Self::Bgra => b | (g << 8) | (r << 16) | (255 << 24),
            _ => r | (g << 8) | (b << 16) | (255 << 24),
        }
    }
}

pub struct Surface {
    params: SurfaceParams,
    uniform: wgpu::Buffer,
    frame: wgpu::Buffer,
    /// The World's buffers the passes read (WORLD_BUFFERS), with their shapes, kept to bind the
    /// images sized at a resize.
    world_buffers: Vec<(&'static str, wgpu::Buffer, BufferShape)>,
    /// The splat's and the spray's draws, one impostor per live particle.
    particles: LiveDraw,
    /// The frame's size at the last update (the images are this over `params.scale`).
    frame_size: (u32, u32),
    layout: BackgroundLayout,
    splat: LayerPipeline,
    /// SMOOTHING_PASSES, in order.
    smoothing: Vec<ComputeKernel>,
    composite: LayerPipeline,
    spray: LayerPipeline,
    /// The images and the bind groups that bind them, once the frame size is known.
    bound: Option<Bound>,
}

struct Bound {
    images: Images,
    splat: wgpu::BindGroup,
    smoothing: Vec<wgpu::BindGroup>,
    composite: wgpu::BindGroup,
    spray: wgpu::BindGroup,
}

impl Surface {
    /// The surface of `world`'s fluid for targets of `format`, reading the scene renderer's
    /// `frame` uniform. Rebuild it when the World is rebuilt.
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        world: &World,
    ) -> Result<Self, BindingError> {
        let scene = world.scene();
        let spacing = scene.fluid.spacing;
        let layout = BackgroundLayout::of(format);
        let clear = crate::render::scene_renderer::BACKGROUND_SRGB.map(crate::render::scene_renderer::srgb_to_linear);
        let (spray_density, spray_speed) = spray_limits(scene);
        let params = SurfaceParams {
            width: 1,
            height: 1,
            background_row: 1,
            background_layout: layout as u32,
            clear_colour: [clear[0] as f32, clear[1] as f32, clear[2] as f32, 1.0],
            sphere_radius: (SPHERE_RADIUS_PER_SPACING * spacing) as f32,
            filter_radius: (FILTER_RADIUS_PER_SPACING * spacing) as f32,
            depth_falloff: (DEPTH_FALLOFF_PER_SPACING * spacing) as f32,
            // The edge of a cube holding the fluid's volume: absorption looks the same at any
            // particle count and for any size of scene.
            fluid_size: ((world.particle_count().max(1) as f64).cbrt() * spacing) as f32,
            thickness_scale: (THICKNESS_UNITS_PER_SPACING / spacing) as f32,
            max_filter_pixels: MAX_FILTER_PIXELS,
            scale: 1,
            spray_density,
            spray_speed,
            spray_radius: (SPRAY_RADIUS_PER_SPACING * spacing) as f32,
            _pad: [0; 2],
        };
        let uniform = crate::gpu::compute::uniform_buffer(device, "surface params", &params);
        let spec =
            |label, modules, topology, output| PipelineSpec { label, modules, topology, flags: Flags::new(), output };
        let splat = LayerPipeline::new(
            device,
            format,
            spec("surface splat", SPLAT_MODULES, wgpu::PrimitiveTopology::TriangleStrip, Output::Storage),
        )?;
        let composite = LayerPipeline::new(
            device,
            format,
            spec("surface composite", COMPOSITE_MODULES, wgpu::PrimitiveTopology::TriangleList, Output::Shaded),
        )?;
        let spray = LayerPipeline::new(
            device,
            format,
            spec("surface spray", SPRAY_MODULES, wgpu::PrimitiveTopology::TriangleStrip, Output::Shaded),
        )?;
        let source = compose(SMOOTH_MODULES, &Flags::new()).map_err(|e| BindingError(e.to_string()))?;
        let reflection = crate::gpu::binding::Reflection::of("surface smooth", &source)?;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("surface smooth"),
            source: wgpu::ShaderSource::Wgsl(source.as_str().into()),
        });
        let smoothing = SMOOTHING_PASSES
            .iter()
            .map(|&entry| ComputeKernel::from_module(device, entry, &reflection, &module, entry, SMOOTH_WORKGROUP))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            params,
            uniform,
            frame: frame.clone(),
            world_buffers: WORLD_BUFFERS
                .iter()
                .map(|&name| {
                    let named = world.named_buffer(name).expect("every World has its particles' buffers");
                    (name, named.buffer.clone(), named.shape)
                })
                .collect(),
            particles: LiveDraw::new(device, world, PerParticle::Instance { vertices: SPLAT_VERTICES }),
            frame_size: (1, 1),
            layout,
            splat,
            smoothing,
            composite,
            spray,
            bound: None,
        })
    }

    fn bind(&self, device: &wgpu::Device, images: Images) -> Result<Bound, BindingError> {
        let world = |name: &str| {
            self.world_buffers
                .iter()
                .find(|(own, _, _)| *own == name)
                .map(|(_, buffer, shape)| NamedBuffer { buffer, shape: *shape })
        };
        let lookup = |name: &str| match name {
            "frame" => Some(uniform::<FrameUniforms>(&self.frame)),
            "surface" => Some(uniform::<SurfaceParams>(&self.uniform)),
            other => world(other).or_else(|| images.named(other)),
        };
        Ok(Bound {
            splat: self.splat.bind(device, lookup)?,
            smoothing: self.smoothing.iter().map(|kernel| kernel.bind(device, lookup)).collect::<Result<_, _>>()?,
            composite: self.composite.bind(device, lookup)?,
            spray: self.spray.bind(device, lookup)?,
            images,
        })
    }

    /// Workgroups of the smoothing passes over the frame: one invocation per pixel.
    fn smoothing_workgroups(&self) -> (u32, u32) {
        (self.params.width.div_ceil(SMOOTH_WORKGROUP), self.params.height)
    }
}

impl Layer for Surface {
    fn label(&self) -> &str {
        "liquid surface"
    }

    fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        let (image, _) = image_size(size);
        if self.bound.as_ref().is_some_and(|b| b.images.fit(image, size)) {
            return;
        }
        let clear_word = self.layout.word(crate::render::scene_renderer::BACKGROUND_SRGB);
        let images = Images::new(device, image, size, clear_word);
        let bound =
            self.bind(device, images).unwrap_or_else(|e| panic!("the surface's shaders do not fit its buffers: {e}"));
        self.bound = Some(bound);
    }

    fn update(&mut self, queue: &wgpu::Queue, view: &ViewState<'_>) {
        let (width, height) = (view.viewport.0.max(1), view.viewport.1.max(1));
        let ((image_width, image_height), scale) = image_size((width, height));
        self.frame_size = (width, height);
        self.params = SurfaceParams {
            width: image_width,
            height: image_height,
            background_row: padded_bytes_per_row(width) / 4,
            scale,
            ..self.params
        };
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.params));
    }

    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        let Some(bound) = &self.bound else { return };
        let images = &bound.images;
        encoder.clear_buffer(&images.depth, 0, None);
        encoder.clear_buffer(&images.thickness, 0, None);
        let (width, height) = self.frame_size;
        let texture = target.colour_texture;
        let copyable = texture.usage().contains(wgpu::TextureUsages::COPY_SRC)
            && self.layout != BackgroundLayout::None
            && (texture.width(), texture.height()) == (width, height);
        if copyable {
            encoder.copy_texture_to_buffer(
                texture.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &images.background,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(padded_bytes_per_row(width)),
                        rows_per_image: Some(height),
                    },
                },
                texture.size(),
            );
        }
        self.particles.prepare(encoder);
        {
            let mut pass = target.begin_colour_only(encoder, "surface splat");
            pass.set_pipeline(&self.splat.pipeline);
            pass.set_bind_group(0, &bound.splat, &[]);
            self.particles.draw(&mut pass);
        }
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("surface smooth"),
                timestamp_writes: None,
            });
            let (x, y) = self.smoothing_workgroups();
            for (kernel, group) in self.smoothing.iter().zip(&bound.smoothing) {
                kernel.dispatch(&mut pass, group, Workgroups { x, y });
            }
        }
        let mut pass = target.begin(encoder, "surface composite");
        pass.set_pipeline(&self.composite.pipeline);
        pass.set_bind_group(0, &bound.composite, &[]);
        pass.draw(0..COMPOSITE_VERTICES, 0..1);
        pass.set_pipeline(&self.spray.pipeline);
        pass.set_bind_group(0, &bound.spray, &[]);
        self.particles.draw(&mut pass);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameters_match_the_wgsl() {
        let layout = host_layout!(SurfaceParams {
            width,
            height,
            background_row,
            background_layout,
            clear_colour,
            sphere_radius,
            filter_radius,
            depth_falloff,
            fluid_size,
            thickness_scale,
            max_filter_pixels,
            scale,
            spray_density,
            spray_speed,
            spray_radius,
        });
        assert_layout(COMPOSITE_MODULES, "SurfaceParams", layout);
    }

    #[test]
    fn the_clear_colour_is_packed_in_the_target_byte_order() {
        let rgba = BackgroundLayout::Rgba.word([1.0, 0.0, 0.5]);
        let bgra = BackgroundLayout::Bgra.word([1.0, 0.0, 0.5]);
        assert_eq!(rgba.to_le_bytes(), [255, 0, 128, 255]);
        assert_eq!(bgra.to_le_bytes(), [128, 0, 255, 255]);
        assert_eq!(BackgroundLayout::of(wgpu::TextureFormat::Bgra8UnormSrgb), BackgroundLayout::Bgra);
        assert_eq!(BackgroundLayout::of(wgpu::TextureFormat::Rgba16Float), BackgroundLayout::None);
    }
}
