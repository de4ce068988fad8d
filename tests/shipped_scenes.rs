//! The shipped scenes do what their header comments say, run as `tamshy run` runs them (frame by
//! frame to `end_time`). The hydrostatic tank (assets/scenes/hydrostatic.toml): from 1 s on, every
//! frame's max speed and kinetic energy stay below the stated bounds, and at `end_time` the pressure
//! away from the walls is p = ρ0 g (H − y) within the stated bounds, over the interior and over its
//! lowest layer. The figures the header quotes are printed (`--nocapture`), the wall layer's
//! known over-pressure included. The window's dam break (assets/scenes/dam_break_pbf.toml) is the
//! dam break solved by PBF, and runs its collapse at the window's count.

mod common;

use std::time::Instant;
use tamshy::scene::{Scene, Shape};
use tamshy::sim::World;

// The bounds assets/scenes/hydrostatic.toml's header states (measured on lavapipe in brackets).
/// From this time on (s) the tank counts as settled.
const SETTLED_FROM: f64 = 1.0;
/// Largest max speed of any frame from `SETTLED_FROM` on (m/s) [0.029].
const MAX_SPEED: f64 = 0.05;
/// Largest kinetic energy of any frame from `SETTLED_FROM` on (J) [3.3e-5].
const MAX_KINETIC_ENERGY: f64 = 2e-3;
/// Relative L2 error of the interior pressure at `end_time` [0.018].
const INTERIOR_PRESSURE_L2: f64 = 0.10;
/// Relative error of the lowest interior layer's mean pressure at `end_time` [-0.007].
const BOTTOM_LAYER_PRESSURE: f64 = 0.05;
/// Relative error of the mean pressure of the layer touching the floor at `end_time` [-0.005].
const FLOOR_LAYER_PRESSURE: f64 = 0.05;

/// The free surface H: the top of the tank's one block of water, spawned at rest up to it.
fn surface(scene: &Scene) -> f64 {
    assert_eq!(scene.fluid.blocks.len(), 1, "the tank has one block of water");
    match scene.fluid.blocks[0].shape {
        Shape::Box { max, .. } => max.y,
        Shape::Sphere { .. } => panic!("the tank's water is a box"),
    }
}

