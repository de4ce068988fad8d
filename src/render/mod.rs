//! Drawing the particles: an orbit camera, sphere-impostor sprites coloured by a chosen quantity,
//! the domain box, and the targets they are drawn into (a window surface or an offscreen texture).

pub mod camera;
pub mod colour;
pub mod frames;
pub mod renderer;
pub mod target;

pub use camera::{OrbitCamera, Ray};
pub use colour::{ColourMode, ColourRange};
pub use frames::{
    camera_for, frame_path, frame_times, render_frame, render_sequence, render_to_directory, CameraOrbit, FrameHook,
    FrameSize, FrameTime, FrameView, NoHook, Point3, RenderOptions, RenderSummary, SequenceTiming,
};
pub use renderer::{FrameUniforms, ParticleRenderer, BACKGROUND_SRGB, SPRITE_RADIUS_PER_SPACING};
pub use target::{bgra_to_rgba, read_png, read_texture_rgba8, write_png, DepthTarget, OffscreenTarget, DEPTH_FORMAT};
