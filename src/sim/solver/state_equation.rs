//! The state-equation solvers, SESPH and WCSPH (seed eqs. 2-6): density by kernel summation plus
//! the boundaries' share, pressure from an equation of state, and all accelerations in one fused
//! neighbour loop. Two entries: `density` (shaders/solver/state_equation/density.wgsl) and
//! `forces` (the accelerations pass, shaders/forces/accelerations.wgsl, with the viscosities
//! and force fields of shaders/forces/).
//!   SESPH:  p = k (ρ − ρ0), pair pressures summed: a_i −= (m/ρ_i) Σ_j (p_i + p_j)/ρ_j ∇W
//!   WCSPH:  p = B((ρ/ρ0)^7 − 1) (Tait, EOS_TAIT), the variational a_i −= m Σ_j (p_i/ρ_i² + p_j/ρ_j²) ∇W
//! with the pressure clamped at 0 when the scene asks (CLAMP_NEGATIVE_PRESSURE). k and B come
//! from `SolverMethod::pressure_coefficient`.

use super::{accelerations_pass, PressureSolver};
use crate::boundary::HookSite;
use crate::gpu::shader::{Flags, ShaderError};
use crate::scene::{Scene, SolverMethod};
use crate::sim::buffers::BufferSpec;
use crate::sim::neighbours::NEIGHBOUR_LOOP;
use crate::sim::program::{Composer, Dispatch, Part, ProgramEntry, Stage};
use bytemuck::{Pod, Zeroable};

/// Host mirror of `StateEquationParams` in shaders/solver/state_equation/params.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct StateEquationParams {
    /// k (SESPH) or B (Tait).
    pub pressure_coefficient: f32,
    /// Factor on the pressure acceleration (`Scene::gradient_calibration`).
    pub gradient_calibration: f32,
    pub _pad: [u32; 2],
}

pub struct StateEquation {
    method: SolverMethod,
    clamp_negative_pressure: bool,
    params: StateEquationParams,
}

impl StateEquation {
    pub fn new(scene: &Scene) -> Self {
        let method = scene.solver.method;
        let coefficient = method.pressure_coefficient(scene.fluid.rest_density);
        Self {
            method,
            clamp_negative_pressure: scene.solver.clamp_negative_pressure,
            params: StateEquationParams {
                pressure_coefficient: coefficient as f32,
                gradient_calibration: scene.gradient_calibration() as f32,
                _pad: [0; 2],
            },
        }
    }
}

impl PressureSolver for StateEquation {
    fn method(&self) -> &'static str {
        self.method.name()
    }

    fn flags(&self, flags: &mut Flags) {
        flags
            .set("EOS_TAIT", matches!(self.method, SolverMethod::Wcsph { .. }))
            .set("CLAMP_NEGATIVE_PRESSURE", self.clamp_negative_pressure)
            .set("SOLVED_PRESSURE", false)
            .set("POSITION_BASED", false)
            .set("DIVERGENCE_FREE", false)
            .set("VORTICITY_CONFINEMENT", false);
    }

    fn parameters(&self) -> BufferSpec {
        BufferSpec::uniform("solver", &self.params)
    }

    fn entries(&self, composer: &Composer<'_>, particles: u32) -> Result<Vec<ProgramEntry>, ShaderError> {
        let each = Dispatch::Particles(particles);
        let density_modules =
            [&NEIGHBOUR_LOOP[..], &["solver/state_equation/params", "solver/summed_density"]].concat();
        let density = composer.compose_pass(&density_modules, &[HookSite::Density], "solver/state_equation/density")?;
        let forces = accelerations_pass(composer, &NEIGHBOUR_LOOP, &["solver/state_equation/params"], &[])?;
        Ok(vec![
            ProgramEntry::once("density", Part::Solve, vec![Stage::new("density", density, "main", each)]),
            ProgramEntry::once("forces", Part::Solve, vec![Stage::new("forces", forces, "main", each)]),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameter_block_matches_the_wgsl() {
        let layout = host_layout!(StateEquationParams { pressure_coefficient, gradient_calibration });
        assert_layout(&["solver/state_equation/params"], "StateEquationParams", layout);
    }
}
