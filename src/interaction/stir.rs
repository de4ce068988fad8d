//! What the stir does, in the scene's units: particles within `radius` of the ray are driven
//! towards `speed` along the mode's direction (the simulation's stir pass, `sim::StirForce`). The speed is capped at a
//! fraction of the sound speed so that a weakly compressible scene stays weakly compressible, and
//! the response time is the time to cross the stir radius, so the acceleration is bounded by
//! speed² / radius whatever the scene's scale.

use crate::render::Ray;
use crate::scene::Scene;
use crate::sim::{StirForce, StirPattern};
use serde::Deserialize;

/// Largest stir speed as a fraction of the scene's sound speed (Mach 0.3: density errors stay
/// around 10% even where the stir is strongest).
pub const MAX_MACH: f64 = 0.3;
/// Default stir speed as a fraction of the sound speed.
const DEFAULT_MACH: f64 = 0.1;
/// Default radius as a fraction of the domain's diagonal.
const DEFAULT_RADIUS_FRACTION: f64 = 0.1;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum StirMode {
    /// Away from the ray.
    Push,
    /// Towards the ray.
    Pull,
    /// Around the ray (right-handed about the view direction).
    Swirl,
}

impl StirMode {
    pub fn next(self) -> Self {
        match self {
            StirMode::Push => StirMode::Pull,
            StirMode::Pull => StirMode::Swirl,
            StirMode::Swirl => StirMode::Push,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            StirMode::Push => "push",
            StirMode::Pull => "pull",
            StirMode::Swirl => "swirl",
        }
    }

    /// The direction pattern of the simulation's stir pass.
    pub fn pattern(self) -> StirPattern {
        match self {
            StirMode::Push => StirPattern::Outward,
            StirMode::Pull => StirPattern::Inward,
            StirMode::Swirl => StirPattern::Around,
        }
    }
}

/// The user-adjustable part of the stir, kept within the scene's bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StirSettings {
    pub mode: StirMode,
    /// m/s, in (0, MAX_MACH c0] (c0: `Scene::speed_scale`)
    pub speed: f64,
    /// m, in [h, domain diagonal]
    pub radius: f64,
    max_speed: f64,
    radius_range: (f64, f64),
}

impl StirSettings {
    pub fn for_scene(scene: &Scene) -> Self {
        let c0 = scene.speed_scale();
        let diagonal = (scene.domain.max - scene.domain.min).length();
        Self {
            mode: StirMode::Swirl,
            speed: DEFAULT_MACH * c0,
            radius: DEFAULT_RADIUS_FRACTION * diagonal,
            max_speed: MAX_MACH * c0,
            radius_range: (scene.smoothing_length(), diagonal),
        }
    }

    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// Scales the speed, staying within (0, max]; returns the new speed.
    pub fn scale_speed(&mut self, factor: f64) -> f64 {
        self.set_speed(self.speed * factor)
    }

    pub fn set_speed(&mut self, speed: f64) -> f64 {
        self.speed = speed.clamp(1e-3 * self.max_speed, self.max_speed);
        self.speed
    }

    pub fn scale_radius(&mut self, factor: f64) -> f64 {
        self.set_radius(self.radius * factor)
    }

    pub fn set_radius(&mut self, radius: f64) -> f64 {
        self.radius = radius.clamp(self.radius_range.0, self.radius_range.1);
        self.radius
    }

    /// The stir these settings exert along `ray`.
    pub fn along(&self, ray: Ray) -> Stir {
        Stir { ray, radius: self.radius as f32, speed: self.speed as f32, mode: self.mode }
    }
}

/// An active stir.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stir {
    pub ray: Ray,
    pub radius: f32,
    pub speed: f32,
    pub mode: StirMode,
}

impl Stir {
    /// Time over which a particle's velocity relaxes to the stir speed: the time to cross the
    /// stir radius.
    pub fn response_time(&self) -> f32 {
        self.radius / self.speed
    }

    /// The largest acceleration the stir can add to a particle.
    pub fn max_acceleration(&self) -> f32 {
        self.speed / self.response_time()
    }

    /// The stir as the simulation takes it (`World::set_stir`).
    pub fn force(&self) -> StirForce {
        StirForce {
            origin: self.ray.origin,
            direction: self.ray.direction,
            radius: self.radius,
            speed: self.speed,
            pattern: self.mode.pattern(),
            response_time: self.response_time(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    #[test]
    fn settings_stay_within_the_scene_bounds() {
        let scene =
            Scene::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/dam_break.toml")))
                .unwrap();
        let mut settings = StirSettings::for_scene(&scene);
        assert!((settings.speed - 3.5).abs() < 1e-9);
        assert_eq!(settings.scale_speed(1e6), MAX_MACH * 35.0);
        assert!(settings.scale_speed(1e-9) > 0.0);
        assert_eq!(settings.scale_radius(1e6), (scene.domain.max - scene.domain.min).length());
        assert_eq!(settings.scale_radius(1e-9), scene.smoothing_length());
        let stir = settings.along(Ray { origin: glam::Vec3::ZERO, direction: glam::Vec3::X });
        assert!((stir.max_acceleration() - stir.speed * stir.speed / stir.radius).abs() < 1e-3);
    }

    #[test]
    fn modes_cycle_through_all_three() {
        let mut mode = StirMode::Push;
        let mut seen = vec![];
        for _ in 0..3 {
            seen.push(mode.pattern());
            mode = mode.next();
        }
        assert_eq!(mode, StirMode::Push);
        assert_eq!(seen, [StirPattern::Outward, StirPattern::Inward, StirPattern::Around]);
    }
}
