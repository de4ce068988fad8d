//! Scripted (kinematic) solids (`[solids.motion]`, src/boundary/solids/motion.rs): every solver's
//! GPU step with moving solids against the f64 reference; plane Couette flow, the known answer
//! for a wall that gives the fluid its velocity (and none without no-slip); a fast paddle that
//! sweeps through the fluid leaves no particle inside it and sets the time step; the picture
//! draws a solid where its script has it.

mod common;

use common::incompressible::{falling_block, to_dvec3, vector_error};
use common::{gpu, load_scene, solid_share};
use glam::DVec3;
use tamshy::reference::{ReferenceParams, ReferenceState};
use tamshy::render::{camera_for, render_frame, ColourMode, FluidView, OffscreenTarget, SceneRenderer};
use tamshy::scene::text::{entry, table};
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::World;

/// A sphere that oscillates and spins about an off-centre pivot, and a flap that slides and
/// turns by keyframes, both inside the falling block.
fn with_scripted_solids(text: SceneText) -> SceneText {
    let keyframes = toml::Value::Array(vec![
        table(vec![entry("time", 0.0)]),
        table(vec![entry("time", 0.012), entry("offset", [0.0, -0.02, 0.0]), entry("angle", 20.0)]),
        table(vec![entry("time", 0.03), entry("offset", [0.01, 0.0, 0.0]), entry("angle", -10.0)]),
    ]);
    text.add_solid(vec![
        entry("name", "ball"),
        entry("shape", "sphere"),
        entry("position", [0.3, 0.25, 0.3]),
        entry("radius", 0.08),
        entry(
            "motion",
            table(vec![
                entry("amplitude", [0.05, 0.02, 0.0]),
                entry("period", 0.2),
                entry("phase", 30.0),
                entry("angular_velocity", [0.0, 200.0, 0.0]),
                entry("pivot", [0.02, 0.0, 0.0]),
            ]),
        ),
    ])
    .add_solid(vec![
        entry("name", "flap"),
        entry("shape", "box"),
        entry("position", [0.45, 0.35, 0.3]),
        entry("size", [0.04, 0.2, 0.3]),
        entry(
            "motion",
            table(vec![
                entry("velocity", [-0.5, 0.0, 0.0]),
                entry("axis", [0.0, 0.0, 1.0]),
                entry("keyframes", keyframes),
            ]),
        ),
    ])
}

/// Steps the GPU and the reference `steps` times from the spawn, asserting the same particles;
/// and that the motion mattered: the same solids held still end far further from the reference.
fn assert_matches_reference(scene: &Scene, steps: u32, position_bound: f64, velocity_bound: f64) {
    let mut world = World::new(gpu(), scene).unwrap_or_else(|e| panic!("{e}"));
    world.clear_target_time();
    let initial = scene.spawn();
    let twin = |scene: &Scene| ReferenceParams::from_scene(scene, scene.smoothing_length(), scene.particle_mass());
    let params = twin(scene);
    let mut still_scene = scene.clone();
    still_scene.solids.iter_mut().for_each(|s| s.motion = Default::default());
    let still = twin(&still_scene);
    let mut reference = ReferenceState::new(initial.positions, initial.velocities);
    let mut held = reference.clone();
    let name = scene.solver.method.name();
    for step in 1..=steps {
        world.step(1);
        reference.step(&params);
        held.step(&still);
        let particles = world.read_particles();
        let positions = vector_error(&particles.id, &to_dvec3(&particles.position), &reference.positions);
        let velocities = vector_error(&particles.id, &to_dvec3(&particles.velocity), &reference.velocities);
        assert!(positions < position_bound, "{name}: step {step}: positions off by {positions:e}");
        assert!(velocities < velocity_bound, "{name}: step {step}: velocities off by {velocities:e}");
    }
    let ids: Vec<u32> = (0..reference.positions.len() as u32).collect();
    let motion = vector_error(&ids, &held.velocities, &reference.velocities);
    assert!(motion > 100.0 * velocity_bound, "{name}: held still, the solids change the velocities by only {motion:e}");
}

#[test]
fn every_solver_with_moving_solids_matches_the_reference() {
    let scene = |text: SceneText| with_scripted_solids(text).scene().unwrap_or_else(|e| panic!("{e}"));
    assert_matches_reference(&scene(falling_block("dfsph")), 6, 1e-5, 1e-4);
    // PBF turns the projection's displacements into velocity over dt: a particle the prediction
    // took into a moving solid lands on its surface to f32 rounding of the pose, which dt
    // magnifies (its iterations and errors match the reference's to 1e-8; a static solid leaves
    // 3e-5 on the same block, tests/pbf.rs).
    assert_matches_reference(&scene(falling_block("pbf")), 6, 2e-5, 1e-3);
    let wcsph = falling_block("wcsph").set("solver.sound_speed", 20.0).set("time.dt", 5e-4);
    assert_matches_reference(&scene(wcsph), 12, 1e-5, 1e-4);
}

/// Plane Couette flow: fluid between the domain's no-slip floor and a plane lid 0.1 m above it
/// that slides at U along the periodic x axis. After t = 0.6 s (6 viscous times H²/ν/π², the
/// start-up transient down to 0.3 % of U) each layer moves at U y / H.
fn couette(no_slip: bool) -> (Scene, World) {
    let scene = SceneText::new()
        .set("end_time", 0.6)
        .set("domain.max", [0.1, 0.14, 0.06])
        .set("domain.periodic", ["x", "z"])
        .set("domain.no_slip", no_slip)
        .set("fluid.spacing", 0.01)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [0.1, 0.1, 0.06])
        .set("forces.gravity", [0.0, 0.0, 0.0])
        .set("solver.sound_speed", 2.0)
        .set("viscosity.kinematic", 1e-2)
        .add_solid(vec![
            entry("name", "lid"),
            entry("shape", "plane"),
            entry("position", [0.05, 0.1, 0.03]),
            entry("normal", [0.0, -1.0, 0.0]),
            entry("motion", table(vec![entry("velocity", [0.02, 0.0, 0.0])])),
        ])
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    world.advance_to(scene.end_time);
    (scene, world)
}

