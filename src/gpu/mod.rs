//! GPU plumbing shared by the simulation and the renderer: device creation, WGSL assembly,
//! bindings by name, compute-kernel helpers and buffer readback.

pub mod binding;
pub mod compute;
pub mod context;
pub mod readback;
pub mod shader;
pub mod timestamps;

pub use compute::{ComputeKernel, Workgroups};
pub use context::{AdapterChoice, BackendChoice, GpuContext, GpuError, DEFAULT_WORKGROUP_SIZE, WORKGROUP_SIZES};
