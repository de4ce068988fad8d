//! Shared test setup: the GPU context (a missing adapter fails the test with the install hint,
//! never skips it) and scene helpers.
#![allow(dead_code)]

pub mod incompressible;

use std::sync::OnceLock;
use tamshy::gpu::{AdapterChoice, GpuContext};
use tamshy::scene::{Scene, SceneText};

/// One device for all tests of a binary: device creation on lavapipe costs ~100 ms.
///
/// wgpu's GL backend serves every thread through one context behind a lock with a timeout, so
/// the harness's parallel tests sharing this device panic inside wgpu-hal ("Could not lock
/// adapter context"). On a GL adapter the tests therefore run only one at a time, and say so
/// otherwise.
pub fn gpu() -> &'static GpuContext {
    static CONTEXT: OnceLock<GpuContext> = OnceLock::new();
    CONTEXT.get_or_init(|| match GpuContext::headless(&AdapterChoice::default()) {
        Ok(ctx) if ctx.info.backend == wgpu::Backend::Gl && !one_test_at_a_time() => panic!(
            "the adapter is a GL one ({}), whose single context the tests running in parallel time out on: \
             install a Vulkan driver (Debian: mesa-vulkan-drivers, Mesa's lavapipe) or run the tests one at a time \
             (RUST_TEST_THREADS=1 cargo test --release)",
            ctx.describe()
        ),
        Ok(ctx) => {
            eprintln!("adapter: {}", ctx.describe());
            ctx
        }
        Err(e) => panic!("GPU tests need an adapter: {e}"),
    })
}

/// Whether the harness runs one test at a time (`--test-threads 1` or `RUST_TEST_THREADS=1`).
fn one_test_at_a_time() -> bool {
    let args: Vec<String> = std::env::args().collect();
    let flag = args.iter().any(|a| a == "--test-threads=1")
        || args.windows(2).any(|w| w[0] == "--test-threads" && w[1] == "1");
    flag || std::env::var("RUST_TEST_THREADS").is_ok_and(|n| n.trim() == "1")
}

pub fn scene_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes").join(name)
}

pub fn load_scene(name: &str) -> Scene {
    Scene::load(&scene_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs the `tamshy` binary with `args`.
pub fn tamshy(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tamshy")).args(args).output().expect("the tamshy binary runs")
}

pub fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The run failed with a message containing every `expected` text, and not with a panic.
pub fn assert_clean_failure(output: &std::process::Output, expected: &[&str]) {
    let err = stderr(output);
    assert!(!output.status.success(), "expected a failure, got success; stderr: {err}");
    assert!(!err.contains("panicked"), "a panic instead of a message: {err}");
    for text in expected {
        assert!(err.contains(text), "message lacks `{text}`: {err}");
    }
}

/// A path under the temp directory, unique to this test process, with nothing at it yet.
pub fn fresh_path(name: &str) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("tamshy-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&path);
    path
}

/// An empty directory under the temp directory, unique to this test process.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = fresh_path(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 0.1 × 0.2 × 0.1 m column in a 0.4 × 0.25 × 0.1 m box at spacing 0.0125 (1 280 particles),
/// WCSPH at c0 = 20 m/s with artificial viscosity 0.05: small enough for any test that steps.
pub fn column() -> SceneText {
    SceneText::new()
        .set("domain.max", [0.4, 0.25, 0.1])
        .set("fluid.spacing", 0.0125)
        .clear_blocks()
        .add_box([0.0, 0.0, 0.0], [0.1, 0.2, 0.1])
        .set("viscosity.artificial", 0.05)
}

/// The share of RGBA pixels in the solids' warm grey (shaders/render/solids.wgsl: sRGB
/// (0.66, 0.6, 0.52) times a shading factor; encoded to sRGB the factor keeps the channels'
/// ratios to within a few hundredths). The fluid's colour maps, the background and the domain
/// box are far from those ratios.
pub fn solid_share(pixels: &[u8]) -> f64 {
    let grey = pixels
        .chunks_exact(4)
        .filter(|p| {
            let (r, g, b) = (p[0] as f64, p[1] as f64, p[2] as f64);
            r > 40.0 && (g / r - 0.6 / 0.66).abs() < 0.03 && (b / r - 0.52 / 0.66).abs() < 0.04
        })
        .count();
    grey as f64 / (pixels.len() / 4) as f64
}
