//! The mouse stir: the ray under a pixel matches the camera maths, a scripted stir moves the
//! particles near the ray, and particles beyond the reach of the steps it ran are bit-for-bit
//! untouched (compared with the same run without a stir).

mod common;

use common::gpu;
use glam::{Vec2, Vec3};
use tamshy::interaction::{StirMode, StirScript, StirSettings};
use tamshy::render::OrbitCamera;
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::{ParticleSnapshot, World};

/// A resting layer without gravity: nothing moves unless the stir moves it. Fixed dt, so the stir
/// cannot change the time step of particles far from it.
fn layer() -> Scene {
    SceneText::new()
        .set("domain.max", [1.2, 0.3, 0.3])
        .set("fluid.spacing", 0.02)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [1.2, 0.2, 0.3])
        .set("solver.sound_speed", 35.0)
        .set("viscosity.artificial", 0.05)
        .set("forces.gravity", [0.0, 0.0, 0.0])
        .set("time.mode", "fixed")
        .set("time.dt", 2e-4)
        .scene()
        .unwrap()
}

const STEPS: u32 = 5;
const VIEWPORT: Vec2 = Vec2::new(320.0, 240.0);

/// Looking almost straight down at x = 0.2 in the middle of the layer.
fn camera() -> OrbitCamera {
    OrbitCamera { target: Vec3::new(0.2, 0.1, 0.15), yaw: 0.0, pitch: 1.5, distance: 1.0, fov_y: 0.8 }
}

fn by_id(snapshot: &ParticleSnapshot) -> Vec<Vec3> {
    let mut positions = vec![Vec3::ZERO; snapshot.id.len()];
    for (id, p) in snapshot.id.iter().zip(&snapshot.position) {
        positions[*id as usize] = Vec3::new(p[0], p[1], p[2]);
    }
    positions
}

fn run(script: Option<&StirScript>) -> (Vec<Vec3>, Vec<Vec3>) {
    let scene = layer();
    let mut world = World::new(gpu(), &scene).unwrap();
    let start = by_id(&world.read_particles());
    let mut settings = StirSettings::for_scene(&scene);
    if let Some(script) = script {
        let stir = script.stir_at(0.0, &camera(), VIEWPORT, &mut settings);
        assert!(stir.is_some(), "the script presses the button at t = 0");
        world.set_stir(stir.map(|s| s.force()).as_ref());
        assert!(world.step_dispatches().iter().any(|d| d == "stir"));
    }
    world.step(STEPS);
    (start, by_id(&world.read_particles()))
}

#[test]
fn the_ray_under_a_pixel_passes_through_what_the_pixel_shows() {
    let cam = camera();
    for point in [Vec3::new(0.2, 0.1, 0.15), Vec3::new(0.35, 0.05, 0.1), Vec3::new(0.05, 0.2, 0.25)] {
        let pixel = cam.project(point, VIEWPORT).unwrap();
        let ray = cam.ray_through_pixel(pixel, VIEWPORT);
        assert!(ray.distance_to(point) < 1e-5, "{point}: {}", ray.distance_to(point));
        assert!((ray.origin - cam.eye()).length() < 1e-5);
    }
}

#[test]
fn a_scripted_stir_moves_near_particles_and_leaves_far_ones_untouched() {
    let script = StirScript::parse(
        "viewport = [320, 240]\n[[key]]\ntime = 0.0\ncursor = [160, 120]\npressed = true\nmode = \"push\"\nradius = 0.1",
        "stir.toml",
    )
    .unwrap();
    let (start, control) = run(None);
    let (_, stirred) = run(Some(&script));
    let ray = camera().ray_through_pixel(0.5 * VIEWPORT, VIEWPORT);
    let scene = layer();
    let h = scene.smoothing_length() as f32;
    let settings = StirSettings::for_scene(&scene);
    // Within a step, density reaches one h and forces another: the stir's influence spreads at
    // most 2h per step beyond its radius.
    let reach = 0.1 + 2.0 * h * (STEPS + 1) as f32;
    let dt = 2e-4f32;
    let t = STEPS as f32 * dt;
    let (mut near, mut far) = (0, 0);
    for i in 0..start.len() {
        let d = ray.distance_to(start[i]);
        let moved = stirred[i] - control[i];
        if d > reach {
            far += 1;
            assert_eq!(stirred[i], control[i], "particle {i} at {} from the ray moved", d);
        } else if d > 0.01 && d < 0.05 {
            near += 1;
            // Pushed outward by the stir: at least a quarter of ½ a_max t² of the weakest
            // falloff in this band, (1 - 0.5)², and never beyond the stir speed times t.
            let outward = (start[i] - ray.origin).reject_from(ray.direction).normalize();
            let a_max = (settings.speed * settings.speed / 0.1) as f32;
            let expected = 0.5 * a_max * t * t * 0.25;
            assert!(moved.dot(outward) > 0.25 * expected, "particle {i}: moved {moved} vs {expected}");
            assert!(moved.length() < settings.speed as f32 * t * 1.5, "particle {i}: moved {moved}");
        }
    }
    assert!(near > 20 && far > 1000, "near {near}, far {far}");
}

#[test]
fn releasing_the_button_removes_the_stir_pass() {
    let scene = layer();
    let mut world = World::new(gpu(), &scene).unwrap();
    let mut settings = StirSettings::for_scene(&scene);
    settings.mode = StirMode::Swirl;
    let stir = settings.along(camera().ray_through_pixel(0.5 * VIEWPORT, VIEWPORT));
    world.set_stir(Some(&stir.force()));
    assert!(world.is_stirring());
    world.set_stir(None);
    assert!(!world.is_stirring());
    assert!(!world.step_dispatches().iter().any(|d| d == "stir"));
}

#[test]
fn the_shipped_scripts_parse() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/stir");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        StirScript::load(&path).unwrap_or_else(|e| panic!("{e}"));
        count += 1;
    }
    assert!(count >= 1);
}
