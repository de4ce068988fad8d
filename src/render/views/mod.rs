//! Views of the fluid, each a `Layer` (src/render/layer.rs) with its own WGSL under
//! shaders/render/: today the sphere sprites. A screen-space surface or a surface mesh goes here
//! beside them.

pub mod sprites;
