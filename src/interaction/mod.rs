//! The mouse: a ray from the camera through the cursor that grabs the dynamic body it hits
//! (`grab.rs`) or else stirs the fluid (the force recorded as a GPU pass only while active), and
//! scripted cursor paths for headless runs and tests, which go through the same ray code and
//! the same `CursorTool` as the window.

pub mod grab;
pub mod script;
pub mod stir;

pub use grab::{CursorTool, Grab};
pub use script::{ScriptedStir, StirKey, StirScript};
pub use stir::{Stir, StirMode, StirSettings};
