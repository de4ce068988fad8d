//! The run's first fault as the GPU recorded it (shaders/guards.wgsl), decoded, and the
//! diagnostic the host builds from it: what went wrong, where, when, and the neighbourhood of the
//! particle it happened to.

use super::params::{StepState, NO_FAULT};
use crate::show::rounded;
use std::fmt;

/// What limited the time step (`StepState::dt_limit`, the LIMIT_* codes of common.wgsl).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DtLimit {
    #[default]
    Cfl,
    Viscous,
    Force,
    DtMax,
    Fixed,
    DensityCut,
    SpeedCut,
}

impl DtLimit {
    pub fn from_code(code: u32) -> Self {
        match code {
            0 => DtLimit::Cfl,
            1 => DtLimit::Viscous,
            2 => DtLimit::Force,
            3 => DtLimit::DtMax,
            4 => DtLimit::Fixed,
            5 => DtLimit::DensityCut,
            _ => DtLimit::SpeedCut,
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            DtLimit::Cfl => "the CFL condition cfl h / (c0 + v_max)",
            DtLimit::Viscous => "the viscous condition 0.125 (h/2)^2 / nu",
            DtLimit::Force => "the force condition 0.25 sqrt(h / a_max)",
            DtLimit::DtMax => "time.dt_max",
            DtLimit::Fixed => "the fixed time.dt",
            DtLimit::DensityCut => "cuts after the density error exceeded limits.max_density_error",
            DtLimit::SpeedCut => "cuts after the speed exceeded limits.max_mach c0",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            DtLimit::Cfl => "cfl",
            DtLimit::Viscous => "viscous",
            DtLimit::Force => "force",
            DtLimit::DtMax => "dt_max",
            DtLimit::Fixed => "fixed",
            DtLimit::DensityCut => "density_cut",
            DtLimit::SpeedCut => "speed_cut",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    NonFinitePosition,
    NonFiniteVelocity,
    NonFiniteDensity,
    NonFinitePressure,
    NonFiniteAcceleration,
    /// The stable time step fell below time.dt_min.
    DtBelowMin(DtLimit),
}

/// The first fault of a run: the step it happened in and, for a non-finite quantity, the
/// particle's index in the current (sorted) order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    pub kind: FaultKind,
    pub step: u32,
    pub sorted_index: Option<u32>,
}

impl Fault {
    pub fn decode(state: &StepState) -> Option<Self> {
        if state.fault == NO_FAULT {
            return None;
        }
        let (index, code) = (state.fault >> 4, state.fault & 0xf);
        let particle = |kind| (kind, Some(index));
        let (kind, sorted_index) = match code {
            1 => particle(FaultKind::NonFinitePosition),
            2 => particle(FaultKind::NonFiniteVelocity),
            3 => particle(FaultKind::NonFiniteDensity),
            4 => particle(FaultKind::NonFinitePressure),
            5 => particle(FaultKind::NonFiniteAcceleration),
            _ => (FaultKind::DtBelowMin(DtLimit::from_code(index)), None),
        };
        Some(Self { kind, step: state.fault_step, sorted_index })
    }

    pub fn quantity(&self) -> &'static str {
        match self.kind {
            FaultKind::NonFinitePosition => "position",
            FaultKind::NonFiniteVelocity => "velocity",
            FaultKind::NonFiniteDensity => "density",
            FaultKind::NonFinitePressure => "pressure",
            FaultKind::NonFiniteAcceleration => "acceleration",
            FaultKind::DtBelowMin(_) => "time step",
        }
    }
}

/// A particle and what is around it, for the diagnostic.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleReport {
    pub id: u32,
    /// In the scene file's coordinates.
    pub position: [f64; 3],
    pub velocity: [f32; 3],
    pub density: f32,
    pub pressure: f32,
    /// Other particles within h.
    pub neighbours: usize,
    /// Distance to the nearest other particle (m); infinite when alone.
    pub nearest: f32,
    /// Smallest and largest density among the neighbours.
    pub neighbour_density: (f32, f32),
}

/// Everything the host says when a run stops on a fault.
#[derive(Clone, Debug, PartialEq)]
pub struct FaultReport {
    pub fault: Fault,
    /// The scene's c0, for the advice when cuts could not keep the fluid weakly compressible.
    pub sound_speed: f64,
    /// Whether the scene steps with a fixed dt (the advice then names time.dt).
    pub fixed_step: bool,
    /// Simulated time at the start of the faulty step (the state the run stopped in).
    pub time: f64,
    /// dt_min and the last stability bound, for a time-step fault.
    pub dt_min: f64,
    pub dt_bound: f64,
    pub particle: Option<ParticleReport>,
}

impl fmt::Display for FaultReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Fault { kind, step, .. } = self.fault;
        match kind {
            FaultKind::DtBelowMin(limit) => write!(
                f,
                "the stable time step {} s fell below time.dt_min = {} s at step {step} (t = {} s), demanded by {}",
                rounded(self.dt_bound, 6),
                rounded(self.dt_min, 6),
                rounded(self.time, 7),
                limit.describe()
            )?,
            _ => write!(f, "non-finite {} at step {step} (t = {} s)", self.fault.quantity(), rounded(self.time, 7))?,
        }
        if let FaultKind::DtBelowMin(limit @ (DtLimit::DensityCut | DtLimit::SpeedCut)) = kind {
            let outran = match limit {
                DtLimit::DensityCut => "the density error outran limits.max_density_error",
                _ => "the flow outran limits.max_mach c0",
            };
            let step = if self.fixed_step { "time.dt" } else { "time.cfl / time.dt_max" };
            if self.sound_speed > 0.0 {
                write!(
                    f,
                    "\n  {outran} however short the step: the sound speed c0 = {} m/s is too soft for this flow. \
                     Raise solver.sound_speed (or solver.stiffness = c0^2) to about 10x the fastest speed, \
                     or lower {step}",
                    rounded(self.sound_speed, 6)
                )?;
            } else {
                write!(
                    f,
                    "\n  {outran} however short the step: the pressure solve did not hold the density. \
                     Lower solver.tolerance or raise solver.max_iterations (the statistics' density_error \
                     and density_iterations show how far each step got), or lower {step}"
                )?;
            }
        }
        if let Some(p) = &self.particle {
            write!(
                f,
                "\n  particle {}: x = {:?} m, v = {:?} m/s, density {} kg/m^3, pressure {} Pa\n  \
                 neighbourhood: {} particles within h, nearest at {:.3e} m, their density in [{}, {}]",
                p.id,
                p.position,
                p.velocity,
                p.density,
                p.pressure,
                p.neighbours,
                p.nearest,
                p.neighbour_density.0,
                p.neighbour_density.1
            )?;
        }
        Ok(())
    }
}

impl FaultReport {
    /// What every command that steps says when the step recorded a fault.
    pub fn stopped(&self) -> String {
        format!("the run stopped: {self}")
    }
}

impl std::error::Error for FaultReport {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faults_decode_from_the_packed_word() {
        assert_eq!(Fault::decode(&StepState::initial()), None);
        let state = StepState { fault: (1234 << 4) | 3, fault_step: 17, ..StepState::initial() };
        let fault = Fault::decode(&state).unwrap();
        assert_eq!(fault, Fault { kind: FaultKind::NonFiniteDensity, step: 17, sorted_index: Some(1234) });
        let state = StepState { fault: (2 << 4) | 6, fault_step: 3, ..StepState::initial() };
        assert_eq!(Fault::decode(&state).unwrap().kind, FaultKind::DtBelowMin(DtLimit::Force));
    }
}
