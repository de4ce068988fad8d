//! The stiff and extreme cases of the stability suite, each small enough for lavapipe: a scene
//! (as TOML, so refusals come through the same validation as a user's file), optionally its own
//! initial particles or a stir, how long to run, and the verdict it must reach.

use super::Expect;
use crate::scene::text::entry;
use crate::scene::{InitialParticles, Scene, SceneText};
use glam::DVec3;

/// A stir held for the whole run: the strongest the scene allows, swirling, along the default
/// camera's view direction through the middle of the settled water (src/stress/mod.rs `stir_ray`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaxStir;

pub struct Case {
    pub name: &'static str,
    /// What is extreme about it, for the table.
    pub setting: String,
    /// The scene text; the particle count comes from `particles` when set.
    pub toml: String,
    pub particles: Option<usize>,
    /// Replaces the scene's spawned particles.
    pub initial: Option<fn(&Scene) -> InitialParticles>,
    pub stir: Option<MaxStir>,
    /// Simulated seconds.
    pub duration: f64,
    pub expect: Expect,
    /// A stable case must keep the largest density error below this.
    pub density_error_bound: f64,
    /// A stable case's total energy may rise by at most this fraction of its initial energy
    /// between samples `energy_window` seconds apart (energy decays under viscosity).
    pub energy_rise: Option<(f64, f64)>,
}

/// The dam-break column the cases vary: a column a × 2a × a in a box 4a × 2.5a × a, WCSPH at
/// c0 = 10 × the fastest flow, artificial viscosity 0.05.
struct Column {
    a: f64,
    /// Particles per column width.
    resolution: f64,
    velocity: [f64; 3],
    /// Fill the whole box instead of the column.
    fill: bool,
    /// Depth of the box (z) as a multiple of a; the column is a deep from z = 0.
    depth: f64,
}

impl Column {
    fn new(a: f64, resolution: f64) -> Self {
        Self { a, resolution, velocity: [0.0; 3], fill: false, depth: 1.0 }
    }

    fn text(&self) -> SceneText {
        let a = self.a;
        let (x, y) = if self.fill { (4.0 * a, 2.5 * a) } else { (a, 2.0 * a) };
        let c0 = 10.0 * (2.0 * 9.81 * 2.0 * a).sqrt();
        SceneText::new()
            .set("domain.max", [4.0 * a, 2.5 * a, self.depth * a])
            .set("fluid.spacing", a / self.resolution)
            .clear_blocks()
            .add_block(vec![
                entry("shape", "box"),
                entry("min", [0.0, 0.0, 0.0]),
                entry("max", [x, y, a]),
                entry("velocity", self.velocity),
            ])
            .set("solver.sound_speed", c0)
            .set("viscosity.artificial", 0.05)
    }
}

/// `text` with SESPH of stiffness k instead of WCSPH.
fn sesph(text: SceneText, k: f64) -> SceneText {
    text.set("solver.method", "sesph").remove("solver.sound_speed").set("solver.stiffness", k)
}

/// `text` solved by DFSPH: no sound speed, and a little Laplacian viscosity for Monaghan's term,
/// which needs one.
fn dfsph(text: SceneText) -> SceneText {
    text.set("solver.method", "dfsph")
        .remove("solver.sound_speed")
        .remove("viscosity.artificial")
        .set("viscosity.kinematic", 1e-4)
}

/// `text` solved by PBF, with DFSPH's viscosity in place of Monaghan's term.
fn pbf(text: SceneText) -> SceneText {
    dfsph(text).set("solver.method", "pbf")
}

/// The CFL bound of a column at rest, λ h / c0 with the defaults (λ = 0.3, h = 2 spacing).
fn rest_cfl(a: f64, resolution: f64, c0: f64) -> f64 {
    0.3 * 2.0 * a / resolution / c0
}

fn case(name: &'static str, setting: impl Into<String>, text: SceneText, duration: f64, expect: Expect) -> Case {
    Case {
        name,
        setting: setting.into(),
        toml: text.to_string(),
        particles: None,
        initial: None,
        stir: None,
        duration,
        expect,
        density_error_bound: 0.2,
        energy_rise: None,
    }
}

