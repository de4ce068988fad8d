//! The step is assembled from the scene: terms a scene does not use are not in the WGSL that is
//! compiled, so they cost nothing. The program is plain data, so this needs no GPU; that the
//! World compiles exactly these sources is checked in `the_world_runs_the_program_it_was_given`.

mod common;

use tamshy::scene::{PositionBased, Scene, SolverMethod};
use tamshy::sim::program::{Repeat, StepProgram};
use tamshy::sim::World;

fn with_viscosity(kinematic: f64, artificial: f64) -> Scene {
    let mut scene = common::load_scene("hydrostatic.toml").with_particle_count(1500).unwrap();
    scene.viscosity.kinematic = kinematic;
    scene.viscosity.artificial = artificial;
    scene.forces.fields.clear();
    scene
}

fn program(scene: &Scene) -> StepProgram {
    StepProgram::for_scene(scene, scene.particle_count() as u32, 256).unwrap()
}

fn source<'a>(program: &'a StepProgram, entry: &str) -> &'a str {
    &program.entry(entry).unwrap_or_else(|| panic!("no entry {entry}")).stages[0].source
}

/// The source of the stage labelled `label`, whichever entry it is in.
fn stage_source(program: &StepProgram, label: &str) -> String {
    let stages = program.stages();
    let (_, stage) =
        stages.iter().find(|(_, stage)| stage.label == label).unwrap_or_else(|| panic!("no stage {label}"));
    stage.source.clone()
}

#[test]
fn an_inviscid_scene_compiles_and_dispatches_no_viscosity_work() {
    let program = program(&with_viscosity(0.0, 0.0));
    let forces = source(&program, "forces");
    for term in ["viscosity_sum", "artificial_sum", "fn kernel_laplacian", "dynamic_viscosity /"] {
        assert!(!forces.contains(term), "inviscid forces pass contains `{term}`");
    }
    assert!(program.stages().iter().all(|(_, stage)| !stage.label.contains("viscosity")));
    assert!(!forces.contains("fn field_acceleration"), "no force fields, no field code");
}

#[test]
fn each_viscosity_model_brings_only_its_own_term() {
    let laplacian = program(&with_viscosity(1e-3, 0.0));
    let source_l = source(&laplacian, "forces");
    assert!(source_l.contains("viscosity_sum") && !source_l.contains("artificial_sum"));
    let artificial = program(&with_viscosity(0.0, 0.1));
    let source_a = source(&artificial, "forces");
    assert!(source_a.contains("artificial_sum") && !source_a.contains("viscosity_sum"));
}

#[test]
fn pressure_law_and_clamping_follow_the_scene() {
    let mut scene = with_viscosity(0.0, 0.0);
    scene.solver.clamp_negative_pressure = false;
    let unclamped = program(&scene);
    let density = source(&unclamped, "density");
    assert!(!density.contains("max(p, 0.0)"), "unclamped scene clamps");
    assert!(!density.contains("x3 * x3 * x"), "SESPH scene compiled the Tait law");
    let dam = program(&common::load_scene("dam_break.toml"));
    let density = source(&dam, "density");
    assert!(density.contains("x3 * x3 * x") && density.contains("max(p, 0.0)"));
}

#[test]
fn periodic_wrapping_and_no_slip_drag_are_compiled_only_when_asked_for() {
    let walled = program(&with_viscosity(1e-3, 0.0));
    for entry in ["density", "forces", "integrate"] {
        let wgsl = source(&walled, entry);
        assert!(
            !wgsl.contains("fn nearest_image") && !wgsl.contains("periodic_correct"),
            "{entry}: periodic code in a box"
        );
    }
    assert!(!source(&walled, "forces").contains("fn box_walls_drag"));
    let mut scene = with_viscosity(1e-3, 0.0);
    scene.domain.periodic = [true, false, false];
    scene.domain.no_slip = true;
    let channel = program(&scene);
    assert!(source(&channel, "density").contains("round(x_ij * params.inv_period)"));
    assert!(source(&channel, "integrate").contains("if (periodic_correct(moved, span, x, v))"));
    assert!(source(&channel, "forces").contains("return box_walls_drag(x, v, rho);"));
    assert!(source(&channel, "forces").contains("a -= boundary_drag(x_i, v_i, rho_i);"));
    let mut all_periodic = with_viscosity(0.0, 0.0);
    all_periodic.domain.periodic = [true; 3];
    let wgsl = program(&all_periodic);
    assert!(!source(&wgsl, "density").contains("wall_table"), "no walls, no wall table");
    assert!(wgsl.buffer("wall_table").is_none());
}

