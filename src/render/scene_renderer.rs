//! The scene renderer: what the window and the offscreen frames draw through. It owns the frame
//! uniform, clears the target to the background and the far plane, and has each of its layers
//! (src/render/layer.rs) update and draw in order: the domain box overlay, the solids, the fluid
//! in the chosen view (src/render/views/: sprites or the liquid surface), then the colour legend
//! (when a quantity is shown) and the caption (when one is set). Other layers plug in with
//! `add_layer`.

use super::camera::OrbitCamera;
use super::colour::ColourMode;
use super::frame::FrameUniforms;
use super::layer::{DrawTarget, Layer, ViewState};
use super::overlays::caption::Caption;
use super::overlays::domain_box::DomainBox;
use super::overlays::legend::Legend;
use super::overlays::solids::Solids;
use super::views::FluidView;
use crate::gpu::binding::BindingError;
use crate::sim::{Vorticity, World};

/// Background, sRGB: a dark blue-grey that every colour map stands out against.
pub const BACKGROUND_SRGB: [f64; 3] = [0.075, 0.085, 0.11];

/// sRGB → linear light, for the clear colour (which wgpu takes in the target's linear space).
pub(crate) fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The domain box overlay and the solids where the scene has any: what the fluid is drawn over.
fn scene_layers(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    frame: &wgpu::Buffer,
    world: &World,
) -> Result<Vec<Box<dyn Layer>>, BindingError> {
    let mut layers: Vec<Box<dyn Layer>> = vec![Box::new(DomainBox::new(device, format, frame, world.scene())?)];
    if !world.scene().solids.is_empty() {
        layers.push(Box::new(Solids::new(device, format, frame, world)?));
    }
    Ok(layers)
}

pub struct SceneRenderer {
    format: wgpu::TextureFormat,
    frame_buffer: wgpu::Buffer,
    size: (u32, u32),
    /// The scene's layers, then the fluid view's at `fluid_layer`, the legend and the caption,
    /// then any added ones.
    layers: Vec<Box<dyn Layer>>,
    fluid_layer: usize,
    view: FluidView,
    caption: Option<String>,
    /// The World's position buffer, to tell whether a world is the one this renderer reads.
    position: wgpu::Buffer,
    /// The World's vorticity pass, built by the first `prepare` for a mode that shows it.
    vorticity: Option<Vorticity>,
    /// Whether the last `update` showed the vorticity (so `draw` has it computed first).
    shows_vorticity: bool,
}

