//! Emitters and drains (`[flow]`, src/flow/mod.rs, src/sim/flow.rs) on the GPU: a nozzle's
//! layers leave at the rest spacing and on time, with the ids that follow; a layer that does not
//! fit in the capacity is left out whole; mass balances exactly, alive = initial + emitted −
//! drained, every frame of a run that fills and drains a tank, with every live particle read
//! back once; a drain empties a box, down to no particle at all, and the step goes on; open flow
//! that has not acted yet leaves the step bit for bit the closed scene's; and a checkpoint of an
//! open scene resumes bit for bit.

mod common;

use common::gpu;
use glam::DVec3;
use tamshy::scene::text::entry;
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::World;

const SPACING: f64 = 0.02;

/// An empty 0.6 × 0.3 × 0.3 m box without gravity, and a nozzle of radius 2 spacings (13 points)
/// at x = 0.05 that emits along +x at 1 m/s: a layer every 0.02 s.
fn jet(capacity: i64) -> SceneText {
    SceneText::new()
        .set("domain.max", [0.6, 0.3, 0.3])
        .set("fluid.spacing", SPACING)
        .clear_blocks()
        .set("forces.gravity", [0.0, 0.0, 0.0])
        .set("viscosity.artificial", 0.05)
        .set("flow.capacity", capacity)
        .add_emitter(vec![
            entry("position", [0.05, 0.15, 0.15]),
            entry("direction", [1.0, 0.0, 0.0]),
            entry("radius", 2.0 * SPACING),
            entry("speed", 1.0),
        ])
}

fn positions(world: &World) -> Vec<DVec3> {
    let snapshot = world.read_particles();
    (0..snapshot.position.len()).map(|i| snapshot.file_position(i)).collect()
}

fn assert_unique_ids(world: &World, below: u32) {
    let mut ids = world.read_particles().id;
    ids.sort_unstable();
    let count = ids.len();
    ids.dedup();
    assert_eq!(ids.len(), count, "every id once");
    assert!(ids.last().is_none_or(|&last| last < below), "ids below {below}: {:?}", ids.last());
}

#[test]
fn a_nozzle_emits_layers_at_the_spacing_on_time() {
    let scene = jet(2000).scene().unwrap();
    let emitter = scene.flow.emitters[0].clone();
    assert_eq!(emitter.layer_points(SPACING).len(), 13);
    let mut world = World::new(gpu(), &scene).unwrap();
    assert_eq!(world.population().alive, 0, "the scene starts empty");
    // Between layer times (0, 0.02, ..., 0.1): the last step started after the sixth layer was due.
    world.advance_to(0.11);
    let population = world.population();
    assert_eq!(population.layers[0], 6, "{population:?}");
    // The f64 statement of the rule agrees: the layers due at the last step's start, after 0.1 s.
    assert_eq!(emitter.layers_due(0.1, SPACING), population.layers[0] as u64);
    assert_eq!((population.emitted, population.alive, population.blocked, population.refused), (78, 78, 0, 0));
    assert_unique_ids(&world, 78);
    let stats = world.statistics();
    assert_eq!(stats.alive, 78);
    assert_eq!(stats.flow.map(|f| f.emitted), Some(78));

    let x = positions(&world);
    // The newest layer (the last ids) left at 0.1 s: 0.01 m along the jet by now, at the nozzle's
    // lattice; it is still in the nozzle's barrel, which keeps it at the jet's velocity.
    let snapshot = world.read_particles();
    let newest_slots: Vec<usize> = (0..x.len()).filter(|&i| snapshot.id[i] >= 65).collect();
    let newest: Vec<DVec3> = newest_slots.iter().map(|&i| x[i]).collect();
    assert_eq!(newest.len(), 13);
    let (u, v) = emitter.basis();
    for o in emitter.layer_offsets(SPACING) {
        let expected = emitter.position + o.x * u + o.y * v + DVec3::X * 0.01;
        let nearest = newest.iter().map(|p| p.distance(expected)).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-4, "a point of the newest layer is {nearest} m from where it should be");
    }
    for &i in &newest_slots {
        let v = snapshot.velocity[i];
        assert!((v[0] - 1.0).abs() < 1e-3 && v[1].abs() < 1e-3 && v[2].abs() < 1e-3, "{v:?} at {}", x[i]);
    }
    // The jet is fluid at rest spacing: no two particles nearer than the clearance.
    let nearest = (0..x.len())
        .flat_map(|i| (0..i).map(move |j| (i, j)))
        .map(|(i, j)| x[i].distance(x[j]))
        .fold(f64::INFINITY, f64::min);
    assert!(nearest > 0.9 * SPACING, "two particles {nearest} m apart");
}

