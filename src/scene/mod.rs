//! Scenes: TOML files under assets/scenes describing a domain, fluid blocks and solver settings.
mod model;
pub use model::*;