#[test]
fn a_sliding_lid_drives_plane_couette_flow() {
    const U: f64 = 0.02;
    let (scene, world) = couette(true);
    assert!((world.read_state().time as f64 - 0.6).abs() < 1e-4);
    let particles = world.read_particles();
    let layers = 10;
    let mut sums = vec![(0.0, 0.0, 0usize); layers];
    for (x, v) in particles.position.iter().zip(&particles.velocity) {
        let layer = ((x[1] as f64 / 0.01) as usize).min(layers - 1);
        sums[layer].0 += x[1] as f64;
        sums[layer].1 += v[0] as f64;
        sums[layer].2 += 1;
    }
    let worst = sums
        .iter()
        .map(|&(y, u, n)| {
            let (y, u) = (y / n as f64, u / n as f64);
            (u - U * y / 0.1).abs() / U
        })
        .fold(0.0, f64::max);
    eprintln!("Couette, {} particles: largest layer error {:.2} % of U", scene.particle_count(), 100.0 * worst);
    assert!(worst < 0.01, "a layer is {:.1} % of U off U y / H", 100.0 * worst);
    // Free slip: the lid slides past without taking the fluid along.
    let (_, slipping) = couette(false);
    let fastest = slipping.read_particles().velocity.iter().map(|v| (v[0] as f64).abs()).fold(0.0, f64::max);
    assert!(fastest < 1e-3 * U, "free slip, yet the fluid moves at {fastest:e} m/s along the lid");
}

/// A box paddle sweeps through the fluid at 3 m/s, much faster than anything else in the scene:
/// the time step follows its speed, and after every frame no particle is inside it.
#[test]
fn a_fast_paddle_keeps_the_fluid_out_and_sets_the_time_step() {
    let scene = falling_block("dfsph")
        .set("time.mode", "adaptive")
        .set("time.dt_max", 0.02)
        .set("time.frame_interval", 0.01)
        .remove("time.dt")
        .add_solid(vec![
            entry("name", "paddle"),
            entry("shape", "box"),
            entry("position", [0.05, 0.25, 0.3]),
            entry("size", [0.03, 0.3, 0.3]),
            entry("motion", table(vec![entry("velocity", [3.0, 0.0, 0.0])])),
        ])
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let bound = scene.time.cfl * scene.smoothing_length() / 3.0;
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let tolerance = 1e-6 * scene.smoothing_length();
    for frame in 1..=15 {
        let time = 0.01 * frame as f64;
        world.advance_to(time);
        let state = world.read_state();
        let dt = state.last_step_dt as f64;
        assert!(dt <= bound * (1.0 + 1e-6), "dt {dt} above the paddle's CFL bound {bound}");
        let paddle = scene.solids[0].at(state.time as f64);
        let particles = world.read_particles();
        let inside =
            to_dvec3(&particles.position).into_iter().filter(|x| paddle.surface(*x).distance < -tolerance).count();
        assert_eq!(inside, 0, "t = {time}: {inside} particles inside the paddle at {}", paddle.position);
    }
    let moved = world.read_particles().velocity.iter().filter(|v| v[0] > 1.0).count();
    assert!(moved > 50, "the paddle pushed only {moved} particles ahead of it");
}

/// The piston of the piston channel is drawn where its keyframes have it: 0.4 m further along
/// at 1.5 s than at the start.
#[test]
fn the_picture_shows_a_solid_where_its_script_has_it() {
    let scene = load_scene("piston_channel.toml").with_particle_count(800).unwrap_or_else(|e| panic!("{e}"));
    let camera = camera_for(&scene, None, None);
    let size = (256, 144);
    let ctx = gpu();
    let target = OffscreenTarget::new(&ctx.device, size.0, size.1);
    let mut world = World::new(ctx, &scene).unwrap_or_else(|e| panic!("{e}"));
    let mut columns = Vec::new();
    for time in [0.0, 1.5] {
        if time > 0.0 {
            world.advance_to(time);
        }
        let mut renderer = SceneRenderer::with_view(&ctx.device, OffscreenTarget::FORMAT, &world, FluidView::Sprites);
        let frame = render_frame(&ctx.device, &ctx.queue, &world, &mut renderer, &target, &camera, ColourMode::Speed);
        assert!(solid_share(&frame) > 0.005, "t = {time}: the solids are drawn");
        // The mean column of the solids' grey in the left half (the piston's side; the weir is
        // right of the middle).
        let grey: Vec<f64> = (0..frame.len() / 4)
            .filter(|&p| (p % size.0 as usize) < size.0 as usize / 2 && solid_share(&frame[4 * p..4 * p + 4]) > 0.0)
            .map(|p| (p % size.0 as usize) as f64)
            .collect();
        columns.push(grey.iter().sum::<f64>() / grey.len() as f64);
    }
    let moved = scene.solids[0].at(1.5).position - scene.solids[0].at(0.0).position;
    assert!((moved - DVec3::new(0.4, 0.0, 0.0)).length() < 1e-12, "{moved}");
    assert!(columns[1] > columns[0] + 10.0, "the piston's pixels moved from column {} to {}", columns[0], columns[1]);
}
