//! Tamshy: real-time 3D SPH fluid simulation on the GPU (wgpu + WGSL compute shaders).

pub mod app;
pub mod bench;
pub mod boundary;
pub mod cli;
pub mod export;
pub mod flow;
pub mod gpu;
pub mod interaction;
pub mod kernel;
pub mod measurements;
pub mod output;
pub mod progress;
pub mod reference;
pub mod render;
pub mod report;
pub mod runner;
pub mod scene;
pub mod show;
pub mod sim;
pub mod stress;
