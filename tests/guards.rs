//! The step's guards: a NaN is caught with its particle, step and quantity and the run halts in
//! its last good state; a stable dt that falls below dt_min stops with the condition that demanded it; the
//! density cut halves dt; the velocity cap holds; `tamshy run` reports all of it cleanly.

mod common;

use common::{column, gpu};
use tamshy::scene::SceneText;
use tamshy::sim::{DtLimit, FaultKind, World};

#[test]
fn a_nan_is_caught_with_its_particle_and_the_state_stays_the_last_good_one() {
    let scene = column().scene().unwrap();
    let mut world = World::new(gpu(), &scene).unwrap();
    world.advance_to(0.01);
    let before = world.read_particles();
    let victim = 137usize;
    let nan = [f32::NAN, 0.0, 0.0, 0.0];
    gpu().queue.write_buffer(world.velocity_buffer(), (victim * 16) as u64, bytemuck::cast_slice(&nan));
    world.advance_to(0.02);
    let stats = world.statistics();
    let fault = stats.fault.expect("the NaN is recorded as a fault");
    assert_eq!(fault.kind, FaultKind::NonFiniteVelocity);
    assert_eq!(fault.sorted_index, Some(victim as u32));
    assert_eq!(fault.step as u64, stats.steps + 1, "the faulty step did not advance time");
    assert!((stats.time - before.time).abs() < 1e-9, "time stopped where the fault happened");
    let report = world.fault_report(fault);
    let particle = report.particle.as_ref().unwrap();
    assert_eq!(particle.id, before.id[victim]);
    assert!(particle.neighbours > 10, "{report}");
    let text = report.to_string();
    assert!(text.contains("non-finite velocity") && text.contains(&format!("particle {}", particle.id)), "{text}");
    // Nothing but the injected value changed: the run halted in its last good state.
    let after = world.read_particles();
    assert_eq!(after.id, before.id);
    for i in 0..after.id.len() {
        assert_eq!(after.position[i], before.position[i], "particle {i} moved after the fault");
        if i != victim {
            assert_eq!(after.velocity[i], before.velocity[i]);
        }
    }
    assert_eq!(stats.nonfinite, 1);
}

/// The column under 100 m/s² with dt_min just under its CFL bound at rest, 0.3 * 0.025 / 20 =
/// 3.75e-4 s: once it falls faster than 0.83 m/s, the CFL bound drops below dt_min. (A dt_min
/// above the bound at rest is refused when the scene loads.)
fn falling_below_dt_min() -> SceneText {
    column().set("time.dt_min", 3.6e-4).set("forces.gravity", [0.0, -100.0, 0.0])
}

#[test]
fn a_stable_dt_below_dt_min_stops_with_the_condition() {
    let scene = falling_below_dt_min().scene().unwrap();
    let mut world = World::new(gpu(), &scene).unwrap();
    world.advance_to(0.1);
    let stats = world.statistics();
    assert!(stats.steps > 0 && stats.time < 0.05, "{stats:?}");
    let fault = stats.fault.expect("the run stopped");
    assert_eq!(fault.kind, FaultKind::DtBelowMin(DtLimit::Cfl));
    let text = world.fault_report(fault).to_string();
    assert!(text.contains("fell below time.dt_min") && text.contains("CFL"), "{text}");
}

#[test]
fn exceeding_the_density_limit_halves_dt_until_the_run_stops() {
    let scene = column().set("limits.max_density_error", 1e-6).scene().unwrap();
    let mut world = World::new(gpu(), &scene).unwrap();
    world.advance_to(0.05);
    let stats = world.statistics();
    assert!(stats.dt_cuts > 0);
    let fault = stats.fault.expect("the cuts drive dt below dt_min");
    assert_eq!(fault.kind, FaultKind::DtBelowMin(DtLimit::DensityCut));
    assert!(world.fault_report(fault).to_string().contains("max_density_error"));
}

#[test]
fn the_velocity_cap_holds() {
    let scene = column().set("limits.velocity_cap", 0.5).scene().unwrap();
    let mut world = World::new(gpu(), &scene).unwrap();
    world.advance_to(0.3);
    let stats = world.statistics();
    assert!(stats.fault.is_none());
    assert!(stats.speed_clamps > 0);
    assert!(stats.max_speed <= 0.5 * (1.0 + 1e-5), "max speed {}", stats.max_speed);
}

#[test]
fn tamshy_run_stops_with_the_diagnostic_and_exports_the_last_good_state() {
    let dir = common::temp_dir("guards");
    let scene = dir.join("too_small_dt_min.toml");
    std::fs::write(&scene, falling_below_dt_min().to_string()).unwrap();
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_tamshy"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--time",
            "0.05",
            "--export",
            "vtk",
            "--out",
            dir.join("vtk").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("the run stopped") && stderr.contains("dt_min") && stderr.contains("frame 1"), "{stderr}");
    assert!(stderr.contains("frame_000001.vtu") && dir.join("vtk/frame_000001.vtu").exists(), "{stderr}");
    let collection = std::fs::read_to_string(dir.join("vtk/particles.pvd")).unwrap();
    assert!(collection.contains("frame_000000.vtu") && collection.contains("frame_000001.vtu"), "{collection}");
}