/// A scene without solids or probes compiles and dispatches nothing of them: no solid in any
/// stage's WGSL, no buffers, no readouts; one with them has both readouts.
#[test]
fn solids_and_probes_are_compiled_only_when_the_scene_has_them() {
    let plain = program(&common::load_scene("dam_break.toml"));
    for (entry, stage) in plain.stages() {
        for code in ["fn solid", "solids_", "var<uniform> solids"] {
            assert!(!stage.source.contains(code), "{}: `{code}` in a scene without solids", entry.name);
        }
    }
    for name in ["solids", "solid_load_partials", "probe_points", "probe_values"] {
        assert!(plain.buffer(name).is_none(), "{name}");
    }
    assert!(plain.entry("probes").is_none() && plain.entry("solid_loads").is_none());
    let obstacles = program(&common::load_scene("dam_break_obstacle.toml"));
    assert!(source(&obstacles, "density").contains("solids_coverage(x)"));
    assert!(source(&obstacles, "integrate").contains("solids_correct(moved, span, x, v)"));
    assert!(obstacles.entry("probes").is_some() && obstacles.entry("solid_loads").is_some());
    assert!(obstacles.buffer("wall_table").is_some() && obstacles.buffer("solids").is_some());
    // Solids at rest carry no script: no motion uniform, no pose evaluation, no wall flux.
    assert!(obstacles.buffer("solid_motion").is_none());
    for (entry, stage) in obstacles.stages() {
        assert!(!stage.source.contains("fn posed_solid"), "{}: motion code for solids at rest", entry.name);
        assert!(!stage.source.contains("solid_curved_table["), "{}: a sphere's table without a sphere", entry.name);
    }
    // A box and a cylinder read the plane's table; a sphere brings its own, read where the solids' terms are.
    assert!(obstacles.buffer("solid_curved_table").is_none());
    let spheres = program(&common::load_scene("floating_bodies.toml"));
    assert!(spheres.buffer("solid_curved_table").is_some());
    for entry in ["density", "accelerations"] {
        assert!(source(&spheres, entry).contains("solid_curved_table["), "{entry}: no sphere's table");
    }
    assert!(stage_source(&spheres, "solid loads").contains("solid_curved_table["), "the loads: no sphere's table");
    let stirred = program(&common::load_scene("stirred_tank.toml"));
    assert!(stirred.buffer("solid_motion").is_some() && stirred.buffer("dfsph_wall_flux").is_some());
    assert!(source(&stirred, "density").contains("dfsph_wall_flux[i] = boundary_flux(x_i);"));
}

#[test]
fn the_world_runs_the_program_it_was_given() {
    let scene = common::load_scene("dam_break.toml").with_particle_count(1000).unwrap();
    let world = World::new(common::gpu(), &scene).unwrap();
    let expected = StepProgram::for_scene(&scene, world.particle_count(), world.workgroup_size()).unwrap();
    assert_eq!(world.program(), &expected);
    assert_eq!(world.shader_source("forces"), Some(source(&expected, "forces")));
    let mut labels = world.step_dispatches();
    labels.dedup();
    let entries: Vec<&str> = expected.entries.iter().filter(|e| !e.switchable).map(|e| e.name.as_str()).collect();
    assert_eq!(labels, entries, "the World records the program's entries, in order");
}

/// The state-equation solvers have nothing of DFSPH: no loops, no solve buffers, no pressure
/// solve in their accelerations; DFSPH's step has its two loops after the time step, its
/// accelerations pass without pressure, and the walls' push only where there are walls.
#[test]
fn the_pressure_solve_is_in_the_step_only_for_dfsph() {
    let wcsph = program(&common::load_scene("dam_break.toml"));
    assert!(wcsph.buffers.iter().all(|b| !b.name.starts_with("dfsph")), "no DFSPH buffers");
    assert!(wcsph.entries.iter().all(|e| matches!(e.repeat, tamshy::sim::program::Repeat::Times(_))));
    assert!(source(&wcsph, "forces").contains("pressure_sum"));
    let dfsph = program(&common::load_scene("dam_break_large.toml").with_particle_count(2000).unwrap());
    let names: Vec<&str> = dfsph.entries.iter().map(|e| e.name.as_str()).collect();
    let after_timestep = &names[names.iter().position(|&n| n == "timestep").unwrap() + 1..];
    assert_eq!(
        after_timestep,
        ["divergence: begin", "divergence solve", "density: begin", "density solve", "finish", "integrate"]
    );
    assert!(!source(&dfsph, "accelerations").contains("pressure_sum"), "the solve applies the pressure");
    assert!(source(&dfsph, "density").contains("box_walls_push(x)"));
    assert!(dfsph.buffer("dfsph_boundary").is_some());
    let mut periodic = common::load_scene("dam_break_large.toml").with_particle_count(2000).unwrap();
    periodic.domain.periodic = [true; 3];
    let periodic = program(&periodic);
    assert!(periodic.buffer("dfsph_boundary").is_none(), "no walls, no per-particle wall terms");
    assert!(!source(&periodic, "density").contains("boundary_push"));
    assert!(dfsph.buffers.iter().chain(&wcsph.buffers).all(|b| !b.name.starts_with("pbf")), "no PBF buffers");
}

