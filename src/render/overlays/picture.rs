//! A picture drawn over the frame at one of its corners (shaders/render/picture.wgsl): what the
//! legend and the caption put on screen. The picture is drawn on the CPU (text.rs) and uploaded
//! when it changes, into a buffer of fixed capacity made with the layer (so an update needs only
//! the queue); a larger picture is cropped to it.

use super::text::Picture;
use crate::gpu::binding::{BindingError, BufferKind, BufferShape, DataLayout, NamedBuffer};
use crate::gpu::shader::Flags;
use crate::render::frame::{uniform, FrameUniforms};
use crate::render::layer::DrawTarget;
use crate::render::pipeline::{LayerPipeline, Output, PipelineSpec};

/// The largest picture, in pixels (wider or taller ones are cropped).
pub const MAX_PICTURE: (u32, u32) = (1024, 256);
/// Frames smaller than this along either axis get no overlays: there a legend would cover a
/// large part of the picture (the 256×144 screenshot goldens, say).
pub const MIN_FRAME: (u32, u32) = (400, 240);
/// Whether frames of `viewport` are too small for overlays (see `MIN_FRAME`).
pub fn too_small(viewport: (u32, u32)) -> bool {
    viewport.0 < MIN_FRAME.0 || viewport.1 < MIN_FRAME.1
}

/// Gap between a picture and the frame's edges, in pixels.
const INSET: u32 = 10;
const QUAD_VERTICES: u32 = 4;

/// Host mirror of `OverlayPicture` in shaders/render/picture.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct OverlayPicture {
    pub origin: [u32; 2],
    pub size: [u32; 2],
}

/// Where on the frame a picture sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    TopRight,
    BottomLeft,
}

pub struct PictureOverlay {
    label: &'static str,
    corner: Corner,
    pipeline: LayerPipeline,
    group: wgpu::BindGroup,
    /// The picture's place on the frame (`overlay`).
    placement: wgpu::Buffer,
    pixels: wgpu::Buffer,
    /// The size of the picture shown (None: nothing shown).
    shown: Option<(u32, u32)>,
    /// The frame is too small for it.
    hidden: bool,
}

impl PictureOverlay {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        label: &'static str,
        corner: Corner,
    ) -> Result<Self, BindingError> {
        let spec = PipelineSpec {
            label,
            modules: &["render/colour_maps", "render/frame", "render/picture"],
            topology: wgpu::PrimitiveTopology::TriangleStrip,
            flags: Flags::new(),
            output: Output::Overlay,
        };
        let pipeline = LayerPipeline::new(device, format, spec)?;
        let placement = crate::gpu::compute::uniform_buffer(device, label, &OverlayPicture::default());
        let pixels = crate::gpu::compute::storage_buffer(device, label, 4 * (MAX_PICTURE.0 * MAX_PICTURE.1) as u64);
        let shape = BufferShape { kind: BufferKind::Storage, layout: DataLayout::Array { stride: 4 } };
        let group = pipeline.bind(device, |name| match name {
            "frame" => Some(uniform::<FrameUniforms>(frame)),
            "overlay" => Some(uniform::<OverlayPicture>(&placement)),
            "overlay_pixels" => Some(NamedBuffer { buffer: &pixels, shape }),
            _ => None,
        })?;
        Ok(Self { label, corner, pipeline, group, placement, pixels, shown: None, hidden: false })
    }

    /// Shows `picture` (cropped to `MAX_PICTURE`) from the next draw on, placed for a frame of
    /// `viewport` (and not drawn on frames under `MIN_FRAME`); None hides it.
    pub fn show(&mut self, queue: &wgpu::Queue, picture: Option<&Picture>, viewport: (u32, u32)) {
        let Some(picture) = picture else {
            self.shown = None;
            return;
        };
        let (width, height) = (picture.width.min(MAX_PICTURE.0), picture.height.min(MAX_PICTURE.1));
        let words: Vec<u32> = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| u32::from_le_bytes(picture.pixels[(y * picture.width + x) as usize]))
            .collect();
        queue.write_buffer(&self.pixels, 0, bytemuck::cast_slice(&words));
        self.shown = Some((width, height));
        self.place(queue, viewport);
    }

    /// Puts the picture shown at its corner of a frame of `viewport`.
    pub fn place(&mut self, queue: &wgpu::Queue, viewport: (u32, u32)) {
        self.hidden = too_small(viewport);
        let Some((width, height)) = self.shown else { return };
        let origin = match self.corner {
            Corner::TopRight => [viewport.0.saturating_sub(width + INSET), INSET],
            Corner::BottomLeft => [INSET, viewport.1.saturating_sub(height + INSET)],
        };
        queue.write_buffer(&self.placement, 0, bytemuck::bytes_of(&OverlayPicture { origin, size: [width, height] }));
    }

    pub fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        if self.shown.is_none() || self.hidden {
            return;
        }
        let mut pass = target.begin_colour_only(encoder, self.label);
        pass.set_pipeline(&self.pipeline.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..QUAD_VERTICES, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameters_match_the_wgsl() {
        let layout = host_layout!(OverlayPicture { origin, size });
        assert_layout(&["render/colour_maps", "render/frame", "render/picture"], "OverlayPicture", layout);
    }
}
