//! Headless runs (`tamshy run`): simulate a scene without a window, one statistics row per frame
//! (the scene's `time.frame_interval`, or every 10 steps with `--steps`), optional particle exports,
//! progress on stderr (a line in place on a terminal, one every few seconds elsewhere), and a
//! clear stop with a diagnostic when the step records a fault (a non-finite quantity, or a stable
//! time step below dt_min). With `--probes`, the probes' pressures and the solids' loads per
//! frame (src/measurements.rs). Outputs are checked and the row count bounded before any work.

use crate::export::vtk::{read_checkpoint, Resumable};
use crate::export::{ExportOptions, Exporter};
use crate::gpu::GpuContext;
use crate::measurements::MeasurementsFile;
use crate::output::check_file;
use crate::progress::Progress;
use crate::scene::Scene;
use crate::show::{count, number};
use crate::sim::{FrameStats, World};
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Steps per statistics row in `--steps` mode.
const STEPS_PER_ROW: u64 = 10;
/// Most statistics rows one run may produce: every row is a readback, so a frame interval typed
/// a million times too small would otherwise run (and write) for days.
pub const MAX_ROWS: u64 = 1_000_000;

#[derive(Clone, Debug, PartialEq)]
pub enum Duration {
    Time(f64),
    Steps(u64),
}

#[derive(Clone, Debug)]
pub struct RunOptions {
    pub duration: Duration,
    pub stats: Option<PathBuf>,
    /// The probes' and solids' measurements, one row per frame (src/measurements.rs).
    pub probes: Option<PathBuf>,
    /// Particle files (src/export/).
    pub export: Option<ExportOptions>,
    /// A `.vtu` of an earlier `--export vtk` to continue from (its frame, time and whole state).
    pub resume: Option<PathBuf>,
    /// Print every row to stdout (otherwise about 20 rows per run).
    pub verbose: bool,
}

impl Duration {
    /// The statistics rows after the initial one, refused past [`MAX_ROWS`] with what to change.
    pub fn rows(&self, frame_interval: f64) -> Result<u64> {
        match *self {
            Duration::Steps(0) => bail!("--steps must be at least 1"),
            Duration::Steps(steps) if steps > MAX_ROWS * STEPS_PER_ROW => bail!(
                "--steps {steps} is more than a run may take: at most {} steps (one statistics row per \
                 {STEPS_PER_ROW}, at most {MAX_ROWS} rows)",
                MAX_ROWS * STEPS_PER_ROW
            ),
            Duration::Steps(steps) => Ok(steps.div_ceil(STEPS_PER_ROW)),
            Duration::Time(time) => {
                let rows = (time / frame_interval).ceil();
                if rows > MAX_ROWS as f64 {
                    bail!(
                        "simulating {} s at time.frame_interval = {} s would be {} statistics rows; at most \
                         {MAX_ROWS} are allowed: raise time.frame_interval in the scene or shorten --time",
                        number(time),
                        number(frame_interval),
                        number(rows)
                    );
                }
                Ok(rows as u64)
            }
        }
    }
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

    /// Steps this run took (a resumed run's count starts at the frame it resumed from).
    pub fn steps(&self) -> u64 {
        self.last().steps - self.rows[0].steps
    }

    /// Particle-steps per wall-clock second.
    pub fn throughput(&self) -> f64 {
        self.steps() as f64 * self.particles as f64 / self.wall_seconds.max(1e-9)
    }
}

struct Output {
    csv: Option<std::io::BufWriter<std::fs::File>>,
    progress: Progress,
    verbose: bool,
    print_every: u64,
    /// Rows under a millisecond apart: times in scientific notation, so they do not all read 0.
    fine_time: bool,
}

/// A simulated time as the table and the progress line show it.
fn time_text(time: f64, fine: bool) -> String {
    if fine {
        format!("{time:.3e}")
    } else {
        format!("{time:.4}")
    }
}

impl Output {
    fn row(&mut self, index: u64, stats: &FrameStats, last: bool) -> Result<()> {
        if let Some(csv) = &mut self.csv {
            writeln!(csv, "{}", stats.csv_row())?;
        }
        if self.verbose || index.is_multiple_of(self.print_every) || last {
            self.progress.clear();
            println!(
                "{:>9} {:>10.3e} {:>6} {:>9.4} {:>+10.3e} {:>10.3e} {:>11.4e} {:>8} {:>6}{}{}",
                time_text(stats.time, self.fine_time),
                stats.dt,
                stats.substeps,
                stats.max_speed,
                stats.density_error_mean,
                stats.density_error_max,
                stats.kinetic_energy,
                stats.wall_corrections,
                stats.nonfinite,
                solve_columns(stats),
                flow_columns(stats)
            );
        }
        Ok(())
    }

