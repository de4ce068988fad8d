//! The stability suite (`tamshy stress`): stiff and extreme cases, each run briefly and judged.
//! A case is stable (finite, no particle lost, density error bounded), stopped with a
//! diagnostic (the step's guards recorded a fault and the run halted in its last good state),
//! refused (the scene or its size was rejected before running, with a message), or failed
//! (anything else: a particle lost or a NaN the guards did not catch).

pub mod cases;

use crate::gpu::GpuContext;
use crate::interaction::StirSettings;
use crate::render::{camera_for, Ray};
use crate::scene::Scene;
use crate::sim::stats::FlowCounts;
use crate::sim::{DtLimit, FrameStats, World};
use cases::Case;
use std::fmt::Write as _;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expect {
    Stable,
    Stopped,
    Refused,
    /// Either is a pass: the case must never fail silently.
    StableOrStopped,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Stable,
    Stopped(String),
    Refused(String),
    Failed(String),
}

impl Verdict {
    pub fn label(&self) -> &'static str {
        match self {
            Verdict::Stable => "stable",
            Verdict::Stopped(_) => "stopped with a diagnostic",
            Verdict::Refused(_) => "refused",
            Verdict::Failed(_) => "FAILED",
        }
    }

    pub fn message(&self) -> &str {
        match self {
            Verdict::Stable => "",
            Verdict::Stopped(m) | Verdict::Refused(m) | Verdict::Failed(m) => m,
        }
    }

    pub fn meets(&self, expect: Expect) -> bool {
        matches!(
            (self, expect),
            (Verdict::Stable, Expect::Stable | Expect::StableOrStopped)
                | (Verdict::Stopped(_), Expect::Stopped | Expect::StableOrStopped)
                | (Verdict::Refused(_), Expect::Refused)
        )
    }
}

/// What one case did.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub name: &'static str,
    pub setting: String,
    pub particles: u32,
    pub verdict: Verdict,
    pub expect: Expect,
    pub simulated: f64,
    pub steps: u64,
    pub max_density_error: f64,
    pub max_speed: f64,
    pub energy_start: f64,
    pub energy_end: f64,
    pub particles_lost: u64,
    pub dt_range: (f64, f64),
    /// What set dt in the last frame.
    pub dt_limit: Option<DtLimit>,
    pub wall_seconds: f64,
    /// With emitters or drains: the particles alive and the flow's counts at the last sample.
    pub flow: Option<(u64, FlowCounts)>,
}

impl Outcome {
    fn new(case: &Case) -> Self {
        Self {
            name: case.name,
            setting: case.setting.clone(),
            particles: 0,
            verdict: Verdict::Stable,
            expect: case.expect,
            simulated: 0.0,
            steps: 0,
            max_density_error: 0.0,
            max_speed: 0.0,
            energy_start: 0.0,
            energy_end: 0.0,
            particles_lost: 0,
            dt_range: (f64::INFINITY, 0.0),
            dt_limit: None,
            wall_seconds: 0.0,
            flow: None,
        }
    }

    pub fn passed(&self) -> bool {
        self.verdict.meets(self.expect)
    }

    fn record(&mut self, stats: &FrameStats) {
        self.simulated = stats.time;
        self.steps = stats.steps;
        self.max_density_error = self.max_density_error.max(stats.density_error_max);
        self.max_speed = self.max_speed.max(stats.max_speed);
        self.energy_end = energy(stats);
        self.particles_lost = stats.nonfinite + stats.outside;
        self.flow = stats.flow.map(|flow| (stats.alive, flow));
        if stats.substeps > 0 && stats.dt > 0.0 {
            self.dt_range = (self.dt_range.0.min(stats.dt), self.dt_range.1.max(stats.dt));
            self.dt_limit = Some(stats.dt_limit);
        }
    }
}

fn energy(stats: &FrameStats) -> f64 {
    stats.kinetic_energy + stats.potential_energy
}

/// Frames per simulated second at which a case is sampled.
const SAMPLES_PER_SECOND: f64 = 100.0;
const MAX_SAMPLES: f64 = 400.0;

fn load(case: &Case) -> Result<Scene, String> {
    let scene = Scene::from_toml_str(&case.toml, case.name).map_err(|e| e.to_string())?;
    match case.particles {
        Some(n) => scene.with_particle_count(n).map_err(|e| e.to_string()),
        None => Ok(scene),
    }
}

fn build(ctx: &GpuContext, case: &Case, scene: &Scene) -> Result<World, String> {
    let world = match case.initial {
        Some(initial) => World::with_particles(ctx, scene, &initial(scene)),
        None => World::new(ctx, scene),
    };
    world.map_err(|e| e.to_string())
}

