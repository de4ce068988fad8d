//! The particle passes' workgroup size is a per-adapter choice that changes speed, never results:
//! every size gives bit-identical particles, the default applies unless one is chosen, bad sizes are refused
//! with the allowed ones, and `bench-step --workgroup-sweep` compares sizes.

mod common;

use common::{stderr, tamshy};
use tamshy::gpu::{AdapterChoice, GpuContext, DEFAULT_WORKGROUP_SIZE, WORKGROUP_SIZES};
use tamshy::scene::Scene;
use tamshy::sim::{ParticleSnapshot, World};

fn context(size: Option<u32>) -> GpuContext {
    GpuContext::headless(&AdapterChoice { workgroup_size: size, ..AdapterChoice::default() })
        .unwrap_or_else(|e| panic!("GPU tests need an adapter: {e}"))
}

fn run(ctx: &GpuContext, scene: &Scene) -> (ParticleSnapshot, f64) {
    let mut world = World::new(ctx, scene).unwrap();
    assert_eq!(world.workgroup_size(), ctx.workgroup_size);
    world.advance_to(0.1);
    let kinetic = world.statistics().kinetic_energy;
    (world.read_particles(), kinetic)
}

#[test]
fn every_workgroup_size_gives_the_same_particles() {
    // 1001 particles: no size divides the count, so every size has a partial last workgroup.
    let scene = common::load_scene("dam_break.toml").with_particle_count(1001).unwrap();
    let mut ctx = context(None);
    let (reference, reference_kinetic) = run(&ctx, &scene);
    let bits = |s: &ParticleSnapshot| s.position.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    for size in WORKGROUP_SIZES {
        ctx.set_workgroup_size(size).unwrap();
        let (snapshot, kinetic) = run(&ctx, &scene);
        assert_eq!(snapshot.id, reference.id, "workgroup size {size}: particle order");
        assert!(bits(&snapshot) == bits(&reference), "workgroup size {size}: positions differ");
        // The statistics are sums over workgroups, so only their rounding may differ.
        let relative = (kinetic - reference_kinetic).abs() / reference_kinetic;
        assert!(relative < 1e-5, "workgroup size {size}: kinetic energy {kinetic} vs {reference_kinetic}");
    }
}

#[test]
fn the_default_applies_unless_chosen_and_bad_sizes_are_refused() {
    let mut ctx = context(None);
    assert_eq!(ctx.workgroup_size, DEFAULT_WORKGROUP_SIZE);
    assert_eq!(context(Some(128)).workgroup_size, 128);
    for bad in [0, 48, 100, 1024, 4096] {
        let message = ctx.set_workgroup_size(bad).unwrap_err().to_string();
        assert!(
            message.contains(&format!("--workgroup-size {bad}")) && message.contains("[32, 64, 128, 256, 512]"),
            "{message}"
        );
    }
    let output = tamshy(&["run", "dam_break", "--particles", "500", "--time", "0.01", "--workgroup-size", "100"]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("--workgroup-size 100 is not allowed"), "{}", stderr(&output));
}

#[test]
fn bench_step_sweeps_workgroup_sizes() {
    let json = std::env::temp_dir().join(format!("tamshy-sweep-{}.json", std::process::id()));
    let args = ["bench-step", "--particles", "1500", "--steps", "2", "--batches", "2", "--warmup", "1"];
    let output = tamshy(&[&args[..], &["--workgroup-sweep", "32,128", "--json", json.to_str().unwrap()]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("workgroup sizes interleaved, 2 batches of 2 steps"), "{text}");
    assert!(text.contains("fastest: "), "{text}");
    let sweep: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = sweep["rows"].as_array().unwrap();
    let sizes: Vec<u64> = rows.iter().map(|r| r["workgroup_size"].as_u64().unwrap()).collect();
    assert_eq!(sizes, [32, 128]);
    for row in rows {
        assert_eq!(row["batch_ms_per_step"].as_array().unwrap().len(), 2);
        assert!(row["ms_per_step"].as_f64().unwrap() > 0.0);
    }
    let _ = std::fs::remove_file(&json);
}
