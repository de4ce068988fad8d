//! The stir as the simulation sees it: plain parameters (a ray, a radius, a speed, a direction
//! pattern and a response time) that the interaction layer fills in, and the uniform the stir
//! pass (shaders/interaction/stir.wgsl) reads. The pass is a switchable entry of the step,
//! recorded between the forces and the time step only while a stir is active.

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// Which way the stir drives the particles near its ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StirPattern {
    /// Away from the ray.
    Outward,
    /// Towards the ray.
    Inward,
    /// Around the ray (right-handed about its direction).
    Around,
}

impl StirPattern {
    /// The code shaders/interaction/stir.wgsl switches on.
    fn gpu_code(self) -> u32 {
        match self {
            StirPattern::Outward => 0,
            StirPattern::Inward => 1,
            StirPattern::Around => 2,
        }
    }
}

/// A stir: particles within `radius` of the ray from `origin` along `direction` are driven
/// towards `speed` in the pattern's direction, their velocity relaxing over `response_time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StirForce {
    pub origin: Vec3,
    pub direction: Vec3,
    pub radius: f32,
    pub speed: f32,
    pub pattern: StirPattern,
    pub response_time: f32,
}

/// Host mirror of `StirParams` in shaders/interaction/stir.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StirParams {
    pub origin: [f32; 3],
    pub radius: f32,
    pub direction: [f32; 3],
    pub speed: f32,
    pub mode: u32,
    pub response_time: f32,
    pub _pad: [u32; 2],
}

impl From<&StirForce> for StirParams {
    fn from(stir: &StirForce) -> Self {
        Self {
            origin: stir.origin.to_array(),
            radius: stir.radius,
            direction: stir.direction.normalize().to_array(),
            speed: stir.speed,
            mode: stir.pattern.gpu_code(),
            response_time: stir.response_time,
            _pad: [0; 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn layout_matches_the_wgsl_struct() {
        let layout = host_layout!(StirParams { origin, radius, direction, speed, mode, response_time });
        assert_layout(&["core/common", "interaction/stir"], "StirParams", layout);
    }
}
