//! Dynamic rigid bodies (`[solids.body]`, src/boundary/solids/body.rs): the bodies pass against
//! its f64 twin, and against known answers: Archimedes (a sphere of half water's density floats
//! half submerged), a heavy box that sinks comes to rest on the floor, and the momentum of fluid
//! plus body in a closed periodic box; and a mesh body against the shape it meshes.

mod common;

use common::gpu;
use common::incompressible::to_dvec3;
use glam::DVec3;
use tamshy::boundary::solids::{body, box_corners};
use tamshy::report::metrics::water_compression;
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
    tank_with_bodies(vec![(shape, density)])
}

/// The same tank with several bodies, each a shape and a density.
fn tank_with_bodies(bodies: Vec<(Vec<(&'static str, toml::Value)>, f64)>) -> Scene {
    tank_text(bodies).scene().unwrap_or_else(|e| panic!("{e}"))
}

/// The tank's scene text, to change before it is read.
fn tank_text(bodies: Vec<(Vec<(&'static str, toml::Value)>, f64)>) -> SceneText {
    let text = SceneText::new()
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
        .add_field(vec![entry("kind", "damping"), entry("rate", 6.0)]);
    bodies.into_iter().fold(text, |text, (mut solid, density)| {
        solid.push(entry("body", table(vec![entry("density", density)])));
        text.add_solid(solid)
    })
}

/// The fraction of a sphere of radius r at height y below a surface at height `surface`.
fn sphere_fraction_below(y: f64, r: f64, surface: f64) -> f64 {
    let depth = (surface - (y - r)).clamp(0.0, 2.0 * r);
    depth * depth * (3.0 * r - depth) / (4.0 * r * r * r)
}

/// Archimedes and the floor, in one tank: a sphere of half water's density dropped onto the
/// water floats half submerged, and a box of twice water's density dropped tilted beside it sinks
/// and rests on the floor.
///
/// The sphere bobs with a period of about 0.45 s, the oscillation halving each period; its
/// equilibrium is the mean over the last half second. The target is the equilibrium depth: its
/// draft (how deep its lowest point is under the surface) within 5 % of r, which is half its
/// volume under water; the surface is where the water's volume and the bodies' under it fill
/// the tank to, the water's volume its lattice's, N s^3, less what the solve leaves it compressed
/// by (measured 0.46 % at the tolerance of 0.5 %: 0.6 mm of surface). The sphere is 5 spacings
/// across its radius: at 4 (r = 0.05 m) it read 6.9 % deep, about 0.2 spacings, as a box raft of
/// 4 spacings' depth in this tank read 5.2 % (both against the lattice's volume, 21 December,
/// with the sphere's own wall table; 3.9 % with the tangent plane's, which lifted it 13 % too
/// much); at 5 spacings it floats 2.4 % deep (22 December; 3.6 % against the lattice's
/// volume). The fluid under the box resting on the floor is a film thinner than a spacing, whose
/// pressure the solver resolves poorly: the loads on the box jump by several times its weight
/// from step to step (measured: -6 to +14 N on 2.8 N). The contacts hold it on the floor through
/// that, so what is asserted is where it rests, not how still it sits.
#[test]
fn a_light_sphere_floats_half_submerged_and_a_heavy_box_sinks_to_the_floor() {
    let r = 0.0625;
    let sphere = vec![entry("shape", "sphere"), entry("position", [0.16, DEPTH + r + 0.005, 0.16]), entry("radius", r)];
    let half = DVec3::new(0.03, 0.02, 0.03);
    let heavy_box = vec![
        entry("shape", "box"),
        entry("position", [0.06, 0.17, 0.06]),
        entry("size", (2.0 * half).to_array()),
        entry("rotation", [0.0, 0.0, 15.0]),
    ];
    let scene = tank_with_bodies(vec![(sphere, 500.0), (heavy_box, 2000.0)]);
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let started = std::time::Instant::now();
    let corners = box_corners(half);
    let (mut heights, mut centres, mut compressions) = (Vec::new(), Vec::new(), Vec::new());
    for frame in 0..=10 {
        let time = 1.0 + 0.05 * frame as f64;
        world.advance_to(time);
        let solids = world.solids_now(time);
        heights.push(solids[0].position.y);
        let block = &solids[1];
        let lowest = corners.iter().map(|c| (block.rotation * *c + block.position).y).fold(f64::INFINITY, f64::min);
        assert!(lowest > -1e-4 && lowest < 0.002, "t = {time}: the box's lowest corner is {lowest} m off the floor");
        let particles = world.read_particles();
        let positions = to_dvec3(&particles.position);
        for solid in &solids {
            let inside = positions.iter().filter(|x| solid.surface(**x).distance < -1e-6).count();
            assert_eq!(inside, 0, "t = {time}: {inside} particles inside the {}", solid.name);
        }
        centres.push(block.position);
        if frame > 0 {
            let column = positions.iter().zip(&particles.density).map(|(x, &rho)| (x.y, rho as f64));
            // Under the still water's surface (the bodies raise it by less than h).
            compressions.push(water_compression(column, 1000.0, SPACING.powi(3), DEPTH, 2.0 * SPACING));
        }
    }
    let mean = heights[1..].iter().sum::<f64>() / (heights.len() - 1) as f64;
    let swing = heights[1..].iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
        - heights[1..].iter().fold(f64::INFINITY, |a, &b| a.min(b));
    // The water's surface: its volume (the lattice's at rest density, less what the solve leaves
    // it compressed by) plus what the bodies displace (the box all of its volume).
    let area = SIDE * SIDE;
    let lattice = world.particle_count() as f64 * SPACING.powi(3);
    let compression = compressions.iter().sum::<f64>() / compressions.len() as f64;
    let water = lattice - compression + 8.0 * half.element_product();
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let mut fraction = 0.5;
    for _ in 0..50 {
        fraction = sphere_fraction_below(mean, r, (water + fraction * sphere) / area);
    }
    let surface = (water + fraction * sphere) / area;
    let draft = surface - (mean - r);
    let wander = centres.iter().map(|c| c.distance(centres[0])).fold(0.0, f64::max);
    eprintln!(
        "floating sphere and sunk box, {} particles, {:.1} s wall: the sphere's centre at {mean:.4} m on average \
         from 1 s to 1.5 s ({:.1} mm crest to trough), its draft {:.2} mm against r = {:.0} mm ({:+.1} %), {:.1} % \
         of it submerged (the water {:.2} % compressed); the box on the floor, its centre within {wander:.5} m",
        world.particle_count(),
        started.elapsed().as_secs_f64(),
        1e3 * swing,
        1e3 * draft,
        1e3 * r,
        100.0 * (draft / r - 1.0),
        100.0 * fraction,
        100.0 * compression / lattice,
    );
    assert!((draft / r - 1.0).abs() < 0.05, "the sphere's draft is {draft} m against r = {r} m");
    assert!(swing < 0.3 * r, "still bobbing {swing} m from crest to trough");
    assert!(wander < SPACING, "the box's centre wandered {wander} m over the last half second");
}

/// A sphere of water's density at mid-depth (r = 1.2 h, 2.4 spacings) stays within one spacing
/// of its start over 2 s (measured: 0.85 spacings at 2 s). Seen as its tangent plane it rose 2.8
/// spacings, to the surface: at R = 1.2 h that plane counts a fifth more solid at the surface
/// than the ball has (src/boundary/solids/curved.rs). And the fluid's load on it answers its
/// motion of the step before, the fluid it moves outweighing it. Without the coupling's
/// relaxation the load changed by up to 6.1 N from step to step over these 16 steps (from -1.9
/// to +4.2 N and back, on a weight of 1.1 N; DFSPH, dt 4 ms); with it, the steps' loads stay near
/// the weight (measured from 0.3 s: 0.78 to 1.41 N, the largest jump 0.58 N: the solve's noise at
/// its tolerance).
#[test]
fn a_neutral_sphere_stays_where_it_is_and_its_load_does_not_flip() {
    let r = 0.03;
    let start = DVec3::new(0.125, 0.5 * DEPTH, 0.125);
    let sphere = vec![entry("shape", "sphere"), entry("position", start.to_array()), entry("radius", r)];
    let scene = tank_text(vec![(sphere, 1000.0)]).set("end_time", 2.0).scene().unwrap_or_else(|e| panic!("{e}"));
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
    let drifts: Vec<f64> = (2..=8)
        .map(|k| {
            let t = 0.25 * k as f64;
            world.advance_to(t);
            (world.solids_now(t)[0].position - start).length() / SPACING
        })
        .collect();
    eprintln!("neutral sphere: its distance from its start every 0.25 s from 0.5 s, in spacings: {drifts:.2?}");
    assert!(drifts.iter().all(|d| *d < 1.0), "the neutral sphere drifts {drifts:?} spacings");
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
    let step = body::BodyStep::whole(dt);
    let expected = body::integrate(&before, &body, beta, loads.force(), loads.torque, scene.forces.gravity, step);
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
/// the screen, lifts it out of the water; released, the sphere falls back. The tank is at twice
/// the spacing (500 particles): what is tested is the grab, not how well the sphere floats.
#[test]
fn a_scripted_cursor_grabs_a_body_and_lifts_it() {
    use tamshy::interaction::{ScriptedStir, StirScript, StirSettings};
    use tamshy::render::{camera_for, ColourMode, FrameHook, FrameTime, FrameView};
    let r = 0.05;
    let sphere =
        vec![entry("shape", "sphere"), entry("position", [0.125, DEPTH + r + 0.005, 0.125]), entry("radius", r)];
    let scene =
        tank_text(vec![(sphere, 500.0)]).set("fluid.spacing", 2.0 * SPACING).scene().unwrap_or_else(|e| panic!("{e}"));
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
    // Lifted clear of the water (measured: its lowest point 2.5 cm above the still surface), by
    // more than half the drag: the spring is critically damped with a 0.3 s period and sags
    // under the sphere's weight (measured: 5.7 cm up).
    assert!(held - r > DEPTH + SPACING, "held at {held} m: its lowest point is not clear of the water");
    assert!(held > resting + 0.05, "held at {held} m, from {resting} m");
    hook.before_frame(&mut world, &mut view, FrameTime { index: 2, time: 1.4 }).unwrap();
    assert_eq!(hook.grabbed(), None, "let go");
    let dropped = world.read_bodies()[0].position.y;
    assert!(dropped < held - 0.03, "released at {held} m, it is at {dropped} m");
}

/// The OBJ text of a box of half sizes `half`, turned by `turn_degrees` about z and moved by
/// `shift` in its file: a mesh body's principal frame is then neither the file's origin nor its
/// axes, which the scene's placement must undo.
fn turned_box_obj(half: DVec3, turn_degrees: f64, shift: DVec3) -> String {
    let turn = glam::DQuat::from_rotation_z(turn_degrees.to_radians());
    let mut text = String::new();
    for corner in box_corners(half) {
        let p = turn * corner + shift;
        text.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    // Vertex k = 1 + x + 2y + 4z; each face counter-clockwise seen from outside.
    for f in [[1, 3, 4, 2], [5, 6, 8, 7], [1, 2, 6, 5], [3, 7, 8, 4], [1, 5, 7, 3], [2, 4, 8, 6]] {
        text.push_str(&format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]));
    }
    text
}

/// The same box body twice, as `shape = "box"` and as a mesh of it whose file turns it by 25°
/// about z and moves it, placed back by the solid's `position` and `rotation`.
fn box_and_its_mesh(centre: [f64; 3], size: [f64; 3], tilt_degrees: f64) -> [Vec<(&'static str, toml::Value)>; 2] {
    let (turn, shift) = (25.0, DVec3::new(0.3, -0.1, 0.2));
    let half = DVec3::from_array(size) * 0.5;
    let path = common::temp_dir(&format!("mesh-body-{}", size[0])).join("box.obj");
    std::fs::write(&path, turned_box_obj(half, turn, shift)).unwrap();
    // The file's frame turned back by `turn` and then tilted: position = centre - R shift.
    let rotation = glam::DQuat::from_rotation_z((tilt_degrees - turn).to_radians());
    let position = DVec3::from_array(centre) - rotation * shift;
    [
        vec![
            entry("shape", "box"),
            entry("position", centre),
            entry("size", size),
            entry("rotation", [0.0, 0.0, tilt_degrees]),
        ],
        vec![
            entry("shape", "mesh"),
            entry("file", path.display().to_string().as_str()),
            entry("resolution", 64i64),
            entry("position", position.to_array()),
            entry("rotation", [0.0, 0.0, tilt_degrees - turn]),
        ],
    ]
}

/// A mesh body is the body of the shape it meshes: its mass and inertia from its triangles, the
/// fluid's loads on it through its distance grid. A box body and a mesh of that box, just
/// submerged (its top at the surface) at 0.7 rho0 and let go, move alike.
#[test]
fn a_mesh_body_moves_as_the_box_it_meshes() {
    let [boxed, meshed] = box_and_its_mesh([0.125, 0.1, 0.125], [0.08, 0.05, 0.06], 10.0);
    let worlds = [boxed, meshed].map(|shape| {
        let scene = tank_with(shape, 700.0);
        let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
        world.advance_to(0.15);
        (scene, world)
    });
    let [(box_scene, box_world), (mesh_scene, mesh_world)] = &worlds;
    let (a, b) = (box_scene.solids[0].body.unwrap(), mesh_scene.solids[0].body.unwrap());
    eprintln!("box body: mass {} kg, inertia {}; its mesh: {} kg, {}", a.mass, a.inertia, b.mass, b.inertia);
    assert!((a.mass - b.mass).abs() < 1e-6 * a.mass, "{} against {}", b.mass, a.mass);
    let mut moments = [b.inertia.x, b.inertia.y, b.inertia.z];
    moments.sort_by(f64::total_cmp);
    let mut expected = [a.inertia.x, a.inertia.y, a.inertia.z];
    expected.sort_by(f64::total_cmp);
    for (m, e) in moments.iter().zip(expected) {
        assert!((m - e).abs() < 1e-5 * e, "moments {moments:?} against {expected:?}");
    }
    assert!(mesh_scene.solids[0].position.distance(box_scene.solids[0].position) < 1e-6);
    let (p, q) = (box_world.read_bodies()[0], mesh_world.read_bodies()[0]);
    let start = box_scene.solids[0].position;
    eprintln!(
        "after 0.15 s: box at {:.5} moving {:.4}, turning {:.3}; mesh at {:.5} moving {:.4}, turning {:.3}",
        p.position, p.velocity, p.angular_velocity, q.position, q.velocity, q.angular_velocity
    );
    let moved = (p.position - start).length();
    assert!(moved > 0.2 * SPACING, "the box moved {moved} m");
    assert!((p.position - q.position).length() < 0.1 * moved.max(SPACING), "{} against {}", q.position, p.position);
    assert!(
        (p.velocity - q.velocity).length() < 0.1 * p.velocity.length().max(0.01),
        "{} against {}",
        q.velocity,
        p.velocity
    );
    // The same turn in the world, whichever principal axes each frame took.
    let (rp, rq) = (box_world.solids_now(0.15)[0].rotation, mesh_world.solids_now(0.15)[0].rotation);
    let tilt = |r: glam::DQuat, solid: &tamshy::boundary::Solid| r * solid.rotation.inverse();
    let (tp, tq) = (tilt(rp, &box_scene.solids[0]), tilt(rq, &mesh_scene.solids[0]));
    assert!(tp.angle_between(tq) < 0.1 * tp.angle_between(glam::DQuat::IDENTITY).max(0.01), "turns {tp} and {tq}");
}

/// A mesh meets the walls with its support vertices: a heavy mesh box dropped on its edge onto
/// the floor of a nearly empty tank comes to rest flat on it, on its corner vertices (the box
/// shape's landing is the sinking test's).
#[test]
fn a_mesh_body_lands_on_its_corners() {
    let [_, mut meshed] = box_and_its_mesh([0.15, 0.06, 0.125], [0.06, 0.04, 0.06], 30.0);
    meshed.push(entry("body", table(vec![entry("density", 3000.0)])));
    let scene = SceneText::new()
        .set("domain.max", [SIDE, 0.2, SIDE])
        .set("fluid.spacing", SPACING)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [0.05, 0.05, 0.05])
        .set("solver.method", "dfsph")
        .remove("solver.sound_speed")
        .set("solver.max_iterations", 5)
        .set("time.dt_max", 4e-3)
        .add_solid(meshed)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut world = World::new(gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    world.advance_to(0.6);
    let solid = world.solids_now(0.6)[0].clone();
    let tamshy::boundary::SolidShape::Mesh(mesh) = &solid.shape else { unreachable!() };
    assert_eq!(mesh.contacts.len(), 8, "a box mesh's support vertices are its corners");
    let lowest = mesh.contacts.iter().map(|c| (solid.rotation * *c + solid.position).y).fold(f64::INFINITY, f64::min);
    let body = world.read_bodies()[0];
    eprintln!(
        "landed mesh box: at {:.5}, lowest point {lowest:.2e} m, moving {:.2e} m/s",
        body.position,
        body.velocity.length()
    );
    assert!(lowest > -1e-4 && lowest < 1e-3, "its lowest point is {lowest} m off the floor");
    assert!((body.position.y - 0.02).abs() < 1e-3, "resting at {}: flat on its 4 cm side", body.position);
}
