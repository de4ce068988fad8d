//! The mouse stir: a ray from the camera through the cursor, the force it exerts on the fluid
//! (recorded as a GPU pass only while active), and scripted cursor paths for headless runs and
//! tests, which go through the same ray code as the window.

pub mod script;
pub mod stir;

pub use script::{ScriptedStir, StirKey, StirScript};
pub use stir::{Stir, StirMode, StirSettings};
