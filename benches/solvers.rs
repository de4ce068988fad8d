//! `cargo bench --bench solvers`: the pressure solvers against each other on the large dam break
//! (assets/scenes/dam_break_large.toml, DFSPH, and its WCSPH and PBF twins in benches/scenes/),
//! respaced to one particle count and simulated for the same time: steps, mean dt, iterations per
//! step, ms per step, wall seconds per simulated second and the largest density error. Each
//! solver runs `--rounds` times, the rounds interleaved (WCSPH, DFSPH, PBF, WCSPH, …), and the
//! table lists every run. Results go to target/bench/ (solvers.md, solvers.json).
//!
//! `cargo bench --bench solvers -- --particles 59319` (the scene's own count) is README
//! "Pressure solvers"' large row; the default, 6 750 particles for 1 s, takes about two minutes on
//! lavapipe, `--quick` (0.2 s) a fraction of that.

use anyhow::{Context, Result};
use clap::Parser;
use std::path::PathBuf;
use tamshy::bench::solvers::{markdown, run};
use tamshy::bench::Machine;
use tamshy::gpu::{AdapterChoice, GpuContext};
use tamshy::scene::Scene;

#[derive(Parser, Debug)]
#[command(about = "Compare the pressure solvers on the large dam break")]
struct Args {
    /// Respace the scenes to about this many particles.
    #[arg(long, default_value_t = 6750)]
    particles: usize,
    /// Simulated seconds per run.
    #[arg(long, default_value_t = 1.0)]
    time: f64,
    /// Runs per solver, interleaved.
    #[arg(long, default_value_t = 1)]
    rounds: u32,
    /// Directory for the results (default: target/bench).
    #[arg(long)]
    out: Option<PathBuf>,
    /// `cargo bench -- --quick`: 0.2 simulated seconds instead of --time.
    #[arg(long)]
    quick: bool,
    /// The step benchmark's options, which `cargo bench -- …` passes to every benchmark: ignored.
    #[arg(long, hide = true)]
    sizes: Option<String>,
    #[arg(long, hide = true)]
    batches: Option<u32>,
    /// Passed by `cargo bench`; ignored.
    #[arg(long, hide = true)]
    bench: bool,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let time = if args.quick { 0.2 } else { args.time };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let files = [
        "benches/scenes/dam_break_large_wcsph.toml",
        "assets/scenes/dam_break_large.toml",
        "benches/scenes/dam_break_large_pbf.toml",
    ];
    let scenes = files
        .iter()
        .map(|file| {
            let scene = Scene::load(&root.join(file))?;
            Ok(scene.with_particle_count(args.particles)?)
        })
        .collect::<Result<Vec<Scene>>>()?;
    let ctx = GpuContext::headless(&AdapterChoice::default())?;
    let machine = Machine::describe(&ctx);
    println!(
        "solver benchmark on {} ({}, {} threads), {} s each\n",
        machine.adapter, machine.cpu, machine.cpu_threads, time
    );
    let mut runs = Vec::new();
    for round in 1..=args.rounds {
        for scene in &scenes {
            let result = run(&ctx, scene, time)?;
            println!(
                "round {round}: {} ({}): {} steps, {:.1} ms/step, {:.1} wall s per simulated s",
                result.scene,
                result.solver,
                result.steps,
                result.ms_per_step(),
                result.wall_per_simulated()
            );
            runs.push(result);
        }
    }
    let table = markdown(&runs);
    println!("\n{table}");
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let out = args.out.unwrap_or_else(|| target.join("bench"));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let json = serde_json::json!({ "machine": machine, "simulated_seconds": time, "runs": runs });
    for (name, contents) in [("solvers.md", table), ("solvers.json", serde_json::to_string_pretty(&json)? + "\n")] {
        let path = out.join(name);
        std::fs::write(&path, contents).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
