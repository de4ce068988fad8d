//! The interactive window (`tamshy view`, and `tamshy` with no arguments): winit events in, one
//! `Viewer` doing the work. Errors inside the event loop stop it and are returned from `run`.

pub mod controls;
pub mod pacing;
pub mod sizing;
mod viewer;

use crate::gpu::context::{list_adapters, windowed_instance};
use crate::gpu::AdapterChoice;
use crate::interaction::StirScript;
use crate::render::{check_frame_size, ColourMode, FrameSize};
use crate::scene::Scene;
use anyhow::{anyhow, Result};
use controls::action_for_key;
use glam::Vec2;
use std::path::PathBuf;
use std::sync::Arc;
use viewer::Viewer;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

/// Most steps one frame may take before simulated time slows down instead.
pub const DEFAULT_MAX_SUBSTEPS: u32 = 40;

#[derive(Clone, Debug)]
pub struct ViewOptions {
    pub adapter: AdapterChoice,
    pub size: (u32, u32),
    pub colour: ColourMode,
    /// How the fluid is drawn (F cycles through the views).
    pub view: crate::render::FluidView,
    pub max_substeps: u32,
    /// The particle count asked for (`--particles`; the first scene arrives respaced to it, the
    /// scenes opened later are respaced here); without one, every scene opened is respaced to the
    /// count that suits the adapter (see `sizing`).
    pub particles: Option<usize>,
    /// Scenes the number keys open, in order.
    pub catalogue: Vec<PathBuf>,
    /// A scripted cursor that replaces the mouse's stir (for demos and tests).
    pub script: Option<StirScript>,
    /// Quit after this many frames.
    pub frames: Option<u64>,
    /// Write the last frame to this PNG (with `frames`).
    pub screenshot: Option<PathBuf>,
    /// Ask for this window size halfway through `frames` (exercises resizing in tests).
    pub resize: Option<(u32, u32)>,
}

const NO_DISPLAY: &str = "no display to open a window on (is DISPLAY or WAYLAND_DISPLAY set?). Without a \
    display, simulate with `tamshy run SCENE` and write frames with `tamshy render SCENE --out DIR`";

/// Opens the window on `scene` and runs until it is closed. A run that stopped on a fault
/// (shown in the window, which pauses) ends with that diagnostic as the error.
pub fn run(scene: Scene, options: ViewOptions) -> Result<()> {
    check_window_sizes(&options)?;
    let event_loop = EventLoop::new().map_err(|e| anyhow!("{NO_DISPLAY}\n  (winit: {e})"))?;
    let mut app = App { scene: Some(scene), options, viewer: None, error: None };
    event_loop.run_app(&mut app).map_err(|e| anyhow!("the window's event loop failed: {e}"))?;
    match app.error {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

/// Refuses a window size (`--size`, `--resize`) over the largest texture of the adapter the
/// window will use, before a window exists: a surface that large cannot be configured.
fn check_window_sizes(options: &ViewOptions) -> Result<()> {
    let (_instance, adapters) = list_adapters(&options.adapter);
    let Some(adapter) = adapters.get(options.adapter.index.unwrap_or(0)) else {
        // No adapter: opening the window reports that, with the install hint.
        return Ok(());
    };
    let largest = adapter.limits().max_texture_dimension_2d;
    for (flag, size) in [("--size", Some(options.size)), ("--resize", options.resize)] {
        if let Some((width, height)) = size {
            check_frame_size(largest, flag, FrameSize { width, height })?;
        }
    }
    Ok(())
}

struct App {
    /// The scene to open, until the window exists.
    scene: Option<Scene>,
    options: ViewOptions,
    viewer: Option<Viewer>,
    error: Option<anyhow::Error>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let (width, height) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title("Tamshy")
            .with_inner_size(winit::dpi::PhysicalSize::new(width, height));
        let window = Arc::new(event_loop.create_window(attributes)?);
        let instance = windowed_instance(&self.options.adapter, Box::new(event_loop.owned_display_handle()));
        let scene = self.scene.take().expect("the window opens once");
        self.viewer = Some(Viewer::new(window, instance, scene, self.options.clone())?);
        Ok(())
    }
}

fn handle(viewer: &mut Viewer, event: WindowEvent) -> Result<bool> {
    match event {
        WindowEvent::CloseRequested => return Ok(false),
        WindowEvent::Resized(size) => viewer.resize(size.width, size.height),
        WindowEvent::RedrawRequested => return viewer.frame(),
        WindowEvent::KeyboardInput { event: KeyEvent { logical_key, state: ElementState::Pressed, .. }, .. } => {
            if let Some(action) = action_for_key(&logical_key) {
                return viewer.act(action);
            }
        }
        WindowEvent::ModifiersChanged(modifiers) => viewer.pointer().shift = modifiers.state().shift_key(),
        WindowEvent::CursorMoved { position, .. } => {
            viewer.cursor_moved(Vec2::new(position.x as f32, position.y as f32))
        }
        WindowEvent::CursorLeft { .. } => viewer.pointer().cursor = None,
        WindowEvent::MouseInput { state, button, .. } => {
            let pressed = state == ElementState::Pressed;
            let pointer = viewer.pointer();
            match button {
                MouseButton::Left => pointer.stirring = pressed,
                MouseButton::Right => pointer.orbiting = pressed,
                MouseButton::Middle => pointer.panning = pressed,
                _ => {}
            }
        }
        WindowEvent::MouseWheel { delta, .. } => viewer.zoom(match delta {
            MouseScrollDelta::LineDelta(_, lines) => lines,
            MouseScrollDelta::PixelDelta(pixels) => pixels.y as f32 / 40.0,
        }),
        _ => {}
    }
    Ok(true)
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_none() && self.scene.is_some() {
            if let Err(error) = self.open_window(event_loop) {
                self.fail(event_loop, error);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(viewer) = self.viewer.as_mut() else { return };
        match handle(viewer, event) {
            Ok(true) => {}
            Ok(false) => match viewer.fault() {
                Some(stopped) => self.fail(event_loop, anyhow!(stopped)),
                None => {
                    println!("{}", viewer.summary());
                    event_loop.exit();
                }
            },
            Err(error) => self.fail(event_loop, error),
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(viewer) = &self.viewer {
            viewer.window.request_redraw();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // Drop the surface before the window it presents to.
        self.viewer = None;
    }
}
