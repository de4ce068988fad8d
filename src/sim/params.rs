//! Host mirrors of the core GPU structs (shaders/core/common.wgsl, shaders/forces/params.wgsl),
//! and their construction from a scene. Field order and padding follow WGSL's uniform layout
//! rules (vec3 + scalar share 16 bytes); a test compares every offset with the WGSL's.

use crate::kernel::KernelKind;
use crate::scene::{ForceField, GridKind, Scene, StepMode};
use bytemuck::{Pod, Zeroable};
use std::f64::consts::PI;

pub use crate::scene::MAX_FORCE_FIELDS;
const FIELD_UNIFORM: u32 = 0;
const FIELD_POINT: u32 = 1;
const FIELD_DAMPING: u32 = 2;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ForceFieldGpu {
    pub vector: [f32; 4],
    pub region_min: [f32; 4],
    pub region_max: [f32; 4],
    pub kind: u32,
    pub _pad: [u32; 3],
}

/// The scene's core constants (`SimParams` in shaders/core/common.wgsl, the `params` uniform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SimParams {
    pub domain_min: [f32; 3],
    pub h: f32,
    pub domain_max: [f32; 3],
    pub mass: f32,
    pub gravity: [f32; 3],
    pub rest_density: f32,
    pub grid_dims: [u32; 3],
    pub particle_count: u32,
    pub inv_h: f32,
    pub sound_speed: f32,
    pub cfl: f32,
    pub dt_min: f32,
    pub dt_max: f32,
    pub dt_fixed: f32,
    pub target_time: f32,
    pub hash_mask: u32,
    pub kernel_w: f32,
    pub kernel_dw: f32,
    pub kernel_laplacian: f32,
    pub max_density_error: f32,
    pub inv_cell_size: [f32; 3],
    pub speed_bound: f32,
    pub inv_period: [f32; 3],
    pub velocity_cap: f32,
    pub solid_speed: f32,
    pub _pad_end: [u32; 3],
}

/// The non-pressure forces' constants (`ForceParams` in shaders/forces/params.wgsl, the `forces`
/// uniform): both viscosities and the force fields.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ForceParams {
    /// μ = ν ρ0 times the lattice calibration (`Scene::viscosity_calibration`).
    pub dynamic_viscosity: f32,
    pub kinematic_viscosity: f32,
    pub artificial_alpha: f32,
    pub field_count: u32,
    pub fields: [ForceFieldGpu; MAX_FORCE_FIELDS],
}

/// The step's GPU-side state (shaders/common.wgsl `StepState`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct StepState {
    pub dt: f32,
    pub time: f32,
    pub time_compensation: f32,
    pub steps: u32,
    pub max_speed_bits: u32,
    pub max_acceleration_bits: u32,
    pub wall_corrections: u32,
    pub dt_cuts: u32,
    pub last_max_speed: f32,
    pub last_max_acceleration: f32,
    pub last_dt_bound: f32,
    pub last_step_dt: f32,
    pub max_density_error_bits: u32,
    pub dt_scale: f32,
    pub fault: u32,
    pub fault_step: u32,
    pub dt_limit: u32,
    pub last_max_density_error: f32,
    pub speed_clamps: u32,
    pub last_cut: u32,
}

/// `StepState::fault` and `fault_step` before anything went wrong.
pub const NO_FAULT: u32 = u32::MAX;

impl StepState {
    /// The state a run starts from: no fault, no cut.
    pub fn initial() -> Self {
        Self { dt_scale: 1.0, fault: NO_FAULT, fault_step: NO_FAULT, ..Self::default() }
    }

    /// Simulated time including the compensation term of the Kahan sum.
    pub fn time(&self) -> f64 {
        self.time as f64 - self.time_compensation as f64
    }
}

/// Normalisations of W, dW/dr and the viscosity weight in terms of q = r/h (shaders/kernels.wgsl).
pub fn kernel_normalisation(kind: KernelKind, h: f64) -> [f64; 3] {
    match kind {
        KernelKind::Muller => [315.0 / (64.0 * PI * h.powi(3)), -45.0 / (PI * h.powi(4)), 45.0 / (PI * h.powi(5))],
        KernelKind::CubicSpline => [8.0 / (PI * h.powi(3)), 8.0 / (PI * h.powi(4)), 0.0],
        KernelKind::WendlandC2 => [21.0 / (2.0 * PI * h.powi(3)), 21.0 / (2.0 * PI * h.powi(4)), 0.0],
    }
}

