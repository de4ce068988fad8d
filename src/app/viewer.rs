//! The window's state and its per-frame work: pace the simulation to wall time, apply the stir
//! under the cursor, draw, and keep the title's figures up to date. Set-up (window, surface,
//! device, the particle count for the adapter) happens once in `Viewer::new`; everything else is
//! per frame or per input. A fault the step records pauses the window with the diagnostic in
//! the title and on stderr, exactly as `tamshy run` prints it, and the window's exit then fails.

use super::controls::{action_for_name, help_text, Action};
use super::pacing::Pacing;
use super::sizing::{fit_to_adapter, measure, Choice};
use super::ViewOptions;
use crate::gpu::GpuContext;
use crate::interaction::{CursorTool, StirSettings};
use crate::render::{
    camera_for, read_texture_rgba8, render_frame, write_png, ColourMode, DepthTarget, OffscreenTarget, OrbitCamera,
    SceneRenderer,
};
use crate::scene::Scene;
use crate::show::count;
use crate::sim::{FrameStats, World};
use anyhow::{Context, Result};
use glam::Vec2;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::window::Window;

const TITLE_REFRESH: Duration = Duration::from_millis(250);

/// The buttons and cursor the window has seen.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pointer {
    pub cursor: Option<Vec2>,
    pub stirring: bool,
    pub orbiting: bool,
    pub panning: bool,
    pub shift: bool,
}

/// The simulation on display and what is built from it.
struct Simulation {
    scene: Scene,
    world: World,
    renderer: SceneRenderer,
    stir: StirSettings,
    /// What the left button does: grab a body or stir.
    cursor: CursorTool,
    /// How the particle count was picked for the adapter (None: the count was asked for).
    sizing: Option<Choice>,
    /// Wall seconds of one step on this adapter, measured without drawing, for the pacing.
    step_cost: f64,
    /// The diagnostic of the fault the step recorded, once it has.
    stopped: Option<String>,
}

impl Simulation {
    fn new(
        ctx: &GpuContext,
        format: wgpu::TextureFormat,
        scene: Scene,
        sizing: Option<Choice>,
        step_cost: f64,
    ) -> Result<Self> {
        let world = World::new(ctx, &interactive(scene.clone()))?;
        let renderer = SceneRenderer::new(&ctx.device, format, &world);
        let stir = StirSettings::for_scene(&scene);
        Ok(Self { scene, world, renderer, stir, cursor: CursorTool::default(), sizing, step_cost, stopped: None })
    }

    /// `scene` at the count asked for on the command line, else at the one that suits the
    /// adapter (said on the terminal).
    fn sized(ctx: &GpuContext, format: wgpu::TextureFormat, scene: Scene, asked: Option<usize>) -> Result<Self> {
        match asked {
            Some(n) => Self::measured(ctx, format, scene.with_particle_count(n)?),
            None => match fit_to_adapter(ctx, &scene) {
                Ok((scene, choice)) => Self::new(ctx, format, scene, Some(choice), choice.step_seconds),
                // Some scenes hold only at their own spacing (a dt_min that a finer one would
                // undercut, say): those run as written.
                Err(error) => {
                    println!(
                        "tamshy view: {} runs at its own {} particles: respacing it for the adapter failed: {error:#}",
                        scene.name,
                        scene.particle_count()
                    );
                    Self::measured(ctx, format, scene)
                }
            },
        }
    }

    /// `scene` as it is, with its step measured for the pacing.
    fn measured(ctx: &GpuContext, format: wgpu::TextureFormat, scene: Scene) -> Result<Self> {
        let cost = measure(ctx, &scene)?.seconds_per_step;
        Self::new(ctx, format, scene, None, cost)
    }

    fn describe(&self) -> String {
        let sizing = self.sizing.map(|choice| format!(", {}", choice.describe())).unwrap_or_default();
        let particles = count(self.world.population().alive as u64, "particle");
        let capacity = self.scene.flow.capacity.map(|c| format!(" (capacity {c})")).unwrap_or_default();
        format!("{particles}{capacity} of {}{sizing}", self.scene.name)
    }

    fn camera(&self) -> OrbitCamera {
        camera_for(&self.scene, None, None)
    }
}

