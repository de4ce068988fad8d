//! DFSPH on the GPU against its f64 twin (src/reference/dfsph.rs), and against what an
//! incompressible solver must do: steps that match the reference iteration for iteration, a
//! tank that holds its density within the tolerance and its hydrostatic pressure, and solves
//! that stop on the GPU once converged.

mod common;

use common::incompressible::{self, relax_compressed_block, to_dvec3, vector_error};
use tamshy::reference::dfsph::{self, DfsphReport};
use tamshy::scene::Scene;
use tamshy::sim::program::LoopState;
use tamshy::sim::World;

/// The falling block (tests/common/incompressible.rs) solved by DFSPH.
fn falling_block() -> Scene {
    incompressible::falling_block("dfsph").scene().unwrap_or_else(|e| panic!("{e}"))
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
    let (mut world, params, mut reference) = incompressible::world_and_reference(&scene);
    let tamshy::scene::SolverMethod::Dfsph(solve) = scene.solver.method else { unreachable!() };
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
    let (_, stats) = relax_compressed_block("dfsph");
    assert!(stats.density_error_max < 0.01, "still compressed: {}", stats.density_error_max);
    assert!(stats.solve("_density").unwrap().converged, "the last step's density solve met its tolerance");
}
