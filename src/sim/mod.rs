//! The simulation step on the GPU. A scene becomes a `StepProgram` (the ordered entries of the
//! step and the named buffers they bind, plain data); one `World` builds it on a device, owns the
//! buffers and the step's state, and advances them with no CPU round trip per step.
//!
//! - `program/`: the program, its composition for a scene, its GPU build, iteration loops;
//! - `buffers.rs`: the table of named buffers, which also feeds the memory estimate;
//! - `neighbours/`: the neighbour search (cell keys, counting sort, scan, reorder);
//! - `solver/`: the pressure solvers behind one trait (SESPH, WCSPH, DFSPH, PBF);
//! - `checkpoint.rs`: a World's state as bytes, to resume a run bit for bit;
//! - `params.rs`, `stats.rs`, `fault.rs`, `profile.rs`, `stir.rs`: host mirrors and readouts;
//! - `measure.rs`: the probes' and the solids' loads readouts, for scenes that have them;
//! - `vorticity.rs`: the vorticity ω = ∇ × v of the particles, on request (the colour mode's).
//!
//! The boundary models the step calls are in src/boundary/. The simulation knows nothing of
//! windows, cameras or input: the stir reaches it as plain parameters (`StirForce`).

pub mod bodies;
pub mod buffers;
pub mod checkpoint;
pub mod fault;
pub mod flow;
pub mod measure;
mod memory;
pub mod neighbours;
pub mod params;
mod profile;
pub mod program;
pub mod solver;
pub mod stats;
pub mod stir;
pub mod vorticity;
mod world;

pub use checkpoint::Checkpoint;
pub use fault::{DtLimit, Fault, FaultKind, FaultReport};
pub use measure::ProbeReading;
pub use memory::{format_bytes, MemoryEstimate, SimError};
pub use profile::{PassTimings, StageTime};
pub use stats::FrameStats;
pub use stir::{StirForce, StirPattern};
pub use vorticity::Vorticity;
pub use world::{GpuEvaluation, ParticleSnapshot, World};
