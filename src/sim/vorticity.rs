//! The vorticity ω = ∇ × v of a World's particles, computed on request (the vorticity colour
//! mode asks once per drawn frame), never as part of the step:
//!
//! ```text
//! ω_i = γ V Σ_j (v_i − v_j) × ∇W_ij,   V = m/ρ0,  γ the lattice's gradient calibration
//! ```
//!
//! (2Ω inside a fluid spinning rigidly at Ω). It is one neighbour pass, shaders/measure/vorticity.wgsl,
//! the same WGSL PBF's vorticity confinement runs inside its step, over the state the last step's
//! neighbour search sorted: `sorted_position` and `sorted_velocity` with the cells they were
//! sorted into, which is the state that step started from (for PBF, the projected state after
//! XSPH). Its output `vorticity` (ω, |ω|) is indexed like `position`, since the step writes its
//! result back in the sorted order. A `Vorticity` owns that buffer and the pass, so a World that is
//! never asked for its vorticity has neither. The f64 twin is src/reference/vorticity.rs.

use super::buffers::{BufferSpec, BufferTable};
use super::neighbours::NEIGHBOUR_LOOP;
use super::program::{domain_boundary, scene_flags, Composer};
use super::{SimError, World};
use crate::boundary::BoundarySet;
use crate::gpu::binding::NamedBuffer;
use crate::gpu::compute::{BoundPass, ComputeKernel, Workgroups};
use crate::gpu::readback::read_pod;
use crate::scene::Scene;
use bytemuck::{Pod, Zeroable};

/// Host mirror of `VorticityParams` in shaders/measure/vorticity.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct VorticityParams {
    /// V = m / ρ0.
    pub volume: f32,
    pub gradient_calibration: f32,
    pub _pad: [u32; 2],
}

impl VorticityParams {
    pub fn new(scene: &Scene) -> Self {
        Self {
            volume: (scene.particle_mass() / scene.fluid.rest_density) as f32,
            gradient_calibration: scene.gradient_calibration() as f32,
            _pad: [0; 2],
        }
    }
}

/// The modules the vorticity pass is composed of (PBF's confinement composes the same).
pub fn modules() -> Vec<&'static str> {
    [&NEIGHBOUR_LOOP[..], &["measure/vorticity"]].concat()
}

/// The pass's own buffers (PBF's confinement adds the same to its step): its output `vorticity`,
/// (ω, |ω|) per particle, and its parameters.
pub fn buffers(params: &VorticityParams, particles: u32) -> [BufferSpec; 2] {
    [BufferSpec::per_particle("vorticity", 16, particles), BufferSpec::uniform("vorticity_params", params)]
}

/// The vorticity pass of one World and the buffers it owns.
pub struct Vorticity {
    buffers: BufferTable,
    pass: BoundPass,
    particles: u32,
}

impl Vorticity {
    /// The pass over `world`'s buffers, built on `device` (the World's), with its own output of
    /// one vec4 per particle: the size of `position`, so it fits wherever the World did.
    pub fn new(device: &wgpu::Device, world: &World) -> Result<Self, SimError> {
        let scene = world.scene();
        let particles = world.particle_count();
        let boundaries = BoundarySet::new(&domain_boundary(scene));
        let source = Composer::new(scene_flags(scene), &boundaries).compose(&modules())?;
        let program = |e: crate::gpu::binding::BindingError| SimError::Program(e.to_string());
        let kernel =
            ComputeKernel::new(device, "vorticity", &source, "main", world.workgroup_size()).map_err(program)?;
        let buffers = BufferTable::allocate(device, &buffers(&VorticityParams::new(scene), particles));
        let group =
            kernel.bind(device, |name| buffers.named(name).or_else(|| world.named_buffer(name))).map_err(program)?;
        let size = Workgroups::for_items(particles, kernel.workgroup_size());
        Ok(Self { buffers, pass: BoundPass { kernel, group, size, indirect: None }, particles })
    }

    /// Records the pass: `vorticity` then holds ω of the World's last sorted state.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder) {
        if self.particles == 0 {
            return;
        }
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("vorticity"), timestamp_writes: None });
        self.pass.encode(&mut pass);
    }

    /// (ω, |ω|) per particle, indexed like the World's `position`.
    pub fn buffer(&self) -> NamedBuffer<'_> {
        self.buffers.named("vorticity").expect("the pass owns its output")
    }

    /// Runs the pass and reads (ω, |ω|) back, waiting for the GPU.
    pub fn measure(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Vec<[f32; 4]> {
        let mut encoder = device.create_command_encoder(&Default::default());
        self.encode(&mut encoder);
        queue.submit([encoder.finish()]);
        read_pod(device, queue, self.buffers.buffer("vorticity"), self.particles as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout_with, host_layout};

    #[test]
    fn the_parameters_match_the_wgsl() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/dam_break.toml");
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let layout = host_layout!(VorticityParams { volume, gradient_calibration });
        assert_layout_with(&modules(), &scene_flags(&scene), "VorticityParams", layout);
    }
}
