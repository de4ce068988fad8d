//! The `tamshy` command line.

use crate::app::{self, ViewOptions, DEFAULT_MAX_SUBSTEPS};
use crate::export::{ExportFormat, ExportOptions};
use crate::gpu::context::{backend_names, describe_adapter, list_adapters};
use crate::gpu::{AdapterChoice, BackendChoice, GpuContext};
use crate::interaction::{ScriptedStir, StirScript, StirSettings};
use crate::render::{ColourMode, FrameSize};
use crate::runner::{self, Duration, RunOptions};
use crate::scene::{catalogue, Scene};
use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

pub const DEFAULT_SCENE: &str = "dam_break";
/// The window's: the same dam break solved by PBF, whose longer steps come closest to real time.
pub const DEFAULT_VIEW_SCENE: &str = "dam_break_pbf";
/// Most steps in one timed batch of `bench-step` (one submission) and untimed warm-up steps.
const MAX_BENCH_STEPS: u32 = 10_000;
/// Most timed batches of `bench-step`.
const MAX_BENCH_BATCHES: u32 = 1_000;

#[derive(Parser, Debug)]
#[command(name = "tamshy", version, about = "Real-time 3D SPH fluid simulation on the GPU")]
pub struct Cli {
    #[command(flatten)]
    pub gpu: GpuArgs,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Args, Debug, Clone)]
pub struct GpuArgs {
    /// Use only this graphics backend.
    #[arg(long, global = true, value_enum)]
    pub backend: Option<BackendChoice>,
    /// Use the adapter with this index in `tamshy adapters` (after --backend filtering).
    #[arg(long, global = true)]
    pub adapter: Option<usize>,
    /// Invocations per workgroup of the particle passes: 32, 64, 128, 256 or 512 (default 256;
    /// `bench-step --workgroup-sweep` finds the fastest for an adapter).
    #[arg(long, global = true)]
    pub workgroup_size: Option<u32>,
}

impl GpuArgs {
    pub fn choice(&self) -> AdapterChoice {
        AdapterChoice { backend: self.backend, index: self.adapter, workgroup_size: self.workgroup_size }
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Open the interactive window on a scene (the default command).
    View(ViewArgs),
    /// Simulate a scene without a window and print/write per-frame statistics.
    Run(RunArgs),
    /// List the GPU adapters present, with backend, type and the limits that matter.
    Adapters,
    /// Simulate a scene headless and write one PNG per frame (offscreen rendering).
    Render(RenderArgs),
    /// Run the stability suite: stiff and extreme cases, each with its verdict.
    Stress(StressArgs),
    /// Time the step on one particle count: ms/step, throughput, GPU time per pass, memory.
    BenchStep(BenchStepArgs),
    /// Validation: error against run time on scenes with known answers, per solver and resolution.
    Report(ReportArgs),
}

#[derive(Args, Debug, Clone)]
pub struct ReportArgs {
    /// The resolutions that finish in under 5 minutes on lavapipe (the default).
    #[arg(long, conflicts_with = "full")]
    pub quick: bool,
    /// Finer resolutions and more time-step factors, meant for a GPU.
    #[arg(long)]
    pub full: bool,
    /// Directory for report.md, results.csv and the plots (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Run only the cases whose name contains this text (hydrostatic, submerged_box, bodies,
    /// dam_break, poiseuille, pipe, cylinder_array, momentum, energy).
    #[arg(long)]
    pub case: Option<String>,
    /// Run only this solver's runs (to refresh one solver's figures after a change to it).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(crate::scene::SolverMethod::NAMES))]
    pub solver: Option<String>,
}

#[derive(Args, Debug, Clone)]
pub struct BenchStepArgs {
    /// Scene file, or the name of a scene in assets/scenes.
    #[arg(default_value = DEFAULT_SCENE)]
    pub scene: String,
    /// Respace the fluid so the scene has about this many particles.
    #[arg(long)]
    pub particles: usize,
    /// Steps in each timed batch (one submission).
    #[arg(long, default_value_t = 10)]
    pub steps: u32,
    /// Timed batches; ms/step is their median.
    #[arg(long, default_value_t = 5)]
    pub batches: u32,
    /// Untimed steps before the batches.
    #[arg(long, default_value_t = 3)]
    pub warmup: u32,
    /// Also write the figures to this JSON file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Also time the renderer at 1280x720 offscreen (3 frames of the initial state).
    #[arg(long)]
    pub render: bool,
    /// Instead, compare these workgroup sizes of the particle passes (comma-separated, e.g.
    /// 64,128,256), their batches interleaved, and name the fastest.
    #[arg(long, value_delimiter = ',')]
    pub workgroup_sweep: Vec<u32>,
}

#[derive(Args, Debug, Clone)]
pub struct StressArgs {
    /// Write stress.md (the table) and stress.csv into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only the cases whose name contains this text.
    #[arg(long)]
    pub case: Option<String>,
}

#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// Scene file, or the name of a scene in assets/scenes (e.g. dam_break, drop, hydrostatic).
    #[arg(default_value = DEFAULT_SCENE)]
    pub scene: String,
    /// Respace the fluid so the scene has about this many particles.
    #[arg(long)]
    pub particles: Option<usize>,
}