/// Runs one case and judges it.
pub fn run_case(ctx: &GpuContext, case: &Case) -> Outcome {
    let started = Instant::now();
    let mut outcome = Outcome::new(case);
    let prepared = load(case).and_then(|scene| build(ctx, case, &scene).map(|world| (scene, world)));
    let (scene, mut world) = match prepared {
        Ok(prepared) => prepared,
        Err(message) => {
            outcome.verdict = Verdict::Refused(message);
            return outcome;
        }
    };
    outcome.particles = world.particle_count();
    if case.stir.is_some() {
        let mut stir = StirSettings::for_scene(&scene);
        stir.set_speed(stir.max_speed());
        world.set_stir(Some(&stir.along(stir_ray(&scene, world.particle_count())).force()));
    }
    let first = world.statistics();
    // With emitters or drains, alive + drained − emitted must stay the count the run started with.
    let initial = first.flow.map(|flow| first.alive + flow.drained - flow.emitted);
    outcome.energy_start = energy(&first);
    outcome.record(&first);
    let samples = (case.duration * SAMPLES_PER_SECOND).clamp(1.0, MAX_SAMPLES).ceil() as u32;
    let mut energies = vec![(0.0, outcome.energy_start)];
    for sample in 1..=samples {
        world.advance_to(case.duration * sample as f64 / samples as f64);
        let stats = world.statistics();
        outcome.record(&stats);
        energies.push((stats.time, energy(&stats)));
        if let Some(fault) = stats.fault {
            outcome.verdict = Verdict::Stopped(world.fault_report(fault).to_string());
            break;
        }
        let unbalanced = initial.zip(stats.flow).and_then(|(initial, flow)| {
            (stats.alive + flow.drained != initial + flow.emitted).then(|| {
                format!(
                    "the counts do not balance at t = {:.4} s: {} alive, {initial} initial + {} emitted - {} drained",
                    stats.time, stats.alive, flow.emitted, flow.drained
                )
            })
        });
        if let Some(failure) = failure(case, &stats).or(unbalanced).or_else(|| inside_solids(&world, stats.time)) {
            outcome.verdict = Verdict::Failed(failure);
            break;
        }
    }
    if outcome.verdict == Verdict::Stable {
        if let Some(failure) = energy_failure(case, &energies, outcome.energy_start) {
            outcome.verdict = Verdict::Failed(failure);
        }
    }
    outcome.wall_seconds = started.elapsed().as_secs_f64();
    outcome
}

/// The stir's line: the default camera's view direction, through the middle of the water as it
/// lies once settled (the floor's centre, half the still depth up). Through the box's centre, as
/// the view ray is, it passed above the collapsed column's 5 cm of water, farther than the stir's
/// radius: the case stirred nothing but splashes.
fn stir_ray(scene: &Scene, particles: u32) -> Ray {
    let viewport = glam::Vec2::new(640.0, 480.0);
    let view = camera_for(scene, None, None).ray_through_pixel(0.5 * viewport, viewport);
    let extent = scene.domain.max - scene.domain.min;
    let depth = particles as f64 * scene.fluid.spacing.powi(3) / (extent.x * extent.z);
    let middle = scene.domain.min + 0.5 * extent;
    let target = glam::DVec3::new(middle.x, scene.domain.min.y + 0.5 * depth.min(extent.y), middle.z).as_vec3();
    let nearest = view.at((target - view.origin).dot(view.direction));
    Ray { origin: view.origin + (target - nearest), direction: view.direction }
}

/// What makes a frame a failure: particles lost without a fault, or an unbounded density error.
fn failure(case: &Case, stats: &FrameStats) -> Option<String> {
    if stats.nonfinite > 0 {
        return Some(format!(
            "{} non-finite particles at t = {:.4} s and no fault recorded",
            stats.nonfinite, stats.time
        ));
    }
    if stats.outside > 0 {
        return Some(format!("{} particles outside the box at t = {:.4} s", stats.outside, stats.time));
    }
    if case.expect != Expect::StableOrStopped && stats.density_error_max > case.density_error_bound {
        return Some(format!(
            "density error {:.3} above the case's bound {} at t = {:.4} s",
            stats.density_error_max, case.density_error_bound, stats.time
        ));
    }
    None
}

/// A particle inside one of the scene's solids (by more than f32 rounding of its surface) is a
/// leak: the solids' correction must have put it back.
fn inside_solids(world: &World, time: f64) -> Option<String> {
    if world.scene().solids.is_empty() {
        return None;
    }
    // Where the solids are now (the f32 clock's time, the pose the GPU met).
    let solids = world.solids_now(time);
    let snapshot = world.read_particles();
    let tolerance = 1e-6 * world.scene().smoothing_length();
    snapshot.position.iter().find_map(|p| {
        let x = glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        solids
            .iter()
            .find(|s| s.surface(x).distance < -tolerance)
            .map(|s| format!("a particle is inside the solid `{}` at t = {time:.4} s (at {x:.4})", s.name))
    })
}

