//! Dynamic rigid bodies (`[solids.body]`, src/boundary/solids/body.rs): the bodies pass against
//! its f64 twin, and against known answers: Archimedes (a sphere of half water's density floats
//! half submerged), a heavy box that sinks comes to rest on the floor, and the momentum of fluid
//! plus body in a closed periodic box.

mod common;

use common::gpu;
use common::incompressible::to_dvec3;
use glam::DVec3;
use tamshy::boundary::solids::body;
use tamshy::scene::text::{entry, table};
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::World;

const SIDE: f64 = 0.25;
const DEPTH: f64 = 0.125;
const SPACING: f64 = 0.0125;

/// A closed tank 0.25 m square with water 0.125 m deep at spacing 0.0125 (4 000 particles),
/// solved by DFSPH, with a body of `density` whose `shape` entries are given, settled by a
/// damping field on the fluid.
fn tank_with(shape: Vec<(&'static str, toml::Value)>, density: f64) -> Scene {
    let mut solid = shape;
    solid.push(entry("body", table(vec![entry("density", density)])));
    SceneText::new()
        .set("end_time", 1.5)
        .set("domain.max", [SIDE, 0.3, SIDE])
        .set("fluid.spacing", SPACING)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [SIDE, DEPTH, SIDE])
        .set("solver.method", "dfsph")
        .remove("solver.sound_speed")
        .set("solver.tolerance", 0.005)
        .set("viscosity.kinematic", 1e-4)
        .set("time.dt_max", 4e-3)
        .add_field(vec![entry("kind", "damping"), entry("rate", 6.0)])
        .add_solid(solid)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The fraction of a sphere of radius r at height y below a surface at height `surface`.
fn sphere_fraction_below(y: f64, r: f64, surface: f64) -> f64 {
    let depth = (surface - (y - r)).clamp(0.0, 2.0 * r);
    depth * depth * (3.0 * r - depth) / (4.0 * r * r * r)
}

/// It bobs with a period of about 0.45 s, the oscillation halving each period (measured: 11 mm
/// from crest to trough from 1 s to 1.5 s); its equilibrium is the mean over that last half second.
#[test]
fn a_sphere_of_half_waters_density_floats_half_submerged() {
    let r = 0.05;
    let scene = tank_with(
        vec![entry("shape", "sphere"), entry("position", [0.125, DEPTH + r + 0.005, 0.125]), entry("radius", r)],
        500.0,
    );
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let started = std::time::Instant::now();
    world.advance_to(1.0);
    let heights: Vec<f64> = (1..=10)
        .map(|k| {
            world.advance_to(1.0 + 0.05 * k as f64);
            world.read_bodies()[0].position.y
        })
        .collect();
    let mean = heights.iter().sum::<f64>() / heights.len() as f64;
    let swing =
        heights.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b)) - heights.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    // The water's surface: its volume (the lattice's, at rest density) plus what the sphere displaces.
    let area = SIDE * SIDE;
    let water = world.particle_count() as f64 * SPACING.powi(3);
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let mut fraction = 0.5;
    for _ in 0..50 {
        fraction = sphere_fraction_below(mean, r, (water + fraction * sphere) / area);
    }
    eprintln!(
        "floating sphere, {} particles, {:.1} s wall: centre at {mean:.4} m on average from 1 s to 1.5 s \
         ({:.1} mm crest to trough), {:.1} % submerged",
        world.particle_count(),
        started.elapsed().as_secs_f64(),
        1e3 * swing,
        100.0 * fraction,
    );
    assert!((fraction - 0.5).abs() < 0.05 * 0.5, "{:.1} % of the sphere is under water", 100.0 * fraction);
    assert!(swing < 0.3 * r, "still bobbing {swing} m from crest to trough");
}

