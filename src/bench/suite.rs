//! A benchmark over several particle counts (what `cargo bench` runs): every count measured or
//! skipped with its reason, and the scaling exponents fitted over the counts measured.

use super::machine::Machine;
use super::measurement::{Measurement, Outcome};
use super::statistics::power_law_exponent;
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SuiteReport {
    pub machine: Machine,
    pub scene: String,
    /// Every requested count, in increasing order.
    pub outcomes: Vec<Outcome>,
    /// k in GPU ms per step ∝ N^k, least squares in log-log over the counts measured.
    pub gpu_exponent: Option<f64>,
    /// The same for the CPU reference.
    pub reference_exponent: Option<f64>,
}

impl SuiteReport {
    pub fn new(machine: Machine, scene: String, mut outcomes: Vec<Outcome>) -> Self {
        outcomes.sort_by_key(Outcome::requested_particles);
        let measured: Vec<&Measurement> = outcomes.iter().filter_map(Outcome::measured).collect();
        let gpu: Vec<(f64, f64)> = measured.iter().map(|m| (m.particles as f64, m.gpu.ms_per_step)).collect();
        let reference: Vec<(f64, f64)> = measured
            .iter()
            .filter_map(|m| Some((m.particles as f64, m.reference.as_ref()?.timing.ms_per_step)))
            .collect();
        Self {
            machine,
            scene,
            gpu_exponent: power_law_exponent(&gpu),
            reference_exponent: power_law_exponent(&reference),
            outcomes,
        }
    }

    pub fn measured(&self) -> impl Iterator<Item = &Measurement> {
        self.outcomes.iter().filter_map(Outcome::measured)
    }
}
