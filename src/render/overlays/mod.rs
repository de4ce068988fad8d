//! Overlays drawn with the fluid, each a `Layer` (src/render/layer.rs): the domain box and the
//! scene's solids in the scene, and in front of everything the colour legend and the caption,
//! pictures drawn on the CPU (text.rs) and put on the frame by picture.rs.

pub mod caption;
pub mod domain_box;
pub mod legend;
pub mod picture;
pub mod solids;
pub mod text;