/// Kinetic plus potential energy, averaged over consecutive windows, must not rise from one
/// window to the next by more than the case allows. The averaging removes the exchange with the
/// elastic energy of the weakly compressible fluid, which KE + PE does not count.
fn energy_failure(case: &Case, energies: &[(f64, f64)], initial: f64) -> Option<String> {
    let (tolerance, window) = case.energy_rise?;
    let allowed = tolerance * initial.abs().max(f64::MIN_POSITIVE);
    let windows = window_means(energies, window);
    windows.windows(2).find(|pair| pair[1].1 > pair[0].1 + allowed).map(|pair| {
        format!(
            "mean energy rose from {:.4e} J (window from t = {:.2} s) to {:.4e} J (from t = {:.2} s), more than {allowed:.2e} J",
            pair[0].1, pair[0].0, pair[1].1, pair[1].0
        )
    })
}

/// (window start, mean of the samples in it) for consecutive windows of `window` seconds.
fn window_means(samples: &[(f64, f64)], window: f64) -> Vec<(f64, f64)> {
    let mut means: Vec<(f64, f64, usize)> = Vec::new();
    for &(t, e) in samples {
        let start = (t / window).floor() * window;
        match means.last_mut() {
            Some(last) if last.0 == start => {
                last.1 += e;
                last.2 += 1;
            }
            _ => means.push((start, e, 1)),
        }
    }
    means.into_iter().map(|(start, sum, n)| (start, sum / n as f64)).collect()
}

/// The outcomes as a markdown table, with the adapter they ran on.
pub fn markdown(outcomes: &[Outcome], adapter: &str) -> String {
    let mut text = format!("Stability suite on {adapter}\n\n");
    text += "| case | setting | particles | verdict | max density error | max speed (m/s) | particles lost | dt range (s) | wall (s) |\n";
    text += "|---|---|---:|---|---:|---:|---:|---|---:|\n";
    for o in outcomes {
        let dt =
            if o.dt_range.1 > 0.0 { format!("{:.2e} – {:.2e}", o.dt_range.0, o.dt_range.1) } else { "–".into() };
        let verdict = if o.passed() {
            o.verdict.label().to_string()
        } else {
            format!("{} (expected {:?})", o.verdict.label(), o.expect)
        };
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} | {:.4} | {:.3} | {} | {} | {:.1} |",
            o.name,
            o.setting,
            o.particles,
            verdict,
            o.max_density_error,
            o.max_speed,
            o.particles_lost,
            dt,
            o.wall_seconds
        );
    }
    let notes: Vec<&Outcome> = outcomes.iter().filter(|o| !o.verdict.message().is_empty()).collect();
    if !notes.is_empty() {
        text += "\nMessages:\n\n";
        for o in notes {
            let _ = writeln!(text, "- `{}`: {}", o.name, o.verdict.message().replace('\n', " "));
        }
    }
    text
}

pub const CSV_HEADER: &str = "case,particles,verdict,passed,simulated_s,steps,max_density_error,max_speed,energy_start,energy_end,particles_lost,dt_min,dt_max,dt_limit,wall_s";

pub fn csv_row(o: &Outcome) -> String {
    format!(
        "{},{},{},{},{:.6},{},{:.6e},{:.6e},{:.6e},{:.6e},{},{:.6e},{:.6e},{},{:.3}",
        o.name,
        o.particles,
        o.verdict.label(),
        o.passed(),
        o.simulated,
        o.steps,
        o.max_density_error,
        o.max_speed,
        o.energy_start,
        o.energy_end,
        o.particles_lost,
        if o.dt_range.1 > 0.0 { o.dt_range.0 } else { 0.0 },
        o.dt_range.1,
        o.dt_limit.map_or("", |l| l.label()),
        o.wall_seconds
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_means_average_consecutive_windows() {
        let samples = [(0.0, 1.0), (0.5, 3.0), (1.0, 2.0), (1.9, 4.0), (2.0, 10.0)];
        assert_eq!(window_means(&samples, 1.0), vec![(0.0, 2.0), (1.0, 3.0), (2.0, 10.0)]);
    }

    #[test]
    fn verdicts_meet_only_their_expectations() {
        assert!(Verdict::Stable.meets(Expect::StableOrStopped));
        assert!(Verdict::Stopped("x".into()).meets(Expect::StableOrStopped));
        assert!(!Verdict::Refused("x".into()).meets(Expect::StableOrStopped));
        assert!(!Verdict::Failed("x".into()).meets(Expect::Stable));
        assert!(!Verdict::Stable.meets(Expect::Refused));
    }
}
