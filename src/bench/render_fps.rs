//! Frames per second of the particle renderer at 1280×720, offscreen (no display needed): each
//! frame is the window's work, uniforms, the render pass and waiting for the GPU, without the
//! read-back and PNG encoding that only `tamshy render` adds.
//!
//! The frames are drawn on a device of their own, with a World of their own. On lavapipe, once a
//! render pass has run on a device, that device's compute-pass timestamps stop bracketing their
//! passes (they come out near zero), so rendering on the measuring device would spoil the
//! per-pass times of every count measured after it.

use super::statistics::median;
use crate::gpu::GpuContext;
use crate::render::{camera_for, ColourMode, FrameSize, OffscreenTarget, SceneRenderer};
use crate::scene::Scene;
use crate::sim::World;
use anyhow::Result;
use serde::Serialize;
use std::time::Instant;

/// The frame size the renderer is benchmarked at: the window's default.
pub const RENDER_SIZE: FrameSize = FrameSize { width: 1280, height: 720 };
/// Frames timed (after one untimed frame) where the renderer is measured.
pub const RENDER_FRAMES: u32 = 3;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RenderTiming {
    pub width: u32,
    pub height: u32,
    /// ms of each timed frame.
    pub frame_ms: Vec<f64>,
    /// 1000 / the median frame time.
    pub frames_per_second: f64,
}

/// Draws `scene`'s initial state `frames` times (after one untimed frame) with the default camera,
/// on a new device of `ctx`'s adapter.
pub fn time_frames(ctx: &GpuContext, scene: &Scene, frames: u32) -> Result<RenderTiming> {
    let mut own = GpuContext::from_adapter(ctx.instance.clone(), ctx.adapter.clone())?;
    own.set_workgroup_size(ctx.workgroup_size)?;
    let ctx = own;
    let world = World::new(&ctx, scene)?;
    let FrameSize { width, height } = RENDER_SIZE;
    let mut renderer = SceneRenderer::new(&ctx.device, OffscreenTarget::FORMAT, &world);
    let target = OffscreenTarget::new(&ctx.device, width, height);
    let camera = camera_for(scene, None, None);
    let mut frame = || {
        let started = Instant::now();
        renderer.update(&ctx.queue, &camera, (width, height), ColourMode::Water);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.draw(&mut encoder, &target.colour_view, &target.depth.view);
        ctx.queue.submit([encoder.finish()]);
        ctx.device.poll(wgpu::PollType::wait_indefinitely()).expect("GPU device lost while rendering");
        1e3 * started.elapsed().as_secs_f64()
    };
    frame();
    let frame_ms: Vec<f64> = (0..frames).map(|_| frame()).collect();
    Ok(RenderTiming { width, height, frames_per_second: 1e3 / median(&frame_ms), frame_ms })
}
