//! Where scenes are found by name: `dam_break` is assets/scenes/dam_break.toml, looked up under
//! the current directory first, then under the crate directory the binary was built from; a path
//! that exists is taken as it is. The catalogue is the window's numbered scene list.

use std::path::{Path, PathBuf};

/// The shipped scenes under assets/scenes, alphabetical: what the window's number keys open.
pub fn catalogue() -> Vec<PathBuf> {
    let Some(directory) = scene_directories().find(|dir| dir.is_dir()) else {
        return vec![];
    };
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(directory)
        .into_iter()
        .flatten()
        .flatten()
        .map(|entry| entry.path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    scenes
}

/// A scene argument is a path if one exists there, else a name under assets/scenes (with or
/// without `.toml`; `validation/poiseuille` names a validation case's scene).
pub fn resolve(arg: &str) -> PathBuf {
    let direct = Path::new(arg);
    if direct.exists() {
        return direct.to_path_buf();
    }
    let file = if arg.ends_with(".toml") { arg.to_string() } else { format!("{arg}.toml") };
    scene_directories().map(|dir| dir.join(&file)).find(|candidate| candidate.exists()).unwrap_or(direct.to_path_buf())
}

/// Where scene names are looked up, in order.
fn scene_directories() -> impl Iterator<Item = PathBuf> {
    [Path::new("."), Path::new(env!("CARGO_MANIFEST_DIR"))].into_iter().map(|root| root.join("assets/scenes"))
}