/// The window's scene: as [`SceneArgs`], with the window's own default.
#[derive(Args, Debug, Clone)]
pub struct ViewSceneArgs {
    /// Scene file, or the name of a scene in assets/scenes (e.g. dam_break_pbf, dam_break, drop).
    #[arg(default_value = DEFAULT_VIEW_SCENE)]
    pub scene: String,
    /// Respace the fluid so the scene has about this many particles.
    #[arg(long)]
    pub particles: Option<usize>,
}

impl ViewSceneArgs {
    pub fn load(&self) -> Result<Scene> {
        SceneArgs { scene: self.scene.clone(), particles: self.particles }.load()
    }
}

impl SceneArgs {
    pub fn load(&self) -> Result<Scene> {
        let scene = load_scene(&self.scene)?;
        Ok(match self.particles {
            Some(n) => scene.with_particle_count(n)?,
            None => scene,
        })
    }
}

/// The scene a SCENE argument names: a file, or a shipped scene's name. A name that is neither
/// is refused with the shipped scenes listed and the closest one suggested.
fn load_scene(arg: &str) -> Result<Scene> {
    let path = catalogue::resolve(arg);
    if !path.exists() {
        bail!("{}", catalogue::unknown_scene(arg));
    }
    Ok(Scene::load(&path)?)
}

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Simulated seconds to run (default: the scene's end_time).
    #[arg(long, conflicts_with = "steps")]
    pub time: Option<f64>,
    /// Number of steps to run instead of a simulated time.
    #[arg(long)]
    pub steps: Option<u64>,
    /// Write one CSV row of statistics per frame to this file.
    #[arg(long)]
    pub stats: Option<PathBuf>,
    /// Write the particles of every K-th frame in this format into the --out directory.
    #[arg(long, value_enum, requires = "out")]
    pub export: Option<ExportFormat>,
    /// Directory for the exported frames (created if missing; with --export).
    #[arg(long, requires = "export")]
    pub out: Option<PathBuf>,
    /// Also write the whole simulation state into every VTK frame, so that --resume can continue from it.
    #[arg(long, requires = "export")]
    pub with_state: bool,
    /// Continue from a .vtu of an earlier `--export vtk --with-state` (its frame, time and state) to --time
    /// (the simulated time to end at; default the scene's end_time). Give the scene and --particles it was written with.
    #[arg(long, value_name = "FILE.vtu", conflicts_with = "steps")]
    pub resume: Option<PathBuf>,
    /// Export every K-th frame (K >= 1; with --export), starting with frame 0, and the last one.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..), requires = "export")]
    pub every: u32,
    /// Write one CSV row per frame of the probes' pressures and the solids' forces and torques to this file.
    #[arg(long, value_name = "FILE.csv")]
    pub probes: Option<PathBuf>,
    /// Print every statistics row (default: about 20 per run).
    #[arg(long)]
    pub verbose: bool,
    /// Replace the files an earlier export left in the --out directory (otherwise they are refused).
    #[arg(long, requires = "export")]
    pub overwrite: bool,
}

