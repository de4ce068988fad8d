//! The step is assembled from the scene: terms a scene does not use are not in the WGSL that is
//! compiled, so they cost nothing.

mod common;

use tamshy::scene::Scene;
use tamshy::sim::World;

fn with_viscosity(kinematic: f64, artificial: f64) -> Scene {
    let mut scene = common::load_scene("hydrostatic.toml").with_particle_count(1500).unwrap();
    scene.viscosity.kinematic = kinematic;
    scene.viscosity.artificial = artificial;
    scene.forces.fields.clear();
    scene
}

#[test]
fn an_inviscid_scene_compiles_and_dispatches_no_viscosity_work() {
    let world = World::new(common::gpu(), &with_viscosity(0.0, 0.0)).unwrap();
    let forces = world.shader_source("forces").unwrap();
    for term in ["viscosity_sum", "artificial_sum", "fn kernel_laplacian", "dynamic_viscosity /"] {
        assert!(!forces.contains(term), "inviscid forces pass contains `{term}`");
    }
    assert!(world.step_dispatches().iter().all(|label| !label.contains("viscosity")));
    assert!(!forces.contains("field_acceleration"), "no force fields, no field code");
}

#[test]
fn each_viscosity_model_brings_only_its_own_term() {
    let laplacian = World::new(common::gpu(), &with_viscosity(1e-3, 0.0)).unwrap();
    let source = laplacian.shader_source("forces").unwrap();
    assert!(source.contains("viscosity_sum") && !source.contains("artificial_sum"));
    let artificial = World::new(common::gpu(), &with_viscosity(0.0, 0.1)).unwrap();
    let source = artificial.shader_source("forces").unwrap();
    assert!(source.contains("artificial_sum") && !source.contains("viscosity_sum"));
}

#[test]
fn pressure_law_and_clamping_follow_the_scene() {
    let mut scene = with_viscosity(0.0, 0.0);
    scene.solver.clamp_negative_pressure = false;
    let world = World::new(common::gpu(), &scene).unwrap();
    let density = world.shader_source("density").unwrap();
    assert!(!density.contains("max(p, 0.0)"), "unclamped scene clamps");
    assert!(!density.contains("x3 * x3 * x"), "SESPH scene compiled the Tait law");
    let dam = World::new(common::gpu(), &common::load_scene("dam_break.toml")).unwrap();
    let density = dam.shader_source("density").unwrap();
    assert!(density.contains("x3 * x3 * x") && density.contains("max(p, 0.0)"));
}

#[test]
fn periodic_wrapping_and_no_slip_drag_are_compiled_only_when_asked_for() {
    let walled = World::new(common::gpu(), &with_viscosity(1e-3, 0.0)).unwrap();
    for pass in ["density", "forces"] {
        assert!(!walled.shader_source(pass).unwrap().contains("inv_period)"), "{pass}: minimum image in a box");
    }
    assert!(!walled.shader_source("integrate").unwrap().contains("wrap_periodic"));
    assert!(!walled.shader_source("forces").unwrap().contains("walls.drag"));
    let mut scene = with_viscosity(1e-3, 0.0);
    scene.domain.periodic = [true, false, false];
    scene.domain.no_slip = true;
    let channel = World::new(common::gpu(), &scene).unwrap();
    assert!(channel.shader_source("density").unwrap().contains("round(x_ij * params.inv_period)"));
    assert!(channel.shader_source("integrate").unwrap().contains("wrap_periodic(x)"));
    assert!(channel.shader_source("forces").unwrap().contains("walls.drag * v_i"));
}
