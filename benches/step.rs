//! `cargo bench`: the dam break respaced to 16k, 65k, 262k and 1M particles. At each count: GPU ms
//! per step (median of timed batches after warm-up), particle-steps and neighbour interactions
//! per second, GPU time per pass, memory per particle, the f64 CPU reference timed at the same
//! count, and the renderer's frames per second at 1280×720 (offscreen: no display needed). Then the
//! scaling exponent. Results go to target/bench/ (step.json, step.csv, passes.csv, step.md).
//!
//! `cargo bench -- --quick` measures only 16k and 65k; `--sizes 16k,262k` (or, without either
//! option, `TAMSHY_BENCH_SIZES=16k,262k`) chooses the counts. Counts not measured are listed as skipped
//! with the reason, whether left out by these options or refused by the adapter.

use anyhow::{Context, Result};
use clap::Parser;
use std::path::PathBuf;
use tamshy::bench::report::{grouped, measurement_text, passes_csv, step_csv, suite_markdown};
use tamshy::bench::sizes::{not_selected, parse_sizes, DEFAULT_SIZES, QUICK_SIZES};
use tamshy::bench::{
    measure, Machine, MeasurementPlan, Outcome, Skipped, StepTimingPlan, SuiteReport, PROFILED_STEPS, RENDER_FRAMES,
};
use tamshy::gpu::{AdapterChoice, GpuContext};
use tamshy::scene::Scene;

/// The CPU reference is timed for about this many particle-steps at each count (at least 2 steps,
/// at most 8): a 1M-particle reference step takes seconds.
const REFERENCE_PARTICLE_STEPS: usize = 1 << 17;

#[derive(Parser, Debug)]
#[command(about = "Benchmark the SPH step over several particle counts")]
struct Args {
    /// Particle counts to measure, e.g. 16k,65k,262k,1M (else TAMSHY_BENCH_SIZES, if set).
    #[arg(long, conflicts_with = "quick")]
    sizes: Option<String>,
    /// Only the two smallest default counts.
    #[arg(long)]
    quick: bool,
    /// Timed batches per count.
    #[arg(long, default_value_t = 5)]
    batches: u32,
    /// Directory for the results (default: target/bench).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Passed by `cargo bench`; ignored.
    #[arg(long, hide = true)]
    bench: bool,
}

fn plan_for(particles: usize, batches: u32) -> MeasurementPlan {
    MeasurementPlan {
        step: StepTimingPlan { warmup_steps: 2, steps_per_batch: None, batches, profiled_steps: PROFILED_STEPS },
        reference_steps: (REFERENCE_PARTICLE_STEPS / particles.max(1)).clamp(2, 8) as u32,
        render_frames: RENDER_FRAMES,
    }
}

fn main() -> Result<()> {
    let args = Args::parse();
    let environment = std::env::var("TAMSHY_BENCH_SIZES").ok().filter(|list| !list.trim().is_empty());
    let (selected, left_out) = match (&args.sizes, args.quick, environment) {
        (Some(list), _, _) => (parse_sizes(list)?, "not selected (--sizes)"),
        (None, true, _) => (QUICK_SIZES.to_vec(), "not selected (--quick)"),
        (None, false, Some(list)) => (parse_sizes(&list)?, "not selected (TAMSHY_BENCH_SIZES)"),
        (None, false, None) => (DEFAULT_SIZES.to_vec(), ""),
    };
    let scene_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/dam_break.toml");
    let scene = Scene::load(&scene_path)?;
    let ctx = GpuContext::headless(&AdapterChoice::default())?;
    let machine = Machine::describe(&ctx);
    println!("step benchmark on {} ({}, {} threads)\n", machine.adapter, machine.cpu, machine.cpu_threads);
    let mut outcomes: Vec<Outcome> = not_selected(&DEFAULT_SIZES, &selected)
        .into_iter()
        .map(|n| Outcome::Skipped(Skipped { requested_particles: n, reason: left_out.to_string() }))
        .collect();
    for &requested in &selected {
        let outcome = measure(&ctx, &scene, requested, &plan_for(requested, args.batches))?;
        match &outcome {
            Outcome::Measured(m) => println!("{}", measurement_text(m)),
            Outcome::Skipped(s) => println!("{} particles skipped: {}\n", grouped(requested as u64), s.reason),
        }
        outcomes.push(outcome);
    }
    let report = SuiteReport::new(machine, scene.name.clone(), outcomes);
    let markdown = suite_markdown(&report);
    println!("{markdown}");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"), PathBuf::from);
    let out = args.out.unwrap_or_else(|| target.join("bench"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let files = [
        ("step.json", serde_json::to_string_pretty(&report)? + "\n"),
        ("step.csv", step_csv(&report)),
        ("passes.csv", passes_csv(&report)),
        ("step.md", markdown),
    ];
    for (name, contents) in files {
        let path = out.join(name);
        std::fs::write(&path, contents).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