#[derive(Args, Debug, Clone)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Simulated seconds to render, from t = 0 (default: the scene's end_time).
    #[arg(long, allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// Frames per simulated second.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub fps: f64,
    /// Frame size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "640x360")]
    pub size: crate::render::FrameSize,
    /// Directory for frame_00000.png, frame_00001.png, ... (created if missing; default `out`
    /// unless --video is given).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also (or, without --out, only) encode the frames into this video with ffmpeg, e.g. dam.mp4:
    /// the extension names the format, the directory must exist, odd sizes are padded to even.
    #[arg(long)]
    pub video: Option<PathBuf>,
    /// What the particle colour shows (the sprites and points views).
    #[arg(long, visible_alias = "colour", value_enum, default_value = "water")]
    pub color: crate::render::ColourMode,
    /// How the fluid is drawn: shaded spheres, flat points, or a smoothed liquid surface.
    #[arg(long, value_enum, default_value = "sprites")]
    pub view: crate::render::FluidView,
    /// Write the simulated time, the particle count and the speed against real time into each frame.
    #[arg(long)]
    pub overlay: bool,
    /// Camera yaw,pitch,distance in degrees, degrees, metres (default: a view framing the box).
    #[arg(long, allow_hyphen_values = true)]
    pub camera: Option<crate::render::CameraOrbit>,
    /// Point the camera orbits, x,y,z in metres (default: the box centre).
    #[arg(long, allow_hyphen_values = true)]
    pub target: Option<crate::render::Point3>,
    /// A scripted cursor (TOML, as for `tamshy view --stir`, without `[[press]]` keys, which act
    /// in the window only) that stirs the fluid.
    #[arg(long)]
    pub stir: Option<PathBuf>,
    /// Replace the frames an earlier render left in the --out directory (otherwise they are refused).
    #[arg(long)]
    pub overwrite: bool,
}

#[derive(Args, Debug, Clone)]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: ViewSceneArgs,
    /// Window size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x720")]
    pub size: FrameSize,
    /// Initial colour mode (C cycles through them).
    #[arg(long, visible_alias = "colour", value_enum, default_value = "water")]
    pub color: ColourMode,
    /// Initial view of the fluid (F cycles through them).
    #[arg(long, value_enum, default_value = "sprites")]
    pub view: crate::render::FluidView,
    /// Most steps per frame (>= 1); beyond it simulated time slows down rather than the frame rate.
    #[arg(long, default_value_t = DEFAULT_MAX_SUBSTEPS, value_parser = clap::value_parser!(u32).range(1..))]
    pub max_substeps: u32,
    /// A scripted cursor (TOML, see README) that stirs instead of the mouse.
    #[arg(long)]
    pub stir: Option<PathBuf>,
    /// Quit after this many frames (>= 1).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub frames: Option<u64>,
    /// Write the last frame to this PNG file (needs --frames).
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// Ask for this window size halfway through --frames (for scripted demos and tests).
    #[arg(long, requires = "frames")]
    pub resize: Option<FrameSize>,
}

impl ViewArgs {
    fn defaults() -> Self {
        Self {
            scene: ViewSceneArgs { scene: DEFAULT_VIEW_SCENE.to_string(), particles: None },
            size: FrameSize { width: 1280, height: 720 },
            color: ColourMode::Water,
            view: crate::render::FluidView::Sprites,
            max_substeps: DEFAULT_MAX_SUBSTEPS,
            stir: None,
            frames: None,
            screenshot: None,
            resize: None,
        }
    }
}

pub fn main_with(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Adapters) => adapters(&cli.gpu),
        Some(Command::Run(args)) => run(&cli.gpu, &args),
        Some(Command::Render(args)) => render(&cli.gpu, &args),
        Some(Command::View(args)) => view(&cli.gpu, &args),
        Some(Command::Stress(args)) => stress(&cli.gpu, &args),
        Some(Command::BenchStep(args)) => bench_step(&cli.gpu, &args),
        Some(Command::Report(args)) => report(&cli.gpu, &args),
        None => view(&cli.gpu, &ViewArgs::defaults()),
    }
}

