//! Offscreen frames: `render_frame` draws one frame of a World and reads it back;
//! `render_sequence` is the frame loop (hook, advance to the frame time, draw, hand the pixels on);
//! `render_to_directory` is `tamshy render`: one PNG per frame time.

use super::camera::OrbitCamera;
use super::colour::ColourMode;
use super::scene_renderer::SceneRenderer;
use super::target::{write_png, OffscreenTarget};
use super::video::VideoEncoder;
use crate::gpu::GpuContext;
use crate::output::{prepare_directory, NumberedFiles};
use crate::progress::Progress;
use crate::scene::Scene;
use crate::sim::World;
use anyhow::{bail, Result};
use glam::Vec3;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

/// Most frames one render may produce (guards against a typo such as `--fps 30000`).
pub const MAX_FRAMES: usize = 1_000_000;

/// Draws `world`'s current state as `camera` sees it into `target` and returns the frame as
/// tightly packed RGBA8 rows (sRGB), top row first. `renderer` must have been built for `world`
/// and for `OffscreenTarget::FORMAT`.
pub fn render_frame(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    world: &World,
    renderer: &mut SceneRenderer,
    target: &OffscreenTarget,
    camera: &OrbitCamera,
    mode: ColourMode,
) -> Vec<u8> {
    assert!(renderer.renders(world), "the renderer was built for another World: rebuild it after recreating the World");
    renderer.prepare(device, world, mode);
    renderer.resize(device, target.size());
    renderer.update(queue, camera, target.size(), mode);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
    renderer.draw(&mut encoder, &target.colour, &target.colour_view, &target.depth.view);
    queue.submit([encoder.finish()]);
    target.read_rgba(device, queue)
}

/// Simulated times of the frames from 0 to `end_time` inclusive, `1 / fps` apart: frame k is at
/// k / fps (computed per frame, so no rounding error accumulates).
pub fn frame_times(end_time: f64, fps: f64) -> Result<Vec<f64>> {
    if !(fps.is_finite() && fps > 0.0) {
        bail!("--fps must be a positive number of frames per simulated second, got {fps}");
    }
    if !(end_time.is_finite() && end_time >= 0.0) {
        bail!("--time must be a non-negative number of seconds, got {end_time}");
    }
    // The small allowance keeps a last frame that lands on end_time up to rounding (0.3 × 30).
    let intervals = (end_time * fps * (1.0 + 1e-12) + 1e-9).floor();
    if intervals >= MAX_FRAMES as f64 {
        bail!("--time {end_time} at --fps {fps} would be {} frames; at most {MAX_FRAMES} are allowed", intervals + 1.0);
    }
    Ok((0..=intervals as usize).map(|k| k as f64 / fps).collect())
}

/// The frames `tamshy render` writes, for `--overwrite` and the stale-frame check.
pub const FRAME_FILES: NumberedFiles =
    NumberedFiles { prefix: "frame_", digits: 5, extensions: &["png"], companions: &[] };

/// Name of frame `index` in an output directory: frame_00000.png, frame_00001.png, …
pub fn frame_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(format!("frame_{index:05}.png"))
}

/// How frames are looked at: the camera and the colour mode. A hook may change them per frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameView {
    pub camera: OrbitCamera,
    pub mode: ColourMode,
}

/// Which frame of a sequence, and its simulated time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTime {
    pub index: usize,
    pub time: f64,
}

/// Per-frame control of a sequence, called before the World is brought to each frame's time.
pub trait FrameHook {
    /// May change the World (forces, stirring) or the view, and may step the World itself as far
    /// as `frame.time`; the loop then advances it the rest of the way with `World::advance_to`.
    fn before_frame(&mut self, _world: &mut World, _view: &mut FrameView, _frame: FrameTime) -> Result<()> {
        Ok(())
    }
}

/// A hook that changes nothing.
pub struct NoHook;

impl FrameHook for NoHook {}

