//! Measuring the step: ms per step, particle-steps and neighbour interactions per second, GPU time
//! per pass from timestamp queries, memory per particle, the CPU reference at the same particle
//! count, and the renderer's frame rate. `cargo bench` (benches/step.rs) runs it over several
//! counts; `tamshy bench-step` measures one, or compares workgroup sizes at one. `solvers.rs`
//! compares the pressure solvers on one scene over simulated time (benches/solvers.rs).

pub mod cpu_reference;
pub mod gpu_step;
pub mod machine;
pub mod measurement;
pub mod render_fps;
pub mod report;
pub mod sizes;
pub mod solvers;
pub mod statistics;
pub mod suite;
pub mod workgroup_sweep;

pub use gpu_step::{StepTimingPlan, PROFILED_STEPS};
pub use machine::Machine;
pub use measurement::{measure, Measurement, MeasurementPlan, Outcome, Skipped};
pub use render_fps::RENDER_FRAMES;
pub use suite::SuiteReport;
