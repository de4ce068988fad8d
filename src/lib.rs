//! Tamshy: real-time 3D SPH fluid simulation on the GPU (wgpu + WGSL compute shaders).

pub mod kernel;
pub mod reference;
pub mod scene;
