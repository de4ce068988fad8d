//! The seam renderers plug into. A `Layer` is one thing drawn into a frame: a view of the fluid
//! (the sphere sprites of views/sprites.rs, the screen-space surface of views/surface/) or an overlay (the domain box of overlays/domain_box.rs; a legend, text). The
//! scene renderer (scene_renderer.rs) clears the target, writes the shared frame uniform, and
//! has each layer update and draw, in order, into the same colour and depth targets; the window
//! and the offscreen frames both draw through it.
//!
//! A layer may record any number of passes of its own (a screen-space surface renders depth and
//! thickness into textures it owns, sized in `resize`, before it composites into the target).

use super::camera::OrbitCamera;
use super::colour::ColourMode;

/// What the frame shows, as the layers need it.
#[derive(Clone, Copy, Debug)]
pub struct ViewState<'a> {
    pub camera: &'a OrbitCamera,
    /// Target size in pixels.
    pub viewport: (u32, u32),
    /// What the particles' colour shows (water where the view does not colour them).
    pub colour: ColourMode,
    /// The caption's text, if any (src/render/overlays/caption.rs).
    pub caption: Option<&'a str>,
}

/// The colour and depth targets a frame is drawn into (the depth `Depth32Float`, of the same size),
/// and the colour's texture, which a layer that reads the frame drawn so far copies from.
#[derive(Clone, Copy)]
pub struct DrawTarget<'a> {
    pub colour: &'a wgpu::TextureView,
    pub colour_texture: &'a wgpu::Texture,
    pub depth: &'a wgpu::TextureView,
}

impl DrawTarget<'_> {
    /// A render pass that draws over what earlier layers left (colour and depth loaded and kept).
    pub fn begin<'e>(&self, encoder: &'e mut wgpu::CommandEncoder, label: &str) -> wgpu::RenderPass<'e> {
        self.pass(encoder, label, true)
    }

    /// A render pass with the colour target only (loaded and kept, no depth): for passes whose
    /// fragments write storage buffers and no pixels.
    pub fn begin_colour_only<'e>(&self, encoder: &'e mut wgpu::CommandEncoder, label: &str) -> wgpu::RenderPass<'e> {
        self.pass(encoder, label, false)
    }

    fn pass<'e>(&self, encoder: &'e mut wgpu::CommandEncoder, label: &str, with_depth: bool) -> wgpu::RenderPass<'e> {
        let keep = wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store };
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: self.colour,
                depth_slice: None,
                resolve_target: None,
                ops: keep,
            })],
            depth_stencil_attachment: with_depth.then_some(wgpu::RenderPassDepthStencilAttachment {
                view: self.depth,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

pub trait Layer {
    /// Its name (the render passes' label).
    fn label(&self) -> &str;
    /// The target is now `size` pixels: layers with textures of their own recreate them.
    fn resize(&mut self, _device: &wgpu::Device, _size: (u32, u32)) {}
    /// Writes this frame's uniforms.
    fn update(&mut self, queue: &wgpu::Queue, view: &ViewState<'_>);
    /// Records its passes into `encoder`, drawing into `target` over the earlier layers.
    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>);
}
