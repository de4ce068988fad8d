//! What the particles' colour shows, over which fixed range, and through which colour map.
//!
//! Ranges are fixed per scene (not rescaled each frame), so a colour means the same value in every
//! frame of a video and in every screenshot of a scene:
//!
//! | mode | quantity | range | map |
//! |---|---|---|---|
//! | `water` | none | — | uniform blue `#3b8ed0` |
//! | `speed` | \|v\| | 0 .. v_max = √(2 \|g\| H) | viridis |
//! | `density-error` | ρ/ρ0 − 1 | −5 % .. +5 % | cool-warm (blue, grey, red) |
//! | `pressure` | p | 0 .. ½ ρ0 v_max² = ρ0 \|g\| H | viridis |
//! | `vorticity` | \|ω\| = \|∇ × v\| | 0 .. v_max / (4 h) | viridis |
//!
//! H is the domain's extent along gravity (its height for the shipped scenes), so v_max is the
//! speed of a free fall from the top of the box to the floor and the pressure range ends at the
//! hydrostatic pressure under a full box. Without gravity, v_max = 1 m/s and the pressure range is
//! the stagnation pressure of that speed, ½ ρ0 (1 m/s)². The vorticity's range is the shear of
//! v_max across four kernel supports h, about the smallest eddy the particles resolve: finer
//! swirl is mostly particle noise, and saturates. Vorticity is not part of the step: the scene
//! renderer has it computed once per frame while this mode is shown (src/sim/vorticity.rs).
//!
//! The maps live in `shaders/colour_maps.wgsl`; the functions here mirror them on the CPU (for
//! tests and documentation) and read their tables from that file, so the WGSL is the only copy.

use crate::gpu::shader::module_source;
use crate::scene::Scene;
use std::sync::OnceLock;

/// The quantity the particles are coloured by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum ColourMode {
    /// A uniform water colour (shading only).
    #[default]
    Water,
    /// Speed |v|, viridis.
    Speed,
    /// Density error ρ/ρ0 − 1, diverging blue–grey–red.
    DensityError,
    /// Pressure p, viridis.
    Pressure,
    /// Vorticity |ω| = |∇ × v|, viridis.
    Vorticity,
}

/// Relative density error at either end of the density-error map.
pub const DENSITY_ERROR_SPAN: f32 = 0.05;
/// Speed scale when the scene has no gravity (m/s).
pub const FALLBACK_SPEED: f64 = 1.0;
/// Kernel supports across which v_max makes the top of the vorticity range.
pub const VORTICITY_SUPPORTS: f64 = 4.0;

impl ColourMode {
    pub const ALL: [ColourMode; 5] =
        [ColourMode::Water, ColourMode::Speed, ColourMode::DensityError, ColourMode::Pressure, ColourMode::Vorticity];

    /// The mode after this one, wrapping around: what a key press cycles to.
    pub fn next(self) -> Self {
        let index = Self::ALL.iter().position(|&m| m == self).expect("every mode is listed");
        Self::ALL[(index + 1) % Self::ALL.len()]
    }

    /// Human-readable name, for window titles and overlays.
    pub fn label(self) -> &'static str {
        match self {
            ColourMode::Water => "water",
            ColourMode::Speed => "speed |v|",
            ColourMode::DensityError => "density error ρ/ρ0 − 1",
            ColourMode::Pressure => "pressure p",
            ColourMode::Vorticity => "vorticity |ω|",
        }
    }

    /// The fixed range of the shown quantity for `scene` (the Water mode has a unit range that
    /// nothing reads).
    pub fn range(self, scene: &Scene) -> ColourRange {
        match self {
            ColourMode::Water => ColourRange { min: 0.0, max: 1.0, unit: "" },
            ColourMode::Speed => ColourRange { min: 0.0, max: speed_scale(scene) as f32, unit: "m/s" },
            ColourMode::DensityError => ColourRange { min: -DENSITY_ERROR_SPAN, max: DENSITY_ERROR_SPAN, unit: "" },
            ColourMode::Pressure => ColourRange { min: 0.0, max: pressure_scale(scene) as f32, unit: "Pa" },
            ColourMode::Vorticity => ColourRange { min: 0.0, max: vorticity_scale(scene) as f32, unit: "1/s" },
        }
    }

    /// The code shaders/render/sprites.wgsl switches on (`MODE_*`).
    pub fn shader_code(self) -> u32 {
        match self {
            ColourMode::Water => 0,
            ColourMode::Speed => 1,
            ColourMode::DensityError => 2,
            ColourMode::Pressure => 3,
            ColourMode::Vorticity => 4,
        }
    }

    /// Whether the mode shows the vorticity, which the step does not compute.
    pub fn needs_vorticity(self) -> bool {
        self == ColourMode::Vorticity
    }

    /// sRGB colour (0..1 per channel) the mode gives a quantity at fraction `t` of its range;
    /// the CPU mirror of the sprite shader's choice.
    pub fn colour_at(self, t: f32) -> [f32; 3] {
        match self {
            ColourMode::Water => unpack_rgb(table("WATER")[0]),
            ColourMode::Speed | ColourMode::Pressure | ColourMode::Vorticity => viridis(t),
            ColourMode::DensityError => cool_warm(t),
        }
    }
}

