//! The measuring side: the timestamp profile covers exactly the step's stages, the benchmark's
//! figures hang together, a count the adapter refuses is skipped with its reason, and
//! `tamshy bench-step` prints its table and writes JSON. No timing is asserted: the machines that
//! run these tests are shared and slow, so only the structure of the results is checked.

mod common;

use glam::Vec3;
use tamshy::bench::report::{step_csv, suite_markdown, STEP_CSV_HEADER};
use tamshy::bench::{measure, Machine, MeasurementPlan, Outcome, StepTimingPlan, SuiteReport};
use tamshy::interaction::StirSettings;
use tamshy::render::Ray;
use tamshy::sim::{PassTimings, World};

/// The stage names `step_dispatches` implies: its labels with runs of one label merged (the sort
/// records many dispatches under one label).
fn dispatch_stages(world: &World) -> Vec<String> {
    let mut stages = world.step_dispatches();
    stages.dedup();
    stages
}

fn assert_well_formed(timings: &PassTimings, world: &World) {
    let names: Vec<String> = timings.stages.iter().map(|s| s.stage.clone()).collect();
    assert_eq!(names, dispatch_stages(world), "profiled stages vs the step's dispatches");
    for stage in &timings.stages {
        assert!(stage.seconds.is_finite() && stage.seconds >= 0.0, "{}: {} s", stage.stage, stage.seconds);
    }
    assert!(timings.total_seconds().is_finite());
}

#[test]
fn the_profile_times_every_stage_of_the_step() {
    let ctx = common::gpu();
    assert!(ctx.has_timestamps(), "lavapipe and the GPUs these tests run on have timestamp queries");
    let scene = common::load_scene("dam_break.toml").with_particle_count(3000).unwrap();
    let mut world = World::new(ctx, &scene).unwrap();
    world.clear_target_time();
    let before = world.read_state().steps;
    let timings = world.profile_step().expect("timestamps are available");
    assert_well_formed(&timings, &world);
    for stage in ["cell_key", "counting sort", "reorder", "density", "forces", "timestep", "integrate"] {
        assert!(timings.seconds_of(stage).is_some(), "no `{stage}` in {timings:?}");
    }
    assert_eq!(world.read_state().steps, before + 1, "a profiled step is a real step");

    // A stir adds its pass to the step, and so to the profile.
    let stir = StirSettings::for_scene(&scene).along(Ray { origin: Vec3::new(0.15, 0.3, -1.0), direction: Vec3::Z });
    world.set_stir(Some(&stir.force()));
    let stirred = world.profile_step().unwrap();
    assert_well_formed(&stirred, &world);
    assert!(stirred.seconds_of("stir").is_some(), "{stirred:?}");
}

fn small_plan() -> MeasurementPlan {
    MeasurementPlan {
        step: StepTimingPlan { warmup_steps: 1, steps_per_batch: None, batches: 3, profiled_steps: 2 },
        // More reference steps than batches: some run between the batches, the rest after them.
        reference_steps: 4,
        render_frames: 1,
    }
}

#[test]
fn a_measurement_and_its_report_hang_together() {
    let ctx = common::gpu();
    let scene = common::load_scene("dam_break.toml");
    let Outcome::Measured(m) = measure(ctx, &scene, 1500, &small_plan()).unwrap() else {
        panic!("1500 particles fit any adapter");
    };
    assert_eq!(m.requested_particles, 1500);
    assert!(m.particles.abs_diff(1500) <= 150, "{} particles", m.particles);
    assert_eq!(m.gpu.batch_ms_per_step.len(), 3);
    assert!(m.gpu.steps_per_batch >= 1 && m.gpu.ms_per_step > 0.0);
    assert!(m.gpu.batch_ms_per_step.iter().all(|ms| ms.is_finite() && *ms > 0.0));
    assert_eq!(m.gpu.profiled_steps, 2);
    assert_eq!(m.gpu.passes.as_ref().unwrap().stages.len(), 7);
    // The lattice starts with at most 26 neighbours within h = 2 spacings, fewer at walls and surfaces.
    assert!(m.neighbours_per_particle > 10.0 && m.neighbours_per_particle <= 26.0, "{}", m.neighbours_per_particle);
    let rate = m.particles as f64 * 1e3 / m.gpu.ms_per_step;
    assert!((m.particle_steps_per_second - rate).abs() <= 1e-9 * rate);
    assert!(m.memory.bytes_per_particle <= 150.0, "{} B per particle", m.memory.bytes_per_particle);
    let reference = m.reference.as_ref().expect("the reference was asked for");
    assert_eq!(reference.timing.step_ms.len(), 4);
    let speedup = m.particle_steps_per_second / reference.particle_steps_per_second;
    assert!((reference.gpu_speedup - speedup).abs() <= 1e-9 * speedup);
    let render = m.render.as_ref().expect("the renderer was asked for");
    assert_eq!((render.width, render.height, render.frame_ms.len()), (1280, 720, 1));
    assert_eq!((render.surface_frame_ms.len(), render.points_frame_ms.len()), (1, 1));
    assert!(render.surface_frames_per_second > 0.0);

    let skipped = Outcome::Skipped(tamshy::bench::Skipped { requested_particles: 9_000_000, reason: "a, b".into() });
    let report = SuiteReport::new(Machine::describe(ctx), scene.name.clone(), vec![skipped, Outcome::Measured(m)]);
    assert_eq!(report.outcomes[0].requested_particles(), 1500, "outcomes in increasing order");
    assert_eq!(report.gpu_exponent, None, "one measured count fits no exponent");
    let markdown = suite_markdown(&report);
    assert!(markdown.contains("| 9 000 000 | skipped: a, b |"), "{markdown}");
    assert!(markdown.contains("| counting sort |") && markdown.contains("First bar"), "{markdown}");
    let csv = step_csv(&report);
    let columns = STEP_CSV_HEADER.split(',').count();
    assert_eq!(csv.lines().count(), 3);
    for line in csv.lines().skip(1) {
        // The skipped row's reason is quoted, so its comma is not a column break.
        let unquoted = line.split('"').step_by(2).collect::<String>();
        assert_eq!(unquoted.split(',').count(), columns, "{line}");
    }
    let json: serde_json::Value = serde_json::from_str(&serde_json::to_string(&report).unwrap()).unwrap();
    assert_eq!(json["outcomes"][0]["status"], "measured");
    assert_eq!(json["outcomes"][1]["status"], "skipped");
}

