//! One simulation of the report: a World advanced to the times a case samples, with the wall time
//! spent advancing (readbacks and measuring excluded) and any fault turned into an error that
//! says where, when and what.

use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::{Fault, ParticleSnapshot, World};
use anyhow::{bail, Result};
use glam::DVec3;
use std::time::{Duration, Instant};

pub struct Run {
    pub world: World,
    advancing: Duration,
}

/// The particles at one time, in f64.
pub struct Snapshot {
    pub position: Vec<DVec3>,
    pub velocity: Vec<DVec3>,
    pub density: Vec<f64>,
    pub pressure: Vec<f64>,
}

impl Run {
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self> {
        Ok(Self { world: World::new(ctx, scene)?, advancing: Duration::ZERO })
    }

    pub fn scene(&self) -> &Scene {
        self.world.scene()
    }

    /// Advances to simulated time `time`; an error if the step recorded a fault on the way.
    pub fn advance_to(&mut self, time: f64) -> Result<()> {
        let start = Instant::now();
        let state = self.world.advance_to(time);
        self.advancing += start.elapsed();
        if let Some(fault) = Fault::decode(&state) {
            let report = self.world.fault_report(fault).to_string();
            bail!("{}", report.lines().map(str::trim).collect::<Vec<_>>().join("; "));
        }
        if (state.time() - time).abs() > 1e-5 * time.max(1e-3) {
            bail!("the run stopped at t = {:.6} s before reaching {time:.6} s", state.time());
        }
        Ok(())
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot::from(self.world.read_particles())
    }

    /// Wall time spent in `advance_to`.
    pub fn wall_seconds(&self) -> f64 {
        self.advancing.as_secs_f64()
    }

    pub fn steps(&self) -> u64 {
        self.world.read_state().steps as u64
    }
}

fn dvec3s(values: &[[f32; 4]]) -> Vec<DVec3> {
    values.iter().map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64)).collect()
}

impl From<ParticleSnapshot> for Snapshot {
    fn from(s: ParticleSnapshot) -> Self {
        Self {
            position: dvec3s(&s.position),
            velocity: dvec3s(&s.velocity),
            density: s.density.iter().map(|&d| d as f64).collect(),
            pressure: s.pressure.iter().map(|&p| p as f64).collect(),
        }
    }
}

impl Snapshot {
    /// Σ m v.
    pub fn momentum(&self, mass: f64) -> DVec3 {
        self.velocity.iter().sum::<DVec3>() * mass
    }

    /// Σ ½ m v².
    pub fn kinetic_energy(&self, mass: f64) -> f64 {
        0.5 * mass * self.velocity.iter().map(|v| v.length_squared()).sum::<f64>()
    }

    /// Particles with a finite state inside the box [min, max]: all of them unless something broke.
    pub fn intact(&self, min: DVec3, max: DVec3) -> usize {
        (0..self.position.len())
            .filter(|&i| {
                let (x, v) = (self.position[i], self.velocity[i]);
                x.is_finite() && v.is_finite() && x.cmpge(min).all() && x.cmple(max).all()
            })
            .count()
    }
}