/// The values at the two ends of a colour map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourRange {
    pub min: f32,
    pub max: f32,
    pub unit: &'static str,
}

impl ColourRange {
    /// Where `value` lies in the range, clamped to [0, 1].
    pub fn fraction(&self, value: f32) -> f32 {
        ((value - self.min) / (self.max - self.min)).clamp(0.0, 1.0)
    }

    /// `value` as the range's ends are written (three significant figures), without the unit.
    pub fn value_text(&self, value: f32) -> String {
        significant(value)
    }

    /// e.g. "0 .. 3.71 m/s".
    pub fn describe(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        format!("{} .. {}{unit}", significant(self.min), significant(self.max))
    }
}

fn significant(value: f32) -> String {
    if value == 0.0 {
        "0".to_string()
    } else {
        format!("{}", format!("{value:.3e}").parse::<f32>().unwrap_or(value))
    }
}

/// Extent of the domain along gravity (m); 0 without gravity.
fn height_along_gravity(scene: &Scene) -> f64 {
    let g = scene.forces.gravity;
    if g.length() == 0.0 {
        return 0.0;
    }
    let extent = scene.domain.max - scene.domain.min;
    (g.normalize().abs() * extent).element_sum()
}

/// v_max: the speed of a free fall through the domain's height, √(2 |g| H).
pub fn speed_scale(scene: &Scene) -> f64 {
    let fall = 2.0 * scene.forces.gravity.length() * height_along_gravity(scene);
    if fall > 0.0 {
        fall.sqrt()
    } else {
        FALLBACK_SPEED
    }
}

/// ½ ρ0 v_max²: with gravity, the hydrostatic pressure ρ0 |g| H under a full box.
pub fn pressure_scale(scene: &Scene) -> f64 {
    0.5 * scene.fluid.rest_density * speed_scale(scene).powi(2)
}

/// v_max / (4 h): the vorticity at the top of its range.
pub fn vorticity_scale(scene: &Scene) -> f64 {
    speed_scale(scene) / (VORTICITY_SUPPORTS * scene.smoothing_length())
}

/// The `0x…u` literals of the WGSL constant `name` in colour_maps.wgsl.
fn parse_table(source: &str, name: &str) -> Vec<u32> {
    let start = source.find(&format!("const {name} ")).unwrap_or_else(|| panic!("colour_maps.wgsl has no {name}"));
    let body = &source[start..];
    let body = &body[body.find('(').expect("a table literal")..body.find(';').expect("a terminated table")];
    body.split(|c: char| !c.is_ascii_alphanumeric())
        .filter_map(|token| token.strip_prefix("0x"))
        .map(|hex| u32::from_str_radix(hex.trim_end_matches('u'), 16).expect("a hex colour"))
        .collect()
}

/// The named colour table of colour_maps.wgsl (0xRRGGBB entries).
pub fn table(name: &str) -> &'static [u32] {
    static TABLES: OnceLock<Vec<(&'static str, Vec<u32>)>> = OnceLock::new();
    let tables = TABLES.get_or_init(|| {
        let source = module_source("render/colour_maps").expect("render/colour_maps is embedded");
        ["VIRIDIS", "COOL_WARM", "WATER"].into_iter().map(|n| (n, parse_table(source, n))).collect()
    });
    &tables.iter().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("no colour table {name}")).1
}

pub fn unpack_rgb(hex: u32) -> [f32; 3] {
    [((hex >> 16) & 0xff) as f32 / 255.0, ((hex >> 8) & 0xff) as f32 / 255.0, (hex & 0xff) as f32 / 255.0]
}

/// Piecewise-linear interpolation of an sRGB table at t ∈ [0, 1], as the WGSL does it.
fn interpolate(samples: &[u32], t: f32) -> [f32; 3] {
    let x = t.clamp(0.0, 1.0) * (samples.len() - 1) as f32;
    let lower = x.floor().min((samples.len() - 2) as f32);
    let (a, b, f) = (unpack_rgb(samples[lower as usize]), unpack_rgb(samples[lower as usize + 1]), x - lower);
    [0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * f)
}

pub fn viridis(t: f32) -> [f32; 3] {
    interpolate(table("VIRIDIS"), t)
}

pub fn cool_warm(t: f32) -> [f32; 3] {
    interpolate(table("COOL_WARM"), t)
}

