//! Frames per second of the renderer at 1280×720, offscreen (no display needed), for each view
//! of the fluid (sprites, points, liquid surface): each frame is the window's work, uniforms, the render
//! and compute passes and waiting for the GPU, without the read-back and PNG encoding that only
//! `tamshy render` adds.
//!
//! The frames are drawn on a device of their own, with a World of their own. On lavapipe, once a
//! render pass has run on a device, that device's compute-pass timestamps stop bracketing their
//! passes (they come out near zero), so rendering on the measuring device would spoil the
//! per-pass times of every count measured after it.

use super::statistics::median;
use crate::gpu::GpuContext;
use crate::render::{camera_for, ColourMode, FluidView, FrameSize, OffscreenTarget, SceneRenderer};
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
    /// ms of each timed frame, sprites view.
    pub frame_ms: Vec<f64>,
    /// 1000 / the median frame time, sprites view.
    pub frames_per_second: f64,
    /// The same for the flat points view.
    pub points_frame_ms: Vec<f64>,
    pub points_frames_per_second: f64,
    /// The same for the liquid surface view.
    pub surface_frame_ms: Vec<f64>,
    pub surface_frames_per_second: f64,
}

/// Draws `scene`'s initial state `frames` times (after one untimed frame) with the default camera
/// in each view, on a new device of `ctx`'s adapter.
pub fn time_frames(ctx: &GpuContext, scene: &Scene, frames: u32) -> Result<RenderTiming> {
    let mut own = GpuContext::from_adapter(ctx.instance.clone(), ctx.adapter.clone())?;
    own.set_workgroup_size(ctx.workgroup_size)?;
    let ctx = own;
    let world = World::new(&ctx, scene)?;
    let frame_ms = time_view(&ctx, &world, FluidView::Sprites, frames);
    let points_frame_ms = time_view(&ctx, &world, FluidView::Points, frames);
    let surface_frame_ms = time_view(&ctx, &world, FluidView::Surface, frames);
    let FrameSize { width, height } = RENDER_SIZE;
    Ok(RenderTiming {
        width,
        height,
        frames_per_second: 1e3 / median(&frame_ms),
        frame_ms,
        points_frames_per_second: 1e3 / median(&points_frame_ms),
        points_frame_ms,
        surface_frames_per_second: 1e3 / median(&surface_frame_ms),
        surface_frame_ms,
    })
}

/// ms of each of `frames` frames of `world` in `view` (after one untimed frame).
fn time_view(ctx: &GpuContext, world: &World, view: FluidView, frames: u32) -> Vec<f64> {
    let FrameSize { width, height } = RENDER_SIZE;
    let mut renderer = SceneRenderer::with_view(&ctx.device, OffscreenTarget::FORMAT, world, view);
    renderer.resize(&ctx.device, (width, height));
    let target = OffscreenTarget::new(&ctx.device, width, height);
    let camera = camera_for(world.scene(), None, None);
    let mut frame = || {
        let started = Instant::now();
        renderer.update(&ctx.queue, &camera, (width, height), ColourMode::Water);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.draw(&mut encoder, &target.colour, &target.colour_view, &target.depth.view);
        ctx.queue.submit([encoder.finish()]);
        ctx.device.poll(wgpu::PollType::wait_indefinitely()).expect("GPU device lost while rendering");
        1e3 * started.elapsed().as_secs_f64()
    };
    frame();
    (0..frames).map(|_| frame()).collect()
}
