//! Bad and extreme input through the binary, one test per failure a user found: every count
//! derived from user numbers is bounded, a scene file is read with a size limit, every command
//! that steps stops on a fault with `run`'s diagnostic, a domain far from the origin gives the
//! same physics, meaningless values are refused at load with their key, keys that would be
//! ignored are refused, stale output files are refused or replaced, output paths are checked
//! before any work, oversized windows are refused without a panic, and messages read well.
//! Most cases end before the GPU does any work; the few that step use about a thousand particles.

mod common;

use common::{assert_clean_failure, column, gpu, stderr, tamshy};
use std::path::{Path, PathBuf};
use tamshy::scene::text::entry;
use tamshy::scene::SceneText;
use tamshy::sim::World;

fn temp_dir(name: &str) -> PathBuf {
    common::temp_dir(&format!("robustness-{name}"))
}

/// The column with its domain, and the fluid in it, moved by `offset`.
fn column_at(offset: [f64; 3]) -> SceneText {
    let add = |p: [f64; 3]| [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]];
    column()
        .set("domain.min", offset)
        .set("domain.max", add([0.4, 0.25, 0.1]))
        .clear_blocks()
        .add_box(offset, add([0.1, 0.2, 0.1]))
}

/// Writes `text` as `name` in `dir` and returns its path as a string.
fn write_scene(dir: &Path, name: &str, text: &SceneText) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text.to_string()).unwrap();
    path.to_str().unwrap().to_owned()
}

fn stdout(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn pngs_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".png"))
        .collect();
    names.sort();
    names
}

// 1. Hangs and unbounded work: counts derived from user numbers are bounded.

#[test]
fn a_frame_interval_below_a_step_or_a_million_rows_is_refused() {
    let dir = temp_dir("rows");
    let tiny = write_scene(&dir, "tiny.toml", &column().set("time.frame_interval", 1e-30));
    let output = tamshy(&["run", &tiny, "--time", "0.01"]);
    assert_clean_failure(&output, &["tiny.toml", "time.frame_interval = 1e-30", ">= 1e-5"]);
    let below_step = column().set("time.frame_interval", 2e-5).set("time.dt_min", 5e-5);
    let path = write_scene(&dir, "below_step.toml", &below_step);
    assert_clean_failure(&tamshy(&["run", &path]), &["time.frame_interval = 2e-5", ">= time.dt_min = 5e-5"]);
    // The shortest frames are allowed, but 100 s of them is ten million rows.
    let many = write_scene(&dir, "many.toml", &column().set("time.frame_interval", 1e-5));
    let output = tamshy(&["run", &many, "--time", "100"]);
    assert_clean_failure(&output, &["1e7 statistics rows", "at most 1000000", "time.frame_interval"]);
    let output = tamshy(&["run", "hydrostatic", "--steps", "100000000000"]);
    assert_clean_failure(&output, &["--steps", "at most 10000000 steps"]);
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--steps", "0"]), &["--steps must be at least 1"]);
}