/// CIE L* (0..100) of an sRGB colour: the lightness the maps are judged by.
pub fn lightness(srgb: [f32; 3]) -> f32 {
    let linear = srgb.map(|c| if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) });
    let y = 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2];
    let f = if y > 216.0 / 24389.0 { y.cbrt() } else { (24389.0 / 27.0 * y + 16.0) / 116.0 };
    116.0 * f - 16.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    fn hex(srgb: [f32; 3]) -> u32 {
        srgb.iter().fold(0, |acc, c| (acc << 8) | (c * 255.0).round() as u32)
    }

    #[test]
    fn tables_are_the_published_samples() {
        assert_eq!(
            table("VIRIDIS"),
            [0x440154, 0x482878, 0x3e4989, 0x31688e, 0x26828e, 0x1f9e89, 0x35b779, 0x6ece58, 0xb5de2b, 0xfde725]
        );
        assert_eq!(table("COOL_WARM"), [0x3b4cc0, 0xdddddd, 0xb40426]);
        assert_eq!(table("WATER").len(), 1);
    }

    #[test]
    fn map_ends_and_samples_equal_the_table() {
        assert_eq!(hex(viridis(0.0)), 0x440154);
        assert_eq!(hex(viridis(1.0)), 0xfde725);
        assert_eq!(hex(viridis(5.0 / 9.0)), 0x1f9e89);
        assert_eq!(hex(cool_warm(0.0)), 0x3b4cc0);
        assert_eq!(hex(cool_warm(0.5)), 0xdddddd);
        assert_eq!(hex(cool_warm(1.0)), 0xb40426);
        // Out-of-range quantities saturate at the ends.
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(cool_warm(7.0), cool_warm(1.0));
    }

    #[test]
    fn viridis_lightness_rises_monotonically() {
        let lightness: Vec<f32> = (0..=200).map(|i| lightness(viridis(i as f32 / 200.0))).collect();
        for pair in lightness.windows(2) {
            assert!(pair[1] > pair[0], "lightness falls: {pair:?}");
        }
        assert!(lightness[0] < 20.0 && lightness[200] > 85.0, "{} .. {}", lightness[0], lightness[200]);
    }

    #[test]
    fn cool_warm_is_lightest_in_the_middle_and_balanced_at_the_ends() {
        let l = |t: f32| lightness(cool_warm(t));
        for i in 0..50 {
            let (t0, t1) = (i as f32 / 100.0, (i + 1) as f32 / 100.0);
            assert!(l(t1) > l(t0) && l(1.0 - t1) > l(1.0 - t0), "not rising towards the middle at {t0}");
        }
        assert!((l(0.0) - l(1.0)).abs() < 8.0, "ends of unequal lightness: {} vs {}", l(0.0), l(1.0));
    }

    #[test]
    fn modes_cycle_through_all_five() {
        let mut mode = ColourMode::Water;
        let mut seen = vec![mode];
        for _ in 0..4 {
            mode = mode.next();
            seen.push(mode);
        }
        assert_eq!(seen, ColourMode::ALL);
        assert_eq!(mode.next(), ColourMode::Water);
        let codes: Vec<u32> = ColourMode::ALL.iter().map(|m| m.shader_code()).collect();
        assert_eq!(codes, [0, 1, 2, 3, 4]);
    }

    #[test]
    fn cli_names_are_kebab_case() {
        use clap::ValueEnum;
        let names: Vec<String> = ColourMode::value_variants()
            .iter()
            .map(|m| m.to_possible_value().unwrap().get_name().to_string())
            .collect();
        assert_eq!(names, ["water", "speed", "density-error", "pressure", "vorticity"]);
    }

    fn scene(gravity: [f64; 3], max: [f64; 3]) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/dam_break.toml");
        let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        scene.forces.gravity = gravity.into();
        scene.domain.max = max.into();
        scene
    }

    #[test]
    fn ranges_follow_gravity_and_the_domain_height() {
        let s = scene([0.0, -9.81, 0.0], [1.2, 0.7, 0.3]);
        let speed = ColourMode::Speed.range(&s);
        assert!((speed.max as f64 - (2.0 * 9.81 * 0.7f64).sqrt()).abs() < 1e-5);
        let pressure = ColourMode::Pressure.range(&s);
        assert!((pressure.max as f64 - 1000.0 * 9.81 * 0.7).abs() < 0.1, "{pressure:?}");
        assert_eq!(ColourMode::DensityError.range(&s).min, -0.05);
        // Gravity along x measures the height along x.
        let sideways = scene([4.0, 0.0, 0.0], [1.2, 0.7, 0.3]);
        assert!((ColourMode::Speed.range(&sideways).max as f64 - (2.0 * 4.0 * 1.2f64).sqrt()).abs() < 1e-5);
        let weightless = scene([0.0, 0.0, 0.0], [1.2, 0.7, 0.3]);
        assert_eq!(ColourMode::Speed.range(&weightless).max, 1.0);
        assert_eq!(ColourMode::Pressure.range(&weightless).max, 500.0);
        assert_eq!(speed.describe(), "0 .. 3.706 m/s");
        // v_max over four supports of h = 2 spacings of 0.02 m.
        let vorticity = ColourMode::Vorticity.range(&s);
        assert!((vorticity.max as f64 - (2.0 * 9.81 * 0.7f64).sqrt() / 0.16).abs() < 1e-4, "{vorticity:?}");
        assert_eq!(ColourMode::Vorticity.range(&weightless).max, (1.0 / 0.16) as f32);
    }
}