/// Only DFSPH keeps a neighbour list: its density pass records it, every later pass of its step
/// reads it (and walks the grid only for a particle that overflowed it); the other solvers walk.
#[test]
fn the_neighbour_list_is_kept_only_by_dfsph() {
    let scene = common::load_scene("dam_break_large.toml").with_particle_count(2000).unwrap();
    let dfsph = program(&scene);
    let list = dfsph.buffer("neighbour_list").expect("DFSPH's neighbour list");
    assert_eq!(list.elements, scene.particle_count() as u64 * 52, "52 neighbours a particle at h = 2 spacings");
    assert!(source(&dfsph, "density").contains("neighbour_list[neighbours_noted * params.particle_count + i] = j"));
    for stage in ["accelerations", "divergence: apply", "divergence: predict", "density: apply", "density: predict"] {
        let wgsl = stage_source(&dfsph, stage);
        assert!(wgsl.contains("var<storage, read> neighbour_list") && wgsl.contains("walk_grid(i, x_i)"), "{stage}");
    }
    let mut pbf = common::load_scene("dam_break.toml");
    pbf.solver.method = SolverMethod::Pbf(PositionBased::default());
    pbf.viscosity.artificial = 0.0;
    for other in [program(&common::load_scene("dam_break.toml")), program(&pbf)] {
        assert!(other.buffer("neighbour_list").is_none() && other.buffer("neighbour_count").is_none());
        assert!(other.stages().iter().all(|(_, stage)| !stage.source.contains("neighbour_list")));
    }
}

/// PBF's step projects before its forces, all before the time step: its loop, its XSPH pass only
/// when c > 0, its tensile term only when k > 0, no hydrostatic wall term in its accelerations
/// (the projection holds the fluid off the walls), and nothing of DFSPH.
#[test]
fn the_projection_is_in_the_step_only_for_pbf() {
    let mut scene = common::load_scene("dam_break.toml");
    scene.solver.method = SolverMethod::Pbf(PositionBased::default());
    scene.viscosity.artificial = 0.0;
    let pbf = program(&scene);
    let names: Vec<&str> = pbf.entries.iter().map(|e| e.name.as_str()).collect();
    let before_timestep = &names[names.iter().position(|&n| n == "reorder").unwrap() + 1..];
    assert_eq!(
        before_timestep,
        [
            "projection: begin",
            "projection",
            "projection: finish",
            "xsph",
            "accelerations",
            "stir",
            "timestep",
            "integrate"
        ]
    );
    assert!(matches!(pbf.entries[names.iter().position(|&n| n == "projection").unwrap()].repeat, Repeat::Until(_)));
    assert!(!source(&pbf, "accelerations").contains("pressure_sum"));
    assert!(!source(&pbf, "accelerations").contains("boundary_pressure_acceleration(x_i"), "no hydrostatic wall term");
    assert!(stage_source(&pbf, "constraint").contains("box_walls_push(x)"));
    assert!(!stage_source(&pbf, "project").contains("tensile_scale * ratio2"), "no tensile term at k = 0");
    assert!(pbf.buffers.iter().all(|b| !b.name.starts_with("dfsph")), "no DFSPH buffers");
    assert!(pbf.buffer("pbf_velocity").is_some() && pbf.buffer("pbf_boundary").is_some());
    assert!(pbf.buffer("vorticity").is_none() && !source(&pbf, "accelerations").contains("confinement_acceleration()"));
    assert!(pbf.buffer("pbf_body_kick").is_none(), "no bodies, no kicks to sum");
    assert!(!stage_source(&pbf, "project").contains("kick_bodies(i"));
    assert!(!source(&pbf, "accelerations").contains("bodies_hydrostatic(x_i"));
    scene.solver.method = SolverMethod::Pbf(PositionBased {
        xsph: 0.0,
        tensile_strength: 0.1,
        vorticity_confinement: 0.05,
        ..PositionBased::default()
    });
    scene.domain.periodic = [true; 3];
    let plain = program(&scene);
    assert!(plain.entries.iter().all(|e| e.name != "xsph") && plain.buffer("pbf_velocity").is_none());
    assert!(plain.buffer("pbf_boundary").is_none(), "no walls, no per-particle wall terms");
    assert!(stage_source(&plain, "project").contains("tensile_scale * ratio2"));
    assert!(plain.entries.iter().any(|e| e.name == "vorticity") && plain.buffer("vorticity").is_some());
    assert!(source(&plain, "accelerations").contains("confinement_acceleration()"));
}