/// Distance from `x` to the nearest wall face of the box, along the axes `axes`.
fn wall_distance(scene: &Scene, x: [f32; 4], axes: &[usize]) -> f64 {
    let d = &scene.domain;
    axes.iter()
        .filter(|&&k| !d.periodic[k])
        .map(|&k| (x[k] as f64 - d.min[k]).min(d.max[k] - x[k] as f64))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_hydrostatic_tank_settles_and_its_pressure_is_hydrostatic_away_from_the_walls() {
    let scene = common::load_scene("hydrostatic.toml");
    let start = Instant::now();
    let mut world = World::new(common::gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let interval = scene.time.frame_interval;
    let frames = (scene.end_time / interval).ceil() as u32;
    let (mut speed, mut kinetic) = (0.0f64, 0.0f64);
    for frame in 1..=frames {
        let time = (frame as f64 * interval).min(scene.end_time);
        world.advance_to(time);
        let stats = world.statistics();
        assert_eq!(stats.fault, None, "t = {time:.3} s: the run stopped");
        assert_eq!((stats.nonfinite, stats.outside), (0, 0), "t = {time:.3} s: particles lost");
        if time >= SETTLED_FROM - 1e-9 {
            speed = speed.max(stats.max_speed);
            kinetic = kinetic.max(stats.kinetic_energy);
        }
    }
    let snapshot = world.read_particles();
    let seconds = start.elapsed().as_secs_f64();
    assert!((snapshot.time - scene.end_time).abs() < 1e-5, "ran to t = {}", snapshot.time);

    let (rho0, g, h, s) =
        (scene.fluid.rest_density, -scene.forces.gravity.y, scene.smoothing_length(), scene.fluid.spacing);
    let top = surface(&scene);
    let hydrostatic = |y: f64| rho0 * g * (top - y);
    let y = |i: usize| snapshot.position[i][1] as f64;
    let p = |i: usize| snapshot.pressure[i] as f64;
    let all: Vec<usize> = (0..snapshot.position.len()).collect();
    // At least h from every wall and from the surface: beyond the reach of the walls' bias and of
    // the kernel's truncation at the free surface.
    let interior: Vec<usize> = all
        .iter()
        .copied()
        .filter(|&i| wall_distance(&scene, snapshot.position[i], &[0, 1, 2]) >= h && top - y(i) >= h)
        .collect();
    let error: f64 = interior.iter().map(|&i| (p(i) - hydrostatic(y(i))).powi(2)).sum();
    let norm: f64 = interior.iter().map(|&i| hydrostatic(y(i)).powi(2)).sum();
    let interior_l2 = (error / norm).sqrt();
    // Mean pressure over a layer against the hydrostatic pressure at its mean height.
    let layer = |members: &[usize]| -> f64 {
        let n = members.len() as f64;
        let mean_p = members.iter().map(|&i| p(i)).sum::<f64>() / n;
        mean_p / hydrostatic(members.iter().map(|&i| y(i)).sum::<f64>() / n) - 1.0
    };
    let bottom: Vec<usize> = interior.iter().copied().filter(|&i| y(i) < h + s).collect();
    let bottom_error = layer(&bottom);
    // The layer touching the floor, away from the side walls: what a pressure gauge on the floor
    // would read.
    let floor: Vec<usize> = all
        .iter()
        .copied()
        .filter(|&i| y(i) < s && wall_distance(&scene, snapshot.position[i], &[0, 2]) >= h)
        .collect();
    let floor_error = layer(&floor);
    eprintln!(
        "{} particles, {frames} frames in {seconds:.1} s wall-clock: from t = {SETTLED_FROM} s max speed {speed:.4} m/s, \
         kinetic energy {kinetic:.2e} J; at t = {}: interior pressure L2 {:.1} % over {} particles, lowest \
         interior layer {:+.1} % over {}, the layer on the floor {:+.1} % over {}",
        snapshot.position.len(),
        scene.end_time,
        100.0 * interior_l2,
        interior.len(),
        100.0 * bottom_error,
        bottom.len(),
        100.0 * floor_error,
        floor.len(),
    );
    assert!(interior.len() > 500 && bottom.len() > 30, "too few particles measured");

    let mut misses = Vec::new();
    if speed >= MAX_SPEED {
        misses.push(format!("max speed {speed:.4} m/s from t = {SETTLED_FROM} s (bound {MAX_SPEED})"));
    }
    if kinetic >= MAX_KINETIC_ENERGY {
        misses.push(format!("kinetic energy {kinetic:.2e} J from t = {SETTLED_FROM} s (bound {MAX_KINETIC_ENERGY:e})"));
    }
    if interior_l2 >= INTERIOR_PRESSURE_L2 {
        misses.push(format!("interior pressure L2 error {interior_l2:.3} (bound {INTERIOR_PRESSURE_L2})"));
    }
    if floor_error.abs() >= FLOOR_LAYER_PRESSURE {
        misses.push(format!("the floor layer's pressure off by {floor_error:+.3} (bound {FLOOR_LAYER_PRESSURE})"));
    }
    if bottom_error.abs() >= BOTTOM_LAYER_PRESSURE {
        misses.push(format!(
            "lowest interior layer's pressure off by {bottom_error:+.3} (bound {BOTTOM_LAYER_PRESSURE})"
        ));
    }
    assert!(misses.is_empty(), "the hydrostatic tank misses what its header says: {}", misses.join("; "));
}

/// The window's dam break (assets/scenes/dam_break_pbf.toml) is the default dam break, but for its
/// solver and its longer steps, and it runs the collapse stably at 2 000 particles (where, at the
/// default density limit, its energy had tripled by t = 0.3 s): no fault, nothing lost, the
/// energy never more than 5 % above its start, the front at the far wall by 0.6 s, its steps
/// several times WCSPH's.
#[test]
fn the_windows_dam_break_is_the_dam_break_solved_by_pbf() {
    let (pbf, wcsph) = (common::load_scene("dam_break_pbf.toml"), common::load_scene("dam_break.toml"));
    assert_eq!((&pbf.domain, &pbf.fluid, &pbf.forces), (&wcsph.domain, &wcsph.fluid, &wcsph.forces));
    assert!(matches!(pbf.solver.method, tamshy::scene::SolverMethod::Pbf(_)), "{:?}", pbf.solver.method);
    let scene = pbf.with_particle_count(2000).unwrap();
    let mut world = World::new(common::gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let energy = |stats: &tamshy::sim::stats::FrameStats| stats.kinetic_energy + stats.potential_energy;
    let start = energy(&world.statistics());
    let mut highest = start;
    // Frame by frame, as `tamshy run` and the window step it.
    let frames = (0.6 / scene.time.frame_interval).round() as u32;
    for frame in 1..=frames {
        let state = world.advance_to(frame as f64 * scene.time.frame_interval);
        assert!(world.fault_in(&state).is_none(), "{:?}", world.fault_in(&state));
        highest = highest.max(energy(&world.statistics()));
    }
    let stats = world.statistics();
    assert_eq!((stats.nonfinite, stats.outside), (0, 0));
    let front = world.read_particles().position.iter().map(|p| p[0] as f64).fold(0.0, f64::max);
    let mean_dt = stats.time / stats.steps as f64;
    eprintln!(
        "dam_break_pbf at {} particles: energy {start:.1} J at most {highest:.1} J, front {front:.3} m at 0.6 s, {} steps, mean dt {mean_dt:.2e} s",
        world.particle_count(),
        stats.steps
    );
    assert!(highest <= 1.05 * start, "the energy rose from {start} J to {highest} J");
    assert!(front > 1.0, "the front reached only x = {front} m");
    assert!(mean_dt > 3e-3, "steps of {mean_dt} s");
}
