//! What the tests of the incompressible solvers share (tests/dfsph.rs, tests/pbf.rs): comparing
//! the GPU's particles with the f64 twin's, the falling block they are compared on, and the
//! compressed block each must relax.

use super::gpu;
use glam::DVec3;
use tamshy::reference::{ReferenceParams, ReferenceState};
use tamshy::scene::text::entry;
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::stats::FrameStats;
use tamshy::sim::World;

pub fn to_dvec3(v: &[[f32; 4]]) -> Vec<DVec3> {
    v.iter().map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect()
}

/// max_i |gpu_i − cpu_i| / max_i |cpu_i|, the GPU's particles matched to the reference's by id.
pub fn vector_error(ids: &[u32], gpu: &[DVec3], cpu: &[DVec3]) -> f64 {
    let scale = cpu.iter().fold(0.0f64, |m, v| m.max(v.length())).max(f64::MIN_POSITIVE);
    ids.iter().zip(gpu).map(|(&id, g)| (*g - cpu[id as usize]).length()).fold(0.0, f64::max) / scale
}

/// A jittered, moving block of about 1 900 particles (not a multiple of any workgroup size)
/// falling in a walled 0.6 m box, with a Laplacian viscosity and no-slip walls, at a fixed dt of
/// 4 ms, solved by `method`.
pub fn falling_block(method: &str) -> SceneText {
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
        .set("solver.method", method)
        .remove("solver.sound_speed")
        .set("viscosity.kinematic", 1e-3)
        .set("viscosity.artificial", 0.0)
        .set("time.mode", "fixed")
        .set("time.dt", 4e-3)
}

/// The GPU world of `scene` (stepping without a target time) beside its f64 twin's parameters
/// and initial state, checked to hold over 1 000 particles, a count no workgroup size divides.
pub fn world_and_reference(scene: &Scene) -> (World, ReferenceParams, ReferenceState) {
    let mut world = World::new(gpu(), scene).unwrap_or_else(|e| panic!("{e}"));
    world.clear_target_time();
    let n = world.particle_count();
    assert!(n > 1000 && !n.is_multiple_of(64), "{n} particles");
    let initial = scene.spawn();
    let params = ReferenceParams::from_scene(scene, scene.smoothing_length(), scene.particle_mass());
    (world, params, ReferenceState::new(initial.positions, initial.velocities))
}

/// A block of 1 000 particles squeezed to 0.93 of its spacing (about 24 % over rest density) in
/// a box periodic along every axis, without gravity, solved by `method` for 0.1 s: the
/// statistics at the start and at the end. The solver must push it back to ρ0 and stop there (no
/// tension holds it below).
pub fn relax_compressed_block(method: &str) -> (FrameStats, FrameStats) {
    let scene = SceneText::new()
        .set("domain.max", [0.8, 0.8, 0.8])
        .set("domain.periodic", ["x", "y", "z"])
        .set("fluid.spacing", 0.04)
        .clear_blocks()
        .add_block(vec![entry("shape", "box"), entry("min", [0.2, 0.2, 0.2]), entry("max", [0.6, 0.6, 0.6])])
        .set("forces.gravity", [0.0, 0.0, 0.0])
        .set("solver.method", method)
        .remove("solver.sound_speed")
        .set("viscosity.kinematic", 1e-3)
        .set("viscosity.artificial", 0.0)
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut initial = scene.spawn();
    let centre = DVec3::splat(0.4);
    initial.positions.iter_mut().for_each(|x| *x = centre + (*x - centre) * 0.93);
    let mut world = World::with_particles(gpu(), &scene, &initial).unwrap_or_else(|e| panic!("{e}"));
    let start = world.statistics();
    assert!(start.density_error_max > 0.2, "starts compressed: {}", start.density_error_max);
    let state = world.advance_to(0.1);
    assert!(world.fault_in(&state).is_none());
    let stats = world.statistics();
    let solve = stats.solve("_density").expect("the density solve's statistics");
    eprintln!(
        "{method}, compressed block: max density error {:.4} -> {:.4} after {} steps, {:.1} iterations per step",
        start.density_error_max, stats.density_error_max, stats.steps, solve.iterations
    );
    (start, stats)
}
