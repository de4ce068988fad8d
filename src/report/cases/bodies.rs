//! Dynamic bodies in a tank of water at rest (assets/scenes/validation/bodies.toml), against three
//! known answers, sampled every 0.05 s:
//! - the raft, a flat box of half water's density, floats with half its height under water
//!   (Archimedes). The headline error is |d / height − 1/2| / (1/2), d its mean depth under the
//!   surface over the last 0.5 s; the surface is where the water's volume and the bodies' under
//!   it fill the tank to, the raft level. The water's volume is its rest lattice's, N s³, less
//!   what the solver compresses it by (metrics.rs `water_compression`, from the densities under
//!   the surface's layers; the metric `water_compression` is that over N s³);
//! - the ball, a sphere of water's density at mid-depth, stays where it is: `ball_drift_spacings`,
//!   its largest distance from its start over the first 2 s, in spacings (target: at most one),
//!   and `ball_end_drift_mm`, its distance at the end (3.5 s);
//! - the sinker, a box of twice water's density, sinks and rests on the floor:
//!   `sinker_gap_spacings`, its lowest corner's height above the floor at the end, in spacings, and
//!   `sinker_wander_mm`, how far its centre moves over the last 0.5 s.

use super::{draw, linear, metric, Case, Curve, Measurement, MetricTarget, Plan, Target};
use crate::boundary::solids::{box_corners, BodyState};
use crate::report::metrics::water_compression;
use crate::report::plot::{Chart, Marker};
use crate::report::run::Run;
use crate::report::{Mode, RunRecord};
use crate::scene::{Scene, SolidShape};
use anyhow::{anyhow, bail, Result};
use glam::DVec3;
use std::path::{Path, PathBuf};

pub struct Bodies;

/// Simulated seconds between samples.
const SAMPLE: f64 = 0.05;
/// The raft's depth and the sinker's rest are judged over this last stretch of the run (s): about
/// one period of the raft's bobbing.
const SETTLED: f64 = 0.5;
/// The ball's drift is judged over the run's first seconds, the target's 2 s (the run goes on to
/// 3.5 s, which the sinker needs: the state-equation solvers' artificial viscosity, of order
/// α c0 h / 10 = 6e-3 m²/s at n = 20, sixty times the scene's, limits its fall to 2.5-4.5 cm/s,
/// and at 2 s it was still 1.6-1.7 spacings above the floor there).
const NEUTRAL_SPAN: f64 = 2.0;

/// The index of the body named `name`.
fn body_index(scene: &Scene, name: &str) -> Result<usize> {
    scene
        .solids
        .iter()
        .position(|s| s.name == name && s.body.is_some())
        .ok_or_else(|| anyhow!("the bodies scene needs a body named `{name}`"))
}

/// The half sizes of the box body `k`.
fn box_half_size(scene: &Scene, k: usize) -> Result<DVec3> {
    match scene.solids[k].shape {
        SolidShape::Box { half_size } => Ok(half_size),
        _ => bail!("the bodies scene's `{}` must be a box", scene.solids[k].name),
    }
}

/// The height of the lowest corner of a box of `half_size` at `state`'s pose.
fn lowest_corner(state: &BodyState, half_size: DVec3) -> f64 {
    box_corners(half_size).iter().map(|c| (state.rotation * *c + state.position).y).fold(f64::INFINITY, f64::min)
}

/// What a run samples: the ball's distance from its start (in spacings), the raft's submerged
/// fraction and the sinker's centre, each with its time.
struct Samples {
    drift: Vec<(f64, f64)>,
    submerged: Vec<(f64, f64)>,
    /// The water's compression: the room it saves against its rest lattice, divided by the
    /// lattice's volume N s³.
    compression: Vec<(f64, f64)>,
    sinker: Vec<(f64, DVec3)>,
    last: Vec<BodyState>,
}

