//! The stir pass (shaders/stir.wgsl): built the first time a stir becomes active, recorded between
//! the forces and the time step only while it is active.

use crate::gpu::compute::{uniform_buffer, workgroup_size_constant, BoundPass};
use crate::gpu::shader::{compose, Flags};
use crate::gpu::{ComputeKernel, Workgroups};
use crate::interaction::Stir;
use bytemuck::{Pod, Zeroable};

pub const STIR_MODULES: &[&str] = &["common", "stir"];

/// Host mirror of `StirParams` in shaders/stir.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct StirParams {
    pub origin: [f32; 3],
    pub radius: f32,
    pub direction: [f32; 3],
    pub speed: f32,
    pub mode: u32,
    pub response_time: f32,
    pub _pad: [u32; 2],
}

impl From<&Stir> for StirParams {
    fn from(stir: &Stir) -> Self {
        Self {
            origin: stir.ray.origin.to_array(),
            radius: stir.radius,
            direction: stir.ray.direction.normalize().to_array(),
            speed: stir.speed,
            mode: stir.mode.gpu_code(),
            response_time: stir.response_time(),
            _pad: [0; 2],
        }
    }
}

pub struct StirPass {
    pub uniform: wgpu::Buffer,
    pub pass: BoundPass,
}

impl StirPass {
    /// `bindings`: sim params, sorted position, sorted velocity, acceleration, step state; one
    /// invocation per particle in workgroups of `workgroup_size`.
    pub fn new(device: &wgpu::Device, bindings: [&wgpu::Buffer; 5], particles: u32, workgroup_size: u32) -> Self {
        let uniform = uniform_buffer(device, "stir params", &StirParams::default());
        let source = compose(STIR_MODULES, &Flags::new());
        let kernel =
            ComputeKernel::with_constants(device, "stir", &source, "main", &workgroup_size_constant(workgroup_size));
        let size = Workgroups::for_items(particles, workgroup_size);
        let [params, position, velocity, acceleration, state] = bindings;
        let group = kernel.bind(device, &[params, &uniform, position, velocity, acceleration, state]);
        Self { uniform, pass: BoundPass { kernel, group, size } }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn layout_matches_the_wgsl_struct() {
        assert_eq!(std::mem::size_of::<super::StirParams>(), 48);
    }
}