/// Size of the spatial-hash table for `n` particles: a power of two with room for every particle's
/// cell, so that collisions stay rare.
pub fn hash_table_size(n: u32) -> u32 {
    (2 * n.max(1)).next_power_of_two().max(1024)
}

/// Number of distinct cell keys the grid produces (the counting sort's key range).
pub fn key_count(scene: &Scene, n: u32) -> u32 {
    match scene.domain.grid {
        GridKind::Dense => scene.dense_grid_dims().iter().product(),
        GridKind::Hash => hash_table_size(n),
    }
}

fn vec3(v: glam::DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// (region min, region max with w = 1) of an optional region, w = 0 without one.
fn region_gpu(region: &Option<(glam::DVec3, glam::DVec3)>) -> ([f32; 4], [f32; 4]) {
    let (min, max, has_region) = match region {
        Some((min, max)) => (vec3(*min), vec3(*max), 1.0),
        None => ([0.0; 3], [0.0; 3], 0.0),
    };
    ([min[0], min[1], min[2], 0.0], [max[0], max[1], max[2], has_region])
}

fn field_gpu(field: &ForceField) -> ForceFieldGpu {
    match field {
        ForceField::Uniform { acceleration, region } => {
            let (region_min, region_max) = region_gpu(region);
            ForceFieldGpu {
                vector: [acceleration.x as f32, acceleration.y as f32, acceleration.z as f32, 0.0],
                region_min,
                region_max,
                kind: FIELD_UNIFORM,
                _pad: [0; 3],
            }
        }
        ForceField::Damping { rate, region } => {
            let (region_min, region_max) = region_gpu(region);
            ForceFieldGpu {
                vector: [0.0, 0.0, 0.0, *rate as f32],
                region_min,
                region_max,
                kind: FIELD_DAMPING,
                _pad: [0; 3],
            }
        }
        ForceField::Point { center, strength, radius } => ForceFieldGpu {
            vector: [center.x as f32, center.y as f32, center.z as f32, *strength as f32],
            region_min: [0.0, 0.0, 0.0, *radius as f32],
            region_max: [0.0; 4],
            kind: FIELD_POINT,
            _pad: [0; 3],
        },
    }
}

impl SimParams {
    pub fn new(scene: &Scene, particle_count: u32) -> Self {
        let h = scene.smoothing_length();
        let [kernel_w, kernel_dw, kernel_laplacian] = kernel_normalisation(scene.solver.kernel, h);
        let dims = match scene.domain.grid {
            GridKind::Dense => scene.dense_grid_dims(),
            GridKind::Hash => [0; 3],
        };
        Self {
            domain_min: vec3(scene.domain.min),
            h: h as f32,
            domain_max: vec3(scene.domain.max),
            mass: scene.particle_mass() as f32,
            gravity: vec3(scene.forces.gravity),
            rest_density: scene.fluid.rest_density as f32,
            grid_dims: dims,
            particle_count,
            inv_h: (1.0 / h) as f32,
            sound_speed: scene.sound_speed() as f32,
            cfl: scene.time.cfl as f32,
            dt_min: scene.time.dt_min as f32,
            dt_max: scene.time.dt_max as f32,
            dt_fixed: match scene.time.mode {
                StepMode::Fixed { dt } => dt as f32,
                StepMode::Adaptive => 0.0,
            },
            target_time: f32::MAX,
            hash_mask: hash_table_size(particle_count) - 1,
            kernel_w: kernel_w as f32,
            kernel_dw: kernel_dw as f32,
            kernel_laplacian: kernel_laplacian as f32,
            max_density_error: scene.limits.max_density_error as f32,
            inv_cell_size: vec3(match scene.domain.grid {
                GridKind::Dense => scene.cell_edges().recip(),
                GridKind::Hash => glam::DVec3::splat(1.0 / scene.cell_size()),
            }),
            // Without a sound speed (DFSPH) no speed leaves the solver's range.
            speed_bound: if scene.solver.method.has_sound_speed() {
                (scene.limits.max_mach * scene.sound_speed()) as f32
            } else {
                f32::MAX
            },
            inv_period: vec3(glam::DVec3::select(
                glam::BVec3::from(scene.domain.periodic),
                scene.domain.size().recip(),
                glam::DVec3::ZERO,
            )),
            velocity_cap: scene.limits.velocity_cap.unwrap_or(0.0) as f32,
            solid_speed: scene.solid_speed_bound() as f32,
            _pad_end: [0; 3],
        }
    }
}

impl ForceParams {
    pub fn new(scene: &Scene) -> Self {
        let mut fields = [ForceFieldGpu::default(); MAX_FORCE_FIELDS];
        for (slot, field) in fields.iter_mut().zip(&scene.forces.fields) {
            *slot = field_gpu(field);
        }
        let rho0 = scene.fluid.rest_density;
        Self {
            dynamic_viscosity: (scene.viscosity.kinematic * rho0 * scene.viscosity_calibration()) as f32,
            kinematic_viscosity: scene.viscosity.kinematic as f32,
            artificial_alpha: scene.viscosity.artificial as f32,
            field_count: scene.forces.fields.len().min(MAX_FORCE_FIELDS) as u32,
            fields,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn every_field_sits_where_the_wgsl_struct_has_it() {
        let sim = host_layout!(SimParams {
            domain_min,
            h,
            domain_max,
            mass,
            gravity,
            rest_density,
            grid_dims,
            particle_count,
            inv_h,
            sound_speed,
            cfl,
            dt_min,
            dt_max,
            dt_fixed,
            target_time,
            hash_mask,
            kernel_w,
            kernel_dw,
            kernel_laplacian,
            max_density_error,
            inv_cell_size,
            speed_bound,
            inv_period,
            velocity_cap,
            solid_speed
        });
        assert_layout(&["core/common"], "SimParams", sim);
        let state = host_layout!(StepState {
            dt,
            time,
            time_compensation,
            steps,
            max_speed_bits,
            max_acceleration_bits,
            wall_corrections,
            dt_cuts,
            last_max_speed,
            last_max_acceleration,
            last_dt_bound,
            last_step_dt,
            max_density_error_bits,
            dt_scale,
            fault,
            fault_step,
            dt_limit,
            last_max_density_error,
            speed_clamps,
            last_cut
        });
        assert_layout(&["core/common"], "StepState", state);
        let forces =
            host_layout!(ForceParams { dynamic_viscosity, kinematic_viscosity, artificial_alpha, field_count, fields });
        assert_layout(&["forces/params"], "ForceParams", forces);
        let field = host_layout!(ForceFieldGpu { vector, region_min, region_max, kind });
        assert_layout(&["forces/params"], "ForceField", field);
    }

    #[test]
    fn normalisations_reproduce_the_cpu_kernels() {
        let h = 0.037;
        for kind in KernelKind::ALL {
            let cpu = kind.with_support(h);
            let [w, dw, lap] = kernel_normalisation(kind, h);
            let q: f64 = 0.3;
            let (w_q, dw_q) = match kind {
                KernelKind::Muller => (w * (1.0 - q * q).powi(3), dw * (1.0 - q).powi(2)),
                KernelKind::CubicSpline => (w * (6.0 * (q.powi(3) - q * q) + 1.0), dw * 6.0 * (3.0 * q * q - 2.0 * q)),
                KernelKind::WendlandC2 => (w * (1.0 - q).powi(4) * (1.0 + 4.0 * q), dw * -20.0 * q * (1.0 - q).powi(3)),
            };
            assert!((w_q / cpu.w(q * h) - 1.0).abs() < 1e-12, "{kind:?} W");
            assert!((dw_q / cpu.dw(q * h) - 1.0).abs() < 1e-12, "{kind:?} dW");
            if kind == KernelKind::Muller {
                assert!((lap * (1.0 - q) / cpu.laplacian(q * h) - 1.0).abs() < 1e-12);
            }
        }
    }
}