fn bench_step(gpu: &GpuArgs, args: &BenchStepArgs) -> Result<()> {
    use crate::bench::{
        measure, report, Machine, MeasurementPlan, Outcome, StepTimingPlan, PROFILED_STEPS, RENDER_FRAMES,
    };
    for (flag, value, range) in [
        ("--steps", args.steps, 1..=MAX_BENCH_STEPS),
        ("--batches", args.batches, 1..=MAX_BENCH_BATCHES),
        ("--warmup", args.warmup, 0..=MAX_BENCH_STEPS),
    ] {
        if !range.contains(&value) {
            bail!("{flag} {value} is out of range: must be in [{}, {}]", range.start(), range.end());
        }
    }
    let scene = load_scene(&args.scene)?;
    if let Some(path) = &args.json {
        crate::output::check_file(path, "--json")?;
    }
    let mut ctx = GpuContext::headless(&gpu.choice())?;
    let machine = Machine::describe(&ctx);
    println!(
        "bench-step on {} ({}, {} threads), workgroup size {}",
        machine.adapter, machine.cpu, machine.cpu_threads, machine.workgroup_size
    );
    if !args.workgroup_sweep.is_empty() {
        return workgroup_sweep(&mut ctx, &scene, args);
    }
    let step = StepTimingPlan {
        warmup_steps: args.warmup,
        steps_per_batch: Some(args.steps),
        batches: args.batches,
        profiled_steps: PROFILED_STEPS,
    };
    let render_frames = if args.render { RENDER_FRAMES } else { 0 };
    let plan = MeasurementPlan { step, reference_steps: 0, render_frames };
    let measurement = match measure(&ctx, &scene, args.particles, &plan)? {
        Outcome::Measured(measurement) => measurement,
        Outcome::Skipped(skipped) => {
            bail!("{} were not measured: {}", crate::show::count(args.particles as u64, "particle"), skipped.reason)
        }
    };
    print!("{}", report::measurement_text(&measurement));
    if let Some(path) = &args.json {
        std::fs::write(path, report::measurement_json(&machine, &measurement))
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn workgroup_sweep(ctx: &mut GpuContext, scene: &Scene, args: &BenchStepArgs) -> Result<()> {
    use crate::bench::workgroup_sweep::sweep_workgroup_sizes;
    let plan = (args.warmup, args.steps, args.batches);
    let sweep = sweep_workgroup_sizes(ctx, scene, args.particles, &args.workgroup_sweep, plan)?;
    print!("{}", sweep.text());
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&sweep)?)
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn report(gpu: &GpuArgs, args: &ReportArgs) -> Result<()> {
    use crate::report::{run_report, write_report, Mode};
    let mode = if args.full { Mode::Full } else { Mode::Quick };
    let ids = crate::report::case_ids();
    if let Some(filter) = args.case.as_deref().filter(|f| !ids.iter().any(|id| id.contains(f))) {
        bail!("no validation case matches `{filter}`; the cases: {}", ids.join(", "));
    }
    crate::output::prepare_directory(&args.out, "--out", None, false)?;
    let ctx = GpuContext::headless(&gpu.choice())?;
    println!("validation report ({}) on {}", mode.name(), ctx.describe());
    let report = run_report(&ctx, mode, args.case.as_deref(), args.solver.as_deref(), |r| {
        let outcome = match &r.outcome {
            Ok(m) => format!("error {:.4e}", m.error),
            Err(message) => format!("FAILED: {message}"),
        };
        println!(
            "{:<12} {:<6} CFL {:<4} n = {:<4} {:>7} particles {:>7} steps {:>8.2} s  {outcome}",
            r.case,
            r.solver.name(),
            r.cfl,
            r.resolution,
            r.particles,
            r.steps,
            r.wall_seconds
        );
    })?;
    if report.records.is_empty() {
        bail!("no validation case matches `{}`", args.case.as_deref().unwrap_or_default());
    }
    let written = write_report(&report, &args.out)?;
    println!("wrote {} files to {} in {:.1} s", written.len(), args.out.display(), report.wall_seconds);
    Ok(())
}

fn stress(gpu: &GpuArgs, args: &StressArgs) -> Result<()> {
    use crate::stress::{cases, csv_row, markdown, run_case, CSV_HEADER};
    let selected: Vec<_> =
        cases::all().into_iter().filter(|c| args.case.as_deref().is_none_or(|name| c.name.contains(name))).collect();
    if selected.is_empty() {
        let names: Vec<&str> = cases::all().iter().map(|c| c.name).collect();
        bail!("no stress case matches `{}`; the cases: {}", args.case.as_deref().unwrap_or_default(), names.join(", "));
    }
    if let Some(dir) = &args.out {
        crate::output::prepare_directory(dir, "--out", None, false)?;
    }
    let ctx = GpuContext::headless(&gpu.choice())?;
    println!("stability suite: {} cases on {}", selected.len(), ctx.describe());
    let mut outcomes = Vec::new();
    for case in &selected {
        let outcome = run_case(&ctx, case);
        let mark = if outcome.passed() { "ok" } else { "UNEXPECTED" };
        println!("{:<22} {:<26} {:>6.1} s  {mark}", case.name, outcome.verdict.label(), outcome.wall_seconds);
        outcomes.push(outcome);
    }
    let table = markdown(&outcomes, &ctx.describe());
    println!("\n{table}");
    if let Some(dir) = &args.out {
        std::fs::write(dir.join("stress.md"), &table)?;
        let rows: Vec<String> = outcomes.iter().map(csv_row).collect();
        std::fs::write(dir.join("stress.csv"), format!("{CSV_HEADER}\n{}\n", rows.join("\n")))?;
        println!("wrote {} and {}", dir.join("stress.md").display(), dir.join("stress.csv").display());
    }
    let unexpected = outcomes.iter().filter(|o| !o.passed()).count();
    if unexpected > 0 {
        bail!("{unexpected} case(s) did not reach their expected verdict");
    }
    Ok(())
}

/// Says on stderr when a colour mode is asked for a view it does not colour, or a caption for
/// frames too small to carry overlays (`overlay_size`), so that neither is dropped unnoticed.
fn warn_unused_looks(colour: ColourMode, view: crate::render::FluidView, overlay_size: Option<FrameSize>) {
    if colour != ColourMode::Water && !view.is_coloured() {
        eprintln!(
            "tamshy: note: --color {} does not apply to the {} view (it colours the sprites and the points)",
            colour.label(),
            view.name()
        );
    }
    use crate::render::overlays::picture::{too_small, MIN_FRAME};
    let (width, height) = MIN_FRAME;
    if let Some(size) = overlay_size.filter(|s| too_small((s.width, s.height))) {
        eprintln!(
            "tamshy: note: --overlay draws nothing on frames smaller than {width}x{height}, and --size is {size}"
        );
    }
}

fn view(gpu: &GpuArgs, args: &ViewArgs) -> Result<()> {
    // Respaced to --particles here, so a bad count is refused before a window opens; the window
    // respaces the scenes it opens later itself.
    let scene = args.scene.load()?;
    warn_unused_looks(args.color, args.view, None);
    if let Some(path) = &args.screenshot {
        crate::output::check_file(path, "--screenshot")?;
    }
    let script = args.stir.as_deref().map(StirScript::load).transpose()?;
    if let (Some(script), Some(path)) = (&script, &args.stir) {
        let is_key = |name: &str| app::controls::action_for_name(name).is_some();
        script.check_presses(&path.display().to_string(), is_key, app::controls::KEY_NAMES)?;
    }
    let options = ViewOptions {
        adapter: gpu.choice(),
        size: (args.size.width, args.size.height),
        colour: args.color,
        view: args.view,
        max_substeps: args.max_substeps,
        particles: args.scene.particles,
        catalogue: catalogue::catalogue(),
        script,
        frames: args.frames,
        screenshot: args.screenshot.clone(),
        resize: args.resize.map(|size| (size.width, size.height)),
    };
    app::run(scene, options)
}

fn run(gpu: &GpuArgs, args: &RunArgs) -> Result<()> {
    let scene = args.scene.load()?;
    let duration = match (args.time, args.steps) {
        (_, Some(steps)) => Duration::Steps(steps),
        (Some(t), None) if !(t.is_finite() && t > 0.0) => bail!("--time must be a positive number of seconds"),
        (Some(t), None) => Duration::Time(t),
        (None, None) => Duration::Time(scene.end_time),
    };
    let ctx = GpuContext::headless(&gpu.choice())?;
    let options = RunOptions {
        duration,
        stats: args.stats.clone(),
        probes: args.probes.clone(),
        export: args.export.zip(args.out.clone()).map(|(format, dir)| ExportOptions {
            format,
            dir,
            every: args.every,
            overwrite: args.overwrite,
            with_state: args.with_state,
        }),
        resume: args.resume.clone(),
        verbose: args.verbose,
    };
    runner::run(&ctx, &scene, &options)?;
    Ok(())
}

fn render(gpu: &GpuArgs, args: &RenderArgs) -> Result<()> {
    use crate::render::{camera_for, render_to_directory, FrameView, NoHook, RenderOptions};
    let scene = args.scene.load()?;
    let end_time = args.time.unwrap_or(scene.end_time);
    // Refuse bad numbers before the (slow) device and World creation.
    crate::render::frame_times(end_time, args.fps)?;
    warn_unused_looks(args.color, args.view, args.overlay.then_some(args.size));
    let script = args.stir.as_deref().map(StirScript::load).transpose()?;
    if let (Some(script), Some(path)) = (&script, &args.stir) {
        if !script.presses.is_empty() {
            bail!(
                "{}: press: key presses act in the window only (tamshy view --stir); for tamshy render \
                 choose the colour and the view with --color and --view",
                path.display()
            );
        }
    }
    let ctx = GpuContext::headless(&gpu.choice())?;
    // The camera works in the simulation's coordinates, relative to the domain's lower corner.
    let target = args.target.map(|p| (p.0 - scene.origin).as_vec3());
    let view = FrameView { camera: camera_for(&scene, args.camera, target), mode: args.color };
    // PNG frames where asked, and by default unless a video is.
    let out = args.out.clone().or_else(|| args.video.is_none().then(|| PathBuf::from("out")));
    let written: Vec<String> = out.iter().chain(&args.video).map(|path| path.display().to_string()).collect();
    let options = RenderOptions {
        out,
        video: args.video.clone(),
        size: args.size,
        end_time,
        fps: args.fps,
        view,
        fluid: args.view,
        overlay: args.overlay,
        overwrite: args.overwrite,
    };
    let summary = match script {
        Some(script) => {
            let viewport = glam::Vec2::new(args.size.width as f32, args.size.height as f32);
            let mut hook = ScriptedStir::new(script, StirSettings::for_scene(&scene), viewport);
            render_to_directory(&ctx, &scene, &options, &mut hook)?
        }
        None => render_to_directory(&ctx, &scene, &options, &mut NoHook)?,
    };
    println!(
        "rendered {} of {} ({}, {}, t = 0 to {} s, {}) to {} on {} in {:.2} s \
         (simulation {:.2} s, drawing + writing {:.1} ms/frame)",
        crate::show::count(summary.frames as u64, "frame"),
        scene.name,
        crate::show::count(summary.particles as u64, "particle"),
        if args.view.is_coloured() {
            format!("{} colouring", args.color.label())
        } else {
            format!("{} view", args.view.name())
        },
        crate::show::rounded(summary.last_time, 6),
        args.size,
        written.join(" and "),
        ctx.describe(),
        summary.wall_seconds,
        summary.timing.simulate_seconds,
        1e3 * summary.timing.render_seconds / summary.frames as f64
    );
    Ok(())
}

fn adapters(gpu: &GpuArgs) -> Result<()> {
    let choice = AdapterChoice { backend: gpu.backend, ..AdapterChoice::default() };
    let (_instance, adapters) = list_adapters(&choice);
    if adapters.is_empty() {
        bail!(crate::gpu::GpuError::NoAdapter { backends: backend_names(&choice) });
    }
    for (index, adapter) in adapters.iter().enumerate() {
        let limits = adapter.limits();
        println!("[{index}] {}", describe_adapter(&adapter.get_info()));
        println!(
            "    max buffer {} MiB, max storage binding {} MiB, {} storage buffers per stage, \
             {} invocations per workgroup, {} B workgroup storage, timestamps: {}",
            limits.max_buffer_size >> 20,
            limits.max_storage_buffer_binding_size >> 20,
            limits.max_storage_buffers_per_shader_stage,
            limits.max_compute_invocations_per_workgroup,
            limits.max_compute_workgroup_storage_size,
            adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY)
        );
    }
    Ok(())
}