    fn progress(&mut self, stats: &FrameStats, end: &Duration, started: Instant) {
        let fraction = match end {
            Duration::Time(t) => stats.time / t,
            Duration::Steps(n) => stats.steps as f64 / *n as f64,
        };
        self.progress.update(|| {
            format!(
                "[{:>5.1}%] t = {} s, {}, {:.1} s wall",
                100.0 * fraction.min(1.0),
                time_text(stats.time, self.fine_time),
                count(stats.steps, "step"),
                started.elapsed().as_secs_f64()
            )
        });
    }
}

const TABLE_HEADER: &str = "   time_s         dt substp max_speed  rho_err_mean rho_err_max   kinetic_J  walls   nan";
/// The table's columns for a solver that iterates: per solve, its iterations per step.
const SOLVE_HEADER: &str = "  iterations";

/// The table's columns for a scene with emitters or drains.
const FLOW_HEADER: &str = "    alive  emitted  drained";

/// The particles alive, emitted and drained, in a scene with open flow; nothing in a closed one.
fn flow_columns(stats: &FrameStats) -> String {
    match &stats.flow {
        Some(flow) => format!(" {:>8} {:>8} {:>8}", stats.alive, flow.emitted, flow.drained),
        None => String::new(),
    }
}

/// A solver's iterations per step, each solve's in step order (`2.0/5.4` for DFSPH's divergence
/// and density solves); nothing for a solver that does not iterate.
fn solve_columns(stats: &FrameStats) -> String {
    if stats.solves.is_empty() {
        return String::new();
    }
    let counts: Vec<String> = stats.solves.iter().map(|s| format!("{:.1}", s.iterations)).collect();
    format!(" {:>11}", counts.join("/"))
}

/// Checks the run's outputs and opens them, before any simulation work: the statistics file is
/// created (with its header) and the export directory made ready.
fn open_outputs(
    options: &RunOptions,
    scene: &Scene,
) -> Result<(Option<std::io::BufWriter<std::fs::File>>, Option<Exporter>)> {
    let row_interval = match options.duration {
        Duration::Time(_) => scene.time.frame_interval,
        Duration::Steps(_) => 0.0,
    };
    let exporter = options.export.as_ref().map(|export| Exporter::create(export, row_interval)).transpose()?;
    let Some(path) = &options.stats else { return Ok((None, exporter)) };
    check_file(path, "--stats")?;
    let file = std::fs::File::create(path).with_context(|| format!("--stats {}: cannot create it", path.display()))?;
    let mut csv = std::io::BufWriter::new(file);
    writeln!(csv, "{}", FrameStats::csv_header(scene.flow.is_open()))?;
    Ok((Some(csv), exporter))
}