/// Wall time of a sequence, split between stepping the World and drawing + handing on frames.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SequenceTiming {
    pub simulate_seconds: f64,
    pub render_seconds: f64,
}

/// The frame loop: for each time in `times` (ascending), runs the hook, advances `world` to the
/// time, renders it and passes the RGBA8 rows to `output`.
#[allow(clippy::too_many_arguments)]
pub fn render_sequence(
    ctx: &GpuContext,
    world: &mut World,
    renderer: &mut SceneRenderer,
    target: &OffscreenTarget,
    view: &mut FrameView,
    times: &[f64],
    hook: &mut dyn FrameHook,
    captions: bool,
    output: &mut dyn FnMut(FrameTime, &[u8]) -> Result<()>,
) -> Result<SequenceTiming> {
    let mut timing = SequenceTiming::default();
    for (index, &time) in times.iter().enumerate() {
        let frame = FrameTime { index, time };
        let started = Instant::now();
        hook.before_frame(world, view, frame)?;
        // advance_to returns after reading the step state, so the steps have finished here.
        let state = world.advance_to(time);
        if let Some(report) = world.fault_in(&state) {
            let written = match index {
                0 => "no frame was written".to_string(),
                1 => "frame 0 (t = 0 s) was written before it".to_string(),
                n => format!(
                    "frames 0 to {} (t = 0 to {} s) were written before it",
                    n - 1,
                    crate::show::rounded(times[n - 1], 6)
                ),
            };
            bail!("{}\n  {written}", report.stopped());
        }
        let simulated = Instant::now();
        timing.simulate_seconds += (simulated - started).as_secs_f64();
        if captions {
            renderer.set_caption(Some(caption(world, time, timing.simulate_seconds)));
        }
        let rgba = render_frame(&ctx.device, &ctx.queue, world, renderer, target, &view.camera, view.mode);
        output(frame, &rgba)?;
        timing.render_seconds += simulated.elapsed().as_secs_f64();
    }
    Ok(timing)
}

/// The caption of a frame at simulated `time`, `simulated_seconds` of wall time into the run:
/// the time, the particle count and how fast the simulation ran against real time.
fn caption(world: &World, time: f64, simulated_seconds: f64) -> String {
    // With emitters or drains, the live count at this frame.
    let particles = crate::show::count(world.population().alive as u64, "particle");
    let speed = if simulated_seconds > 0.0 && time > 0.0 {
        format!("  ·  {:.3}x real time", time / simulated_seconds)
    } else {
        String::new()
    };
    format!("t = {time:.3} s  ·  {particles}{speed}")
}

/// A frame size `WIDTHxHEIGHT` in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameSize {
    pub width: u32,
    pub height: u32,
}

impl FromStr for FrameSize {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("expected WIDTHxHEIGHT in pixels, e.g. 640x360, got `{s}`");
        let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
        let (width, height) =
            (w.trim().parse::<u32>().map_err(|_| bad())?, h.trim().parse::<u32>().map_err(|_| bad())?);
        if width == 0 || height == 0 {
            return Err(format!("a frame needs at least 1x1 pixels, got `{s}`"));
        }
        Ok(Self { width, height })
    }
}

impl std::fmt::Display for FrameSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

/// Three comma-separated finite numbers.
fn parse_three(s: &str, what: &str) -> Result<[f64; 3], String> {
    let bad = || format!("expected {what}, three comma-separated numbers, got `{s}`");
    let values: Vec<f64> =
        s.split(',').map(|v| v.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    match values[..] {
        [a, b, c] if values.iter().all(|v| v.is_finite()) => Ok([a, b, c]),
        _ => Err(bad()),
    }
}

/// `--camera yaw,pitch,distance`: degrees, degrees, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraOrbit {
    pub yaw_degrees: f32,
    pub pitch_degrees: f32,
    pub distance: f32,
}