/// Every particle of the scene's blocks moved to one point, the column's centre.
fn one_point(scene: &Scene) -> InitialParticles {
    let mut initial = scene.spawn();
    let centre = 0.5 * (scene.domain.min + scene.domain.max);
    initial.positions.iter_mut().for_each(|p| *p = centre);
    initial
}

/// Every particle inside one grid cell (a cube of side h/2 at the box's centre), on a lattice.
fn one_cell(scene: &Scene) -> InitialParticles {
    let mut initial = scene.spawn();
    let n = initial.positions.len();
    let side = (n as f64).cbrt().ceil() as usize;
    let h = scene.smoothing_length();
    let corner = 0.5 * (scene.domain.min + scene.domain.max) - DVec3::splat(0.25 * h);
    for (i, p) in initial.positions.iter_mut().enumerate() {
        let (x, y, z) = (i % side, (i / side) % side, i / (side * side));
        *p = corner + DVec3::new(x as f64, y as f64, z as f64) * (0.5 * h / side as f64);
    }
    initial
}

/// The column's particles moved onto cell boundaries: the lattice (spacing h/2, points at
/// half-integer multiples) shifted up by half a spacing, so every coordinate is a whole
/// multiple of h/2 and every other plane of particles lies exactly on a cell face. The box is
/// deeper than the column so that the shift puts no layer onto a wall.
fn on_cell_faces(scene: &Scene) -> InitialParticles {
    let mut initial = scene.spawn();
    let half = 0.5 * scene.smoothing_length();
    for p in &mut initial.positions {
        *p = (*p / half).ceil() * half;
    }
    initial
}

/// The column with its first particle duplicated onto its second's position.
fn coincident_pair(scene: &Scene) -> InitialParticles {
    let mut initial = scene.spawn();
    initial.positions[0] = initial.positions[1];
    initial
}

