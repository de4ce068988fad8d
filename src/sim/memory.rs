//! GPU memory a scene needs, computed from its program's buffer table (src/sim/buffers.rs) and
//! checked against the adapter before anything is allocated.

use super::buffers::{BufferSpec, Extent};
use super::program::StepProgram;
use crate::gpu::shader::ShaderError;
use crate::gpu::DEFAULT_WORKGROUP_SIZE;
use crate::scene::Scene;
use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub struct MemoryEstimate {
    pub particles: u32,
    /// The particle slots are a scene's `flow.capacity` (its emitters' and drains'), not its
    /// initial particles: the advice is then to lower the capacity.
    pub from_capacity: bool,
    /// Every buffer of the program.
    pub total_bytes: u64,
    /// The per-particle buffers' element sizes added up.
    pub per_particle_bytes: u64,
    /// The grid's buffers (cell starts and the scan's block sums).
    pub grid_bytes: u64,
    /// The largest single buffer (each is bound whole to one binding).
    pub largest_binding: (String, u64),
}

impl MemoryEstimate {
    /// The memory of `scene`'s step with `particles` particles (particle passes at the default
    /// workgroup size).
    pub fn new(scene: &Scene, particles: u32) -> Result<Self, ShaderError> {
        Ok(Self::of(&StepProgram::for_scene(scene, particles, DEFAULT_WORKGROUP_SIZE)?.buffers, particles))
    }

    /// The memory of these buffers.
    pub fn of(buffers: &[BufferSpec], particles: u32) -> Self {
        let sum = |extent: Extent| buffers.iter().filter(|b| b.extent == extent).map(BufferSpec::bytes).sum::<u64>();
        // A per-particle buffer can hold several elements a particle (the neighbour list).
        let per_particle = |b: &BufferSpec| match particles {
            0 => b.element_bytes(),
            n => b.bytes() / n as u64,
        };
        let per_particle_bytes = buffers.iter().filter(|b| b.extent == Extent::Particles).map(per_particle).sum();
        // The first of the largest: the position buffer among the vec4 arrays of equal size.
        let largest = buffers.iter().fold(None::<&BufferSpec>, |best, b| match best {
            Some(best) if best.bytes() >= b.bytes() => Some(best),
            _ => Some(b),
        });
        Self {
            particles,
            from_capacity: false,
            total_bytes: buffers.iter().map(BufferSpec::bytes).sum(),
            per_particle_bytes,
            grid_bytes: sum(Extent::Cells),
            largest_binding: largest.map_or((String::new(), 0), |b| (b.name.clone(), b.bytes())),
        }
    }

    /// What the buffers were sized for, as the messages say it.
    fn counted(&self) -> String {
        if self.from_capacity {
            format!("{} particle slots (flow.capacity)", self.particles)
        } else {
            format!("{} particles", self.particles)
        }
    }

    /// Refuses a scene whose buffers exceed what the adapter can bind or allocate.
    pub fn check(&self, limits: &wgpu::Limits) -> Result<(), SimError> {
        let (name, bytes) = &self.largest_binding;
        let binding_limit = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        if *bytes > binding_limit {
            return Err(SimError::TooLarge {
                estimate: self.clone(),
                buffer: name.clone(),
                buffer_bytes: *bytes,
                limit: binding_limit,
            });
        }
        Ok(())
    }
}

#[derive(Debug)]
pub enum SimError {
    /// A buffer would exceed the adapter's binding or buffer size limit.
    TooLarge { estimate: MemoryEstimate, buffer: String, buffer_bytes: u64, limit: u64 },
    /// The driver could not allocate the buffers.
    OutOfMemory { estimate: MemoryEstimate, message: String },
    /// The step's WGSL or its bindings do not fit together: a bug, which `cargo test` catches.
    Program(String),
}

pub fn format_bytes(bytes: u64) -> String {
    const MIB: f64 = 1024.0 * 1024.0;
    if bytes as f64 >= 1024.0 * MIB {
        format!("{:.2} GiB", bytes as f64 / (1024.0 * MIB))
    } else {
        format!("{:.1} MiB", bytes as f64 / MIB)
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::TooLarge { estimate, buffer, buffer_bytes, limit } => write!(
                f,
                "{} do not fit this adapter: buffer `{buffer}` needs {} but the adapter \
                 binds at most {} per buffer (total needed {}, {} B per particle + {} of grid); \
                 {}",
                estimate.counted(),
                format_bytes(*buffer_bytes),
                format_bytes(*limit),
                format_bytes(estimate.total_bytes),
                estimate.per_particle_bytes,
                format_bytes(estimate.grid_bytes),
                if estimate.from_capacity {
                    "lower flow.capacity, or use a coarser spacing"
                } else {
                    "use fewer particles (--particles) or a coarser spacing"
                },
            ),
            SimError::OutOfMemory { estimate, message } => write!(
                f,
                "out of GPU memory: {} need {} ({} B per particle + {} of grid) and the \
                 driver refused the allocation ({message}); {}",
                estimate.counted(),
                format_bytes(estimate.total_bytes),
                estimate.per_particle_bytes,
                format_bytes(estimate.grid_bytes),
                if estimate.from_capacity { "lower flow.capacity" } else { "use fewer particles (--particles)" },
            ),
            SimError::Program(message) => {
                write!(f, "internal error: the step's shaders do not fit together ({message}); please report it")
            }
        }
    }
}

impl std::error::Error for SimError {}

impl From<ShaderError> for SimError {
    fn from(error: ShaderError) -> Self {
        SimError::Program(error.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_per_particle_are_counted_from_the_buffers() {
        let buffers = vec![
            BufferSpec::per_particle("position", 16, 1000),
            BufferSpec::per_particle("density", 4, 1000),
            BufferSpec::per_particle("velocity", 16, 1000),
            BufferSpec::array("cell_start", 4, 5001, Extent::Cells),
            BufferSpec::array("table", 16, 256, Extent::Fixed),
        ];
        let estimate = MemoryEstimate::of(&buffers, 1000);
        assert_eq!(estimate.per_particle_bytes, 36);
        assert_eq!(estimate.grid_bytes, 20_004);
        assert_eq!(estimate.total_bytes, 36_000 + 20_004 + 4096);
        assert_eq!(estimate.largest_binding, ("cell_start".to_owned(), 20_004));
        let estimate = MemoryEstimate::of(&buffers[..3], 1000);
        assert_eq!(estimate.largest_binding, ("position".to_owned(), 16_000), "the first of the largest");
    }
}
