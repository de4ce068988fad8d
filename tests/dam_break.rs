//! The default dam break, scaled down for CI: one second of simulated time stays finite, keeps
//! every particle in the box, never steps past the stability bounds, and is bit-reproducible
//! (a second run, through the collapse and the impact on the far wall, lands on the same bits).

mod common;

use tamshy::scene::Scene;
use tamshy::sim::{ParticleSnapshot, World};

const FRAME: f64 = 0.05;
/// How far the second run goes: past the front's impact on the far wall (about 0.3 s).
const REPEATED: f64 = 0.4;

fn scene() -> Scene {
    common::load_scene("dam_break.toml").with_particle_count(2000).unwrap()
}

/// Runs `seconds` of simulated time frame by frame, checking each frame, and returns the state at
/// `REPEATED` and at the end.
fn run(scene: &Scene, seconds: f64) -> (ParticleSnapshot, ParticleSnapshot) {
    let mut world = World::new(common::gpu(), scene).unwrap();
    let h = scene.smoothing_length();
    let c0 = scene.sound_speed();
    let frames = (seconds / FRAME).round() as u32;
    let mut repeated = None;
    for frame in 1..=frames {
        let state = world.advance_to(frame as f64 * FRAME);
        let dt = state.last_step_dt as f64;
        let v_max = state.last_max_speed as f64;
        let a_max = state.last_max_acceleration as f64;
        let mut bound = scene.time.cfl * h / (c0 + v_max);
        if a_max > 0.0 {
            bound = bound.min(0.25 * (h / a_max).sqrt());
        }
        // The frame's last step may be shortened to land on the frame time, never lengthened.
        assert!(dt > 0.0 && dt <= bound * (1.0 + 1e-5), "frame {frame}: dt {dt:e} exceeds the bound {bound:e}");
        assert!(dt <= scene.time.dt_max * (1.0 + 1e-6));
        let stats = world.statistics();
        assert_eq!(stats.fault, None, "frame {frame}: the run stopped");
        assert_eq!(stats.dt_cuts, 0, "frame {frame}: the density error or speed exceeded the scene's limits");
        assert_eq!(stats.nonfinite, 0, "frame {frame}: non-finite particles");
        assert_eq!(stats.outside, 0, "frame {frame}: particles outside the box");
        if (frame as f64 * FRAME - REPEATED).abs() < 1e-9 {
            repeated = Some(world.read_particles());
        }
    }
    let snapshot = world.read_particles();
    assert!((snapshot.time - seconds).abs() < 1e-5, "ran to t = {}", snapshot.time);
    (repeated.expect("the run passes REPEATED"), snapshot)
}

#[test]
fn one_second_of_dam_break_is_stable_bounded_and_reproducible() {
    let scene = scene();
    let (first_repeated, first) = run(&scene, 1.0);
    let (min, max) = (scene.domain.min.as_vec3(), scene.domain.max.as_vec3());
    for p in &first.position {
        for k in 0..3 {
            assert!(p[k].is_finite() && p[k] >= min[k] && p[k] <= max[k], "particle outside the box: {p:?}");
        }
    }
    // The column has collapsed: the front has run well past the initial column width.
    let front = first.position.iter().map(|p| p[0]).fold(0.0f32, f32::max);
    assert!(front > 2.0 * 0.3, "front at {front} m after 1 s");
    let (second, _) = run(&scene, REPEATED);
    assert_eq!(first_repeated.id, second.id, "particle order differs between runs");
    let bits = |s: &ParticleSnapshot| s.position.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(bits(&first_repeated) == bits(&second), "positions are not bit-identical between runs");
}