pub fn run(ctx: &GpuContext, scene: &Scene, options: &RunOptions) -> Result<RunSummary> {
    let rows_expected = options.duration.rows(scene.time.frame_interval)?;
    // Read before the outputs are opened: --overwrite must not remove the frame resumed from.
    let resumed = options.resume.as_deref().map(read_checkpoint).transpose()?;
    if let (Some(resumed), Some(path)) = (&resumed, &options.resume) {
        check_resumable(resumed, path, &options.duration, scene.time.frame_interval)?;
        if let Some(export) = &options.export {
            check_resume_target(path, &export.dir)?;
        }
    }
    let (csv, mut exporter) = open_outputs(options, scene)?;
    let mut measurements = options.probes.as_deref().map(|path| MeasurementsFile::create(path, scene)).transpose()?;
    let mut world = World::new(ctx, scene)?;
    let first_frame = match (&resumed, &options.resume) {
        (Some(resumed), Some(path)) => {
            world.restore(&resumed.checkpoint).map_err(|e| anyhow::anyhow!("--resume {}: {e}", path.display()))?;
            resumed.frame
        }
        _ => 0,
    };
    let row_interval = match options.duration {
        Duration::Time(_) => scene.time.frame_interval,
        Duration::Steps(_) => STEPS_PER_ROW as f64 * scene.time.dt_max,
    };
    let mut out = Output {
        csv,
        progress: Progress::new(),
        verbose: options.verbose,
        print_every: (rows_expected / 20).max(1),
        fine_time: row_interval < 1e-3,
    };
    // With emitters or drains: the live count, of the slots (the capacity), and the spawn.
    let particles = match scene.flow.is_open() {
        true => {
            let population = world.population();
            let spawned = population.alive + population.drained - population.emitted;
            let capacity = world.particle_count();
            format!("{} (capacity {capacity}, {spawned} spawned)", count(population.alive as u64, "particle"))
        }
        false => count(world.particle_count() as u64, "particle"),
    };
    println!(
        "{}: {}, h = {} m, {} on {}",
        scene.name,
        particles,
        crate::show::rounded(scene.smoothing_length(), 4),
        describe_solver(scene),
        ctx.describe()
    );
    let mut rows = vec![world.statistics()];
    let solve_header = if rows[0].solves.is_empty() { "" } else { SOLVE_HEADER };
    let flow_header = if rows[0].flow.is_some() { FLOW_HEADER } else { "" };
    println!("{TABLE_HEADER}{solve_header}{flow_header}");
    let started = Instant::now();
    out.row(first_frame as u64, &rows[0], false)?;
    export_frame(&mut exporter, &world, first_frame, false)?;
    if let Some(file) = &mut measurements {
        file.write(&world, rows[0].time)?;
    }
    for frame in first_frame as u64 + 1..=rows_expected {
        match options.duration {
            Duration::Time(t) => {
                world.advance_to((frame as f64 * scene.time.frame_interval).min(t));
            }
            Duration::Steps(n) => {
                let target = (frame * STEPS_PER_ROW).min(n);
                world.step((target - (frame - 1) * STEPS_PER_ROW) as u32);
            }
        }
        let stats = world.statistics();
        out.row(frame, &stats, frame == rows_expected)?;
        out.progress(&stats, &options.duration, started);
        if stats.fault.is_some() || stats.nonfinite > 0 {
            out.progress.finish();
        }
        if let Some(fault) = stats.fault {
            let report = world.fault_report(fault);
            let exported = match &mut exporter {
                Some(exporter) => {
                    let path = exporter.write_world(&world, frame as u32)?;
                    format!(
                        "\n  the state the run stopped in (before the faulty step) is frame {frame}: {}",
                        path.display()
                    )
                }
                None => String::new(),
            };
            bail!("{}{exported}", report.stopped());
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
        export_frame(&mut exporter, &world, frame as u32, frame == rows_expected)?;
        if let Some(file) = &mut measurements {
            file.write(&world, stats.time)?;
        }
        rows.push(stats);
    }
    out.progress.finish();
    if let Some(csv) = &mut out.csv {
        csv.flush()?;
    }
    if let Some(file) = &mut measurements {
        file.finish()?;
    }
    let summary = RunSummary { rows, wall_seconds: started.elapsed().as_secs_f64(), particles: world.particle_count() };
    println!(
        "done: {} s simulated in {}, {:.2} s wall, {:.3e} particle-steps/s",
        time_text(summary.last().time, out.fine_time),
        count(summary.steps(), "step"),
        summary.wall_seconds,
        summary.throughput()
    );
    Ok(summary)
}

/// A resumed run goes on with the rows of `--time`, one per `frame_interval`: the run that wrote
/// the frame must have had the same rows, and `--time` must end after the frame.
fn check_resumable(resumed: &Resumable, path: &Path, duration: &Duration, frame_interval: f64) -> Result<()> {
    let Duration::Time(end) = *duration else { return Ok(()) };
    let shown = path.display();
    if resumed.row_interval == 0.0 {
        bail!("--resume {shown}: was written by a run of --steps, whose rows are counted in steps; resume from a run of --time");
    }
    if resumed.row_interval != frame_interval {
        bail!(
            "--resume {shown}: was written with time.frame_interval = {} s, this scene has {} s: the frames would not line up",
            number(resumed.row_interval),
            number(frame_interval)
        );
    }
    if end <= resumed.time {
        bail!(
            "--time {} does not end after the resumed frame's time, {} s: --time is the simulated time to run to",
            number(end),
            resumed.time as f32
        );
    }
    Ok(())
}

/// A resumed run exports into another directory than the one it resumes from: there, `--overwrite`
/// would delete the frame and the earlier ones, and without it the directory is refused anyway.
fn check_resume_target(path: &Path, out: &Path) -> Result<()> {
    let source = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let same = match (source.canonicalize(), out.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        bail!(
            "--out {}: holds the frame --resume continues from; --overwrite would delete it and the frames \
             before it. Write the resumed run into another directory",
            out.display()
        );
    }
    Ok(())
}

/// Exports `frame` if it is due, and the `last` frame of the run in any case (the state a run
/// ends in is the one to look at, or to resume from).
fn export_frame(exporter: &mut Option<Exporter>, world: &World, frame: u32, last: bool) -> Result<()> {
    match exporter {
        Some(exporter) if last || exporter.is_due(frame) => {
            exporter.write_world(world, frame)?;
            Ok(())
        }
        _ => Ok(()),
    }
}

pub fn describe_solver(scene: &Scene) -> String {
    format!("{}, {} kernel", scene.solver.method.describe(), scene.solver.kernel.name())
}
