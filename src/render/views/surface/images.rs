//! The screen-space surface's per-pixel buffers: the depth codes and fixed-point thickness the
//! splat pass accumulates, depth and thickness smoothed along x and along y, and a copy of the frame
//! drawn before the surface (its background). Storage buffers rather than textures, so every
//! pass binds them by name like the step's buffers. They grow with the frame and are kept when
//! it shrinks, so a window being resized does not reallocate on every event.

use crate::gpu::binding::{BufferKind, BufferShape, DataLayout, NamedBuffer};
use crate::render::target::padded_bytes_per_row;
use wgpu::util::DeviceExt;

/// Image buffers of up to `pixels` pixels (the images' own resolution, a frame's or a quarter
/// of it) and a background copy of up to `background_bytes` (always the frame's resolution).
pub struct Images {
    pub pixels: u64,
    pub background_bytes: u64,
    pub depth: wgpu::Buffer,
    pub thickness: wgpu::Buffer,
    pub smoothed_x: wgpu::Buffer,
    pub thickness_x: wgpu::Buffer,
    pub smoothed: wgpu::Buffer,
    pub smoothed_thickness: wgpu::Buffer,
    pub background: wgpu::Buffer,
}

/// Bytes of the background copy of a `width` × `height` frame (rows padded as copies need).
pub fn background_bytes(width: u32, height: u32) -> u64 {
    padded_bytes_per_row(width) as u64 * height as u64
}

impl Images {
    /// Images of `image` pixels (width, height) for a `frame` of that many; the background
    /// starts as `clear_word` (the clear colour in the target's byte order), which it keeps where
    /// the target cannot be copied.
    pub fn new(device: &wgpu::Device, image: (u32, u32), frame: (u32, u32), clear_word: u32) -> Self {
        let pixels = image.0.max(1) as u64 * image.1.max(1) as u64;
        let background_bytes = background_bytes(frame.0.max(1), frame.1.max(1));
        let image = |label: &str| crate::gpu::compute::storage_buffer(device, label, 4 * pixels);
        let words = vec![clear_word; (background_bytes / 4) as usize];
        let background = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("surface background"),
            contents: bytemuck::cast_slice(&words),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        Self {
            pixels,
            background_bytes,
            depth: image("surface depth"),
            thickness: image("surface thickness"),
            smoothed_x: image("surface smoothed x"),
            thickness_x: image("surface thickness x"),
            smoothed: image("surface smoothed"),
            smoothed_thickness: image("surface smoothed thickness"),
            background,
        }
    }

    /// Whether images of `image` pixels for a `frame` of that many fit.
    pub fn fit(&self, image: (u32, u32), frame: (u32, u32)) -> bool {
        image.0 as u64 * image.1 as u64 <= self.pixels && background_bytes(frame.0, frame.1) <= self.background_bytes
    }

    /// The buffer a pass's binding `name` means, if it is one of these.
    pub fn named(&self, name: &str) -> Option<NamedBuffer<'_>> {
        let buffer = match name {
            "surface_depth" => &self.depth,
            "surface_thickness" => &self.thickness,
            "surface_smoothed_x" => &self.smoothed_x,
            "surface_thickness_x" => &self.thickness_x,
            "surface_smoothed" => &self.smoothed,
            "surface_smoothed_thickness" => &self.smoothed_thickness,
            "surface_background" => &self.background,
            _ => return None,
        };
        let shape = BufferShape { kind: BufferKind::Storage, layout: DataLayout::Array { stride: 4 } };
        Some(NamedBuffer { buffer, shape })
    }
}
