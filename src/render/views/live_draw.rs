//! A draw of one instance (or one vertex) per live particle, its count read by the GPU from the
//! World's `population` (src/sim/flow.rs): in a scene with emitters or drains the count changes
//! on the GPU between frames, and the slots past it hold no particle. The count is copied into
//! the draw's indirect arguments before each pass that draws it, so no frame waits on a read.

use crate::sim::flow::POPULATION;
use crate::sim::World;
use wgpu::util::DeviceExt;

/// What a particle is in the draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PerParticle {
    /// An instance of this many vertices (an impostor's quad).
    Instance { vertices: u32 },
    /// A vertex (a point list).
    Vertex,
}

pub struct LiveDraw {
    arguments: wgpu::Buffer,
    population: wgpu::Buffer,
    per_particle: PerParticle,
    /// Whether the World has slots at all (an empty one draws nothing).
    any: bool,
}

impl LiveDraw {
    pub fn new(device: &wgpu::Device, world: &World, per_particle: PerParticle) -> Self {
        let vertices = match per_particle {
            PerParticle::Instance { vertices } => vertices,
            PerParticle::Vertex => 0,
        };
        let arguments = wgpu::util::DrawIndirectArgs {
            vertex_count: vertices,
            instance_count: 1,
            first_vertex: 0,
            first_instance: 0,
        };
        Self {
            arguments: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("live particles draw"),
                contents: arguments.as_bytes(),
                usage: wgpu::BufferUsages::INDIRECT | wgpu::BufferUsages::COPY_DST,
            }),
            population: world.buffer(POPULATION).expect("every World has its population").clone(),
            per_particle,
            any: world.particle_count() > 0,
        }
    }

    /// Copies the live count into the arguments: before the pass that draws.
    pub fn prepare(&self, encoder: &mut wgpu::CommandEncoder) {
        let offset = match self.per_particle {
            PerParticle::Instance { .. } => std::mem::offset_of!(wgpu::util::DrawIndirectArgs, instance_count),
            PerParticle::Vertex => std::mem::offset_of!(wgpu::util::DrawIndirectArgs, vertex_count),
        };
        // `Population::alive` is the buffer's first word.
        encoder.copy_buffer_to_buffer(&self.population, 0, &self.arguments, offset as u64, Some(4));
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.any {
            pass.draw_indirect(&self.arguments, 0);
        }
    }
}
