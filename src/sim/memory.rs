//! GPU memory a scene needs, checked against the adapter before anything is allocated.

use super::params::key_count;
use super::sort::SORT_BYTES_PER_PARTICLE;
use crate::scene::Scene;
use std::fmt;

/// Bytes per particle of every per-particle buffer: position, velocity, sorted copies and
/// acceleration (vec4 f32 each), density, pressure, id and sorted id, the sort's keys, arrival
/// ranks, slots and sorted order, and the statistics partials.
pub const BYTES_PER_PARTICLE: u64 = 5 * 16 + 4 * 4 + SORT_BYTES_PER_PARTICLE + 1;

#[derive(Clone, Debug, PartialEq)]
pub struct MemoryEstimate {
    pub particles: u32,
    pub total_bytes: u64,
    pub per_particle_bytes: u64,
    pub grid_bytes: u64,
    /// The largest single buffer (each is bound whole to one binding).
    pub largest_binding: (&'static str, u64),
}

impl MemoryEstimate {
    pub fn new(scene: &Scene, particles: u32) -> Self {
        let n = particles as u64;
        // cell_start has one entry per key and one past the last.
        let grid_bytes = (key_count(scene, particles) as u64 + 1) * 4;
        let vec4_bytes = n * 16;
        let largest_binding =
            if grid_bytes > vec4_bytes { ("cell_start", grid_bytes) } else { ("position", vec4_bytes) };
        Self {
            particles,
            total_bytes: n * BYTES_PER_PARTICLE + grid_bytes,
            per_particle_bytes: BYTES_PER_PARTICLE,
            grid_bytes,
            largest_binding,
        }
    }

    /// Refuses a scene whose buffers exceed what the adapter can bind or allocate.
    pub fn check(&self, limits: &wgpu::Limits) -> Result<(), SimError> {
        let (name, bytes) = self.largest_binding;
        let binding_limit = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        if bytes > binding_limit {
            return Err(SimError::TooLarge {
                estimate: self.clone(),
                buffer: name,
                buffer_bytes: bytes,
                limit: binding_limit,
            });
        }
        Ok(())
    }
}

#[derive(Debug)]
pub enum SimError {
    /// A buffer would exceed the adapter's binding or buffer size limit.
    TooLarge { estimate: MemoryEstimate, buffer: &'static str, buffer_bytes: u64, limit: u64 },
    /// The driver could not allocate the buffers.
    OutOfMemory { estimate: MemoryEstimate, message: String },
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
                "{} particles do not fit this adapter: buffer `{buffer}` needs {} but the adapter \
                 binds at most {} per buffer (total needed {}, {} B per particle + {} of grid); \
                 use fewer particles (--particles) or a coarser spacing",
                estimate.particles,
                format_bytes(*buffer_bytes),
                format_bytes(*limit),
                format_bytes(estimate.total_bytes),
                estimate.per_particle_bytes,
                format_bytes(estimate.grid_bytes),
            ),
            SimError::OutOfMemory { estimate, message } => write!(
                f,
                "out of GPU memory: {} particles need {} ({} B per particle + {} of grid) and the \
                 driver refused the allocation ({message}); use fewer particles (--particles)",
                estimate.particles,
                format_bytes(estimate.total_bytes),
                estimate.per_particle_bytes,
                format_bytes(estimate.grid_bytes),
            ),
        }
    }
}

impl std::error::Error for SimError {}
