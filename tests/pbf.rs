//! PBF on the GPU against its f64 twin (src/reference/pbf.rs), and against what a
//! position-based incompressible solver must do: steps that match the reference iteration for
//! iteration, and a compressed block that the projection brings back to rest density.

mod common;

use common::incompressible::{self, relax_compressed_block, to_dvec3, vector_error};
use tamshy::reference::pbf::{self, PbfReport};
use tamshy::scene::text::entry;
use tamshy::scene::{Scene, SolverMethod};

/// The falling block (tests/common/incompressible.rs) solved by PBF with every term (the tensile
/// term, XSPH, the vorticity confinement) and a tight tolerance, falling onto a sphere.
fn falling_block() -> Scene {
    incompressible::falling_block("pbf")
        .add_solid(vec![entry("shape", "sphere"), entry("position", [0.3, 0.05, 0.3]), entry("radius", 0.1)])
        .set("solver.tensile_strength", 0.05)
        .set("solver.xsph", 0.05)
        .set("solver.vorticity_confinement", 0.05)
        .set("solver.tolerance", 2e-4)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn pbf_steps_match_the_reference_iteration_for_iteration() {
    let scene = falling_block();
    let (mut world, params, mut reference) = incompressible::world_and_reference(&scene);
    let SolverMethod::Pbf(solve) = scene.solver.method else { unreachable!() };
    // The same without the vorticity confinement: the GPU must be nearer the reference than that.
    let unconfined = tamshy::scene::PositionBased { vorticity_confinement: 0.0, ..solve };
    let mut without = reference.clone();
    let mut iterations = 0;
    let mut velocity_error = 0.0;
    for step in 1..=6 {
        world.step(1);
        let (_, expected) = pbf::step(&params, &solve, &mut reference);
        pbf::step(&params, &unconfined, &mut without);
        let loops = world.read_loops();
        assert_eq!(loops.len(), 1, "one loop: {loops:?}");
        let (name, gpu) = &loops[0];
        assert_eq!(name, "pbf_density");
        let PbfReport { iterations: cpu_iterations, error, .. } = expected;
        assert_eq!(gpu.iterations, cpu_iterations, "step {step}: iterations, GPU {gpu:?}, reference {expected:?}");
        iterations += cpu_iterations;
        assert!(
            (gpu.error as f64 - error).abs() <= 1e-4 * solve.tolerance.max(error),
            "step {step}: error {} vs {error}",
            gpu.error
        );
        let particles = world.read_particles();
        let position_error = vector_error(&particles.id, &to_dvec3(&particles.position), &reference.positions);
        velocity_error = vector_error(&particles.id, &to_dvec3(&particles.velocity), &reference.velocities);
        eprintln!("step {step}: {cpu_iterations} iterations, error {error:.3e}, positions {position_error:.1e}, velocities {velocity_error:.1e}");
        assert!(position_error < 1e-5, "step {step}: positions off by {position_error:e} of the extent");
        assert!(velocity_error < 1e-4, "step {step}: velocities off by {velocity_error:e}");
    }
    assert!(iterations > 6 * solve.min_iterations, "the projection had work to do");
    let ids: Vec<u32> = (0..world.particle_count()).collect();
    let confinement = vector_error(&ids, &without.velocities, &reference.velocities);
    assert!(
        confinement > 10.0 * velocity_error,
        "the confinement moved velocities by {confinement:e}, the GPU is off by {velocity_error:e}"
    );
}

#[test]
fn a_compressed_block_relaxes_to_rest_density() {
    let (_, stats) = relax_compressed_block("pbf");
    assert!(stats.density_error_max < 0.01, "still compressed: {}", stats.density_error_max);
    assert!(stats.solve("_density").unwrap().converged, "the last step's projection met its tolerance");
}
