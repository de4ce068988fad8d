//! Overlays drawn with the fluid, each a `Layer` (src/render/layer.rs): today the domain box. A
//! colour legend or a text overlay goes here.

pub mod domain_box;