#[test]
fn devices_huge_files_and_directories_are_not_read_as_scenes() {
    for device in ["/dev/zero", "/dev/urandom"] {
        if Path::new(device).exists() {
            assert_clean_failure(&tamshy(&["run", device]), &[device, "not a regular file"]);
        }
    }
    let dir = temp_dir("large");
    let large = dir.join("large.toml");
    std::fs::write(&large, vec![b'#'; 2 << 20]).unwrap();
    assert_clean_failure(&tamshy(&["run", large.to_str().unwrap()]), &["large.toml", "2097152 bytes", "at most"]);
    assert_clean_failure(&tamshy(&["run", dir.to_str().unwrap()]), &["a directory"]);
    let script = dir.join("stir.toml");
    std::fs::write(&script, vec![b'#'; 2 << 20]).unwrap();
    let output = tamshy(&["render", "hydrostatic", "--stir", script.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_clean_failure(&output, &["stir.toml", "a stir script file is at most"]);
}

// 3. Every command that steps stops on a fault with the same diagnostic as `run`.

#[test]
fn render_stops_on_a_fault_with_the_run_diagnostic() {
    let dir = temp_dir("render-fault");
    // Gravity at its bound with c0 = 20 m/s: the density cuts drive dt below dt_min at once.
    let scene = write_scene(&dir, "crushed.toml", &column().set("forces.gravity", [0.0, -1e4, 0.0]));
    let run = tamshy(&["run", &scene, "--time", "0.05"]);
    assert_clean_failure(&run, &["the run stopped", "fell below time.dt_min"]);
    let out = dir.join("frames");
    let render = tamshy(&[
        "render",
        &scene,
        "--time",
        "0.05",
        "--fps",
        "100",
        "--size",
        "64x48",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_clean_failure(&render, &["the run stopped", "fell below time.dt_min", "was written before it"]);
    assert!(!stdout(&render).contains("rendered"), "no summary of a render that stopped: {}", stdout(&render));
    let diagnostic = |output: &std::process::Output| {
        let text = stderr(output);
        text.lines().find(|l| l.contains("the run stopped")).unwrap_or_default().to_owned()
    };
    assert_eq!(diagnostic(&render), diagnostic(&run), "render says what run says");
    assert_eq!(pngs_in(&out), ["frame_00000.png"], "only the frames before the fault");
}

// 4. A domain far from the origin: positions are stored relative to it.

#[test]
fn a_shifted_domain_gives_the_same_physics() {
    let run = |offset: f64| {
        let scene = column_at([offset; 3]).scene().unwrap();
        let mut world = World::new(gpu(), &scene).unwrap();
        world.advance_to(0.05);
        (world.statistics(), world.read_particles())
    };
    let (reference, reference_particles) = run(0.0);
    for offset in [1e4, 1e7] {
        let (stats, particles) = run(offset);
        assert!(stats.fault.is_none(), "offset {offset}: {:?}", stats.fault);
        assert!(
            stats.steps.abs_diff(reference.steps) <= 1,
            "offset {offset}: {} vs {} steps",
            stats.steps,
            reference.steps
        );
        let close = |a: f64, b: f64, tolerance: f64| (a - b).abs() <= tolerance;
        assert!(close(stats.max_speed, reference.max_speed, 1e-4), "offset {offset}: {stats:?} vs {reference:?}");
        assert!(close(stats.density_error_max, reference.density_error_max, 1e-4), "offset {offset}");
        assert!(close(stats.density_error_mean, reference.density_error_mean, 1e-5), "offset {offset}");
        // The file coordinates come back with the offset added, particle by particle (by id).
        let by_id = |snapshot: &tamshy::sim::ParticleSnapshot| {
            let mut order: Vec<usize> = (0..snapshot.id.len()).collect();
            order.sort_by_key(|&i| snapshot.id[i]);
            order.into_iter().map(|i| snapshot.file_position(i)).collect::<Vec<_>>()
        };
        let (expected, actual) = (by_id(&reference_particles), by_id(&particles));
        for (id, (a, e)) in actual.iter().zip(&expected).enumerate() {
            let e = *e + glam::DVec3::splat(offset);
            assert!((*a - e).length() < 1e-4, "offset {offset}, particle {id}: {a} vs {e}");
        }
    }
}

#[test]
fn exports_of_a_far_domain_are_in_file_coordinates() {
    let dir = temp_dir("far-export");
    let o = 1e7;
    let path = write_scene(&dir, "far.toml", &column_at([o, 0.0, 0.0]));
    let exports = dir.join("exports");
    let output = tamshy(&["run", &path, "--steps", "1", "--export", "csv", "--out", exports.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(exports.join("frame_000000.csv")).unwrap();
    let first = text.lines().nth(1).unwrap();
    let x: f64 = first.split(',').nth(2).unwrap().parse().unwrap();
    assert!((x - (o + 0.00625)).abs() < 1e-6, "{first}");
}

// 5. Physically meaningless values are refused at load, with the key.

#[test]
fn meaningless_values_are_refused_with_their_key() {
    let dir = temp_dir("meaningless");
    let fast = column().clear_blocks().add_block(vec![
        entry("shape", "box"),
        entry("min", [0.0, 0.0, 0.0]),
        entry("max", [0.1, 0.2, 0.1]),
        entry("velocity", [1e30, 0.0, 0.0]),
    ]);
    let cases = [
        ("velocity.toml", fast, vec!["fluid.blocks[0].velocity", "1e30", "between -10000 and 10000"]),
        ("density.toml", column().set("fluid.rest_density", 1e30), vec!["fluid.rest_density = 1e30", "[0.1, 100000]"]),
        (
            "sound.toml",
            column().set("solver.sound_speed", 1e6),
            vec!["solver.sound_speed", "could not take a single step", "time.dt_min"],
        ),
        (
            "viscous.toml",
            column().set("viscosity.kinematic", 1.0).set("time.dt_min", 1e-4),
            vec!["viscosity.kinematic", "viscous step"],
        ),
    ];
    for (name, text, expected) in cases {
        let path = write_scene(&dir, name, &text);
        let output = tamshy(&["run", &path]);
        let mut all = vec![name];
        all.extend(expected);
        assert_clean_failure(&output, &all);
    }
    // A speed that passes the bound but makes the first step shorter than dt_min.
    let thrown = column().clear_blocks().add_block(vec![
        entry("shape", "box"),
        entry("min", [0.0, 0.0, 0.0]),
        entry("max", [0.1, 0.2, 0.1]),
        entry("velocity", [9000.0, 0.0, 0.0]),
    ]);
    let path = write_scene(&dir, "thrown.toml", &thrown.set("time.dt_min", 1e-6));
    assert_clean_failure(&tamshy(&["run", &path]), &["fluid.blocks[0].velocity", "initial speed 9000 m/s"]);
}

#[test]
fn a_too_soft_sound_speed_says_to_raise_it() {
    let dir = temp_dir("soft");
    let scene = write_scene(&dir, "soft.toml", &column().set("solver.sound_speed", 0.5));
    let output = tamshy(&["run", &scene, "--time", "0.3"]);
    assert_clean_failure(&output, &["the run stopped", "too soft", "Raise solver.sound_speed"]);
}

// 6. Keys and options that would be ignored are refused.

#[test]
fn ignored_keys_and_options_are_refused() {
    let dir = temp_dir("ignored");
    let fixed = column().set("time.mode", "fixed").set("time.dt", 1e-4).set("time.dt_max", 1e-3);
    let path = write_scene(&dir, "fixed.toml", &fixed);
    assert_clean_failure(&tamshy(&["run", &path]), &["time.dt_max is not allowed for mode = \"fixed\""]);
    let path = write_scene(&dir, "periodic.toml", &column().set("domain.periodic", ["x", "x"]));
    assert_clean_failure(&tamshy(&["run", &path]), &["domain.periodic", "x axis twice"]);
    let exports = dir.join("exports");
    let output = tamshy(&["run", "hydrostatic", "--export", "csv", "--out", exports.to_str().unwrap(), "--every", "0"]);
    assert_clean_failure(&output, &["--every", "0"]);
    assert_clean_failure(&tamshy(&["view", "--max-substeps", "0"]), &["--max-substeps", "0"]);
    let output = tamshy(&["run", "dam_break", "--particles", "1"]);
    assert_clean_failure(&output, &["1 particle would make the spacing", "smallest side", "at least about"]);
}

// 7. Stale numbered files of an earlier, longer run.

#[test]
fn stale_frames_and_exports_are_refused_or_replaced() {
    let dir = temp_dir("stale");
    let frames = dir.join("frames");
    std::fs::create_dir_all(&frames).unwrap();
    std::fs::write(frames.join("frame_00099.png"), b"old").unwrap();
    std::fs::write(frames.join("notes.txt"), b"mine").unwrap();
    let out = frames.to_str().unwrap();
    let render = [
        "render",
        "hydrostatic",
        "--particles",
        "300",
        "--time",
        "0.05",
        "--fps",
        "20",
        "--size",
        "32x24",
        "--out",
        out,
    ];
    assert_clean_failure(&tamshy(&render), &["already holds 1 file", "frame_00099.png", "--overwrite"]);
    let mut overwrite = render.to_vec();
    overwrite.push("--overwrite");
    let output = tamshy(&overwrite);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(pngs_in(&frames), ["frame_00000.png", "frame_00001.png"]);
    assert!(frames.join("notes.txt").exists(), "files that are not frames stay");

    let exports = dir.join("exports");
    std::fs::create_dir_all(&exports).unwrap();
    std::fs::write(exports.join("frame_000042.csv"), b"old").unwrap();
    let out = exports.to_str().unwrap();
    let run = ["run", "hydrostatic", "--particles", "300", "--steps", "10", "--export", "csv", "--out", out];
    assert_clean_failure(&tamshy(&run), &["--out", "frame_000042.csv", "--overwrite"]);
    let mut overwrite = run.to_vec();
    overwrite.push("--overwrite");
    assert!(tamshy(&overwrite).status.success());
    assert!(!exports.join("frame_000042.csv").exists() && exports.join("frame_000001.csv").exists());
}

// 8. Output paths are checked before any work.

#[test]
fn output_paths_are_checked_before_any_work() {
    let dir = temp_dir("outputs");
    let file = dir.join("existing.txt");
    std::fs::write(&file, b"x").unwrap();
    let file = file.to_str().unwrap();
    let started = std::time::Instant::now();
    assert_clean_failure(&tamshy(&["report", "--full", "--out", file]), &["--out", "not a directory"]);
    assert_clean_failure(&tamshy(&["stress", "--out", file]), &["--out", "not a directory"]);
    let json = dir.to_str().unwrap();
    assert_clean_failure(
        &tamshy(&["bench-step", "--particles", "1000", "--json", json]),
        &["--json", "is a directory"],
    );
    assert_clean_failure(
        &tamshy(&["run", "hydrostatic", "--export", "vtk", "--out", file]),
        &["--out", "not a directory"],
    );
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--stats", json]), &["--stats", "is a directory"]);
    let shot = dir.join("missing/shot.png");
    let output = tamshy(&["view", "--frames", "2", "--screenshot", shot.to_str().unwrap()]);
    assert_clean_failure(&output, &["--screenshot", "does not exist"]);
    assert!(started.elapsed().as_secs_f64() < 30.0, "refused before the work: {:?}", started.elapsed());
}

// 9. Window sizes the adapter cannot present are refused, not a panic.

#[test]
fn oversized_windows_are_refused_without_a_panic() {
    for size in ["100000x100000", "70000x100", "20000x20000", "16385x100"] {
        let output = tamshy(&["view", "--size", size]);
        // 16385 fits an adapter whose textures reach 32768: then the window may open, which a
        // test machine without a display refuses cleanly too.
        assert_clean_failure(&output, &[]);
        if size != "16385x100" {
            assert!(stderr(&output).contains("exceeds the adapter's largest texture"), "{}", stderr(&output));
        }
    }
    let output = tamshy(&["view", "--frames", "2", "--resize", "100000x100000"]);
    assert_clean_failure(&output, &["--resize 100000x100000", "largest texture"]);
}

// 13. Messages read well.

#[test]
fn numbers_counts_and_names_read_well() {
    let dir = temp_dir("messages");
    let path = write_scene(&dir, "tiny_spacing.toml", &column().set("fluid.spacing", 1e-30));
    let output = tamshy(&["run", &path]);
    assert_clean_failure(&output, &["fluid.spacing = 1e-30"]);
    assert!(!stderr(&output).contains("0.00000000"), "{}", stderr(&output));
    let output = tamshy(&["run", "dambreak"]);
    assert_clean_failure(&output, &["no scene `dambreak`", "Did you mean `dam_break`?", "hydrostatic"]);
    let script = dir.join("bad_stir.toml");
    std::fs::write(&script, "viewport = [10, 10]\n[[key]]\ntime = 0\ncursor = [1, 0]\npressed = maybe\n").unwrap();
    let output = tamshy(&["render", "hydrostatic", "--stir", script.to_str().unwrap()]);
    assert_clean_failure(&output, &["bad_stir.toml", "line 5, column 11"]);

    // One particle, one frame, and the span the frames really cover.
    let single = column().clear_blocks().add_box([0.0, 0.0, 0.0], [0.0125, 0.0125, 0.0125]);
    let path = write_scene(&dir, "single.toml", &single);
    let output = tamshy(&["run", &path, "--steps", "1"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stdout(&output).contains(": 1 particle,") && stdout(&output).contains("in 1 step,"), "{}", stdout(&output));
    let out = dir.join("one");
    let output = tamshy(&["render", &path, "--time", "0", "--size", "32x24", "--out", out.to_str().unwrap()]);
    assert!(
        stdout(&output).contains("rendered 1 frame of") && stdout(&output).contains("(1 particle,"),
        "{}",
        stdout(&output)
    );
    let out = dir.join("span");
    let args =
        ["render", "hydrostatic", "--particles", "300", "--time", "0.99", "--fps", "4", "--size", "32x24", "--out"];
    let output = tamshy(&[&args[..], &[out.to_str().unwrap()]].concat());
    assert!(stdout(&output).contains("t = 0 to 0.75 s"), "{}", stdout(&output));
}

#[test]
fn progress_is_logged_when_stderr_is_not_a_terminal() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_tamshy"))
        .args(["run", "hydrostatic", "--particles", "300", "--steps", "30"])
        .env("TAMSHY_PROGRESS_SECONDS", "0")
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let lines = stderr(&output).lines().filter(|l| l.starts_with("progress: [")).count();
    assert!(lines >= 3, "a progress line per row: {}", stderr(&output));
}

// What a second look with bad input found.

#[test]
fn respaced_scenes_pass_the_same_checks_as_loaded_ones() {
    let dir = temp_dir("respaced");
    // A fixed dt at 0.9x the CFL bound at rest of the column's spacing: finer spacings undercut it.
    let fixed = column().set("time.mode", "fixed").set("time.dt", 0.9 * 0.3 * 0.025 / 20.0);
    let path = write_scene(&dir, "fixed.toml", &fixed);
    assert!(tamshy(&["run", &path, "--steps", "1"]).status.success());
    assert_clean_failure(&tamshy(&["run", &path, "--particles", "20000", "--steps", "1"]), &["time.dt", "CFL bound"]);
    let slow = write_scene(&dir, "dt_min.toml", &column().set("time.dt_min", 3.6e-4));
    assert_clean_failure(
        &tamshy(&["run", &slow, "--particles", "20000", "--steps", "1"]),
        &["time.dt_min", "first stable step"],
    );
}

#[test]
fn far_coordinates_fields_and_tiny_frames_are_refused() {
    let dir = temp_dir("far");
    let path = write_scene(&dir, "far.toml", &column_at([1e15, 0.0, 0.0]));
    assert_clean_failure(&tamshy(&["run", &path]), &["domain.min", "no longer resolve", "fluid.spacing"]);
    let point = |center: [f64; 3], radius: f64| {
        column().add_field(vec![
            entry("kind", "point"),
            entry("center", center),
            entry("strength", 5.0),
            entry("radius", radius),
        ])
    };
    let path = write_scene(&dir, "point.toml", &point([1e20, 0.1, 0.05], 1e21));
    assert_clean_failure(&tamshy(&["run", &path]), &["forces.fields[0].center", "domain diagonals"]);
    let path = write_scene(&dir, "short.toml", &point([2.0, 0.1, 0.05], 0.5));
    assert_clean_failure(&tamshy(&["run", &path]), &["forces.fields[0].radius", "does not reach the domain"]);
    let region = column().add_field(vec![
        entry("kind", "damping"),
        entry("rate", 1.0),
        entry("region_min", [5.0, 5.0, 5.0]),
        entry("region_max", [6.0, 6.0, 6.0]),
    ]);
    let path = write_scene(&dir, "region.toml", &region);
    assert_clean_failure(&tamshy(&["run", &path]), &["region_min", "outside the domain"]);
    let tiny = column().set("time.frame_interval", 1e-6).set("time.dt_min", 1e-9);
    let path = write_scene(&dir, "tiny.toml", &tiny);
    assert_clean_failure(&tamshy(&["run", &path]), &["time.frame_interval = 1e-6", ">= 1e-5"]);
    let fixed = column().set("time.mode", "fixed").set("time.dt", 1e-4).set("time.dt_min", 1e-3);
    let path = write_scene(&dir, "fixed.toml", &fixed);
    assert_clean_failure(&tamshy(&["run", &path]), &["time.dt: time.dt = 0.0001 is out of range", "time.dt_min"]);
}

#[test]
fn short_frames_print_their_times_and_options_need_what_they_modify() {
    let dir = temp_dir("short-frames");
    let path = write_scene(&dir, "short.toml", &column().set("time.frame_interval", 1e-5));
    let output = tamshy(&["run", &path, "--time", "3e-5"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stdout(&output).contains("2.000e-5") && stdout(&output).contains("done: 3.000e-5 s"),
        "{}",
        stdout(&output)
    );
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--every", "2"]), &["--export"]);
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--out", "somewhere"]), &["--export"]);
    assert_clean_failure(&tamshy(&["view", "--frames", "0"]), &["--frames", "0"]);
    let output = tamshy(&["render", "hydrostatic", "--camera", "0,89,1"]);
    assert_clean_failure(&output, &["strictly between -89° and 89°"]);
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_tamshy"))
        .args(["run", "hydrostatic", "--particles", "300", "--steps", "10"])
        .env("TAMSHY_PROGRESS_SECONDS", "1e20")
        .output()
        .unwrap();
    assert!(output.status.success() && !stderr(&output).contains("panicked"), "{}", stderr(&output));
    assert!(stderr(&output).contains("TAMSHY_PROGRESS_SECONDS = `1e20`"), "{}", stderr(&output));
}
