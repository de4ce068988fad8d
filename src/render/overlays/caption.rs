//! The caption: a line of text in the frame's bottom-left corner, set by whoever draws the frame
//! (`tamshy render --overlay` writes the time, the particle count and the speed relative to wall
//! time into each frame). Nothing is drawn while no caption is set.

use super::picture::{Corner, PictureOverlay};
use super::text::text_panel;
use crate::gpu::binding::BindingError;
use crate::render::layer::{DrawTarget, Layer, ViewState};

const TEXT_SIZE: f32 = 14.0;

pub struct Caption {
    overlay: PictureOverlay,
    /// The text and frame size the caption shown was made for.
    shown: Option<(Option<String>, (u32, u32))>,
}

impl Caption {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, frame: &wgpu::Buffer) -> Result<Self, BindingError> {
        Ok(Self { overlay: PictureOverlay::new(device, format, frame, "caption", Corner::BottomLeft)?, shown: None })
    }
}

impl Layer for Caption {
    fn label(&self) -> &str {
        "caption"
    }

    fn update(&mut self, queue: &wgpu::Queue, view: &ViewState<'_>) {
        let wanted = (view.caption.map(str::to_owned), view.viewport);
        if self.shown.as_ref() == Some(&wanted) {
            return;
        }
        let picture = view.caption.map(|text| text_panel(&[text.to_owned()], TEXT_SIZE));
        self.overlay.show(queue, picture.as_ref(), view.viewport);
        self.shown = Some(wanted);
    }

    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        self.overlay.draw(encoder, target);
    }
}