/// The demo caps speeds at half the sound speed where the scene sets no cap, so that no amount
/// of stirring takes a weakly compressible scene out of its range (physics runs leave it off).
pub fn interactive(mut scene: Scene) -> Scene {
    let cap = DEMO_VELOCITY_CAP_MACH * scene.speed_scale();
    scene.limits.velocity_cap.get_or_insert(cap);
    scene
}

pub const DEMO_VELOCITY_CAP_MACH: f64 = 0.5;

/// A solve's name in the title: its loop's name without the solver's prefix (`dfsph_density`: density).
fn solve_label(name: &str) -> &str {
    name.rsplit('_').next().unwrap_or(name)
}

/// Frames per second over the last title refresh.
struct FrameCounter {
    since: Instant,
    frames: u32,
    fps: f64,
}

pub struct Viewer {
    pub window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    ctx: GpuContext,
    depth: DepthTarget,
    sim: Simulation,
    camera: OrbitCamera,
    colour: ColourMode,
    pointer: Pointer,
    pacing: Pacing,
    paused: bool,
    last_frame: Instant,
    stats: Option<FrameStats>,
    substeps: u32,
    speed: f64,
    counter: FrameCounter,
    frames_drawn: u64,
    /// When the scene on display started (opened or reset) and the frames drawn before, for the
    /// closing summary.
    shown_since: (Instant, u64),
    options: ViewOptions,
    /// How many of the script's key presses have been carried out.
    presses_done: usize,
    /// A scripted Escape was pressed: the next frame drawn is the last.
    quitting: bool,
}

