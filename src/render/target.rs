//! What the renderer draws into: a depth texture (shared by the window and offscreen frames), an
//! offscreen sRGB colour texture that can be read back, and PNG files.
//!
//! Offscreen frames are `Rgba8UnormSrgb` because the window surface on lavapipe is
//! `Bgra8UnormSrgb`: both encode the same linear shading to the same bytes (in a different channel
//! order, which `read_texture_rgba8` undoes), so a screenshot of the window equals an offscreen
//! frame of the same state.

use anyhow::{bail, Context, Result};
use std::path::Path;

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A `Depth32Float` texture and its view; recreate it when the colour target is resized.
pub struct DepthTarget {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl DepthTarget {
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("depth"),
            size: extent(width, height),
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        Self { texture, view }
    }

    pub fn size(&self) -> (u32, u32) {
        (self.texture.width(), self.texture.height())
    }
}

fn extent(width: u32, height: u32) -> wgpu::Extent3d {
    wgpu::Extent3d { width: width.max(1), height: height.max(1), depth_or_array_layers: 1 }
}

/// An offscreen frame: sRGB colour that can be copied out, and its depth.
pub struct OffscreenTarget {
    pub colour: wgpu::Texture,
    pub colour_view: wgpu::TextureView,
    pub depth: DepthTarget,
}

impl OffscreenTarget {
    pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let colour = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen colour"),
            size: extent(width, height),
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: Self::FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let colour_view = colour.create_view(&Default::default());
        Self { colour, colour_view, depth: DepthTarget::new(device, width, height) }
    }

    pub fn size(&self) -> (u32, u32) {
        (self.colour.width(), self.colour.height())
    }

    /// The frame as tightly packed RGBA8 rows, top row first, waiting for the GPU.
    pub fn read_rgba(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Vec<u8> {
        read_texture_rgba8(device, queue, &self.colour)
    }
}

/// Bytes per row of a 4-byte-per-pixel image of `width` in a texture-to-buffer copy: wgpu needs
/// rows padded to `COPY_BYTES_PER_ROW_ALIGNMENT` (256 bytes).
pub fn padded_bytes_per_row(width: u32) -> u32 {
    (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
}

/// Drops the padding at the end of each `padded_row`-byte row, keeping `width` pixels of 4 bytes.
pub fn unpad_rows(padded: &[u8], width: u32, height: u32, padded_row: u32) -> Vec<u8> {
    let row = width as usize * 4;
    assert!(padded_row as usize >= row && padded.len() >= padded_row as usize * height as usize, "short readback");
    padded.chunks(padded_row as usize).take(height as usize).flat_map(|r| &r[..row]).copied().collect()
}

/// Swaps B and R of every 4-byte pixel in place: BGRA8 ↔ RGBA8.
pub fn bgra_to_rgba(bytes: &mut [u8]) {
    for pixel in bytes.chunks_exact_mut(4) {
        pixel.swap(0, 2);
    }
}

/// Reads mip 0 of a 2D texture of a 4-byte RGBA or BGRA 8-bit format (Rgba8Unorm[Srgb],
/// Bgra8Unorm[Srgb]) as RGBA8 rows, top row first, waiting for the GPU. The texture needs
/// `COPY_SRC` usage: a window surface must be configured with it to be read. Bytes are copied as
/// stored, so an sRGB texture gives sRGB-encoded bytes, as a PNG expects.
pub fn read_texture_rgba8(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Vec<u8> {
    use wgpu::TextureFormat as F;
    let format = texture.format();
    let swap = match format {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => panic!("read_texture_rgba8 reads RGBA8/BGRA8 textures, not {other:?}"),
    };
    let (width, height) = (texture.width(), texture.height());
    let padded_row = padded_bytes_per_row(width);
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("texture readback"),
        size: padded_row as u64 * height as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded_row), rows_per_image: None },
        },
        extent(width, height),
    );
    queue.submit([encoder.finish()]);
    let mut rgba = unpad_rows(&crate::gpu::readback::map_blocking(device, &staging), width, height, padded_row);
    if swap {
        bgra_to_rgba(&mut rgba);
    }
    rgba
}

/// Writes an 8-bit RGBA PNG (tagged sRGB, like the bytes the renderer produces).
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<()> {
    if rgba.len() != width as usize * height as usize * 4 {
        bail!("cannot write {}: {} bytes is not a {width}x{height} RGBA image", path.display(), rgba.len());
    }
    let write = || -> Result<()> {
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgba)?;
        writer.finish()?;
        Ok(())
    };
    write().with_context(|| format!("cannot write PNG {}", path.display()))
}

/// Reads an 8-bit RGBA PNG (as `write_png` writes them): (width, height, rows).
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<u8>)> {
    let read = || -> Result<(u32, u32, Vec<u8>)> {
        let file = std::io::BufReader::new(std::fs::File::open(path)?);
        let mut reader = png::Decoder::new(file).read_info()?;
        let mut rgba = vec![0; reader.output_buffer_size().context("image too large")?];
        let info = reader.next_frame(&mut rgba)?;
        if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
            bail!("expected 8-bit RGBA, found {:?} {:?}", info.color_type, info.bit_depth);
        }
        rgba.truncate(info.line_size * info.height as usize);
        Ok((info.width, info.height, rgba))
    };
    read().with_context(|| format!("cannot read PNG {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_padded_to_256_bytes_and_unpadded_exactly() {
        assert_eq!(padded_bytes_per_row(64), 256);
        assert_eq!(padded_bytes_per_row(100), 512);
        let (width, height) = (100u32, 3u32);
        let padded_row = padded_bytes_per_row(width);
        let mut padded = vec![0xeeu8; (padded_row * height) as usize];
        for y in 0..height as usize {
            for x in 0..width as usize * 4 {
                padded[y * padded_row as usize + x] = (y * 7 + x) as u8;
            }
        }
        let rows = unpad_rows(&padded, width, height, padded_row);
        assert_eq!(rows.len(), (width * height * 4) as usize);
        for (i, &b) in rows.iter().enumerate() {
            assert_eq!(b, ((i / 400) * 7 + i % 400) as u8, "byte {i}");
        }
    }

    #[test]
    fn bgra_swaps_to_rgba() {
        let mut bytes = vec![1, 2, 3, 4, 5, 6, 7, 8];
        bgra_to_rgba(&mut bytes);
        assert_eq!(bytes, [3, 2, 1, 4, 7, 6, 5, 8]);
    }

    #[test]
    fn png_round_trips_and_errors_name_the_path() {
        let dir = std::env::temp_dir().join(format!("tamshy-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.png");
        let rgba: Vec<u8> = (0..5 * 3 * 4).map(|i| (i * 11) as u8).collect();
        write_png(&path, 5, 3, &rgba).unwrap();
        assert_eq!(read_png(&path).unwrap(), (5, 3, rgba.clone()));
        let missing = dir.join("no/such/dir/t.png");
        let message = format!("{:#}", write_png(&missing, 5, 3, &rgba).unwrap_err());
        assert!(message.contains("no/such/dir/t.png"), "{message}");
        assert!(write_png(&path, 4, 3, &rgba).is_err(), "size mismatch must be refused");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
