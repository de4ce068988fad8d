//! Where scenes are found by name: `dam_break` is assets/scenes/dam_break.toml, looked up under
//! the current directory first, then under the crate directory the binary was built from; a path
//! that exists is taken as it is. The catalogue is the window's numbered scene list. A name that
//! matches nothing gets the list of shipped scenes and the closest name.

use std::path::{Path, PathBuf};

/// The shipped scenes under assets/scenes, alphabetical: what the window's number keys open.
pub fn catalogue() -> Vec<PathBuf> {
    let Some(directory) = scene_directories().find(|dir| dir.is_dir()) else {
        return vec![];
    };
    let mut scenes = scene_files(&directory);
    scenes.sort();
    scenes
}

/// The `.toml` files directly in `dir` (none if it cannot be read).
fn scene_files(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|entry| entry.path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect()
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

/// Every shipped scene's name as `resolve` takes it (`dam_break`, `validation/poiseuille`), sorted.
pub fn shipped_names() -> Vec<String> {
    let Some(root) = scene_directories().find(|dir| dir.is_dir()) else { return vec![] };
    let mut names: Vec<String> = [root.clone(), root.join("validation")]
        .iter()
        .flat_map(|dir| scene_files(dir))
        .filter_map(|path| Some(path.with_extension("").strip_prefix(&root).ok()?.to_string_lossy().replace('\\', "/")))
        .collect();
    names.sort();
    names
}

/// The message for a SCENE argument that is neither a file nor a shipped scene's name: the
/// closest shipped name (when one is close) and all of them.
pub fn unknown_scene(arg: &str) -> String {
    let names = shipped_names();
    let typed = arg.trim_end_matches(".toml").to_lowercase();
    let closest = names
        .iter()
        .map(|name| {
            // A validation scene also matches by its own name (`poiseuille`).
            let lower = name.to_lowercase();
            let own = lower.rsplit('/').next().unwrap_or(&lower);
            let similarity = |other: &str| strsim::normalized_damerau_levenshtein(&typed, other);
            // Ties (`dam_break`, `validation/dam_break`) go to the closer full name.
            ((similarity(&lower).max(similarity(own)), similarity(&lower)), name)
        })
        .max_by(|a, b| a.0 .0.total_cmp(&b.0 .0).then(a.0 .1.total_cmp(&b.0 .1)))
        .filter(|((similarity, _), _)| *similarity >= 0.5)
        .map(|(_, name)| format!(" Did you mean `{name}`?"))
        .unwrap_or_default();
    format!(
        "no scene `{arg}`: it is not a file, nor the name of a scene in assets/scenes.{closest} The shipped scenes: {}",
        names.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_typo_gets_the_closest_shipped_name() {
        let message = unknown_scene("dambreak");
        assert!(message.contains("Did you mean `dam_break`?"), "{message}");
        assert!(message.contains("hydrostatic") && message.contains("validation/poiseuille"), "{message}");
        assert!(!unknown_scene("zzzzzzzzzzzz").contains("Did you mean"));
        assert!(unknown_scene("poiseuille").contains("Did you mean `validation/poiseuille`?"));
    }
}