impl Viewer {
    pub fn new(window: Arc<Window>, instance: wgpu::Instance, scene: Scene, options: ViewOptions) -> Result<Self> {
        let surface = instance.create_surface(window.clone()).context("creating the window surface")?;
        let ctx = GpuContext::for_surface(instance, &surface, &options.adapter)?;
        let capabilities = surface.get_capabilities(&ctx.adapter);
        let format = capabilities
            .formats
            .iter()
            .copied()
            .find(wgpu::TextureFormat::is_srgb)
            .or_else(|| capabilities.formats.first().copied())
            .context("the surface supports no texture format")?;
        // Screenshots copy the frame itself where the surface allows it, else they re-render it.
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | (capabilities.usages & wgpu::TextureUsages::COPY_SRC);
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            // Never larger than the adapter's largest texture (the command line checked the size
            // asked for; the window system may still give more).
            width: size.width.clamp(1, ctx.limits.max_texture_dimension_2d),
            height: size.height.clamp(1, ctx.limits.max_texture_dimension_2d),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&ctx.device, &config);
        let depth = DepthTarget::new(&ctx.device, config.width, config.height);
        // A scene at the asked count arrives respaced already; otherwise the adapter picks it.
        let mut sim = match options.particles {
            Some(_) => Simulation::measured(&ctx, format, scene)?,
            None => Simulation::sized(&ctx, format, scene, None)?,
        };
        sim.renderer.set_view(&ctx.device, &sim.world, options.view);
        let camera = sim.camera();
        println!("tamshy view: {} on {}", sim.describe(), ctx.describe());
        println!("press H for the controls");
        let pacing = Pacing::new(0.0, options.max_substeps, sim.step_cost);
        Ok(Self {
            window,
            surface,
            config,
            ctx,
            depth,
            sim,
            camera,
            colour: options.colour,
            pointer: Pointer::default(),
            pacing,
            paused: false,
            last_frame: Instant::now(),
            stats: None,
            substeps: 0,
            speed: 1.0,
            counter: FrameCounter { since: Instant::now(), frames: 0, fps: 0.0 },
            frames_drawn: 0,
            shown_since: (Instant::now(), 0),
            options,
            presses_done: 0,
            quitting: false,
        })
    }

    fn viewport(&self) -> Vec2 {
        Vec2::new(self.config.width as f32, self.config.height as f32)
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        // A minimised window reports 0 × 0: keep the old surface until it comes back.
        if width == 0 || height == 0 {
            return;
        }
        // A window dragged larger than the adapter's largest texture keeps that size of surface.
        let largest = self.ctx.limits.max_texture_dimension_2d;
        let (width, height) = (width.min(largest), height.min(largest));
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.ctx.device, &self.config);
        self.depth = DepthTarget::new(&self.ctx.device, width, height);
    }

    pub fn pointer(&mut self) -> &mut Pointer {
        &mut self.pointer
    }

    /// Moves the camera for a cursor move to `position`.
    pub fn cursor_moved(&mut self, position: Vec2) {
        if let Some(previous) = self.pointer.cursor {
            let delta = position - previous;
            let pan = self.pointer.panning || (self.pointer.orbiting && self.pointer.shift);
            if pan {
                self.camera.pan(delta, self.viewport().y);
            } else if self.pointer.orbiting {
                self.camera.orbit(delta);
            }
        }
        self.pointer.cursor = Some(position);
    }

    pub fn zoom(&mut self, notches: f32) {
        self.camera.zoom(notches);
    }

    /// Carries out a key's action; returns false when the app should quit.
    pub fn act(&mut self, action: Action) -> Result<bool> {
        match action {
            Action::Quit => return Ok(false),
            Action::TogglePause | Action::SingleStep if self.sim.stopped.is_some() => {
                println!("the run stopped on a fault and cannot go on: R resets the scene");
            }
            Action::TogglePause => {
                self.paused = !self.paused;
                self.pacing.restart(self.simulated_time());
                println!("{}", if self.paused { "paused" } else { "running" });
            }
            Action::SingleStep => {
                self.paused = true;
                self.sim.world.clear_target_time();
                self.sim.world.step(1);
                let time = self.sim.world.read_state().time();
                self.pacing.restart(time);
                self.sim.world.set_target_time(time);
            }
            Action::ResetScene => self.load(self.sim.scene.clone())?,
            Action::ResetView => self.camera = self.sim.camera(),
            Action::NextColourMode => {
                self.colour = self.colour.next();
                println!("colour: {}", self.colour.label());
            }
            Action::NextView => {
                self.options.view = self.options.view.next();
                self.sim.renderer.set_view(&self.ctx.device, &self.sim.world, self.options.view);
                println!("view: {}", self.options.view.name());
            }
            Action::NextStirMode => {
                self.sim.stir.mode = self.sim.stir.mode.next();
                println!("stir mode: {}", self.sim.stir.mode.label());
            }
            Action::StirStronger | Action::StirWeaker => {
                let factor = if action == Action::StirStronger { 1.25 } else { 0.8 };
                println!("stir speed: {:.3} m/s", self.sim.stir.scale_speed(factor));
            }
            Action::StirWider | Action::StirNarrower => {
                let factor = if action == Action::StirWider { 1.25 } else { 0.8 };
                println!("stir radius: {:.3} m", self.sim.stir.scale_radius(factor));
            }
            Action::PickScene(index) => match self.options.catalogue.get(index).cloned() {
                Some(path) => self.open(&path),
                None => println!("no scene number {} (assets/scenes has {})", index + 1, self.options.catalogue.len()),
            },
            Action::Help => print!("{}", help_text()),
        }
        Ok(true)
    }

    /// Opens a scene file at the count asked for or the adapter's; a bad file is reported and
    /// the current scene stays.
    fn open(&mut self, path: &Path) {
        let (ctx, format, asked) = (&self.ctx, self.config.format, self.options.particles);
        let loaded = Scene::load(path)
            .map_err(anyhow::Error::from)
            .and_then(|scene| Simulation::sized(ctx, format, scene, asked));
        match loaded {
            Ok(sim) => {
                self.show(sim);
                println!("opened {}", self.sim.describe());
            }
            Err(error) => eprintln!("tamshy: could not open {}: {error:#}", path.display()),
        }
    }

    /// Starts the current scene again from its start, at the same count.
    fn load(&mut self, scene: Scene) -> Result<()> {
        let (sizing, cost) = (self.sim.sizing, self.sim.step_cost);
        let sim = Simulation::new(&self.ctx, self.config.format, scene, sizing, cost)?;
        self.show(sim);
        Ok(())
    }

    fn show(&mut self, sim: Simulation) {
        let new_scene = sim.scene.name != self.sim.scene.name;
        self.sim = sim;
        self.sim.renderer.set_view(&self.ctx.device, &self.sim.world, self.options.view);
        if new_scene {
            self.camera = self.sim.camera();
        }
        self.paused = false;
        self.pacing = Pacing::new(0.0, self.options.max_substeps, self.sim.step_cost);
        self.stats = None;
        self.shown_since = (Instant::now(), self.frames_drawn);
    }

    /// What the scene on display achieved: frames, frame rate, simulated time and its speed.
    pub fn summary(&self) -> String {
        let (since, frames_before) = self.shown_since;
        let (wall, frames) = (since.elapsed().as_secs_f64(), self.frames_drawn - frames_before);
        let simulated = self.sim.world.read_state().time();
        format!(
            "tamshy view: {} in {wall:.1} s ({:.1} fps), {simulated:.3} s simulated ({:.3}x real time) with {}",
            count(frames, "frame"),
            frames as f64 / wall,
            simulated / wall,
            count(self.sim.world.population().alive as u64, "particle")
        )
    }

    /// The diagnostic of the fault the simulation on display stopped on, if it did.
    pub fn fault(&self) -> Option<String> {
        self.sim.stopped.clone()
    }

    /// Pauses on the first fault the statistics show, printing the same diagnostic `run` does.
    fn notice_fault(&mut self, stats: &FrameStats) {
        let Some(fault) = stats.fault.filter(|_| self.sim.stopped.is_none()) else { return };
        let stopped = self.sim.world.fault_report(fault).stopped();
        eprintln!("tamshy view: {stopped}\n  the window is paused; R resets the scene, Esc quits");
        self.sim.stopped = Some(stopped);
        self.paused = true;
    }

    fn simulated_time(&self) -> f64 {
        self.stats.as_ref().map_or(self.pacing.target(), |s| s.time)
    }

    /// Carries out the script's key presses due by now (its simulated time); false when one quits.
    fn press_scripted_keys(&mut self) -> Result<bool> {
        let Some(script) = &self.options.script else { return Ok(true) };
        let time = self.pacing.target();
        let due: Vec<String> = script
            .presses
            .iter()
            .skip(self.presses_done)
            .take_while(|p| p.time <= time)
            .map(|p| p.key.clone())
            .collect();
        self.presses_done += due.len();
        for key in due {
            let action = action_for_name(&key).expect("the command line checked the script's keys");
            if !self.act(action)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// The cursor this frame, the script's while it runs, else the left button's: it grabs the
    /// body it pressed on, or stirs (`CursorTool`).
    fn apply_stir(&mut self) {
        let viewport = self.viewport();
        let ray = match &self.options.script {
            Some(script) => script.ray_at(self.pacing.target(), &self.camera, viewport, &mut self.sim.stir),
            None => match (self.pointer.stirring, self.pointer.cursor) {
                (true, Some(cursor)) => Some(self.camera.ray_through_pixel(cursor, viewport)),
                _ => None,
            },
        };
        let sim = &mut self.sim;
        sim.cursor.apply(&mut sim.world, ray, &sim.stir);
    }

    fn advance(&mut self) {
        let now = Instant::now();
        let wall_dt = (now - self.last_frame).as_secs_f64();
        self.last_frame = now;
        self.pacing.measure(wall_dt, self.substeps);
        if let Some(stats) = self.sim.world.poll_statistics() {
            self.pacing.observe(stats.time);
            self.notice_fault(&stats);
            self.stats = Some(stats);
        }
        if self.paused {
            self.substeps = 0;
            return;
        }
        self.apply_stir();
        let dt_estimate =
            self.stats.as_ref().map_or(self.sim.scene.time.dt_max, |s| s.dt).max(self.sim.scene.time.dt_min);
        let plan = self.pacing.plan(wall_dt, dt_estimate);
        self.sim.world.set_target_time(plan.target);
        self.sim.world.step(plan.steps);
        self.substeps = plan.steps;
        self.speed = plan.speed;
        self.sim.world.request_statistics();
    }

    /// One frame: step, draw, present. Returns false once the requested frame count is done.
    pub fn frame(&mut self) -> Result<bool> {
        // A scripted Escape ends the run after the next frame drawn, which is then the last one
        // (and the screenshot's).
        self.quitting |= !self.press_scripted_keys()?;
        self.advance();
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.ctx.device, &self.config);
                return Ok(true);
            }
            // Nothing to draw into this time (minimised, occluded, a slow compositor).
            _ => return Ok(true),
        };
        let view = frame.texture.create_view(&Default::default());
        let size = (self.config.width, self.config.height);
        self.sim.renderer.prepare(&self.ctx.device, &self.sim.world, self.colour);
        self.sim.renderer.resize(&self.ctx.device, size);
        self.sim.renderer.update(&self.ctx.queue, &self.camera, size, self.colour);
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        self.sim.renderer.draw(&mut encoder, &frame.texture, &view, &self.depth.view);
        self.ctx.queue.submit([encoder.finish()]);
        self.frames_drawn += 1;
        if let (Some(frames), Some((width, height))) = (self.options.frames, self.options.resize) {
            if self.frames_drawn == frames.div_ceil(2) {
                let _ = self.window.request_inner_size(winit::dpi::PhysicalSize::new(width, height));
            }
        }
        let last = self.quitting || self.options.frames.is_some_and(|n| self.frames_drawn >= n);
        if last {
            if let Some(path) = self.options.screenshot.clone() {
                self.screenshot(&frame.texture, &path)?;
            }
        }
        self.window.pre_present_notify();
        self.ctx.queue.present(frame);
        self.refresh_title();
        Ok(!last)
    }

    fn screenshot(&mut self, texture: &wgpu::Texture, path: &Path) -> Result<()> {
        let (width, height) = (self.config.width, self.config.height);
        let rgba = if self.config.usage.contains(wgpu::TextureUsages::COPY_SRC) {
            read_texture_rgba8(&self.ctx.device, &self.ctx.queue, texture)
        } else {
            let target = OffscreenTarget::new(&self.ctx.device, width, height);
            let (format, view) = (OffscreenTarget::FORMAT, self.options.view);
            let mut renderer = SceneRenderer::with_view(&self.ctx.device, format, &self.sim.world, view);
            let (device, queue) = (&self.ctx.device, &self.ctx.queue);
            render_frame(device, queue, &self.sim.world, &mut renderer, &target, &self.camera, self.colour)
        };
        write_png(path, width, height, &rgba)?;
        println!("screenshot: {}", path.display());
        Ok(())
    }

    fn refresh_title(&mut self) {
        self.counter.frames += 1;
        let elapsed = self.counter.since.elapsed();
        if elapsed < TITLE_REFRESH {
            return;
        }
        self.counter.fps = self.counter.frames as f64 / elapsed.as_secs_f64();
        self.counter = FrameCounter { since: Instant::now(), frames: 0, fps: self.counter.fps };
        self.window.set_title(&self.title());
    }

    fn title(&self) -> String {
        let (time, dt, density_error) =
            self.stats.as_ref().map_or((0.0, 0.0, 0.0), |s| (s.time, s.dt, s.density_error_max));
        let state = match (&self.sim.stopped, self.paused) {
            (Some(stopped), _) => format!("STOPPED, paused: {}", stopped.lines().next().unwrap_or_default()),
            (None, true) => "paused".to_string(),
            (None, false) => String::new(),
        };
        let auto = if self.sim.sizing.is_some() { " (for this adapter)" } else { "" };
        let solves: String = self.stats.as_ref().map_or(String::new(), |s| {
            s.solves.iter().map(|solve| format!(" | {} {:.1} it", solve_label(&solve.name), solve.iterations)).collect()
        });
        // With emitters or drains: alive of the capacity, and what came and went.
        let particles =
            match (self.stats.as_ref().and_then(|s| s.flow.map(|f| (s.alive, f))), self.sim.scene.flow.capacity) {
                (Some((alive, flow)), Some(capacity)) => {
                    format!("{alive}/{capacity} particles (+{} −{})", flow.emitted, flow.drained)
                }
                _ => format!("{} particles", self.sim.world.particle_count()),
            };
        format!(
            "Tamshy: {} | {:.0} fps | {particles}{auto} | {} substeps | dt {:.2e} s | t {:.3} s ({:.2}x) | ρ err {:+.2}%{solves} | {} | stir {} {state}",
            self.sim.scene.name,
            self.counter.fps,
            self.substeps,
            dt,
            time,
            self.speed,
            100.0 * density_error,
            if self.options.view.is_coloured() { self.colour.label() } else { self.options.view.name() },
            self.sim.stir.mode.label(),
        )
    }
}