#[test]
fn a_layer_that_does_not_fit_is_refused_whole() {
    // 50 slots hold three layers of 13 (39); every later one is refused.
    let mut world = World::new(gpu(), &jet(50).scene().unwrap()).unwrap();
    world.advance_to(0.15);
    let population = world.population();
    assert_eq!(population.layers[0], 8, "{population:?}");
    assert_eq!((population.alive, population.emitted, population.refused), (39, 39, 5 * 13), "{population:?}");
    assert_unique_ids(&world, 39);
    let stats = world.statistics();
    assert!(stats.fault.is_none() && stats.nonfinite == 0, "{stats:?}");
}

/// A tank 0.4 × 0.2 × 0.2 m with 0.06 m of water, a tap of 5 points above it, and a drain box
/// in the floor's far corner; WCSPH.
fn tap_and_drain() -> Scene {
    tap_and_drain_text().scene().unwrap()
}

fn tap_and_drain_text() -> SceneText {
    SceneText::new()
        .set("domain.max", [0.4, 0.4, 0.2])
        .set("fluid.spacing", SPACING)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [0.4, 0.06, 0.2])
        .set("solver.sound_speed", 25.0)
        .set("viscosity.artificial", 0.05)
        .set("time.frame_interval", 0.02)
        .set("flow.capacity", 3000_i64)
        .add_emitter(vec![
            entry("position", [0.1, 0.3, 0.1]),
            entry("direction", [0.0, -1.0, 0.0]),
            entry("radius", SPACING),
            entry("volume_rate", 0.001),
        ])
        .add_drain(vec![entry("min", [0.34, 0.0, 0.0]), entry("max", [0.4, 0.03, 0.06])])
}

#[test]
fn dfsph_and_pbf_emit_and_drain_in_balance() {
    for method in ["dfsph", "pbf"] {
        let scene = tap_and_drain_text()
            .set("solver.method", method)
            .remove("solver.sound_speed")
            .remove("viscosity.artificial")
            .set("viscosity.kinematic", 1e-4)
            .scene()
            .unwrap();
        let initial = scene.particle_count() as u64;
        let mut world = World::new(gpu(), &scene).unwrap();
        world.advance_to(0.25);
        let stats = world.statistics();
        let flow = stats.flow.unwrap();
        assert_eq!(stats.alive, initial + flow.emitted - flow.drained, "{method}: {stats:?}");
        assert!(flow.emitted >= 25 && flow.drained > 0, "{method}: {flow:?}");
        assert!(stats.fault.is_none() && stats.nonfinite == 0 && stats.outside == 0, "{method}: {stats:?}");
        assert!(stats.density_error_max < 0.1, "{method}: the solve holds the density: {stats:?}");
        assert_unique_ids(&world, (initial + flow.emitted) as u32);
    }
}

