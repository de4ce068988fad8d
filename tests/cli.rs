//! The `tamshy` binary as a user runs it: headless runs write statistics and exports, and bad input
//! (no adapter, a bad scene) ends with a clear message and a non-zero exit, never a panic.

mod common;

use common::{assert_clean_failure, stderr, tamshy};
use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    common::temp_dir(&format!("cli-{name}"))
}

#[test]
fn run_writes_statistics_and_exports() {
    let dir = temp_dir("run");
    let stats = dir.join("stats.csv");
    let exports = dir.join("exports");
    let output = tamshy(&[
        "run",
        "hydrostatic",
        "--particles",
        "800",
        "--steps",
        "30",
        "--stats",
        stats.to_str().unwrap(),
        "--export",
        "csv",
        "--out",
        exports.to_str().unwrap(),
        "--every",
        "2",
    ]);
    assert!(output.status.success(), "run failed: {}", stderr(&output));
    let csv = std::fs::read_to_string(&stats).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), tamshy::sim::FrameStats::CSV_HEADER);
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 4, "initial row + one per 10 steps");
    assert!(rows.last().unwrap().split(',').nth(3) == Some("30"), "30 steps recorded: {}", rows.last().unwrap());
    let frames: Vec<_> = std::fs::read_dir(&exports).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(frames.len(), 3, "frames 0 and 2, and the last (3), exported: {frames:?}");
    let text = std::fs::read_to_string(exports.join("frame_000002.csv")).unwrap();
    let particles = text.lines().skip(1).count();
    assert!((700..900).contains(&particles), "{particles} rows");
    assert!(text.lines().nth(1).unwrap().starts_with("0,"), "rows are in id order");
}

#[test]
fn a_missing_adapter_says_what_to_install() {
    // No Metal adapter exists on Linux (nor DX12): the same path as a machine with no driver.
    let backend = if cfg!(target_os = "macos") { "dx12" } else { "metal" };
    let output = tamshy(&["--backend", backend, "run", "hydrostatic", "--steps", "1"]);
    assert_clean_failure(&output, &["no GPU adapter found", "mesa-vulkan-drivers"]);
    let output = tamshy(&["--backend", backend, "adapters"]);
    assert_clean_failure(&output, &["no GPU adapter found"]);
}

#[test]
fn a_bad_scene_names_file_and_key() {
    let dir = temp_dir("bad");
    let path = dir.join("broken.toml");
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/hydrostatic.toml"))
        .unwrap()
        .replacen("spacing = 0.025", "spacing = -0.025", 1);
    assert!(text.contains("spacing = -0.025"));
    std::fs::write(&path, text).unwrap();
    let output = tamshy(&["run", path.to_str().unwrap()]);
    assert_clean_failure(&output, &["broken.toml", "fluid.spacing", "> 0"]);
    let output = tamshy(&["run", "no_such_scene"]);
    assert_clean_failure(
        &output,
        &["no scene `no_such_scene`", "The shipped scenes: bowl_pour, cylinder_channel, dam_break"],
    );
    let output = tamshy(&["run", "hydrostatic", "--time=-1"]);
    assert_clean_failure(&output, &["--time"]);
}