pub fn all() -> Vec<Case> {
    let (a, res) = (0.1, 8.0);
    let c0 = 10.0 * (2.0f64 * 9.81 * 2.0 * a).sqrt();
    let v_max = (2.0f64 * 9.81 * 2.0 * a).sqrt();
    let base = || Column::new(a, res).text();
    let spacing = a / res;
    let lone = |points: f64| {
        base().clear_blocks().add_box([0.0, 2.0 * a - spacing, 0.0], [points * spacing, 2.0 * a, spacing])
    };
    vec![
        case(
            "sesph_stiff_100x",
            "SESPH k = 1e5 (100x the hydrostatic scene's 1e3)",
            sesph(base(), 1e5),
            0.05,
            Expect::Stable,
        ),
        case("sesph_stiff_10000x", "SESPH k = 1e7 (10^4 x), c = 3162 m/s", sesph(base(), 1e7), 0.004, Expect::Stable),
        case(
            "tait_c0_100vmax",
            format!("Tait c0 = 100 v_max = {:.0} m/s", 100.0 * v_max),
            base().set("solver.sound_speed", 100.0 * v_max),
            0.05,
            Expect::Stable,
        ),
        case(
            "fixed_dt_above_cfl",
            "fixed dt = 10x the CFL bound at rest",
            base().set("time.mode", "fixed").set("time.dt", 10.0 * rest_cfl(a, res, c0)),
            0.1,
            Expect::Refused,
        ),
        case(
            "fixed_dt_at_cfl",
            "fixed dt = 0.9x the CFL bound at rest",
            base().set("time.mode", "fixed").set("time.dt", 0.9 * rest_cfl(a, res, c0)),
            0.3,
            Expect::Stable,
        ),
        case(
            "dt_max_10x_cfl",
            "adaptive, dt_max = 10x the CFL bound: held to CFL",
            base().set("time.dt_max", 10.0 * rest_cfl(a, res, c0)),
            0.3,
            Expect::Stable,
        ),
        Case {
            initial: Some(one_point),
            ..case("one_point", "all particles at one point", base(), 0.05, Expect::StableOrStopped)
        },
        Case {
            initial: Some(one_cell),
            ..case("one_cell", "all particles in one cell (h/2 cube)", base(), 0.05, Expect::StableOrStopped)
        },
        Case {
            initial: Some(on_cell_faces),
            ..case(
                "on_cell_faces",
                "particles exactly on cell boundaries",
                Column { depth: 2.0, ..Column::new(a, res) }.text(),
                0.2,
                Expect::Stable,
            )
        },
        Case {
            initial: Some(coincident_pair),
            ..case("coincident_pair", "two particles at the same position", base(), 0.2, Expect::Stable)
        },
        case(
            "thrown_100ms_mach5",
            format!("block thrown at 100 m/s into a wall, c0 = {c0:.0} m/s"),
            Column { velocity: [100.0, 0.0, 0.0], ..Column::new(a, res) }.text(),
            0.05,
            Expect::Stopped,
        ),
        case(
            "thrown_100ms_c0_2000",
            "block thrown at 100 m/s into a wall, c0 = 2000 m/s",
            Column { velocity: [100.0, 0.0, 0.0], ..Column::new(a, res) }.text().set("solver.sound_speed", 2000.0),
            0.01,
            Expect::Stable,
        ),
        Case {
            stir: Some(MaxStir),
            density_error_bound: 0.3,
            ..case(
                "stir_max_2s",
                "strongest swirl (0.3 c0) held for 2 s (density bound 0.3)",
                base(),
                2.0,
                Expect::Stable,
            )
        },
        Case {
            density_error_bound: 0.3,
            ..case(
                "inviscid",
                "no viscosity at all (density bound 0.3: impacts are noisier)",
                base().set("viscosity.artificial", 0.0),
                0.5,
                Expect::Stable,
            )
        },
        case(
            "viscous_dt_dominates",
            "nu = 1 m^2/s: the viscous bound 0.125 (h/2)^2 / nu sets dt",
            base().remove("viscosity.artificial").set("viscosity.kinematic", 1.0),
            0.02,
            Expect::Stable,
        ),
        // Blocks of one and two lattice points at the column's top, falling 2a onto the floor:
        // the particles keep the column's h (respacing the column to one particle would make h
        // larger than the box, which is refused).
        case("one_particle", "a single particle dropped from 2a", lone(1.0), 0.3, Expect::Stable),
        case("two_particles", "two particles dropped from 2a", lone(2.0), 0.3, Expect::Stable),
        case("domain_1mm", "the column in a 4 mm box (a = 1 mm)", Column::new(0.001, res).text(), 0.02, Expect::Stable),
        case(
            "domain_100m",
            "the column in a 400 m box (a = 100 m)",
            Column::new(100.0, res).text(),
            2.0,
            Expect::Stable,
        ),
        case(
            "fills_the_box",
            "fluid touching all six walls at t = 0",
            Column { fill: true, ..Column::new(a, res) }.text(),
            0.2,
            Expect::Stable,
        ),
        // Solids: a block at 10 m/s against a wall two spacings thick, and the dam break over a
        // box turned onto its edge; any particle ending inside a solid fails the case.
        Case {
            density_error_bound: 0.3,
            ..case(
                "impact_thin_wall",
                "block at 10 m/s into a solid wall 2 spacings thick, c0 = 150 m/s (density bound 0.3)",
                Column { velocity: [10.0, 0.0, 0.0], ..Column::new(a, res) }
                    .text()
                    .set("solver.sound_speed", 150.0)
                    .set("solver.kernel", "wendland_c2")
                    .add_solid(vec![
                        entry("name", "wall"),
                        entry("shape", "box"),
                        entry("position", [2.0 * a, 1.25 * a, 0.5 * a]),
                        entry("size", [2.0 * spacing, 2.5 * a, a]),
                    ]),
                0.06,
                Expect::Stable,
            )
        },
        case(
            "sharp_corner",
            "the dam break over a box stood on its edge (turned 45 deg about z)",
            base().set("solver.kernel", "wendland_c2").add_solid(vec![
                entry("name", "edge"),
                entry("shape", "box"),
                entry("position", [2.2 * a, 0.0, 0.5 * a]),
                entry("size", [0.6 * a, 0.6 * a, 2.0 * a]),
                entry("rotation", [0.0, 0.0, 45.0]),
            ]),
            0.4,
            Expect::Stable,
        ),
        // DFSPH where WCSPH had to cut dt or stop: steps ten times WCSPH's CFL bound at rest, and
        // the block thrown at 100 m/s (which stops WCSPH at c0 = 20 m/s).
        Case {
            density_error_bound: 0.3,
            ..case(
                "dfsph_steps_10x_wcsph",
                "DFSPH, dt_max = 10x WCSPH's CFL bound at rest (density bound 0.3)",
                dfsph(base()).set("time.dt_max", 10.0 * rest_cfl(a, res, c0)),
                0.5,
                Expect::Stable,
            )
        },
        Case {
            density_error_bound: 0.3,
            ..case(
                "dfsph_thrown_100ms",
                "DFSPH, block thrown at 100 m/s into a wall (density bound 0.3)",
                dfsph(Column { velocity: [100.0, 0.0, 0.0], ..Column::new(a, res) }.text()),
                0.05,
                Expect::Stable,
            )
        },
        // A dense body thrown into the column at 10 m/s: the body's speed sets dt, its contacts
        // keep it in the box and the correction keeps the fluid out of it.
        Case {
            density_error_bound: 0.3,
            ..case(
                "dfsph_heavy_body_10ms",
                "DFSPH, a body of 5 rho0 thrown into the column at 10 m/s (density bound 0.3)",
                dfsph(base()).add_solid(vec![
                    entry("shape", "box"),
                    entry("position", [0.05, 0.225, 0.05]),
                    entry("size", [0.03, 0.03, 0.03]),
                    entry(
                        "body",
                        crate::scene::text::table(vec![entry("density", 5000.0), entry("velocity", [0.0, -10.0, 0.0])]),
                    ),
                ]),
                0.1,
                Expect::Stable,
            )
        },
        // PBF in the same two places.
        Case {
            density_error_bound: 0.3,
            ..case(
                "pbf_steps_10x_wcsph",
                "PBF, dt_max = 10x WCSPH's CFL bound at rest (density bound 0.3)",
                pbf(base()).set("time.dt_max", 10.0 * rest_cfl(a, res, c0)),
                0.5,
                Expect::Stable,
            )
        },
        Case {
            density_error_bound: 0.3,
            ..case(
                "pbf_thrown_100ms",
                "PBF, block thrown at 100 m/s into a wall (density bound 0.3)",
                pbf(Column { velocity: [100.0, 0.0, 0.0], ..Column::new(a, res) }.text()),
                0.05,
                Expect::Stable,
            )
        },
        // A jet at a tenth of c0 into the column until the buffers are full: from then on every
        // layer is refused, and the counts must still balance (src/stress/mod.rs checks them).
        case(
            "emitter_at_capacity",
            "a 2 m/s jet of 13-point layers into the column, flow.capacity = 1 500 (full after 0.23 s)",
            base().set("flow.capacity", 1500_i64).add_emitter(vec![
                entry("position", [0.3, 0.2, 0.05]),
                entry("direction", [-1.0, -1.0, 0.0]),
                entry("radius", 2.0 * spacing),
                entry("speed", 2.0),
            ]),
            0.3,
            Expect::Stable,
        ),
        Case {
            particles: Some(1 << 28),
            ..case(
                "over_memory",
                "2^28 particles: over the adapter's limits",
                base().set("domain.grid", "hash"),
                0.1,
                Expect::Refused,
            )
        },
        Case {
            energy_rise: Some((0.01, 2.0)),
            density_error_bound: 0.1,
            ..case(
                "long_run_20s",
                "dam break for 20 s with nu = 0.01 m^2/s",
                Column::new(a, 5.0).text().set("viscosity.kinematic", 0.01),
                20.0,
                Expect::Stable,
            )
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(name: &str) -> Scene {
        let case = all().into_iter().find(|c| c.name == name).unwrap();
        Scene::from_toml_str(&case.toml, name).unwrap()
    }

    #[test]
    fn cell_face_packing_lies_on_faces_without_duplicates() {
        let scene = scene("on_cell_faces");
        let positions = on_cell_faces(&scene).positions;
        let half = 0.5 * scene.smoothing_length();
        let mut nearest = f64::INFINITY;
        for (i, p) in positions.iter().enumerate() {
            let ratio = *p / half;
            assert!((ratio - ratio.round()).abs().max_element() < 1e-9, "{p} is not on a multiple of h/2");
            for q in &positions[i + 1..] {
                nearest = nearest.min(p.distance(*q));
            }
        }
        assert!(nearest > 0.99 * scene.fluid.spacing, "nearest pair {nearest}");
    }
}
