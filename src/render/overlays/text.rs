//! Text and small pictures for the overlays, drawn on the CPU into an RGBA image (sRGB, straight
//! alpha) that `image.rs` puts on the frame: lines of DejaVu Sans (the font the report's charts
//! use, compiled in) rasterised with ab_glyph, over a dark translucent panel so they read on any
//! background.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

/// An RGBA8 picture, rows top to bottom, channels sRGB-encoded with straight (not premultiplied)
/// alpha.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[u8; 4]>,
}

/// The panel behind overlay text: the background's blue-grey, mostly opaque.
pub const PANEL: [u8; 4] = [12, 14, 20, 200];
/// Text colour: a light grey.
pub const INK: [u8; 3] = [235, 238, 242];
/// Margin of a panel around what it holds, in pixels.
pub const MARGIN: u32 = 6;

fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(dejavu::sans::regular()).expect("the embedded DejaVu Sans parses"))
}

/// Each glyph of `text` at `size` pixels with its pen position on a line starting at `start`,
/// kerned, and where the line ends.
fn layout(text: &str, size: f32, start: f32) -> (Vec<(ab_glyph::GlyphId, f32)>, f32) {
    let scaled = font().as_scaled(PxScale::from(size));
    let mut caret = start;
    let mut previous = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(before) = previous {
            caret += scaled.kern(before, id);
        }
        glyphs.push((id, caret));
        caret += scaled.h_advance(id);
        previous = Some(id);
    }
    (glyphs, caret)
}

/// Width and line height in pixels of `text` at `size` pixels.
pub fn measure(text: &str, size: f32) -> (u32, u32) {
    let (_, width) = layout(text, size, 0.0);
    (width.ceil() as u32, font().as_scaled(PxScale::from(size)).height().ceil() as u32)
}

impl Picture {
    /// A `width` × `height` panel of the colour `fill`.
    pub fn filled(width: u32, height: u32, fill: [u8; 4]) -> Self {
        Self { width, height, pixels: vec![fill; (width * height) as usize] }
    }

    /// The pixel at (x, y), if inside.
    pub fn pixel_mut(&mut self, x: i64, y: i64) -> Option<&mut [u8; 4]> {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return None;
        }
        Some(&mut self.pixels[(y as u32 * self.width + x as u32) as usize])
    }

    /// Draws `text` at `size` pixels with its top-left corner at (x, y), blending `ink` over the
    /// picture by each glyph's coverage.
    pub fn draw_text(&mut self, x: f32, y: f32, text: &str, size: f32, ink: [u8; 3]) {
        let baseline = y + font().as_scaled(PxScale::from(size)).ascent();
        for (id, caret) in layout(text, size, x).0 {
            let glyph = id.with_scale_and_position(PxScale::from(size), ab_glyph::point(caret, baseline));
            let Some(outline) = font().outline_glyph(glyph) else { continue };
            let bounds = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                let (px, py) = (bounds.min.x as i64 + gx as i64, bounds.min.y as i64 + gy as i64);
                if let Some(pixel) = self.pixel_mut(px, py) {
                    *pixel = blend(*pixel, ink, coverage);
                }
            });
        }
    }

    /// Fills the rectangle at (x, y) of `width` × `height` with the opaque `colour`.
    pub fn fill_rect(&mut self, x: u32, y: u32, width: u32, height: u32, colour: [u8; 3]) {
        for row in y..y + height {
            for column in x..x + width {
                if let Some(pixel) = self.pixel_mut(column as i64, row as i64) {
                    *pixel = [colour[0], colour[1], colour[2], 255];
                }
            }
        }
    }
}

/// `ink` over `under` by `coverage` (0..1), in the encoded values: good enough for text edges.
fn blend(under: [u8; 4], ink: [u8; 3], coverage: f32) -> [u8; 4] {
    let c = coverage.clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * c).round() as u8;
    [mix(under[0], ink[0]), mix(under[1], ink[1]), mix(under[2], ink[2]), mix(under[3], 255)]
}

/// Lines of text at `size` pixels on a panel sized to hold them.
pub fn text_panel(lines: &[String], size: f32) -> Picture {
    let measured: Vec<(u32, u32)> = lines.iter().map(|line| measure(line, size)).collect();
    let width = measured.iter().map(|m| m.0).max().unwrap_or(0) + 2 * MARGIN;
    let line_height = measured.iter().map(|m| m.1).max().unwrap_or(size as u32);
    let height = line_height * lines.len() as u32 + 2 * MARGIN;
    let mut picture = Picture::filled(width.max(1), height.max(1), PANEL);
    for (k, line) in lines.iter().enumerate() {
        picture.draw_text(MARGIN as f32, (MARGIN + k as u32 * line_height) as f32, line, size, INK);
    }
    picture
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_inside_a_panel_that_holds_it() {
        let panel = text_panel(&["t = 0.25 s".to_string(), "6 750 particles".to_string()], 14.0);
        let (wide, _) = measure("6 750 particles", 14.0);
        assert_eq!(panel.width, wide + 2 * MARGIN);
        let inked = panel.pixels.iter().filter(|p| p[0] > 150).count();
        assert!(inked > 50, "only {inked} pixels of text");
        assert!(panel.pixels.iter().all(|p| p[3] >= PANEL[3]), "the panel is translucent, never clear");
        let corner = panel.pixels[0];
        assert_eq!(corner, PANEL, "the margin holds no text");
    }
}