impl FromStr for CameraOrbit {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let [yaw_degrees, pitch_degrees, distance] =
            parse_three(s, "yaw,pitch,distance (degrees, degrees, metres)")?.map(|v| v as f32);
        if !distance.is_finite() || !yaw_degrees.is_finite() {
            return Err(format!("camera yaw and distance must be finite in f32, got `{s}`"));
        }
        if distance <= 0.0 {
            return Err(format!("camera distance must be > 0 m, got `{s}`"));
        }
        if pitch_degrees.abs() >= 89.0 {
            return Err(format!("camera pitch must lie strictly between -89° and 89°, got `{s}`"));
        }
        Ok(Self { yaw_degrees, pitch_degrees, distance })
    }
}

/// `--target x,y,z`: the point the camera orbits, in metres, in the scene file's coordinates (f64,
/// so that a domain far from the file's zero can still be aimed at).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point3(pub glam::DVec3);

impl FromStr for Point3 {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        parse_three(s, "x,y,z in metres").map(|p| Point3(glam::DVec3::from_array(p)))
    }
}

/// The default framing of `scene`'s domain with the given parts replaced.
pub fn camera_for(scene: &Scene, orbit: Option<CameraOrbit>, target: Option<Vec3>) -> OrbitCamera {
    let mut camera = OrbitCamera::framing(scene.domain.min.as_vec3(), scene.domain.max.as_vec3());
    if let Some(orbit) = orbit {
        camera.yaw = orbit.yaw_degrees.to_radians();
        camera.pitch = orbit.pitch_degrees.to_radians();
        camera.distance = orbit.distance;
    }
    if let Some(target) = target {
        camera.target = target;
    }
    camera
}

/// What `tamshy render` was asked for.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// The directory of the PNG frames, if any.
    pub out: Option<PathBuf>,
    /// The video file ffmpeg writes, if any (src/render/video.rs).
    pub video: Option<PathBuf>,
    pub size: FrameSize,
    pub end_time: f64,
    pub fps: f64,
    pub view: FrameView,
    /// How the fluid is drawn.
    pub fluid: crate::render::FluidView,
    /// Write the time, particle count and speed into each frame (the caption).
    pub overlay: bool,
    /// Replace the frames an earlier render left in `out` (otherwise they are refused).
    pub overwrite: bool,
}

#[derive(Clone, Debug)]
pub struct RenderSummary {
    pub frames: usize,
    /// Simulated time of the last frame (s): `end_time` rounded down to a whole frame.
    pub last_time: f64,
    /// Alive at the last frame (every particle of a closed scene).
    pub particles: u32,
    /// Everything, from building the World to writing the last frame.
    pub wall_seconds: f64,
    pub timing: SequenceTiming,
}

/// Refuses a frame size (given with `flag`) over `largest`, the adapter's largest texture edge
/// (`max_texture_dimension_2d`), naming both.
pub fn check_frame_size(largest: u32, flag: &str, size: FrameSize) -> Result<()> {
    if size.width > largest || size.height > largest {
        bail!("{flag} {size} exceeds the adapter's largest texture, {largest}x{largest}");
    }
    Ok(())
}

