//! Headless runs (`tamshy run`): simulate a scene without a window, one statistics row per frame
//! (the scene's `time.frame_interval`, or every 10 steps with `--steps`), optional particle dumps,
//! a progress line on a terminal, and a clear stop with a diagnostic when the step records a fault
//! (a non-finite quantity, or a stable time step below dt_min).

use crate::dump::{write_dump, DumpFormat};
use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::{FrameStats, World};
use anyhow::{bail, Context, Result};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

/// Steps per statistics row in `--steps` mode.
const STEPS_PER_ROW: u64 = 10;

#[derive(Clone, Debug, PartialEq)]
pub enum Duration {
    Time(f64),
    Steps(u64),
}

#[derive(Clone, Debug)]
pub struct RunOptions {
    pub duration: Duration,
    pub stats: Option<PathBuf>,
    pub dump: Option<PathBuf>,
    /// Dump every this many frames (rows).
    pub dump_every: u32,
    pub dump_format: DumpFormat,
    /// Print every row to stdout (otherwise about 20 rows per run).
    pub verbose: bool,
}

#[derive(Clone, Debug)]
pub struct RunSummary {
    pub rows: Vec<FrameStats>,
    pub wall_seconds: f64,
    pub particles: u32,
}

impl RunSummary {
    pub fn last(&self) -> &FrameStats {
        self.rows.last().expect("a run has at least the initial row")
    }

    /// Particle-steps per wall-clock second.
    pub fn throughput(&self) -> f64 {
        self.last().steps as f64 * self.particles as f64 / self.wall_seconds.max(1e-9)
    }
}

struct Output {
    csv: Option<std::io::BufWriter<std::fs::File>>,
    progress: bool,
    verbose: bool,
    print_every: usize,
}

impl Output {
    fn row(&mut self, index: usize, stats: &FrameStats, last: bool) -> Result<()> {
        if let Some(csv) = &mut self.csv {
            writeln!(csv, "{}", stats.csv_row())?;
        }
        if self.verbose || index.is_multiple_of(self.print_every) || last {
            if self.progress {
                eprint!("\r\x1b[K");
            }
            println!(
                "{:>9.4} {:>10.3e} {:>6} {:>9.4} {:>+10.3e} {:>10.3e} {:>11.4e} {:>8} {:>6}",
                stats.time,
                stats.dt,
                stats.substeps,
                stats.max_speed,
                stats.density_error_mean,
                stats.density_error_max,
                stats.kinetic_energy,
                stats.wall_corrections,
                stats.nonfinite
            );
        }
        Ok(())
    }

    fn progress(&self, stats: &FrameStats, end: &Duration, started: Instant) {
        if !self.progress {
            return;
        }
        let fraction = match end {
            Duration::Time(t) => stats.time / t,
            Duration::Steps(n) => stats.steps as f64 / *n as f64,
        };
        eprint!(
            "\r\x1b[K[{:>5.1}%] t = {:.4} s, {} steps, {:.1} s wall",
            100.0 * fraction.min(1.0),
            stats.time,
            stats.steps,
            started.elapsed().as_secs_f64()
        );
        let _ = std::io::stderr().flush();
    }
}

const TABLE_HEADER: &str = "   time_s         dt substp max_speed  rho_err_mean rho_err_max   kinetic_J  walls   nan";

pub fn run(ctx: &GpuContext, scene: &Scene, options: &RunOptions) -> Result<RunSummary> {
    let mut world = World::new(ctx, scene)?;
    let rows_expected = match options.duration {
        Duration::Time(t) => (t / scene.time.frame_interval).ceil() as usize,
        Duration::Steps(n) => n.div_ceil(STEPS_PER_ROW) as usize,
    };
    let csv = match &options.stats {
        Some(path) => {
            let mut file = std::io::BufWriter::new(
                std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?,
            );
            writeln!(file, "{}", FrameStats::CSV_HEADER)?;
            Some(file)
        }
        None => None,
    };
    if let Some(dir) = &options.dump {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut out = Output {
        csv,
        progress: std::io::stderr().is_terminal(),
        verbose: options.verbose,
        print_every: (rows_expected / 20).max(1),
    };
    println!(
        "{}: {} particles, h = {:.4} m, {} on {}",
        scene.name,
        world.particle_count(),
        scene.smoothing_length(),
        describe_solver(scene),
        ctx.describe()
    );
    println!("{TABLE_HEADER}");
    let started = Instant::now();
    let mut rows = vec![world.statistics()];
    out.row(0, &rows[0], false)?;
    dump_frame(&world, options, 0)?;
    for frame in 1..=rows_expected {
        match options.duration {
            Duration::Time(t) => {
                world.advance_to((frame as f64 * scene.time.frame_interval).min(t));
            }
            Duration::Steps(n) => {
                let target = (frame as u64 * STEPS_PER_ROW).min(n);
                world.step((target - (frame as u64 - 1) * STEPS_PER_ROW) as u32);
            }
        }
        let stats = world.statistics();
        out.row(frame, &stats, frame == rows_expected)?;
        out.progress(&stats, &options.duration, started);
        if out.progress && (stats.fault.is_some() || stats.nonfinite > 0) {
            eprintln!();
        }
        if let Some(fault) = stats.fault {
            let report = world.fault_report(fault);
            let dumped = match &options.dump {
                Some(dir) => {
                    write_dump(dir, frame as u32, &world.read_particles(), options.dump_format)?;
                    format!(
                        "\n  the state the run stopped in (before the faulty step) is frame {frame} in {}",
                        dir.display()
                    )
                }
                None => String::new(),
            };
            bail!("the run stopped: {report}{dumped}");
        }
        if stats.nonfinite > 0 {
            bail!(
                "simulation became unstable at t = {:.6} s (step {}): {} particles have a NaN or infinite \
                 position, velocity or density; max speed before was {:.3} m/s",
                stats.time,
                stats.steps,
                stats.nonfinite,
                rows.last().map_or(0.0, |r| r.max_speed)
            );
        }
        dump_frame(&world, options, frame as u32)?;
        rows.push(stats);
    }
    if out.progress {
        eprintln!();
    }
    if let Some(csv) = &mut out.csv {
        csv.flush()?;
    }
    let summary = RunSummary { rows, wall_seconds: started.elapsed().as_secs_f64(), particles: world.particle_count() };
    println!(
        "done: {:.4} s simulated in {} steps, {:.2} s wall, {:.3e} particle-steps/s",
        summary.last().time,
        summary.last().steps,
        summary.wall_seconds,
        summary.throughput()
    );
    Ok(summary)
}

fn dump_frame(world: &World, options: &RunOptions, frame: u32) -> Result<()> {
    let Some(dir) = &options.dump else { return Ok(()) };
    if !frame.is_multiple_of(options.dump_every.max(1)) {
        return Ok(());
    }
    write_dump(dir, frame, &world.read_particles(), options.dump_format)
        .with_context(|| format!("cannot write a dump into {}", dir.display()))?;
    Ok(())
}

pub fn describe_solver(scene: &Scene) -> String {
    format!("{}, {} kernel", scene.solver.method.describe(), scene.solver.kernel.name())
}
