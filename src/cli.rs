//! The `tamshy` command line.

use crate::dump::DumpFormat;
use crate::gpu::context::{backend_names, describe_adapter, list_adapters};
use crate::gpu::{AdapterChoice, BackendChoice, GpuContext};
use crate::runner::{self, Duration, RunOptions};
use crate::scene::Scene;
use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};

pub const DEFAULT_SCENE: &str = "dam_break";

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
}

impl GpuArgs {
    pub fn choice(&self) -> AdapterChoice {
        AdapterChoice { backend: self.backend, index: self.adapter }
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Simulate a scene without a window and print/write per-frame statistics.
    Run(RunArgs),
    /// List the GPU adapters present, with backend, type and the limits that matter.
    Adapters,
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

impl SceneArgs {
    pub fn load(&self) -> Result<Scene> {
        let scene = Scene::load(&resolve_scene(&self.scene))?;
        Ok(match self.particles {
            Some(n) => scene.with_particle_count(n)?,
            None => scene,
        })
    }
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
    /// Write particle dumps into this directory.
    #[arg(long)]
    pub dump: Option<PathBuf>,
    /// Dump every K-th frame.
    #[arg(long, default_value_t = 1)]
    pub every: u32,
    /// Dump format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: DumpFormat,
    /// Print every statistics row (default: about 20 per run).
    #[arg(long)]
    pub verbose: bool,
}

/// A scene argument is a path if one exists there, else a name under assets/scenes.
pub fn resolve_scene(arg: &str) -> PathBuf {
    let direct = Path::new(arg);
    if direct.exists() {
        return direct.to_path_buf();
    }
    let file = if arg.ends_with(".toml") { arg.to_string() } else { format!("{arg}.toml") };
    for root in [Path::new("."), Path::new(env!("CARGO_MANIFEST_DIR"))] {
        let candidate = root.join("assets/scenes").join(&file);
        if candidate.exists() {
            return candidate;
        }
    }
    direct.to_path_buf()
}

pub fn main_with(cli: Cli) -> Result<()> {
    match cli.command {
        Some(Command::Adapters) => adapters(&cli.gpu),
        Some(Command::Run(args)) => run(&cli.gpu, &args),
        None => run(
            &cli.gpu,
            &RunArgs {
                scene: SceneArgs { scene: DEFAULT_SCENE.to_string(), particles: None },
                time: None,
                steps: None,
                stats: None,
                dump: None,
                every: 1,
                format: DumpFormat::Csv,
                verbose: false,
            },
        ),
    }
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
        dump: args.dump.clone(),
        dump_every: args.every,
        dump_format: args.format,
        verbose: args.verbose,
    };
    runner::run(&ctx, &scene, &options)?;
    Ok(())
}

fn adapters(gpu: &GpuArgs) -> Result<()> {
    let choice = AdapterChoice { backend: gpu.backend, index: None };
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
