//! Scene files: one test per class of error (each checks that the message names the file, the key
//! and the allowed range), and the spawn's counts, ordering, determinism and calibration.

use glam::DVec3;
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use tamshy::scene::{Scene, SceneError, Shape};

const FILE: &str = "base.toml";

/// A small valid scene; each error test edits one line of it.
const BASE: &str = r#"
end_time = 1.0
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.5, 0.5]
restitution = 0.0
[fluid]
spacing = 0.02
[[fluid.blocks]]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.2]
[solver]
method = "wcsph"
sound_speed = 30.0
support = 2.0
"#;

/// BASE with `from` replaced by `to` (which must occur, so a typo here cannot pass silently).
fn edited(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "BASE has no {from:?}");
    BASE.replacen(from, to, 1)
}

fn error_of(text: &str) -> SceneError {
    match Scene::from_toml_str(text, FILE) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

/// Asserts the error is for `key` and its Display names the file, the key and every `needle`.
fn assert_error(e: &SceneError, key: &str, needles: &[&str]) {
    let shown = e.to_string();
    assert_eq!(e.file, FILE, "{shown}");
    assert_eq!(e.key.as_deref(), Some(key), "{shown}");
    assert!(shown.starts_with(&format!("{FILE}: {key}: ")), "{shown}");
    for needle in needles {
        assert!(shown.contains(needle), "{shown:?} does not mention {needle:?}");
    }
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes")
}

fn dam_break() -> Scene {
    Scene::load(&scenes_dir().join("dam_break.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn base_scene_is_valid() {
    Scene::from_toml_str(BASE, FILE).unwrap_or_else(|e| panic!("{e}"));
}

// ---- errors ---------------------------------------------------------------------------------

#[test]
fn unknown_top_level_key() {
    let e = error_of(&format!("colour = \"blue\"\n{BASE}"));
    assert_error(&e, "colour", &["unknown field `colour`", "line 1"]);
}

#[test]
fn unknown_nested_key() {
    let e = error_of(&edited("sound_speed = 30.0", "sound_speed = 30.0\nsound_sped = 3.0"));
    assert_error(&e, "solver.sound_sped", &["unknown field `sound_sped`", "sound_speed"]);
}

#[test]
fn unknown_key_in_a_block() {
    let e = error_of(&edited("shape = \"box\"", "shape = \"box\"\ncolor = 1"));
    assert_error(&e, "fluid.blocks[0].color", &["unknown field `color`"]);
}

#[test]
fn wrong_type() {
    let e = error_of(&edited("spacing = 0.02", "spacing = \"fine\""));
    assert_error(&e, "fluid.spacing", &["invalid type: string \"fine\"", "f64"]);
}

#[test]
fn unknown_enum_value_lists_the_choices() {
    let e = error_of(&edited("method = \"wcsph\"", "method = \"pcisph\""));
    assert_error(&e, "solver.method", &["pcisph", "sesph", "wcsph"]);
}

#[test]
fn negative_spacing() {
    let e = error_of(&edited("spacing = 0.02", "spacing = -0.01"));
    assert_error(&e, "fluid.spacing", &["fluid.spacing = -0.01 is out of range: must be > 0 (metres)"]);
}

#[test]
fn support_not_above_one() {
    for support in ["1.0", "0.5", "0", "-2"] {
        let e = error_of(&edited("support = 2.0", &format!("support = {support}")));
        assert_error(
            &e,
            "solver.support",
            &["out of range", "(1, 4]", "h = support * spacing", "must be > fluid.spacing"],
        );
    }
    let e = error_of(&edited("support = 2.0", "support = 4.5"));
    assert_error(&e, "solver.support", &["solver.support = 4.5 is out of range: must be in (1, 4]"]);
}

#[test]
fn sound_speed_missing_for_wcsph() {
    let e = error_of(&edited("sound_speed = 30.0", ""));
    assert_error(&e, "solver.sound_speed", &["required", "wcsph", "> 0", "m/s"]);
}

#[test]
fn stiffness_given_for_wcsph() {
    let e = error_of(&edited("sound_speed = 30.0", "sound_speed = 30.0\nstiffness = 1000.0"));
    assert_error(&e, "solver.stiffness", &["not allowed", "wcsph", "sesph"]);
}

/// BASE solved by DFSPH (no sound speed), with `extra` lines in its [solver] table.
fn dfsph(extra: &str) -> String {
    edited("method = \"wcsph\"\nsound_speed = 30.0", &format!("method = \"dfsph\"\n{extra}"))
}

#[test]
fn dfsph_parses_with_its_defaults_and_keys() {
    let scene = Scene::from_toml_str(&dfsph(""), FILE).unwrap_or_else(|e| panic!("{e}"));
    let tamshy::scene::SolverMethod::Dfsph(solve) = scene.solver.method else { panic!("{:?}", scene.solver.method) };
    assert_eq!(solve, tamshy::scene::IterativeSolve::default());
    assert_eq!(scene.sound_speed(), 0.0);
    let text = dfsph(
        "tolerance = 1e-4\ndivergence_tolerance = 2e-3\nmin_iterations = 3\nmax_iterations = 40\nrelaxation = 0.7",
    );
    let scene = Scene::from_toml_str(&text, FILE).unwrap_or_else(|e| panic!("{e}"));
    let tamshy::scene::SolverMethod::Dfsph(solve) = scene.solver.method else { unreachable!() };
    assert_eq!((solve.tolerance, solve.divergence_tolerance), (1e-4, 2e-3));
    assert_eq!((solve.min_iterations, solve.max_iterations, solve.relaxation), (3, 40, 0.7));
}

#[test]
fn dfsph_keys_are_checked_and_refused_elsewhere() {
    let e = error_of(&dfsph("tolerance = 0.5"));
    assert_error(&e, "solver.tolerance", &["out of range", "[1e-5, 0.05]", "mean rho/rho0 - 1"]);
    let e = error_of(&dfsph("min_iterations = 5\nmax_iterations = 3"));
    assert_error(&e, "solver.max_iterations", &["out of range", "[5, 1000]", "min_iterations"]);
    let e = error_of(&dfsph("max_iterations = 5000"));
    assert_error(&e, "solver.max_iterations", &["[2, 1000]"]);
    let e = error_of(&dfsph("relaxation = 0.0"));
    assert_error(&e, "solver.relaxation", &["out of range", "(0, 1]"]);
    let e = error_of(&dfsph("sound_speed = 30.0"));
    assert_error(&e, "solver.sound_speed", &["not allowed", "dfsph", "wcsph"]);
    let e = error_of(&edited("sound_speed = 30.0", "sound_speed = 30.0\ntolerance = 1e-3"));
    assert_error(&e, "solver.tolerance", &["not allowed", "wcsph", "dfsph"]);
}

/// BASE solved by PBF, with `extra` lines in its [solver] table.
fn pbf(extra: &str) -> String {
    edited("method = \"wcsph\"\nsound_speed = 30.0", &format!("method = \"pbf\"\n{extra}"))
}

#[test]
fn pbf_parses_with_its_defaults_and_keys() {
    let scene = Scene::from_toml_str(&pbf(""), FILE).unwrap_or_else(|e| panic!("{e}"));
    let tamshy::scene::SolverMethod::Pbf(solve) = scene.solver.method else { panic!("{:?}", scene.solver.method) };
    assert_eq!(solve, tamshy::scene::PositionBased::default());
    assert_eq!(scene.sound_speed(), 0.0);
    let text =
        pbf("tolerance = 1e-4\nmin_iterations = 3\nmax_iterations = 3\nrelaxation = 0.5\ntensile_strength = 0.1\n\
         tensile_distance = 0.3\nxsph = 0.0\nvorticity_confinement = 0.02");
    let scene = Scene::from_toml_str(&text, FILE).unwrap_or_else(|e| panic!("{e}"));
    let tamshy::scene::SolverMethod::Pbf(solve) = scene.solver.method else { unreachable!() };
    assert_eq!((solve.tolerance, solve.min_iterations, solve.max_iterations), (1e-4, 3, 3));
    assert_eq!((solve.relaxation, solve.tensile_strength, solve.tensile_distance, solve.xsph), (0.5, 0.1, 0.3, 0.0));
    assert_eq!(solve.vorticity_confinement, 0.02);
}

#[test]
fn pbf_keys_are_checked_and_refused_elsewhere() {
    let e = error_of(&pbf("tolerance = 0.5"));
    assert_error(&e, "solver.tolerance", &["out of range", "[1e-5, 0.05]", "mean max(rho/rho0 - 1, 0)"]);
    let e = error_of(&pbf("min_iterations = 5\nmax_iterations = 3"));
    assert_error(&e, "solver.max_iterations", &["out of range", "[5, 1000]", "min_iterations"]);
    let e = error_of(&pbf("relaxation = -1.0"));
    assert_error(&e, "solver.relaxation", &["out of range", "[0, 10]", "epsilon"]);
    let e = error_of(&pbf("tensile_strength = 2.0"));
    assert_error(&e, "solver.tensile_strength", &["out of range", "[0, 1]"]);
    let e = error_of(&pbf("tensile_distance = 0.0"));
    assert_error(&e, "solver.tensile_distance", &["out of range", "(0, 0.9]"]);
    let e = error_of(&pbf("xsph = 1.5"));
    assert_error(&e, "solver.xsph", &["out of range", "XSPH"]);
    let e = error_of(&pbf("vorticity_confinement = 20.0"));
    assert_error(&e, "solver.vorticity_confinement", &["out of range", "[0, 10]", "m/s"]);
    let e = error_of(&dfsph("vorticity_confinement = 0.1"));
    assert_error(&e, "solver.vorticity_confinement", &["not allowed", "dfsph", "pbf"]);
    let e = error_of(&pbf("divergence_tolerance = 1e-3"));
    assert_error(&e, "solver.divergence_tolerance", &["not allowed", "pbf", "dfsph"]);
    let e = error_of(&pbf("stiffness = 100.0"));
    assert_error(&e, "solver.stiffness", &["not allowed", "pbf", "sesph"]);
    let e = error_of(&dfsph("xsph = 0.1"));
    assert_error(&e, "solver.xsph", &["not allowed", "dfsph", "pbf"]);
    let e = error_of(&edited("sound_speed = 30.0", "sound_speed = 30.0\ntensile_strength = 0.1"));
    assert_error(&e, "solver.tensile_strength", &["not allowed", "wcsph", "pbf"]);
    let e = error_of(&format!("{}[viscosity]\nartificial = 0.1\n", pbf("")));
    assert_error(&e, "viscosity.artificial", &["pbf", "viscosity.kinematic"]);
}

#[test]
fn dfsph_refuses_what_needs_a_sound_speed() {
    let e = error_of(&format!("{}[viscosity]\nartificial = 0.1\n", dfsph("")));
    assert_error(&e, "viscosity.artificial", &["dfsph", "viscosity.kinematic"]);
    let e = error_of(&format!("{}[limits]\nmax_mach = 0.5\n", dfsph("")));
    assert_error(&e, "limits.max_mach", &["not allowed", "dfsph"]);
}

#[test]
fn stiffness_missing_for_sesph() {
    let e = error_of(&edited("method = \"wcsph\"\nsound_speed = 30.0", "method = \"sesph\""));
    assert_error(&e, "solver.stiffness", &["required", "sesph", "> 0", "m^2/s^2"]);
}

#[test]
fn fluid_block_outside_the_domain() {
    let e = error_of(&edited("max = [0.2, 0.2, 0.2]", "max = [0.2, 0.7, 0.2]"));
    assert_error(&e, "fluid.blocks[0]", &["y-max face", "y = 0.7", "y range is [0, 0.5]"]);
    let sphere = "shape = \"sphere\"\ncenter = [0.05, 0.2, 0.2]\nradius = 0.1";
    let e = error_of(&edited("shape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.2]", sphere));
    assert_error(&e, "fluid.blocks[0]", &["sphere", "x-min face", "x range is [0, 1]"]);
}

#[test]
fn zero_particles() {
    let e = error_of(&edited("spacing = 0.02", "spacing = 0.3"));
    assert_error(&e, "fluid.spacing", &["spawns zero particles", "spacing 0.3 is larger than every fluid block"]);
}

#[test]
fn too_many_particles() {
    // 0.2³ / (2.5e-4)³ = 5.1e8 > 2^28; the hash grid keeps the dense-grid check out of the way.
    let text = edited("spacing = 0.02", "spacing = 2.5e-4").replacen("restitution = 0.0", "grid = \"hash\"", 1);
    let e = error_of(&text);
    assert_error(&e, "fluid.spacing", &["512000000 particles", "2^28 = 268435456"]);
}

#[test]
fn dense_grid_too_large() {
    // h = 0.002 m over the 1 x 0.5 x 0.5 m box: 500 x 250 x 250 = 3.1e7 cells.
    let e = error_of(&edited("spacing = 0.02", "spacing = 0.001"));
    assert_error(&e, "domain.grid", &["500 x 250 x 250", "2^24 = 16777216", "grid = \"hash\"", "larger fluid.spacing"]);
    let hashed = edited("spacing = 0.02", "spacing = 0.001").replacen("restitution = 0.0", "grid = \"hash\"", 1);
    Scene::from_toml_str(&hashed, FILE).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn periodic_axes_need_a_dense_grid_a_period_over_2h_and_no_seam() {
    let periodic = |axes: &str| edited("restitution = 0.0", &format!("restitution = 0.0\nperiodic = [{axes}]"));
    let ok = Scene::from_toml_str(&periodic("\"x\", \"z\""), FILE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ok.domain.periodic, [true, false, true]);
    // Cells stretch to tile the period: 1.0 m / 0.02 m cells = 50, 0.5 m = 25.
    assert_eq!(ok.dense_grid_dims(), [50, 25, 25]);
    let e = error_of(&periodic("\"x\"").replacen("restitution = 0.0", "grid = \"hash\"", 1));
    assert_error(&e, "domain.periodic", &["grid = \"dense\""]);
    let e = error_of(&periodic("\"w\""));
    assert_error(&e, "domain.periodic", &["unknown variant `w`", "x", "y", "z"]);
    // h = 0.04 m: a 0.07 m period is too short for one image per neighbour.
    let short = periodic("\"z\"").replacen("max = [1.0, 0.5, 0.5]", "max = [1.0, 0.5, 0.07]", 1);
    let e = error_of(&short.replacen("max = [0.2, 0.2, 0.2]", "max = [0.2, 0.2, 0.07]", 1));
    assert_error(&e, "domain.periodic", &["periodic z axis is 0.07 m long", "more than 2h = 0.08 m"]);
    // A block filling a period of 25.5 spacings would leave a seam.
    let seam = periodic("\"z\"").replacen("max = [1.0, 0.5, 0.5]", "max = [1.0, 0.5, 0.51]", 1);
    let e = error_of(&seam.replacen("max = [0.2, 0.2, 0.2]", "max = [0.2, 0.2, 0.51]", 1));
    assert_error(&e, "domain.periodic", &["25.5000 times fluid.spacing", "whole number of spacings"]);
}

#[test]
fn damping_fields_need_a_rate_in_range_and_no_other_field_keys() {
    let field = |body: &str| BASE.to_owned() + "[[forces.fields]]\nkind = \"damping\"\n" + body;
    let ok = Scene::from_toml_str(&field("rate = 20.0\n"), FILE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ok.forces.fields, vec![tamshy::scene::ForceField::Damping { rate: 20.0, region: None }]);
    let e = error_of(&field(""));
    assert_error(&e, "forces.fields[0].rate", &["required", "damping"]);
    let e = error_of(&field("rate = 2000.0\n"));
    assert_error(&e, "forces.fields[0].rate", &["(0, 1000]", "1/s"]);
    let e = error_of(&field("rate = 5.0\nstrength = 1.0\n"));
    assert_error(&e, "forces.fields[0].strength", &["not allowed", "damping"]);
}

#[test]
fn respacing_keeps_the_layers_of_a_filled_periodic_axis() {
    // The Poiseuille channel: 8 x 20 x 6 layers, periodic in x and z, walls in y.
    let channel = Scene::load(&scenes_dir().join("validation/poiseuille.toml")).unwrap_or_else(|e| panic!("{e}"));
    let respaced = channel.with_particle_count(3000).unwrap_or_else(|e| panic!("{e}"));
    let layers = respaced.domain.size() / respaced.fluid.spacing;
    assert!((layers.x - 8.0).abs() < 1e-9 && (layers.z - 6.0).abs() < 1e-9, "{layers}");
    assert_eq!(respaced.domain.size().y, channel.domain.size().y, "the wall axis keeps its length");
    assert_eq!(respaced.spawn().positions.len(), respaced.particle_count());
}

#[test]
fn no_slip_walls_need_viscosity() {
    let e = error_of(&edited("restitution = 0.0", "no_slip = true"));
    assert_error(&e, "domain.no_slip", &["viscosity.kinematic > 0"]);
    let viscous = edited("restitution = 0.0", "no_slip = true") + "[viscosity]\nkinematic = 1e-3\n";
    assert!(Scene::from_toml_str(&viscous, FILE).unwrap_or_else(|e| panic!("{e}")).domain.no_slip);
}

#[test]
fn non_finite_values() {
    let e = error_of(&edited("end_time = 1.0", "end_time = nan"));
    assert_error(&e, "end_time", &["end_time = NaN is not a finite number", "(0, 1e6]"]);
    let e = error_of(&edited("max = [1.0, 0.5, 0.5]", "max = [1.0, inf, 0.5]"));
    assert_error(&e, "domain.max", &["domain.max.y = inf is not a finite number"]);
    let e = error_of(&edited("sound_speed = 30.0", "sound_speed = -inf"));
    assert_error(&e, "solver.sound_speed", &["not a finite number", "must be > 0"]);
}

#[test]
fn restitution_out_of_range() {
    let e = error_of(&edited("restitution = 0.0", "restitution = 1.5"));
    assert_error(&e, "domain.restitution", &["domain.restitution = 1.5 is out of range: must be in [0, 1]"]);
}

#[test]
fn domain_max_not_above_min() {
    let e = error_of(&edited("max = [1.0, 0.5, 0.5]", "max = [1.0, 0.0, 0.5]"));
    assert_error(&e, "domain.max", &["domain.max.y = 0 is out of range: must be > domain.min.y = 0"]);
}

#[test]
fn no_blocks() {
    let text = edited("[[fluid.blocks]]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.2]", "");
    assert_error(&error_of(&text), "fluid.blocks", &["at least one"]);
}

#[test]
fn missing_file() {
    let path = scenes_dir().join("no_such_scene.toml");
    let e = Scene::load(&path).unwrap_err();
    let file = path.display().to_string();
    assert_eq!((e.file.as_str(), e.key.as_deref()), (file.as_str(), None));
    assert!(e.to_string().starts_with(&format!("{file}: cannot read it: ")), "{e}");
}

// ---- spawn ----------------------------------------------------------------------------------

fn with_blocks(blocks: &str, fluid_extra: &str) -> Scene {
    let text = edited(
        "[[fluid.blocks]]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.2]",
        &format!("{fluid_extra}\n{blocks}"),
    );
    Scene::from_toml_str(&text, FILE).unwrap_or_else(|e| panic!("{e}"))
}

const SMALL_BOX: &str = "[[fluid.blocks]]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.1, 0.1, 0.1]\n";
const SPHERE: &str = "[[fluid.blocks]]\nshape = \"sphere\"\ncenter = [0.25, 0.25, 0.25]\nradius = 0.07\n";

#[test]
fn box_spawn_count_and_wall_distance() {
    let scene = with_blocks(SMALL_BOX, "");
    let particles = scene.spawn();
    assert_eq!(scene.particle_count(), 125);
    assert_eq!(particles.positions.len(), 125);
    assert_eq!(particles.velocities, vec![DVec3::ZERO; 125]);
    let (lo, hi) =
        particles.positions.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    assert!((lo - DVec3::splat(0.01)).abs().max_element() < 1e-12, "{lo}");
    assert!((hi - DVec3::splat(0.09)).abs().max_element() < 1e-12, "{hi}");
}

#[test]
fn sphere_spawn_is_symmetric() {
    let scene = with_blocks(SPHERE, "");
    let positions = scene.spawn().positions;
    assert_eq!(positions.len(), scene.particle_count());
    let center = DVec3::splat(0.25);
    let keys: HashSet<[i64; 3]> = positions.iter().map(|p| lattice_key(*p - center)).collect();
    assert_eq!(keys.len(), positions.len());
    for k in &keys {
        for mirrored in [[-k[0], k[1], k[2]], [k[0], -k[1], k[2]], [k[0], k[1], -k[2]], [k[1], k[2], k[0]]] {
            assert!(keys.contains(&mirrored), "{k:?} has no mirror {mirrored:?}");
        }
    }
    // Radius 3.5 spacings: every integer offset with |offset| <= 3.5.
    let brute = (-3i64..=3)
        .flat_map(|i| (-3i64..=3).flat_map(move |j| (-3i64..=3).map(move |k| i * i + j * j + k * k)))
        .filter(|&d| d as f64 <= 12.25)
        .count();
    assert_eq!(positions.len(), brute);
}

/// A position in units of 1e-9 m, for exact set comparisons.
fn lattice_key(p: DVec3) -> [i64; 3] {
    (p * 1e9).round().to_array().map(|c| c as i64)
}

#[test]
fn overlapping_blocks_spawn_no_duplicates() {
    // A sphere on the same lattice as the box (centre at a box lattice point), overlapping it,
    // then a box that repeats the first: only the part outside earlier blocks is added.
    let blocks = format!(
        "{SMALL_BOX}[[fluid.blocks]]\nshape = \"sphere\"\ncenter = [0.09, 0.09, 0.09]\nradius = 0.06\n{SMALL_BOX}"
    );
    let scene = with_blocks(&blocks, "overlap = \"merge\"");
    let positions = scene.spawn().positions;
    assert_eq!(positions.len(), scene.particle_count());
    let unique: HashSet<[i64; 3]> = positions.iter().map(|p| lattice_key(*p)).collect();
    assert_eq!(unique.len(), positions.len(), "duplicate positions");
    let sphere_alone =
        with_blocks("[[fluid.blocks]]\nshape = \"sphere\"\ncenter = [0.09, 0.09, 0.09]\nradius = 0.06\n", "");
    // The union is smaller than the sum, larger than either part.
    assert!(positions.len() < 125 + sphere_alone.particle_count());
    assert!(positions.len() > 125.max(sphere_alone.particle_count()));
    // No point of a later block lies inside an earlier one.
    let Shape::Box { min, max } = scene.fluid.blocks[0].shape else { unreachable!() };
    let inside_first = positions.iter().filter(|p| p.cmpge(min).all() && p.cmple(max).all()).count();
    assert_eq!(inside_first, 125);
}

#[test]
fn overlapping_blocks_are_refused_unless_merged() {
    let sphere = "[[fluid.blocks]]\nshape = \"sphere\"\ncenter = [0.09, 0.09, 0.09]\nradius = 0.06\n";
    let text = edited(
        "[[fluid.blocks]]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.2]",
        &format!("{SMALL_BOX}{sphere}"),
    );
    let error = Scene::from_toml_str(&text, FILE).unwrap_err();
    assert_eq!(error.key.as_deref(), Some("fluid.blocks[1]"), "{error}");
    assert!(error.message.contains("overlaps fluid.blocks[0]") && error.message.contains("overlap = \"merge\""));
    // Blocks that only touch are fine.
    let touching = "[[fluid.blocks]]\nshape = \"box\"\nmin = [0.1, 0.0, 0.0]\nmax = [0.2, 0.1, 0.1]\n";
    let text = edited(
        "[[fluid.blocks]]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.2]",
        &format!("{SMALL_BOX}{touching}"),
    );
    assert!(Scene::from_toml_str(&text, FILE).is_ok());
}

#[test]
fn jitter_is_deterministic_and_bounded() {
    let jittered = |seed: u64| with_blocks(SMALL_BOX, &format!("jitter = 0.3\nseed = {seed}")).spawn().positions;
    let lattice = with_blocks(SMALL_BOX, "").spawn().positions;
    let (a, b, c) = (jittered(7), jittered(7), jittered(8));
    assert_eq!(a, b);
    assert_ne!(a, c);
    let bound = 0.3 * 0.02 + 1e-12;
    let mut moved = 0;
    for (p, q) in a.iter().zip(&lattice) {
        assert!((*p - *q).abs().max_element() <= bound, "{p} vs {q}");
        assert!(p.cmpge(DVec3::ZERO).all(), "{p} left the domain");
        moved += usize::from(p != q);
    }
    assert_eq!(moved, a.len());
}

#[test]
fn with_particle_count_lands_near_the_request() {
    let scene = dam_break();
    for n in [20_000usize, 100_000] {
        let resized = scene.with_particle_count(n).unwrap_or_else(|e| panic!("{e}"));
        let count = resized.particle_count();
        assert!(count.abs_diff(n) as f64 <= 0.1 * n as f64, "asked {n}, got {count}");
        assert_eq!(resized.spawn().positions.len(), count);
        assert!((resized.smoothing_length() / resized.fluid.spacing - scene.solver.support).abs() < 1e-12);
    }
    assert!(scene.with_particle_count(0).is_err());
}

#[test]
fn particle_mass_gives_rest_density_on_the_lattice() {
    let base = dam_break();
    for kernel in tamshy::kernel::KernelKind::ALL {
        for support in [1.5, 2.0, 3.0] {
            let mut scene = base.clone();
            scene.solver.kernel = kernel;
            scene.solver.support = support;
            let (m, h, s) = (scene.particle_mass(), scene.smoothing_length(), scene.fluid.spacing);
            let w = kernel.with_support(h);
            // Density at the centre of a 9³ lattice (reach 4 > support), summed independently.
            let mut density = 0.0;
            for i in -4..=4 {
                for j in -4..=4 {
                    for k in -4..=4 {
                        density += m * w.w(DVec3::new(i as f64, j as f64, k as f64).length() * s);
                    }
                }
            }
            let rel = (density - scene.fluid.rest_density).abs() / scene.fluid.rest_density;
            assert!(rel < 1e-12, "{kernel:?} support {support}: density {density}");
        }
    }
}

#[test]
fn bundled_scenes_have_the_documented_setup() {
    let dam = dam_break();
    assert_eq!(dam.particle_count(), 15 * 30 * 15);
    assert_eq!(dam.sound_speed(), 35.0);
    // Cells of h/2 = 0.02 m over the 1.2 x 0.7 x 0.3 m box.
    assert_eq!(dam.cell_size(), 0.5 * dam.smoothing_length());
    assert_eq!(dam.dense_grid_dims(), [60, 35, 15]);
    let drop = Scene::load(&scenes_dir().join("drop.toml")).unwrap();
    assert_eq!(drop.fluid.blocks.len(), 2);
    let tank = Scene::load(&scenes_dir().join("hydrostatic.toml")).unwrap();
    assert!((tank.sound_speed() - 1000f64.sqrt()).abs() < 1e-12);
    assert_eq!(tank.particle_count(), 12 * 16 * 12);
}

#[test]
fn a_respacing_that_breaks_a_check_names_a_count_that_holds() {
    // The channel's cylinder is clear of the periodic x faces by more than h at the file's
    // spacing, not at the coarser spacing of 1 000 particles.
    let scene = Scene::load(&scenes_dir().join("cylinder_channel.toml")).unwrap_or_else(|e| panic!("{e}"));
    let error = scene.with_particle_count(1000).unwrap_err();
    assert_eq!(error.key.as_deref(), Some("solids[0]"), "{error}");
    for needle in ["respaced to 1000 particles", "the scene holds at about", "or more"] {
        assert!(error.message.contains(needle), "{error} does not mention {needle:?}");
    }
    let named: usize = error
        .message
        .split("holds at about ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in: {error}"));
    assert!(named > 1000 && named < scene.particle_count(), "{named}");
    assert!(scene.with_particle_count(named).is_ok(), "{named} particles do not hold: {error}");
}

/// BASE with a box solid inside its fluid whose `[solids.motion]` table holds `motion`.
fn with_motion(motion: &str) -> String {
    format!(
        "{BASE}[[solids]]\nshape = \"box\"\nposition = [0.1, 0.1, 0.1]\nsize = [0.05, 0.05, 0.05]\n[solids.motion]\n{motion}\n"
    )
}

#[test]
fn a_scripted_solid_is_read_with_its_script() {
    let scene = Scene::from_toml_str(
        &with_motion(
            "amplitude = [0.02, 0.0, 0.0]\nperiod = 0.5\nphase = 90.0\nangle_amplitude = 10.0\naxis = [0.0, 2.0, 0.0]\n\
             pivot = [0.0, -0.025, 0.0]\nkeyframes = [{ time = 0.0 }, { time = 1.0, offset = [0.1, 0.0, 0.0], angle = 45.0 }]",
        ),
        FILE,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let motion = &scene.solids[0].motion;
    assert_eq!(motion.axis, DVec3::Y, "the axis is normalised");
    assert!((motion.frequency - 4.0 * std::f64::consts::PI).abs() < 1e-12);
    assert!((motion.phase - 0.5 * std::f64::consts::PI).abs() < 1e-12, "degrees");
    assert!((motion.keyframes[1].angle - 0.25 * std::f64::consts::PI).abs() < 1e-12);
    // The spawn keeps clear of the solid where its script has it at t = 0: 2 cm further along x.
    let posed = scene.solids[0].at(0.0);
    assert!((posed.position.x - 0.12).abs() < 1e-3, "{}", posed.position);
    let spawned = scene.spawn();
    assert!(spawned.positions.iter().all(|x| posed.surface(*x).distance > 0.0));
}

#[test]
fn a_bad_script_names_its_key() {
    let cases: [(&str, &str, &[&str]); 9] = [
        ("amplitude = [0.1, 0.0, 0.0]", "solids[0].motion.period", &["required for a sinusoid"]),
        ("velocity = [0.1, 0.0, 0.0]\nperiod = 1.0", "solids[0].motion.period", &["needs a sinusoid"]),
        ("amplitude = [0.1, 0.0, 0.0]\nperiod = -1.0", "solids[0].motion.period", &["must be in (0, 1e6] (s)"]),
        ("angle_amplitude = 5.0\nperiod = 1.0", "solids[0].motion.axis", &["required to turn"]),
        ("angular_velocity = [0.0, 90.0, 0.0]\naxis = [0.0, 1.0, 0.0]", "solids[0].motion.axis", &["not allowed"]),
        ("velocity = [0.1, 0.0, 0.0]\npivot = [0.0, 0.1, 0.0]", "solids[0].motion.pivot", &["needs a rotation"]),
        ("keyframes = [{ time = 0.0 }]", "solids[0].motion.keyframes", &["one keyframe", "two or more"]),
        (
            "keyframes = [{ time = 1.0 }, { time = 0.5 }]",
            "solids[0].motion.keyframes[1].time",
            &["later than the keyframe before it"],
        ),
        ("velocity = [0.0, 0.0, 0.0]", "solids[0].motion.velocity", &["moves nothing"]),
    ];
    for (motion, key, needles) in cases {
        assert_error(&error_of(&with_motion(motion)), key, needles);
    }
    let unknown = error_of(&with_motion("speed = 1.0"));
    assert!(unknown.to_string().contains("speed"), "{unknown}");
}

/// BASE with a sphere solid whose `[solids.body]` table holds `body` (and `extra` solid keys).
fn with_body(extra: &str, body: &str) -> String {
    format!(
        "{BASE}[[solids]]\nshape = \"sphere\"\nposition = [0.5, 0.3, 0.25]\nradius = 0.05\n{extra}\n[solids.body]\n{body}\n"
    )
}

#[test]
fn a_body_is_read_with_its_mass_and_inertia() {
    let scene = Scene::from_toml_str(&with_body("", "density = 500.0\nangular_velocity = [0.0, 90.0, 0.0]"), FILE)
        .unwrap_or_else(|e| panic!("{e}"));
    let body = scene.solids[0].body.expect("a body");
    let mass = 500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3);
    assert!((body.mass - mass).abs() < 1e-12 * mass);
    assert!((body.inertia - DVec3::splat(0.4 * mass * 0.0025)).length() < 1e-12);
    assert!((body.angular_velocity.y - 0.5 * std::f64::consts::PI).abs() < 1e-12, "degrees");
    assert_eq!(body.friction, 0.5);
}

#[test]
fn a_bad_body_names_its_key() {
    let cases: [(&str, &str, &str, &[&str]); 5] = [
        ("", "velocity = [1.0, 0.0, 0.0]", "solids[0].body.density", &["exactly one of"]),
        ("", "density = 500.0\nmass = 1.0", "solids[0].body.density", &["exactly one of"]),
        ("", "mass = -1.0", "solids[0].body.mass", &["must be in (0, 1e9] (kg)"]),
        ("fluid = \"inside\"", "density = 500.0", "solids[0].body", &["a container cannot be a body"]),
        ("[solids.motion]\nvelocity = [0.1, 0.0, 0.0]", "density = 500.0", "solids[0].body", &["not both"]),
    ];
    for (extra, body, key, needles) in cases {
        assert_error(&error_of(&with_body(extra, body)), key, needles);
    }
}

/// BASE with `[flow]` text (its capacity, emitters and drains).
fn with_flow(flow: &str) -> String {
    format!("{BASE}{flow}\n")
}

const NOZZLE: &str = "[[flow.emitters]]\nposition = [0.5, 0.3, 0.25]\ndirection = [0.0, -2.0, 0.0]\nradius = 0.04";

#[test]
fn an_open_flow_is_read_with_its_nozzles_and_drains() {
    let text = with_flow(&format!(
        "[flow]\ncapacity = 5000\n{NOZZLE}\nvolume_rate = 0.001\nstop = 2.0\n[[flow.drains]]\nface = \"+x\"\n\
         [[flow.drains]]\nmin = [0.9, 0.0, 0.0]\nmax = [1.0, 0.1, 0.1]"
    ));
    let scene = Scene::from_toml_str(&text, FILE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.flow.capacity, Some(5000));
    let nozzle = &scene.flow.emitters[0];
    assert_eq!(nozzle.direction, DVec3::new(0.0, -1.0, 0.0), "normalised");
    assert_eq!((nozzle.start, nozzle.stop), (0.0, 2.0));
    // 13 points of 0.02² m² carry 0.001 m³/s at 0.001 / (13 × 0.0004) m/s.
    assert!((nozzle.speed(0.02) - 0.001 / (13.0 * 0.0004)).abs() < 1e-12);
    let face = &scene.flow.drains[0];
    // The face's slab is one support radius (2 × 0.02) deep.
    assert_eq!((face.min.x, face.max.x, face.face.as_deref()), (0.96, 1.0, Some("+x")));
    // --particles respacing keeps the capacity's volume: twice the spacing, an eighth the slots.
    let coarse = scene.with_particle_count(scene.particle_count() / 8).unwrap_or_else(|e| panic!("{e}"));
    let ratio = coarse.flow.capacity.unwrap() as f64 / 5000.0;
    assert!((ratio - (0.02 / coarse.fluid.spacing).powi(3)).abs() < 0.01, "{ratio}");
}

#[test]
fn a_bad_flow_names_its_key() {
    let speed = format!("{NOZZLE}\nspeed = 1.0");
    let cases: Vec<(String, &str, Vec<&str>)> = vec![
        (speed.clone(), "flow.capacity", vec!["required with [[flow.emitters]]"]),
        ("[flow]\ncapacity = 100".into(), "flow.capacity", vec!["only allowed with"]),
        (format!("[flow]\ncapacity = 100.5\n{speed}"), "flow.capacity", vec!["whole number"]),
        (format!("[flow]\ncapacity = 100\n{speed}"), "flow.capacity", vec!["below the 1000 particles"]),
        (format!("[flow]\ncapacity = 2000\n{NOZZLE}"), "flow.emitters[0].speed", vec!["volume_rate", "required"]),
        (
            format!("[flow]\ncapacity = 2000\n{speed}\nvolume_rate = 1.0"),
            "flow.emitters[0].volume_rate",
            vec!["not both"],
        ),
        (
            format!("[flow]\ncapacity = 2000\n{speed}\nstart = 1.0\nstop = 0.5"),
            "flow.emitters[0].stop",
            vec!["must be in (1, 1e6] (s)"],
        ),
        (
            format!("[flow]\ncapacity = 2000\n{}\nspeed = 1.0", NOZZLE.replace("[0.0, -2.0, 0.0]", "[0.0, 0.0, 0.0]")),
            "flow.emitters[0].direction",
            vec!["non-zero"],
        ),
        (
            format!("[flow]\ncapacity = 2000\n{}\nspeed = 1.0", NOZZLE.replace("[0.5, 0.3, 0.25]", "[0.5, 0.3, 0.49]")),
            "flow.emitters[0].position",
            vec!["outside the domain"],
        ),
        (
            format!("[flow]\ncapacity = 2000\n{}\nspeed = 1.0", NOZZLE.replace("0.04", "0.4")),
            "flow.emitters[0].radius",
            vec!["at most 1024"],
        ),
        ("[[flow.drains]]\nface = \"up\"".into(), "flow.drains[0].face", vec!["\"-x\"", "\"+z\""]),
        ("[[flow.drains]]\nmin = [0.0, 0.0, 0.0]".into(), "flow.drains[0].max", vec!["go together"]),
        ("[[flow.drains]]\nface = \"-y\"\nmin = [0.0, 0.0, 0.0]".into(), "flow.drains[0].face", vec!["not both"]),
        ("[[flow.drains]]\nface = \"-y\"\ndepth = 2.0".into(), "flow.drains[0].depth", vec!["must be in (0, 0.5] (m)"]),
        (
            "[[flow.drains]]\nmin = [2.0, 0.0, 0.0]\nmax = [3.0, 1.0, 1.0]".into(),
            "flow.drains[0].min",
            vec!["does not reach into the domain"],
        ),
        (
            format!("[flow]\ncapacity = 2000\n{speed}\n[[flow.drains]]\nmin = [0.4, 0.2, 0.2]\nmax = [0.6, 0.4, 0.3]"),
            "flow.emitters[0].position",
            vec!["inside flow.drains[0]"],
        ),
    ];
    for (flow, key, needles) in cases {
        assert_error(&error_of(&with_flow(&flow)), key, &needles);
    }
    let solid = "[[solids]]\nname = \"post\"\nshape = \"sphere\"\nposition = [0.5, 0.28, 0.25]\nradius = 0.03";
    let inside = format!("{BASE}{solid}\n[flow]\ncapacity = 2000\n{speed}\n");
    assert_error(&error_of(&inside), "flow.emitters[0].position", &["inside the sphere `post`"]);
    let periodic = edited("restitution = 0.0", "restitution = 0.0\nperiodic = [\"x\"]");
    assert_error(
        &error_of(&format!("{periodic}[[flow.drains]]\nface = \"+x\"\n")),
        "flow.drains[0].face",
        &["periodic"],
    );
}

#[test]
fn only_an_emitter_lets_a_scene_start_empty() {
    let empty = BASE.replace("[[fluid.blocks]]\nshape = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.2]\n", "");
    assert_ne!(empty, BASE);
    assert_error(&error_of(&empty), "fluid.blocks", &["at least one", "[[flow.emitters]]"]);
    let filled = format!("{empty}[flow]\ncapacity = 500\n{NOZZLE}\nspeed = 1.0\n");
    let scene = Scene::from_toml_str(&filled, FILE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.particle_count(), 0);
    let respaced = scene.with_particle_count(100).unwrap_err();
    assert!(respaced.message.contains("starts with no fluid"), "{respaced}");
}