impl Case for Bodies {
    fn id(&self) -> &'static str {
        "bodies"
    }

    fn title(&self) -> &'static str {
        "Floating, sinking and neutral bodies"
    }

    fn resolution_meaning(&self) -> &'static str {
        "particles per water depth H"
    }

    fn error_definition(&self) -> &'static str {
        "relative error of the raft's (ρ0/2) submerged fraction against 1/2, its mean over the last 0.5 s \
         (ball_drift_spacings: the largest distance of the sphere of ρ0 from its start over 2 s; sinker_gap_spacings: \
         the lowest corner of the box of 2ρ0 above the floor at the end)"
    }

    fn target(&self) -> Option<Target> {
        Some(Target { bound: 0.05, statement: "a box of ρ0/2 floats half submerged (depth within 5 %)" })
    }

    fn metric_targets(&self) -> Vec<MetricTarget> {
        vec![
            MetricTarget {
                metric: "ball_drift_spacings",
                bound: 1.0,
                statement: "a sphere of ρ0 stays within one spacing of its start over 2 s",
            },
            MetricTarget {
                metric: "sinker_gap_spacings",
                bound: 0.5,
                statement: "a box of 2ρ0 sinks and rests on the floor (within half a spacing)",
            },
        ]
    }

    fn plan(&self, mode: Mode) -> Plan {
        match mode {
            Mode::Quick => Plan { resolutions: &[10, 15, 20], cfls: &[0.4] },
            Mode::Full => Plan { resolutions: &[20, 30, 40], cfls: &[0.4] },
        }
    }

    fn length(&self, base: &Scene) -> f64 {
        base.fluid.blocks[0].shape.bounding_box().1.y - base.domain.min.y
    }

    fn measure(&self, run: &mut Run) -> Result<Measurement> {
        let scene = run.scene().clone();
        let (raft, ball, sinker) =
            (body_index(&scene, "raft")?, body_index(&scene, "ball")?, body_index(&scene, "sinker")?);
        let (raft_half, sinker_half) = (box_half_size(&scene, raft)?, box_half_size(&scene, sinker)?);
        let samples = sample(run, &scene, [raft, ball, sinker], raft_half)?;
        let spacing = scene.fluid.spacing;
        let settled = |t: f64| t > scene.end_time - SETTLED + 1e-9;
        let last_stretch =
            |series: &[(f64, f64)]| -> Vec<f64> { series.iter().filter(|p| settled(p.0)).map(|p| p.1).collect() };
        let mean = |values: &[f64]| values.iter().sum::<f64>() / values.len().max(1) as f64;
        let fractions = last_stretch(&samples.submerged);
        let fraction = mean(&fractions);
        let swing = fractions.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - fractions.iter().copied().fold(f64::INFINITY, f64::min);
        let rest: Vec<DVec3> = samples.sinker.iter().filter(|p| settled(p.0)).map(|p| p.1).collect();
        let wander = rest.iter().map(|c| c.distance(rest[0])).fold(0.0, f64::max);
        let gap = lowest_corner(&samples.last[sinker], sinker_half) - scene.domain.min.y;
        let drift = samples.drift.iter().filter(|p| p.0 <= NEUTRAL_SPAN + 1e-9).map(|p| p.1).fold(0.0, f64::max);
        let error = (fraction - 0.5).abs() / 0.5;
        let compression = mean(&last_stretch(&samples.compression));
        Ok(Measurement {
            error,
            metrics: vec![
                metric("raft_submerged", fraction),
                metric("raft_error", error),
                metric("raft_swing_mm", 1e3 * swing * 2.0 * raft_half.y),
                metric("water_compression", compression),
                metric("ball_drift_spacings", drift),
                metric("ball_end_drift_mm", 1e3 * samples.drift.last().map_or(0.0, |p| p.1) * spacing),
                metric("sinker_gap_spacings", gap / spacing),
                metric("sinker_wander_mm", 1e3 * wander),
            ],
            curves: vec![
                Curve { name: "ball_drift".into(), points: samples.drift },
                Curve { name: "raft_submerged".into(), points: samples.submerged },
            ],
        })
    }

    fn plots(&self, finest: &[&RunRecord], dir: &Path) -> Result<Vec<PathBuf>> {
        let drift = Chart {
            title: "Sphere of water's density at mid-depth: distance from its start (finest runs)".into(),
            x: linear("t (s)"),
            y: linear("distance (spacings)"),
            series: super::finest_curves(finest, "ball_drift", Marker::LineAndPoints),
        };
        let raft = Chart {
            title: "Raft of half water's density: submerged fraction of its height (finest runs)".into(),
            x: linear("t (s)"),
            y: linear("submerged fraction"),
            series: super::finest_curves(finest, "raft_submerged", Marker::LineAndPoints),
        };
        Ok(vec![draw(&drift, dir, "bodies_ball_drift.png")?, draw(&raft, dir, "bodies_raft_submerged.png")?])
    }
}

/// Runs to the end, sampling every `SAMPLE` seconds.
fn sample(run: &mut Run, scene: &Scene, [raft, ball, sinker]: [usize; 3], raft_half: DVec3) -> Result<Samples> {
    let spacing = scene.fluid.spacing;
    let size = scene.domain.size();
    let (tank_area, raft_area) = (size.x * size.z, 4.0 * raft_half.x * raft_half.z);
    // Under the surface: the water (its lattice's volume at rest density, less what it is
    // compressed by, each sample's) and every body but the raft, whole (`under`).
    let rest_water = run.world.particle_count() as f64 * spacing.powi(3);
    let under: f64 = [ball, sinker].iter().filter_map(|&k| scene.solids[k].shape.volume()).sum::<f64>();
    let start = run.world.read_bodies()[ball].position;
    let mut samples = Samples {
        drift: vec![(0.0, 0.0)],
        submerged: Vec::new(),
        compression: Vec::new(),
        sinker: Vec::new(),
        last: Vec::new(),
    };
    let count = (scene.end_time / SAMPLE).round().max(1.0) as usize;
    for k in 1..=count {
        let t = scene.end_time * k as f64 / count as f64;
        run.advance_to(t)?;
        let bodies = run.world.read_bodies();
        samples.drift.push((t, (bodies[ball].position - start).length() / spacing));
        // The raft level, partly under: the surface H fills the tank with the water and the
        // bodies under it, and the raft's (H − bottom) raft_area below it.
        let bottom = bodies[raft].position.y - raft_half.y;
        let level = |water: f64| (water + under - raft_area * bottom) / (tank_area - raft_area);
        let particles = run.snapshot();
        let shrink = water_compression(
            particles.position.iter().zip(&particles.density).map(|(x, &rho)| (x.y, rho)),
            scene.fluid.rest_density,
            spacing.powi(3),
            level(rest_water),
            scene.smoothing_length(),
        );
        let surface = level(rest_water - shrink);
        samples.compression.push((t, shrink / rest_water));
        samples.submerged.push((t, ((surface - bottom) / (2.0 * raft_half.y)).clamp(0.0, 1.0)));
        samples.sinker.push((t, bodies[sinker].position));
        samples.last = bodies;
    }
    Ok(samples)
}