/// Renders `scene` from t = 0 to `options.end_time` into `options.out`, one PNG per frame, and
/// into `options.video` through ffmpeg. Whatever stops the run, the frames drawn before it are
/// written and the video is closed.
pub fn render_to_directory(
    ctx: &GpuContext,
    scene: &Scene,
    options: &RenderOptions,
    hook: &mut dyn FrameHook,
) -> Result<RenderSummary> {
    let times = frame_times(options.end_time, options.fps)?;
    let FrameSize { width, height } = options.size;
    check_frame_size(ctx.limits.max_texture_dimension_2d, "--size", options.size)?;
    if let Some(out) = &options.out {
        prepare_directory(out, "--out", Some(FRAME_FILES), options.overwrite)?;
    }
    let mut video =
        options.video.as_deref().map(|path| VideoEncoder::start(path, options.size, options.fps)).transpose()?;
    let started = Instant::now();
    let mut world = World::new(ctx, scene)?;
    let mut renderer = SceneRenderer::with_view(&ctx.device, OffscreenTarget::FORMAT, &world, options.fluid);
    let target = OffscreenTarget::new(&ctx.device, width, height);
    let mut progress = Progress::new();
    let mut write_frame = |frame: FrameTime, rgba: &[u8]| -> Result<()> {
        if let Some(out) = &options.out {
            write_png(&frame_path(out, frame.index), width, height, rgba)?;
        }
        if let Some(video) = video.as_mut() {
            video.write(rgba)?;
        }
        progress.update(|| format!("frame {}/{} (t = {:.4} s)", frame.index + 1, times.len(), frame.time));
        Ok(())
    };
    let mut view = options.view;
    let captions = options.overlay;
    let result =
        render_sequence(ctx, &mut world, &mut renderer, &target, &mut view, &times, hook, captions, &mut write_frame);
    progress.finish();
    let closed = video.map_or(Ok(()), VideoEncoder::finish);
    let timing = result?;
    closed?;
    Ok(RenderSummary {
        frames: times.len(),
        last_time: times.last().copied().unwrap_or(0.0),
        particles: world.population().alive,
        wall_seconds: started.elapsed().as_secs_f64(),
        timing,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_times_include_both_ends() {
        assert_eq!(frame_times(0.0, 30.0).unwrap(), [0.0]);
        let times = frame_times(0.3, 30.0).unwrap();
        assert_eq!(times.len(), 10, "0.3 s at 30 fps is frames 0..=9");
        assert!((times[9] - 0.3).abs() < 1e-12);
        assert_eq!(frame_times(1.0, 4.0).unwrap(), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(frame_times(0.99, 4.0).unwrap().len(), 4);
    }

    #[test]
    fn bad_times_and_rates_are_refused() {
        for (time, fps) in [(-1.0, 30.0), (1.0, 0.0), (1.0, -5.0), (f64::NAN, 30.0), (1.0, f64::INFINITY), (1e9, 30.0)]
        {
            assert!(frame_times(time, fps).is_err(), "time {time}, fps {fps}");
        }
        let message = frame_times(1.0, 0.0).unwrap_err().to_string();
        assert!(message.contains("--fps"), "{message}");
    }

    #[test]
    fn sizes_cameras_and_points_parse_with_clear_errors() {
        assert_eq!("640x360".parse::<FrameSize>(), Ok(FrameSize { width: 640, height: 360 }));
        assert_eq!("1X2".parse::<FrameSize>(), Ok(FrameSize { width: 1, height: 2 }));
        for bad in ["640", "640x", "x360", "0x10", "-4x3", "ax3", "640x360x2"] {
            let err = bad.parse::<FrameSize>().unwrap_err();
            assert!(err.contains(bad), "{bad}: {err}");
        }
        let orbit: CameraOrbit = "30, -10, 2.5".parse().unwrap();
        assert_eq!(orbit, CameraOrbit { yaw_degrees: 30.0, pitch_degrees: -10.0, distance: 2.5 });
        assert!("30,10".parse::<CameraOrbit>().is_err());
        assert!("30,10,0".parse::<CameraOrbit>().unwrap_err().contains("distance"));
        assert!("30,95,1".parse::<CameraOrbit>().unwrap_err().contains("pitch"));
        assert!("1,nan,1".parse::<CameraOrbit>().is_err());
        assert_eq!("0.1,0.2,0.3".parse::<Point3>().unwrap().0, glam::DVec3::new(0.1, 0.2, 0.3));
        assert!("1,2,nan".parse::<Point3>().is_err());
        assert!("0.1,0.2".parse::<Point3>().is_err());
    }

    #[test]
    fn frames_are_numbered_with_five_digits() {
        assert_eq!(frame_path(Path::new("out"), 7), Path::new("out/frame_00007.png"));
    }
}
