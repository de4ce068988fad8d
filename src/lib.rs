//! Tamshy: real-time 3D SPH fluid simulation on the GPU (wgpu + WGSL compute shaders).

pub mod boundary;
pub mod cli;
pub mod dump;
pub mod gpu;
pub mod kernel;
pub mod reference;
pub mod runner;
pub mod scene;
pub mod sim;
