//! DFSPH on the GPU against its f64 twin (src/reference/dfsph.rs), and against what an
//! incompressible solver must do: steps that match the reference iteration for iteration, a
//! tank that holds its density within the tolerance and its hydrostatic pressure, and solves
//! that stop on the GPU once converged.

mod common;

use glam::DVec3;
use tamshy::reference::dfsph::{self, DfsphReport};
use tamshy::reference::{ReferenceParams, ReferenceState};
use tamshy::scene::text::entry;
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::program::LoopState;
use tamshy::sim::World;

/// A jittered, moving block of about 1 900 particles (not a multiple of any workgroup size)
/// falling in a walled 0.6 m box, with a Laplacian viscosity and no-slip walls.
fn falling_block() -> Scene {
    SceneText::new()
        .set("domain.max", [0.6, 0.6, 0.6])
        .set("domain.no_slip", true)
        .set("fluid.spacing", 0.04)
        .set("fluid.jitter", 0.1)
        .set("fluid.seed", 5)
        .clear_blocks()
        .add_block(vec![
            entry("shape", "box"),
            entry("min", [0.0, 0.0, 0.05]),
            entry("max", [0.52, 0.5, 0.55]),
            entry("velocity", [0.8, -0.3, 0.2]),
        ])
        .set("solver.method", "dfsph")
        .remove("solver.sound_speed")
        .set("viscosity.kinematic", 1e-3)
        .set("viscosity.artificial", 0.0)
        .set("time.mode", "fixed")
        .set("time.dt", 4e-3)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"))
}

fn to_dvec3(v: &[[f32; 4]]) -> Vec<DVec3> {
    v.iter().map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect()
}

/// max_i |gpu_i − cpu_i| / max_i |cpu_i|, the GPU's particles matched to the reference's by id.
fn vector_error(ids: &[u32], gpu: &[DVec3], cpu: &[DVec3]) -> f64 {
    let scale = cpu.iter().fold(0.0f64, |m, v| m.max(v.length())).max(f64::MIN_POSITIVE);
    ids.iter().zip(gpu).map(|(&id, g)| (*g - cpu[id as usize]).length()).fold(0.0, f64::max) / scale
}

fn loops(world: &World) -> (LoopState, LoopState) {
    let loops = world.read_loops();
    let names: Vec<&str> = loops.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(names, ["dfsph_divergence", "dfsph_density"]);
    (loops[0].1, loops[1].1)
}

#[test]
fn dfsph_steps_match_the_reference_iteration_for_iteration() {
    let scene = falling_block();
    let mut world = World::new(common::gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    world.clear_target_time();
    let n = world.particle_count();
    assert!(n > 1000 && !n.is_multiple_of(64), "{n} particles");
    let initial = scene.spawn();
    let params = ReferenceParams::from_scene(&scene, scene.smoothing_length(), scene.particle_mass());
    let tamshy::scene::SolverMethod::Dfsph(solve) = scene.solver.method else { unreachable!() };
    let mut reference = ReferenceState::new(initial.positions.clone(), initial.velocities.clone());
    let mut density_iterations = 0;
    for step in 1..=6 {
        world.step(1);
        let (_, DfsphReport { divergence, density }) = dfsph::step(&params, &solve, &mut reference);
        let (gpu_divergence, gpu_density) = loops(&world);
        assert_eq!(
            (gpu_divergence.iterations, gpu_density.iterations),
            (divergence.iterations, density.iterations),
            "step {step}: iterations (divergence, density), GPU {gpu_divergence:?} {gpu_density:?}, reference \
             {divergence:?} {density:?}"
        );
        density_iterations += density.iterations;
        for (gpu, cpu) in [(gpu_divergence.error, divergence.error), (gpu_density.error, density.error)] {
            assert!((gpu as f64 - cpu).abs() <= 1e-4 * solve.tolerance.max(cpu), "step {step}: error {gpu} vs {cpu}");
        }
        let particles = world.read_particles();
        let position_error = vector_error(&particles.id, &to_dvec3(&particles.position), &reference.positions);
        let velocity_error = vector_error(&particles.id, &to_dvec3(&particles.velocity), &reference.velocities);
        assert!(position_error < 1e-5, "step {step}: positions off by {position_error:e} of the extent");
        assert!(velocity_error < 1e-4, "step {step}: velocities off by {velocity_error:e}");
    }
    assert!(density_iterations > 6 * solve.min_iterations, "the density solve had work to do");
}

#[test]
fn a_compressed_block_relaxes_to_rest_density() {
    // A block of 1 000 particles squeezed to 0.93 of its spacing (about 24 % over rest density)
    // in a box periodic along every axis, without gravity: the solves must push it back to ρ0
    // and stop there (no tension holds it below).
    let scene = SceneText::new()
        .set("domain.max", [0.8, 0.8, 0.8])
        .set("domain.periodic", ["x", "y", "z"])
        .set("fluid.spacing", 0.04)
        .clear_blocks()
        .add_block(vec![entry("shape", "box"), entry("min", [0.2, 0.2, 0.2]), entry("max", [0.6, 0.6, 0.6])])
        .set("forces.gravity", [0.0, 0.0, 0.0])
        .set("solver.method", "dfsph")
        .remove("solver.sound_speed")
        .set("viscosity.kinematic", 1e-3)
        .set("viscosity.artificial", 0.0)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut initial = scene.spawn();
    let centre = DVec3::splat(0.4);
    initial.positions.iter_mut().for_each(|x| *x = centre + (*x - centre) * 0.93);
    let mut world = World::with_particles(common::gpu(), &scene, &initial).unwrap_or_else(|e| panic!("{e}"));
    let start = world.statistics();
    assert!(start.density_error_max > 0.2, "starts compressed: {}", start.density_error_max);
    let state = world.advance_to(0.1);
    assert!(world.fault_in(&state).is_none());
    let stats = world.statistics();
    let density = stats.solve("_density").expect("the density solve's statistics");
    eprintln!(
        "compressed block: max density error {:.4} -> {:.4} after {} steps, density solve {:.1} iterations per step",
        start.density_error_max, stats.density_error_max, stats.steps, density.iterations
    );
    assert!(stats.density_error_max < 0.01, "still compressed: {}", stats.density_error_max);
    assert!(density.converged, "the last step's density solve met its tolerance");
}
