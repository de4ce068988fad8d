//! Drawing the simulation: an orbit camera, layers behind one seam (`layer.rs`: the sphere
//! sprites of `views/`, the domain box of `overlays/`), the scene renderer that draws them in
//! order (`scene_renderer.rs`, used by the window and by offscreen frames alike), and the targets
//! they are drawn into (a window surface or an offscreen texture).

pub mod camera;
pub mod colour;
pub mod frame;
pub mod frames;
pub mod layer;
pub mod overlays;
pub mod pipeline;
pub mod scene_renderer;
pub mod target;
pub mod video;
pub mod views;

pub use camera::{OrbitCamera, Ray};
pub use colour::{ColourMode, ColourRange};
pub use frame::FrameUniforms;
pub use frames::{
    camera_for, check_frame_size, frame_path, frame_times, render_frame, render_sequence, render_to_directory,
    CameraOrbit, FrameHook, FrameSize, FrameTime, FrameView, NoHook, Point3, RenderOptions, RenderSummary,
    SequenceTiming, FRAME_FILES,
};
pub use layer::{DrawTarget, Layer, ViewState};
pub use scene_renderer::{SceneRenderer, BACKGROUND_SRGB};
pub use target::{bgra_to_rgba, read_png, read_texture_rgba8, write_png, DepthTarget, OffscreenTarget, DEPTH_FORMAT};
pub use views::sprites::SPRITE_RADIUS_PER_SPACING;
pub use views::FluidView;