/// The fluid under a body resting on the floor is a film thinner than a spacing, whose pressure
/// the solver resolves poorly: the loads on the box jump by several times its weight from step
/// to step (measured: -6 to +14 N on 2.8 N). The contacts hold it on the floor through that, so
/// what is asserted is where it rests, not how still it sits.
#[test]
fn a_heavy_box_sinks_and_rests_on_the_floor() {
    let scene = tank_with(
        vec![
            entry("shape", "box"),
            entry("position", [0.125, 0.17, 0.125]),
            entry("size", [0.06, 0.04, 0.06]),
            entry("rotation", [0.0, 0.0, 15.0]),
        ],
        2000.0,
    );
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let corners: Vec<DVec3> = (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 2.0 - DVec3::ONE)
        .map(|c| c * DVec3::new(0.03, 0.02, 0.03))
        .collect();
    let mut centres = Vec::new();
    for frame in 0..=10 {
        let time = 1.0 + 0.05 * frame as f64;
        world.advance_to(time);
        let solid = &world.solids_now(time)[0];
        let lowest = corners.iter().map(|c| (solid.rotation * *c + solid.position).y).fold(f64::INFINITY, f64::min);
        assert!(lowest > -1e-4 && lowest < 0.002, "t = {time}: its lowest corner is {lowest} m off the floor");
        let particles = world.read_particles();
        let inside = to_dvec3(&particles.position).iter().filter(|x| solid.surface(**x).distance < -1e-6).count();
        assert_eq!(inside, 0, "t = {time}: {inside} particles inside the box");
        centres.push(solid.position);
    }
    let wander = centres.iter().map(|c| c.distance(centres[0])).fold(0.0, f64::max);
    eprintln!("sunk box: rests on the floor from 1 s to 1.5 s, its centre within {wander:.5} m");
    assert!(wander < SPACING, "its centre wandered {wander} m over the last half second");
}

/// A sphere of water's density at mid-depth: the fluid's load on it answers its motion of the
/// step before, and the fluid it moves outweighs it. Without the coupling's relaxation the load
/// changed by up to 6.1 N from step to step over these 16 steps (from -1.9 to +4.2 N and back,
/// on a weight of 1.1 N; DFSPH, dt 4 ms); with it, the steps' loads stay near the weight (measured from 0.3 s: 0.66 to
/// 1.53 N, the largest jump 0.87 N: the solve's noise at its tolerance).
#[test]
fn a_neutral_sphere_feels_no_step_to_step_flip_in_its_load() {
    let r = 0.03;
    let scene = tank_with(
        vec![entry("shape", "sphere"), entry("position", [0.125, 0.5 * DEPTH, 0.125]), entry("radius", r)],
        1000.0,
    );
    let weight = 1000.0 * 9.81 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    world.advance_to(0.3);
    world.clear_target_time();
    let loads: Vec<f64> = (0..16)
        .map(|_| {
            world.step(1);
            world.read_solid_loads()[0].force().y
        })
        .collect();
    let jump = loads.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    eprintln!("neutral sphere: loads {loads:.2?} N on a weight of {weight:.2} N, largest jump {jump:.2} N");
    assert!(jump < 1.5 * weight, "the load jumps {jump} N from one step to the next");
    assert!(loads.iter().all(|f| *f > 0.0 && *f < 2.0 * weight), "loads {loads:?} on a weight of {weight}");
}

/// One step's body update against `body::integrate` from the loads the step summed.
#[test]
fn the_bodies_pass_integrates_as_its_f64_twin() {
    let scene = tank_with(
        vec![entry("shape", "box"), entry("position", [0.125, 0.1, 0.125]), entry("size", [0.08, 0.05, 0.06])],
        700.0,
    );
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    world.clear_target_time();
    world.step(20);
    let before = world.read_bodies()[0];
    world.step(1);
    let after = world.read_bodies()[0];
    let loads = world.read_solid_loads()[0];
    let dt = world.read_state().last_step_dt as f64;
    let body = scene.solids[0].body.unwrap();
    let beta =
        body::added_mass_ratio(&scene.solids[0].shape, &body, scene.fluid.rest_density, scene.smoothing_length());
    assert!(before.acceleration.length() > 0.0, "the relaxation has a last step to carry");
    let expected = body::integrate(&before, &body, beta, loads.force(), loads.torque, scene.forces.gravity, dt);
    assert!(loads.force().length() > 1.0, "the fluid holds it up: {}", loads.force());
    let scale = before.velocity.length().max(dt * 9.81);
    assert!(
        (after.velocity - expected.velocity).length() < 1e-3 * scale,
        "{} against {}",
        after.velocity,
        expected.velocity
    );
    assert!((after.position - expected.position).length() < 1e-6, "{} against {}", after.position, expected.position);
    let w_scale = before.angular_velocity.length().max(1e-3);
    assert!(
        (after.angular_velocity - expected.angular_velocity).length() < 1e-3 * w_scale,
        "{} against {}",
        after.angular_velocity,
        expected.angular_velocity
    );
}

