//! The colour legend: whenever the particles are coloured by a quantity, a panel in the frame's
//! top-right corner names it and shows its colour map as a bar from the range's low end to its
//! high end, with both values and the unit (the range is fixed per scene, so the legend is too).

use super::picture::{Corner, PictureOverlay};
use super::text::{measure, Picture, INK, MARGIN, PANEL};
use crate::gpu::binding::BindingError;
use crate::render::colour::{ColourMode, ColourRange};
use crate::render::layer::{DrawTarget, Layer, ViewState};
use crate::scene::Scene;

const TITLE_SIZE: f32 = 14.0;
const VALUE_SIZE: f32 = 12.0;
const BAR_WIDTH: u32 = 200;
const BAR_HEIGHT: u32 = 12;
const GAP: u32 = 4;

pub struct Legend {
    overlay: PictureOverlay,
    ranges: [ColourRange; ColourMode::ALL.len()],
    /// The mode and frame size the legend shown was made for.
    shown: Option<(ColourMode, (u32, u32))>,
}

impl Legend {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        scene: &Scene,
    ) -> Result<Self, BindingError> {
        let overlay = PictureOverlay::new(device, format, frame, "colour legend", Corner::TopRight)?;
        Ok(Self { overlay, ranges: ColourMode::ALL.map(|mode| mode.range(scene)), shown: None })
    }
}

/// The legend of `mode` over `range`; None for the uniform water colour, which shows nothing.
pub fn legend_picture(mode: ColourMode, range: ColourRange) -> Option<Picture> {
    if mode == ColourMode::Water {
        return None;
    }
    let unit = if range.unit.is_empty() { String::new() } else { format!(" {}", range.unit) };
    let (low, high) = (range.value_text(range.min), format!("{}{unit}", range.value_text(range.max)));
    let (title_width, title_height) = measure(mode.label(), TITLE_SIZE);
    let (high_width, value_height) = measure(&high, VALUE_SIZE);
    let inner = BAR_WIDTH.max(title_width);
    let height = 2 * MARGIN + title_height + GAP + BAR_HEIGHT + GAP + value_height;
    let mut picture = Picture::filled(inner + 2 * MARGIN, height, PANEL);
    picture.draw_text(MARGIN as f32, MARGIN as f32, mode.label(), TITLE_SIZE, INK);
    let bar_top = MARGIN + title_height + GAP;
    for column in 0..inner {
        let t = column as f32 / (inner - 1) as f32;
        let colour = mode.colour_at(t).map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        picture.fill_rect(MARGIN + column, bar_top, 1, BAR_HEIGHT, colour);
    }
    let values_top = (bar_top + BAR_HEIGHT + GAP) as f32;
    picture.draw_text(MARGIN as f32, values_top, &low, VALUE_SIZE, INK);
    picture.draw_text((MARGIN + inner - high_width) as f32, values_top, &high, VALUE_SIZE, INK);
    Some(picture)
}

impl Layer for Legend {
    fn label(&self) -> &str {
        "colour legend"
    }

    fn update(&mut self, queue: &wgpu::Queue, view: &ViewState<'_>) {
        let wanted = (view.colour, view.viewport);
        if self.shown == Some(wanted) {
            return;
        }
        let picture = legend_picture(view.colour, self.ranges[view.colour.shader_code() as usize]);
        self.overlay.show(queue, picture.as_ref(), view.viewport);
        self.shown = Some(wanted);
    }

    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        self.overlay.draw(encoder, target);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_coloured_mode_gets_its_map_and_the_water_colour_none() {
        let range = ColourRange { min: 0.0, max: 3.71, unit: "m/s" };
        assert!(legend_picture(ColourMode::Water, range).is_none());
        let picture = legend_picture(ColourMode::Speed, range).unwrap();
        // The bar's first and last columns are the map's two ends.
        let bar_row = MARGIN + measure(ColourMode::Speed.label(), TITLE_SIZE).1 + GAP;
        let at = |x: u32| picture.pixels[(bar_row * picture.width + x) as usize];
        let ends = [ColourMode::Speed.colour_at(0.0), ColourMode::Speed.colour_at(1.0)]
            .map(|c| c.map(|v| (v * 255.0).round() as u8));
        assert_eq!(at(MARGIN)[..3], ends[0]);
        assert_eq!(at(picture.width - MARGIN - 1)[..3], ends[1]);
    }
}