/// PBF with dynamic bodies: the projection sums each body's share of every particle's push
/// (`pbf_body_kick`, a slot per solid), the loads pass takes their reaction, a correction out of a
/// body in the projection gives it the reaction too, and the accelerations add the bodies' push
/// at zero pressure.
#[test]
fn pbf_sums_the_pushes_its_bodies_give() {
    let mut scene = common::load_scene("floating_bodies.toml");
    scene.solver.method = SolverMethod::Pbf(PositionBased::default());
    let pbf = program(&scene);
    let kicks = pbf.buffer("pbf_body_kick").expect("the kicks' buffer");
    assert_eq!(kicks.elements, scene.particle_count() as u64 * scene.solids.len() as u64);
    assert!(stage_source(&pbf, "project").contains("kick_bodies(i"));
    assert!(stage_source(&pbf, "begin").contains("pbf_body_kick[body_kick_slot(i, k)] = vec4<f32>(0.0)"));
    assert!(stage_source(&pbf, "displace").contains("(uncorrected - *x) / projection_dt()"));
    assert!(source(&pbf, "body loads").contains("pbf_body_kick[body_kick_slot(i, k)].xyz"));
    assert!(source(&pbf, "accelerations").contains("bodies_hydrostatic(x_i"));
    // DFSPH's bodies take the reaction of its own totals, and none of this.
    let dfsph = program(&common::load_scene("floating_bodies.toml"));
    assert!(dfsph.buffer("pbf_body_kick").is_none());
    let loads = source(&dfsph, "body loads");
    assert!(!loads.contains("pbf_body_kick[body_kick_slot") && loads.contains("dfsph_stiffness[j]"));
    assert!(!source(&dfsph, "integrate").contains("/ projection_dt()"), "no projection's reaction at integration");
}

#[test]
fn the_vorticity_colour_mode_adds_nothing_to_any_step() {
    // Only PBF's confinement computes the vorticity in the step; the colour mode's pass
    // (src/sim/vorticity.rs) is the renderer's, outside the program.
    for name in ["dam_break", "dam_break_pbf", "dam_break_large", "hydrostatic", "dam_break_obstacle"] {
        let scene = common::load_scene(&format!("{name}.toml"));
        let plan = program(&scene);
        let confined = matches!(scene.solver.method, SolverMethod::Pbf(p) if p.vorticity_confinement > 0.0);
        let has = plan.buffer("vorticity").is_some() || plan.entries.iter().any(|e| e.name == "vorticity");
        assert_eq!(has, confined, "{name}: a vorticity buffer or entry without the confinement");
        assert!(plan.readouts.iter().all(|r| r.name != "vorticity"), "{name}");
    }
}

/// A closed scene has no flow in its step: no live count, no emitters or drains entry, no flow
/// uniform; an open one has the emitters first and the drains' count right after the sort, and
/// every particle pass bounds itself by the live count.
#[test]
fn emitters_and_drains_are_in_the_step_only_where_the_scene_has_them() {
    for name in ["dam_break.toml", "floating_bodies.toml", "wave_tank.toml"] {
        let closed = program(&common::load_scene(name));
        for (entry, stage) in closed.stages() {
            for code in ["var<storage, read_write> population", "fn in_drain", "var<uniform> flow", "in_drain(x)"] {
                assert!(!stage.source.contains(code), "{name}: {}: `{code}` in a closed scene", entry.name);
            }
        }
        assert!(closed.entry("emitters").is_none() && closed.entry("drains").is_none());
        assert!(closed.buffer("flow").is_none() && closed.buffer("nozzle_points").is_none());
    }
    let open = common::load_scene("tap_drain.toml");
    let slots = open.particle_slots(open.particle_count()) as u32;
    let program = StepProgram::for_scene(&open, slots, 256).unwrap();
    let names: Vec<&str> = program.entries.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(&names[..5], ["emitters", "cell_key", "counting sort", "drains", "reorder"], "{names:?}");
    assert!(source(&program, "cell_key").contains("select(cell_key(cell_of(x)), flow.dead_key, in_drain(x))"));
    assert!(source(&program, "forces").contains("return population.alive;"));
    // Only DFSPH carries a warm start an emitted particle must start without.
    assert!(!stage_source(&program, "emit layers").contains("dfsph_carried[slot]"));
    let mut dfsph = open.clone();
    dfsph.solver.method = SolverMethod::Dfsph(Default::default());
    let program = StepProgram::for_scene(&dfsph, slots, 256).unwrap();
    assert!(stage_source(&program, "emit layers").contains("dfsph_carried[slot] = vec2<f32>(0.0);"));
    // A fountain's nozzle without drains: no dead key, no drains' count.
    let fountain = common::load_scene("fountain.toml");
    let program = StepProgram::for_scene(&fountain, 3200, 256).unwrap();
    assert!(program.entry("drains").is_none() && !source(&program, "cell_key").contains("in_drain"));
}
