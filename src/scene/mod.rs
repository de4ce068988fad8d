//! Scenes: TOML files under assets/scenes describing a domain, fluid blocks and solver settings.
//!
//! - `model`: the validated types the simulation is built from;
//! - `file`: the TOML schema, `Scene::load` / `Scene::from_toml_str` and every range check;
//! - `spawn`: derived quantities (h, particle mass, grid size) and the initial particles;
//! - `catalogue`: scene look-up by name under assets/scenes;
//! - `text`: `SceneText`, the builder of scene files that tests and the stress suite write.
pub mod catalogue;
mod file;
mod model;
mod spawn;
pub mod text;

pub(crate) use file::{read_text_file, toml_error};
pub use file::{
    SceneError, MAX_DENSE_CELLS, MAX_FORCE_FIELDS, MAX_PARTICLES, MAX_SPACINGS_PER_AXIS, MAX_TEXT_FILE_BYTES,
};
pub use model::*;
pub use spawn::InitialParticles;
pub use text::SceneText;
