//! The simulation step on the GPU: one `World` owns the particle buffers, the scene-built
//! pipelines and the step's state, and advances them with no CPU round trip per step.

pub mod fault;
mod memory;
pub mod params;
pub mod plan;
mod profile;
mod scan;
pub mod sort;
pub mod stats;
mod stir;
mod world;

pub use fault::{DtLimit, Fault, FaultKind, FaultReport};
pub use memory::{MemoryEstimate, SimError};
pub use profile::{PassTimings, StageTime};
pub use stats::FrameStats;
pub use world::{GpuEvaluation, ParticleSnapshot, World};