/// A sphere moving through fluid at rest in a box periodic along every axis, without gravity:
/// the fluid's and the sphere's momentum together stays what it was.
#[test]
fn fluid_and_body_momentum_is_conserved() {
    let scene = SceneText::new()
        .set("domain.max", [0.3, 0.3, 0.3])
        .set("domain.periodic", ["x", "y", "z"])
        .set("fluid.spacing", 0.015)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [0.3, 0.3, 0.3])
        .set("forces.gravity", [0.0, 0.0, 0.0])
        .set("solver.sound_speed", 5.0)
        .set("viscosity.kinematic", 1e-3)
        .set("viscosity.artificial", 0.0)
        .add_solid(vec![
            entry("shape", "sphere"),
            entry("position", [0.15, 0.15, 0.15]),
            entry("radius", 0.04),
            entry("body", table(vec![entry("density", 1500.0), entry("velocity", [0.2, 0.05, 0.0])])),
        ])
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let mass = scene.particle_mass();
    let body = scene.solids[0].body.unwrap();
    // The sphere's momentum in the coupling, with the relaxation's velocity in transit.
    let momentum = |world: &World| {
        let fluid: DVec3 = to_dvec3(&world.read_particles().velocity).iter().map(|v| *v * mass).sum();
        (fluid, world.read_bodies()[0].momentum(body.mass))
    };
    let (_, start) = momentum(&world);
    world.advance_to(0.2);
    let (fluid, sphere) = momentum(&world);
    let total = fluid + sphere;
    eprintln!("momentum: start {start}, fluid {fluid}, sphere {sphere}, total {total}");
    assert!((start - sphere).length() > 0.05 * start.length(), "the fluid took up some of the sphere's momentum");
    assert!((total - start).length() < 1e-3 * start.length(), "total {total} against {start}");
}

/// A scripted cursor pressed on the floating sphere grabs it (it does not stir) and, dragged up
/// the screen, lifts it out of the water; released, the sphere falls back.
#[test]
fn a_scripted_cursor_grabs_a_body_and_lifts_it() {
    use tamshy::interaction::{ScriptedStir, StirScript, StirSettings};
    use tamshy::render::{camera_for, ColourMode, FrameHook, FrameTime, FrameView};
    let r = 0.05;
    let scene = tank_with(
        vec![entry("shape", "sphere"), entry("position", [0.125, DEPTH + r + 0.005, 0.125]), entry("radius", r)],
        500.0,
    );
    let camera = camera_for(&scene, None, None);
    let viewport = glam::Vec2::new(640.0, 360.0);
    let pixel = |x: DVec3| {
        let clip = camera.view_projection(viewport.x / viewport.y) * x.as_vec3().extend(1.0);
        let ndc = clip.truncate() / clip.w;
        [(ndc.x + 1.0) * 0.5 * viewport.x, (1.0 - ndc.y) * 0.5 * viewport.y]
    };
    // Pressed on the sphere's top at 0.4 s, dragged to a point 0.1 m higher by 0.8 s, let go at 1.0 s.
    let top = DVec3::new(0.125, DEPTH + r, 0.125);
    let (start, end) = (pixel(top), pixel(top + DVec3::new(0.0, 0.1, 0.0)));
    let script = StirScript::parse(
        &format!(
            "viewport = [640, 360]\n[[key]]\ntime = 0.4\ncursor = [{}, {}]\npressed = true\n\
             [[key]]\ntime = 0.8\ncursor = [{}, {}]\npressed = true\n[[key]]\ntime = 1.0\ncursor = [{}, {}]\npressed = false\n",
            start[0], start[1], end[0], end[1], end[0], end[1]
        ),
        "grab.toml",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let mut hook = ScriptedStir::new(script, StirSettings::for_scene(&scene), viewport);
    let mut view = FrameView { camera, mode: ColourMode::Speed };
    world.advance_to(0.4);
    let resting = world.read_bodies()[0].position.y;
    hook.before_frame(&mut world, &mut view, FrameTime { index: 1, time: 0.95 }).unwrap();
    assert_eq!(hook.grabbed(), Some(0), "the press on the sphere grabbed it");
    assert!(!world.is_stirring(), "a grab does not stir");
    let held = world.read_bodies()[0].position.y;
    eprintln!("grabbed sphere: centre at {resting:.4} m before, {held:.4} m held up");
    assert!(held > resting + 0.06, "held at {held} m, from {resting} m");
    hook.before_frame(&mut world, &mut view, FrameTime { index: 2, time: 1.4 }).unwrap();
    assert_eq!(hook.grabbed(), None, "let go");
    let dropped = world.read_bodies()[0].position.y;
    assert!(dropped < held - 0.03, "released at {held} m, it is at {dropped} m");
}