impl SceneRenderer {
    /// The box, the solids and the sprites of `world` for colour targets of `format` (sRGB or
    /// not: a non-sRGB target gets the encoding in the shader). Rebuild it when the World is
    /// rebuilt.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, world: &World) -> Self {
        Self::with_view(device, format, world, FluidView::Sprites)
    }

    /// As `new`, with the fluid drawn in `view`.
    pub fn with_view(device: &wgpu::Device, format: wgpu::TextureFormat, world: &World, view: FluidView) -> Self {
        let frame_buffer = crate::gpu::compute::uniform_buffer(device, "render frame", &FrameUniforms::initial(format));
        let mut fluid_layer = 0;
        let built = scene_layers(device, format, &frame_buffer, world).and_then(|mut layers| {
            fluid_layer = layers.len();
            layers.push(view.layer(device, format, &frame_buffer, world, None)?);
            layers.push(Box::new(Legend::new(device, format, &frame_buffer, world.scene())?));
            layers.push(Box::new(Caption::new(device, format, &frame_buffer)?));
            Ok(layers)
        });
        let layers = built.unwrap_or_else(|e| panic!("the renderer's shaders do not fit its buffers: {e}"));
        let position = world.position_buffer().clone();
        Self {
            format,
            frame_buffer,
            size: (0, 0),
            layers,
            fluid_layer,
            view,
            caption: None,
            position,
            vorticity: None,
            shows_vorticity: false,
        }
    }

    /// Builds what showing `mode` needs from `world` (the World this renderer was built for),
    /// once: for the vorticity, its pass (src/sim/vorticity.rs) and the fluid layer again, bound
    /// to its output. Call before an `update` in `mode` (after the first, it is free).
    pub fn prepare(&mut self, device: &wgpu::Device, world: &World, mode: ColourMode) {
        if mode.needs_vorticity() && self.vorticity.is_none() {
            let vorticity = Vorticity::new(device, world)
                .unwrap_or_else(|e| panic!("the vorticity pass does not fit the World's buffers: {e}"));
            self.vorticity = Some(vorticity);
            self.rebuild_fluid(device, world, self.view);
        }
    }

    /// Draws the fluid of `world` (the World this renderer was built for) in `view` from now on,
    /// building that view's layer (sized at the next `resize`).
    pub fn set_view(&mut self, device: &wgpu::Device, world: &World, view: FluidView) {
        if view != self.view {
            self.rebuild_fluid(device, world, view);
        }
    }

    fn rebuild_fluid(&mut self, device: &wgpu::Device, world: &World, view: FluidView) {
        let vorticity = self.vorticity.as_ref().map(Vorticity::buffer);
        let layer = view
            .layer(device, self.format, &self.frame_buffer, world, vorticity)
            .unwrap_or_else(|e| panic!("the renderer's shaders do not fit its buffers: {e}"));
        self.layers[self.fluid_layer] = layer;
        self.view = view;
        self.size = (0, 0);
    }

    /// Draws `layer` after the others (it is sized at the next `resize`, like the rest).
    pub fn add_layer(&mut self, layer: Box<dyn Layer>) {
        self.layers.push(layer);
        self.size = (0, 0);
    }

    /// The frame uniform layers bind as `frame`.
    pub fn frame_buffer(&self) -> &wgpu::Buffer {
        &self.frame_buffer
    }

    /// The target is now `size` pixels (a no-op when it already was).
    pub fn resize(&mut self, device: &wgpu::Device, size: (u32, u32)) {
        if size != self.size {
            self.size = size;
            self.layers.iter_mut().for_each(|layer| layer.resize(device, size));
        }
    }

    /// The caption drawn in the frame's corner from the next `update` on (None: none).
    pub fn set_caption(&mut self, caption: Option<String>) {
        self.caption = caption;
    }

    /// Writes the camera, viewport size (pixels) and colour mode for the next `draw` (a mode
    /// this renderer was `prepare`d for).
    pub fn update(&mut self, queue: &wgpu::Queue, camera: &OrbitCamera, viewport: (u32, u32), mode: ColourMode) {
        let frame = FrameUniforms::new(camera, viewport, self.format);
        queue.write_buffer(&self.frame_buffer, 0, bytemuck::bytes_of(&frame));
        // The legend follows what the particles show: nothing where the view does not colour them.
        let colour = if self.view.is_coloured() { mode } else { ColourMode::Water };
        assert!(
            !colour.needs_vorticity() || self.vorticity.is_some(),
            "the renderer was not prepared for the {} mode",
            colour.label()
        );
        self.shows_vorticity = colour.needs_vorticity();
        let view = ViewState { camera, viewport, colour, caption: self.caption.as_deref() };
        self.layers.iter_mut().for_each(|layer| layer.update(queue, &view));
    }

    /// Clears `colour` (a view of `colour_texture`) to the background and `depth` to the far
    /// plane, then records every layer. `colour` must have the format the renderer was built
    /// for; `depth` must be `Depth32Float` of the same size.
    pub fn draw(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        colour_texture: &wgpu::Texture,
        colour: &wgpu::TextureView,
        depth: &wgpu::TextureView,
    ) {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clear"),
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
        if let Some(vorticity) = self.vorticity.as_ref().filter(|_| self.shows_vorticity) {
            vorticity.encode(encoder);
        }
        let target = DrawTarget { colour, colour_texture, depth };
        for layer in &self.layers {
            layer.draw(encoder, &target);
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

    /// Whether this renderer reads `world`'s buffers (false after the World was rebuilt).
    pub fn renders(&self, world: &World) -> bool {
        self.position == *world.position_buffer()
    }
}
