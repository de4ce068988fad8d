//! Shared test setup: the GPU context (a missing adapter fails the test with the install hint,
//! never skips it) and scene helpers.
#![allow(dead_code)]

use std::sync::OnceLock;
use tamshy::gpu::{AdapterChoice, GpuContext};
use tamshy::scene::Scene;

/// One device for all tests of a binary: device creation on lavapipe costs ~100 ms.
pub fn gpu() -> &'static GpuContext {
    static CONTEXT: OnceLock<GpuContext> = OnceLock::new();
    CONTEXT.get_or_init(|| match GpuContext::headless(&AdapterChoice::default()) {
        Ok(ctx) => {
            eprintln!("adapter: {}", ctx.describe());
            ctx
        }
        Err(e) => panic!("GPU tests need an adapter: {e}"),
    })
}

pub fn scene_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes").join(name)
}

pub fn load_scene(name: &str) -> Scene {
    Scene::load(&scene_path(name)).unwrap_or_else(|e| panic!("{e}"))
}

pub fn scene_from(text: &str) -> Scene {
    Scene::from_toml_str(text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}
