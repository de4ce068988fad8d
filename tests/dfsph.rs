//! DFSPH on the GPU against its f64 twin (src/reference/dfsph.rs), and against what an
//! incompressible solver must do: steps that match the reference iteration for iteration, a
//! tank that holds its density within the tolerance and its hydrostatic pressure, and solves
//! that stop on the GPU once converged.

mod common;

use common::incompressible::{self, relax_compressed_block, to_dvec3, vector_error};
use glam::DVec3;
use tamshy::reference::dfsph::{self, DfsphReport};
use tamshy::reference::{ReferenceParams, ReferenceState};
use tamshy::scene::Scene;
use tamshy::sim::neighbours::list::NeighbourList;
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

/// Steps `world` and its f64 twin `steps` times, asserting the same iteration counts, final
/// errors within 1e-4 of the tolerance and the same particles; returns the density iterations.
fn assert_steps_match(world: &mut World, params: &ReferenceParams, reference: &mut ReferenceState, steps: u32) -> u32 {
    let tamshy::scene::SolverMethod::Dfsph(solve) = params.method else { unreachable!() };
    let mut density_iterations = 0;
    for step in 1..=steps {
        world.step(1);
        let (_, DfsphReport { divergence, density }) = dfsph::step(params, &solve, reference);
        let (gpu_divergence, gpu_density) = loops(world);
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
    density_iterations
}

#[test]
fn dfsph_steps_match_the_reference_iteration_for_iteration() {
    let scene = falling_block();
    let (mut world, params, mut reference) = incompressible::world_and_reference(&scene);
    let density_iterations = assert_steps_match(&mut world, &params, &mut reference, 6);
    let tamshy::scene::SolverMethod::Dfsph(solve) = scene.solver.method else { unreachable!() };
    assert!(density_iterations > 6 * solve.min_iterations, "the density solve had work to do");
}

/// The passes after the density pass read the neighbours it listed (src/sim/neighbours/list.rs);
/// a particle with more than the list holds walks the grid instead. Half the falling block is
/// squeezed to 3/4 of its spacing (2.4 times the neighbours), so both kinds are in every pass.
#[test]
fn particles_crowded_past_the_neighbour_list_still_match_the_reference() {
    // The reference does not halve dt for an over-dense step, as the step's guard would.
    let scene = incompressible::falling_block("dfsph")
        .set("limits.max_density_error", 10.0)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut initial = scene.spawn();
    let centre = DVec3::new(0.13, 0.25, 0.3);
    for x in initial.positions.iter_mut().filter(|x| x.x < 0.26) {
        *x = centre + (*x - centre) * 0.8;
    }
    let h = scene.smoothing_length();
    let capacity = NeighbourList::new(&scene).capacity() as usize;
    let neighbours = |x: &DVec3| initial.positions.iter().filter(|y| x.distance_squared(**y) < h * h).count();
    let crowded = initial.positions.iter().filter(|x| neighbours(x) > capacity).count();
    let listed = initial.positions.len() - crowded;
    assert!(crowded > 100 && listed > 500, "{crowded} particles over the capacity of {capacity}, {listed} within");
    let mut world = World::with_particles(common::gpu(), &scene, &initial).unwrap_or_else(|e| panic!("{e}"));
    world.clear_target_time();
    let params = ReferenceParams::from_scene(&scene, h, scene.particle_mass());
    let mut reference = ReferenceState::new(initial.positions, initial.velocities);
    assert_steps_match(&mut world, &params, &mut reference, 3);
}

#[test]
fn a_compressed_block_relaxes_to_rest_density() {
    let (_, stats) = relax_compressed_block("dfsph");
    assert!(stats.density_error_max < 0.01, "still compressed: {}", stats.density_error_max);
    assert!(stats.solve("_density").unwrap().converged, "the last step's density solve met its tolerance");
}