#[test]
fn mass_balances_exactly_every_frame() {
    let scene = tap_and_drain();
    let initial = scene.particle_count() as u64;
    let drain = scene.flow.drains[0].clone();
    let mut world = World::new(gpu(), &scene).unwrap();
    let (mut emitted, mut drained) = (0, 0);
    for frame in 1..=20 {
        world.advance_to(frame as f64 * 0.02);
        let stats = world.statistics();
        let flow = stats.flow.expect("an open scene's statistics have the flow's counts");
        assert_eq!(stats.alive, initial + flow.emitted - flow.drained, "frame {frame}: {stats:?}");
        assert!(flow.emitted >= emitted && flow.drained >= drained, "counts only grow");
        (emitted, drained) = (flow.emitted, flow.drained);
        let snapshot = world.read_particles();
        assert_eq!(snapshot.id.len() as u64, stats.alive, "frame {frame}: every live particle is read back");
        assert!(stats.fault.is_none() && stats.nonfinite == 0 && stats.outside == 0, "frame {frame}: {stats:?}");
    }
    assert!(emitted >= 40 && drained > 20, "the tap ran and the drain took water: {emitted} in, {drained} out");
    assert_unique_ids(&world, (initial + emitted) as u32);
    // What the drain holds at the end entered it in the last step; the next step removes it.
    world.step(1);
    let deep_inside = positions(&world).iter().filter(|x| drain.contains(**x)).count();
    assert!(deep_inside < 20, "{deep_inside} particles in the drain right after a step removed its contents");
}

#[test]
fn a_drain_can_empty_the_scene_and_the_step_goes_on() {
    // A block that falls onto a floor drain: every particle is drained, then the empty box steps on.
    let scene = SceneText::new()
        .set("domain.max", [0.3, 0.4, 0.3])
        .set("fluid.spacing", SPACING)
        .clear_blocks()
        .add_box([0.1, 0.2, 0.1], [0.2, 0.3, 0.2])
        .set("viscosity.artificial", 0.05)
        .add_drain(vec![entry("face", "-y"), entry("depth", 0.05)])
        .scene()
        .unwrap();
    assert_eq!(scene.flow.capacity, None, "drains alone need no capacity");
    let initial = scene.particle_count() as u32;
    let mut world = World::new(gpu(), &scene).unwrap();
    let state = world.advance_to(0.5);
    let population = world.population();
    assert_eq!((population.alive, population.drained), (0, initial), "{population:?}");
    assert!(world.read_particles().id.is_empty());
    let later = world.advance_to(0.6);
    assert!(later.steps > state.steps && (later.time() - 0.6).abs() < 1e-5, "the empty scene steps on");
    let stats = world.statistics();
    assert_eq!((stats.alive, stats.nonfinite, stats.kinetic_energy), (0, 0, 0.0));
}

/// A column in a 0.4 × 0.3 × 0.2 m box, by `method` (DFSPH and PBF with a little Laplacian
/// viscosity, WCSPH with Monaghan's).
fn column(method: &str) -> SceneText {
    let text = SceneText::new()
        .set("domain.max", [0.4, 0.3, 0.2])
        .set("fluid.spacing", SPACING)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [0.12, 0.2, 0.2]);
    match method {
        "wcsph" => text.set("viscosity.artificial", 0.05),
        _ => text.set("solver.method", method).remove("solver.sound_speed").set("viscosity.kinematic", 1e-4),
    }
}

#[test]
fn idle_open_flow_leaves_the_step_bit_for_bit() {
    // A nozzle that opens after the run and a drain the fluid never reaches: the live count,
    // the capacity's extra slots, the sort's dead key, the passes sized to the live particles and
    // (DFSPH, PBF) the loops' means over them change nothing the particles see.
    for method in ["wcsph", "dfsph", "pbf"] {
        assert_idle_flow_changes_nothing(column(method));
    }
    // A body sums its loads over the live passes' workgroups only.
    let ball = vec![
        entry("shape", "sphere"),
        entry("position", [0.06, 0.1, 0.1]),
        entry("radius", 0.03),
        entry("body", tamshy::scene::text::table(vec![entry("density", 500.0)])),
    ];
    assert_idle_flow_changes_nothing(column("wcsph").add_solid(ball));
}