#[test]
fn a_count_over_the_adapters_limits_is_skipped_with_the_reason() {
    let ctx = common::gpu();
    let binding_limit = ctx.limits.max_storage_buffer_binding_size.min(ctx.limits.max_buffer_size);
    let too_many = (binding_limit / 16 + 50_000) as usize;
    let scene = common::load_scene("dam_break.toml");
    match measure(ctx, &scene, too_many, &small_plan()).unwrap() {
        Outcome::Skipped(skipped) => {
            assert_eq!(skipped.requested_particles, too_many);
            // Either the adapter's binding limit or, on a large adapter, the scene's particle cap.
            assert!(skipped.reason.contains("particles"), "{}", skipped.reason);
        }
        Outcome::Measured(m) => panic!("{} particles were measured", m.particles),
    }
}

#[test]
fn bench_step_prints_the_table_and_writes_json() {
    let json_path = common::fresh_path("bench-step.json");
    let output = common::tamshy(&[
        "bench-step",
        "dam_break",
        "--particles",
        "2000",
        "--steps",
        "5",
        "--render",
        "--json",
        json_path.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "bench-step failed: {}", common::stderr(&output));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let texts =
        ["ms (median of 5 batches of 5 steps", "particle-steps/s", "neighbour interactions/s", "B per particle"];
    let render = ["frames/s with sprites", "with points", "with the liquid surface, at 1280x720 (medians of 3 frames)"];
    for text in texts.into_iter().chain(render) {
        assert!(stdout.contains(text), "no `{text}` in:\n{stdout}");
    }
    for stage in ["cell_key", "counting sort", "reorder", "density", "forces", "timestep", "integrate"] {
        assert!(stdout.lines().any(|line| line.trim_start().starts_with(stage)), "no `{stage}` row in:\n{stdout}");
    }
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    for key in [
        "machine",
        "particles",
        "neighbours_per_particle",
        "particle_steps_per_second",
        "neighbour_interactions_per_second",
        "memory",
        "gpu",
    ] {
        assert!(!json[key].is_null(), "no `{key}` in {json}");
    }
    assert!(json["machine"]["adapter"].is_string() && json["memory"]["bytes_per_particle"].is_number());
    assert_eq!(json["gpu"]["batch_ms_per_step"].as_array().unwrap().len(), 5);
    assert_eq!(json["gpu"]["passes"]["stages"][0]["stage"], "cell_key");
    assert_eq!(json["render"]["frame_ms"].as_array().unwrap().len(), 3);
    assert_eq!(json["render"]["surface_frame_ms"].as_array().unwrap().len(), 3);
    assert_eq!(json["render"]["points_frame_ms"].as_array().unwrap().len(), 3);
    assert!(json["machine"]["workgroup_size"].is_number());
    let _ = std::fs::remove_file(json_path);
}

#[test]
fn bench_step_refuses_bad_counts_with_a_message() {
    common::assert_clean_failure(&common::tamshy(&["bench-step", "--particles", "0"]), &["particle count"]);
    common::assert_clean_failure(&common::tamshy(&["bench-step", "--particles", "100", "--steps", "0"]), &["--steps"]);
}

#[test]
fn the_gpu_session_script_writes_every_measurement() {
    let out = common::fresh_path("gpu-session");
    let status = std::process::Command::new("bash")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/benches/gpu_session.sh"))
        .env("TAMSHY", env!("CARGO_BIN_EXE_tamshy"))
        .env("OUT", &out)
        .env("SIZES", "1500 2500")
        .env("SWEEP", "64,256")
        .env("STEPS", "2")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("bash runs");
    assert!(status.status.success(), "the script failed: {}", common::stderr(&status));
    for file in
        ["adapters.txt", "step_1500.json", "step_2500.txt", "dfsph_1500.json", "pbf_1500.json", "sweep_1500.json"]
    {
        assert!(out.join(file).is_file(), "no {file} in {}", out.display());
    }
    let step: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("step_2500.json")).unwrap()).unwrap();
    assert!(step["render"]["frames_per_second"].as_f64().unwrap() > 0.0);
    let sweep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep_1500.json")).unwrap()).unwrap();
    assert_eq!(sweep["rows"].as_array().unwrap().len(), 2);
    let _ = std::fs::remove_dir_all(&out);
}