fn assert_idle_flow_changes_nothing(closed: SceneText) {
    let open = closed
        .clone()
        .set("flow.capacity", 5000_i64)
        .add_emitter(vec![
            entry("position", [0.3, 0.25, 0.1]),
            entry("direction", [0.0, -1.0, 0.0]),
            entry("radius", SPACING),
            entry("speed", 1.0),
            entry("start", 50.0),
        ])
        .add_drain(vec![entry("min", [0.36, 0.25, 0.0]), entry("max", [0.4, 0.3, 0.2])]);
    let mut worlds: Vec<World> =
        [closed, open].iter().map(|text| World::new(gpu(), &text.scene().unwrap()).unwrap()).collect();
    for world in &mut worlds {
        world.advance_to(0.08);
    }
    let [a, b] = [&worlds[0], &worlds[1]].map(|w| w.read_particles());
    let method = worlds[0].scene().solver.method.name();
    assert_eq!(b.id.len(), a.id.len());
    assert_eq!(a.id, b.id, "{method}");
    assert_eq!(a.position, b.position, "{method}: positions differ");
    assert_eq!(a.velocity, b.velocity, "{method}: velocities differ");
    assert_eq!(worlds[0].read_loops(), worlds[1].read_loops(), "{method}: the solves differ");
    assert_eq!(worlds[0].read_bodies(), worlds[1].read_bodies(), "{method}: the bodies differ");
    assert_eq!(worlds[1].population().drained, 0);
}

#[test]
fn an_open_scene_resumes_bit_for_bit() {
    let scene = tap_and_drain();
    let mut first = World::new(gpu(), &scene).unwrap();
    first.advance_to(0.1);
    let checkpoint = first.checkpoint();
    first.advance_to(0.2);
    let mut resumed = World::new(gpu(), &scene).unwrap();
    resumed.restore(&checkpoint).unwrap();
    resumed.advance_to(0.2);
    assert_eq!(first.population(), resumed.population());
    let [a, b] = [&first, &resumed].map(|w| w.read_particles());
    assert_eq!(a.id, b.id);
    assert_eq!(a.position, b.position);
    assert!(first.population().emitted > 0 && first.population().drained > 0);
}

#[test]
fn a_capacity_over_the_adapter_is_refused_naming_it() {
    let ctx = gpu();
    let binding_limit = ctx.limits.max_storage_buffer_binding_size.min(ctx.limits.max_buffer_size);
    let slots = (binding_limit / 16 + 50_000).min(tamshy::scene::MAX_PARTICLES as u64) as i64;
    let scene = jet(slots).scene().unwrap();
    match World::new(ctx, &scene) {
        Err(error) => {
            let message = error.to_string();
            assert!(message.contains(&format!("{slots} particle slots (flow.capacity)")), "{message}");
            assert!(message.contains("lower flow.capacity"), "{message}");
        }
        Ok(_) => assert!(slots as usize == tamshy::scene::MAX_PARTICLES, "{slots} slots were accepted"),
    }
}

#[test]
fn tamshy_run_prints_and_writes_the_counts_and_exports_the_live_particles() {
    let dir = common::temp_dir("open-flow-run");
    let stats = dir.join("stats.csv");
    let out = dir.join("frames");
    let args = ["run", "tap_drain", "--time", "0.1", "--stats", stats.to_str().unwrap()];
    let output =
        common::tamshy(&[&args[..], &["--export", "vtk", "--out", out.to_str().unwrap(), "--every", "3"]].concat());
    let printed = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{}", common::stderr(&output));
    assert!(
        printed.contains("(capacity 14000, 4800 spawned)") && printed.contains("alive  emitted  drained"),
        "{printed}"
    );
    let text = std::fs::read_to_string(&stats).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (alive, emitted, drained) = (column("alive"), column("emitted"), column("drained"));
    let rows: Vec<Vec<u64>> = lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            [alive, emitted, drained].iter().map(|&k| fields[k].parse().unwrap()).collect()
        })
        .collect();
    let initial = rows[0][0] + rows[0][2] - rows[0][1];
    assert_eq!(initial, 4800, "the tank's block");
    for row in &rows {
        assert_eq!(row[0] + row[2], initial + row[1], "{row:?}");
    }
    let last = rows.last().unwrap();
    assert!(last[1] > 0 && last[2] > 0, "{last:?}");
    // The last frame's file holds the live particles, no more.
    let last_frame = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "vtu"))
        .max()
        .unwrap();
    let vtu = std::fs::read_to_string(&last_frame).unwrap();
    assert!(vtu.contains(&format!("NumberOfPoints=\"{}\"", last[0])), "{}", &vtu[..vtu.len().min(600)]);
}
