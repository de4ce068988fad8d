//! Every GPU pass of the step against the f64 CPU reference (src/reference) on a jittered block
//! of more than 10 000 particles: density and pressure for each kernel and pressure law, the
//! accelerations with every force term on, momentum conservation of the internal forces, and one
//! integration step with the walls.
//!
//! Errors are measured per particle and normalised by the largest reference magnitude of the
//! quantity (a per-particle ratio is meaningless where forces cancel to ~0).

mod common;

use glam::DVec3;
use tamshy::gpu::{AdapterChoice, BackendChoice, GpuContext};
use tamshy::kernel::KernelKind;
use tamshy::reference::{evaluate, ReferenceParams, ReferenceState};
use tamshy::scene::text::entry;
use tamshy::scene::{Scene, SceneText};
use tamshy::sim::{GpuEvaluation, World};

const TOLERANCE: f64 = 1e-4;

/// A jittered block of more than 10 000 particles, moving, in a 0.6 m box.
fn block_scene(kernel: KernelKind, law: Law, extra: fn(SceneText) -> SceneText) -> Scene {
    let text = SceneText::new()
        .set("domain.max", [0.6, 0.6, 0.6])
        .set("fluid.spacing", 0.022)
        .set("fluid.jitter", 0.15)
        .set("fluid.seed", 3)
        .clear_blocks()
        .add_block(vec![
            entry("shape", "box"),
            entry("min", [0.05, 0.0, 0.05]),
            entry("max", [0.55, 0.5, 0.55]),
            entry("velocity", [0.3, 0.0, -0.2]),
        ])
        .set("solver.kernel", kernel.name())
        .set("solver.support", 2.1)
        .set("solver.clamp_negative_pressure", false);
    extra(law.apply(text)).scene().unwrap_or_else(|e| panic!("{e}"))
}

#[derive(Clone, Copy, Debug)]
enum Law {
    Sesph,
    Wcsph,
}

impl Law {
    fn apply(self, text: SceneText) -> SceneText {
        match self {
            Law::Sesph => {
                text.set("solver.method", "sesph").remove("solver.sound_speed").set("solver.stiffness", 800.0)
            }
            Law::Wcsph => text.set("solver.method", "wcsph").set("solver.sound_speed", 30.0),
        }
    }
}

/// Every force term: both viscosities, gravity, and a uniform, a point and a damping field.
fn all_forces(text: SceneText) -> SceneText {
    text.set("viscosity.kinematic", 2e-3)
        .set("viscosity.artificial", 0.1)
        .set("forces.gravity", [0.0, -9.81, 0.0])
        .add_field(vec![
            entry("kind", "uniform"),
            entry("acceleration", [1.5, 0.0, 0.0]),
            entry("region_min", [0.0, 0.2, 0.0]),
            entry("region_max", [0.6, 0.6, 0.3]),
        ])
        .add_field(vec![
            entry("kind", "point"),
            entry("center", [0.3, 0.25, 0.3]),
            entry("strength", -4.0),
            entry("radius", 0.15),
        ])
        .add_field(vec![
            entry("kind", "damping"),
            entry("rate", 3.0),
            entry("region_min", [0.0, 0.0, 0.3]),
            entry("region_max", [0.6, 0.6, 0.6]),
        ])
}

/// Viscosity but no external force.
fn no_external(text: SceneText) -> SceneText {
    text.set("viscosity.kinematic", 2e-3).set("viscosity.artificial", 0.1).set("forces.gravity", [0.0, 0.0, 0.0])
}

fn to_dvec3(v: &[[f32; 4]]) -> Vec<DVec3> {
    v.iter().map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect()
}

fn reference_for(scene: &Scene) -> ReferenceParams {
    ReferenceParams::from_scene(scene, scene.smoothing_length(), scene.particle_mass())
}

/// max_i |gpu_i − cpu_i| / max_i |cpu_i|
fn normalised_error(gpu: impl Iterator<Item = f64>, cpu: &[f64]) -> f64 {
    let scale = cpu.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE);
    gpu.zip(cpu).map(|(g, c)| (g - c).abs()).fold(0.0, f64::max) / scale
}

fn vector_error(gpu: &[DVec3], cpu: &[DVec3]) -> f64 {
    let scale = cpu.iter().fold(0.0f64, |m, v| m.max(v.length())).max(f64::MIN_POSITIVE);
    gpu.iter().zip(cpu).map(|(g, c)| (*g - *c).length()).fold(0.0, f64::max) / scale
}

/// Runs a few steps so velocities vary (viscosity has something to act on), then evaluates.
fn gpu_evaluation(scene: &Scene, warmup_steps: u32) -> (World, GpuEvaluation) {
    let mut world = World::new(common::gpu(), scene).unwrap_or_else(|e| panic!("{e}"));
    assert!(world.particle_count() >= 10_000, "the block must have ≥ 10k particles");
    world.step(warmup_steps);
    let evaluation = world.evaluate();
    (world, evaluation)
}

fn check_against_reference(kernel: KernelKind, law: Law) {
    let scene = block_scene(kernel, law, all_forces);
    let (_world, gpu) = gpu_evaluation(&scene, 3);
    let params = reference_for(&scene);
    let cpu = evaluate(&params, &to_dvec3(&gpu.position), &to_dvec3(&gpu.velocity));
    let label = format!("{} / {law:?}", kernel.name());
    let density_error =
        gpu.density.iter().zip(&cpu.density).map(|(&g, &c)| (g as f64 - c).abs() / c).fold(0.0, f64::max);
    assert!(density_error <= TOLERANCE, "{label}: density relative error {density_error:e}");
    let pressure_error = normalised_error(gpu.pressure.iter().map(|&p| p as f64), &cpu.pressure);
    assert!(pressure_error <= TOLERANCE, "{label}: pressure error {pressure_error:e}");
    let acceleration_error = vector_error(&to_dvec3(&gpu.acceleration), &cpu.acceleration);
    assert!(acceleration_error <= TOLERANCE, "{label}: acceleration error {acceleration_error:e}");
    eprintln!(
        "{label}: density {density_error:.2e}, pressure {pressure_error:.2e}, acceleration {acceleration_error:.2e}"
    );
}

#[test]
fn muller_kernels_match_the_reference_for_both_pressure_laws() {
    check_against_reference(KernelKind::Muller, Law::Sesph);
    check_against_reference(KernelKind::Muller, Law::Wcsph);
}

#[test]
fn cubic_spline_matches_the_reference_for_both_pressure_laws() {
    check_against_reference(KernelKind::CubicSpline, Law::Sesph);
    check_against_reference(KernelKind::CubicSpline, Law::Wcsph);
}

#[test]
fn wendland_c2_matches_the_reference_for_both_pressure_laws() {
    check_against_reference(KernelKind::WendlandC2, Law::Sesph);
    check_against_reference(KernelKind::WendlandC2, Law::Wcsph);
}

#[test]
fn clamped_pressure_and_the_hashed_grid_match_the_reference() {
    let mut scene = block_scene(KernelKind::Muller, Law::Wcsph, all_forces);
    scene.solver.clamp_negative_pressure = true;
    scene.domain.grid = tamshy::scene::GridKind::Hash;
    let (world, gpu) = gpu_evaluation(&scene, 3);
    let collisions = hash_collisions(&gpu.position, world.params().inv_h, world.params().hash_mask);
    assert!(collisions > 0, "the block must exercise cells that share a hash bucket");
    let cpu = evaluate(&reference_for(&scene), &to_dvec3(&gpu.position), &to_dvec3(&gpu.velocity));
    assert!(gpu.pressure.iter().all(|&p| p >= 0.0), "clamping leaves no negative pressure");
    let error = vector_error(&to_dvec3(&gpu.acceleration), &cpu.acceleration);
    assert!(error <= TOLERANCE, "hashed grid acceleration error {error:e}");
}

/// Occupied cells whose hash bucket (shaders/grid.wgsl) also holds another occupied cell.
fn hash_collisions(positions: &[[f32; 4]], inv_h: f32, mask: u32) -> usize {
    use std::collections::{HashMap, HashSet};
    let cells: HashSet<[i32; 3]> = positions.iter().map(|p| [0, 1, 2].map(|k| (p[k] * inv_h).floor() as i32)).collect();
    let mut buckets: HashMap<u32, usize> = HashMap::new();
    for c in &cells {
        let u = c.map(|v| v as u32);
        let key =
            (u[0].wrapping_mul(73_856_093) ^ u[1].wrapping_mul(19_349_663) ^ u[2].wrapping_mul(83_492_791)) & mask;
        *buckets.entry(key).or_default() += 1;
    }
    buckets.values().filter(|&&count| count > 1).sum()
}

#[test]
fn internal_forces_conserve_momentum() {
    for kernel in KernelKind::ALL {
        let mut scene = block_scene(kernel, Law::Wcsph, no_external);
        // Far from every wall: the walls' push is an external force.
        scene.domain.min = glam::DVec3::splat(-0.5);
        scene.domain.max = glam::DVec3::splat(1.1);
        let (world, gpu) = gpu_evaluation(&scene, 0);
        let mass = world.params().mass as f64;
        let forces: Vec<DVec3> = to_dvec3(&gpu.acceleration).into_iter().map(|a| a * mass).collect();
        let net = forces.iter().copied().sum::<DVec3>().length();
        let total: f64 = forces.iter().map(|f| f.length()).sum();
        assert!(total > 0.0);
        assert!(net / total < 1e-5, "{}: |Σ F| / Σ |F| = {:e}", kernel.name(), net / total);
    }
}

#[test]
fn one_step_integrates_like_the_reference() {
    let scene = block_scene(KernelKind::Muller, Law::Wcsph, all_forces);
    let (mut world, gpu) = gpu_evaluation(&scene, 3);
    world.step(1);
    let dt = world.read_state().last_step_dt as f64;
    let after = world.read_particles();
    let mut reference = ReferenceState::new(to_dvec3(&gpu.position), to_dvec3(&gpu.velocity));
    let report = reference.advance(&reference_for(&scene), &to_dvec3(&gpu.acceleration), dt);
    // The step re-sorted the particles: match them by id.
    let mut by_id = vec![usize::MAX; gpu.id.len()];
    for (i, &id) in after.id.iter().enumerate() {
        by_id[id as usize] = i;
    }
    let extent = 0.6;
    for (k, &id) in gpu.id.iter().enumerate() {
        let i = by_id[id as usize];
        let x = DVec3::new(after.position[i][0] as f64, after.position[i][1] as f64, after.position[i][2] as f64);
        assert!((x - reference.positions[k]).length() <= 1e-5 * extent, "particle {id} position");
    }
    assert!(report.dt == dt);
}

/// A slab periodic along x and z between no-slip walls in y, filled across both periods and
/// sheared, so that pairs meet across the periodic faces and the walls drag.
fn periodic_channel_scene(depth: f64) -> Scene {
    SceneText::new()
        .set("domain.max", [0.55, 0.5, depth])
        .set("domain.periodic", ["x", "z"])
        .set("domain.no_slip", true)
        .set("fluid.spacing", 0.022)
        .set("fluid.jitter", 0.15)
        .set("fluid.seed", 5)
        .clear_blocks()
        .add_block(vec![
            entry("shape", "box"),
            entry("min", [0.0, 0.0, 0.0]),
            entry("max", [0.55, 0.396, depth]),
            entry("velocity", [0.4, 0.0, 0.25]),
        ])
        .set("solver.sound_speed", 30.0)
        .set("solver.kernel", "wendland_c2")
        .set("solver.support", 2.1)
        .set("solver.clamp_negative_pressure", false)
        .set("viscosity.kinematic", 2e-3)
        .set("viscosity.artificial", 0.1)
        .set("forces.gravity", [0.5, -9.81, 0.0])
        .scene()
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_period_barely_over_2h_visits_each_cell_once() {
    // 5 spacings = 2.4 h across z: 4 grid cells, fewer than the 5 that x ± h overlaps, so the
    // range is capped at one period and a cell's nearest image is not always the one visited.
    let scene = periodic_channel_scene(0.11);
    assert_eq!(scene.dense_grid_dims()[2], 4);
    let world = World::new(common::gpu(), &scene).unwrap_or_else(|e| panic!("{e}"));
    let gpu = world.evaluate();
    let cpu = evaluate(&reference_for(&scene), &to_dvec3(&gpu.position), &to_dvec3(&gpu.velocity));
    let density_error =
        gpu.density.iter().zip(&cpu.density).map(|(&g, &c)| (g as f64 - c).abs() / c).fold(0.0, f64::max);
    assert!(density_error <= TOLERANCE, "narrow period density relative error {density_error:e}");
    let acceleration_error = vector_error(&to_dvec3(&gpu.acceleration), &cpu.acceleration);
    assert!(acceleration_error <= TOLERANCE, "narrow period acceleration error {acceleration_error:e}");
}

/// A box periodic along all three axes and filled: every particle has a full neighbourhood, the
/// ones at the faces through their images. The wrapped cell ranges once took `%` of negative
/// cell indices, which GLSL leaves undefined: on the GL backend the first layer along y and z
/// lost its images (its density 12 % low) while Vulkan was right. Checked on each backend the
/// machine has an adapter for.
#[test]
fn every_backend_wraps_all_three_periodic_axes() {
    let scene = SceneText::new()
        .set("domain.max", [0.1, 0.1, 0.1])
        .set("domain.periodic", ["x", "y", "z"])
        .set("fluid.spacing", 0.01)
        .set("fluid.jitter", 0.1)
        .clear_blocks()
        .add_block(vec![entry("shape", "box"), entry("min", [0.0, 0.0, 0.0]), entry("max", [0.1, 0.1, 0.1])])
        .set("solver.kernel", "wendland_c2")
        .scene()
        .unwrap_or_else(|e| panic!("{e}"));
    let mut checked = Vec::new();
    for backend in [BackendChoice::Vulkan, BackendChoice::Gl] {
        let choice = AdapterChoice { backend: Some(backend), ..AdapterChoice::default() };
        let Ok(ctx) = GpuContext::headless(&choice) else {
            eprintln!("no {backend:?} adapter on this machine: not checked there");
            continue;
        };
        let gpu = World::new(&ctx, &scene).unwrap_or_else(|e| panic!("{}: {e}", ctx.describe())).evaluate();
        let cpu = evaluate(&reference_for(&scene), &to_dvec3(&gpu.position), &to_dvec3(&gpu.velocity));
        let density_error =
            gpu.density.iter().zip(&cpu.density).map(|(&g, &c)| (g as f64 - c).abs() / c).fold(0.0, f64::max);
        assert!(density_error <= TOLERANCE, "{}: density relative error {density_error:e}", ctx.describe());
        checked.push(ctx.describe());
    }
    assert!(!checked.is_empty(), "no Vulkan or GL adapter: the GPU tests need one");
    eprintln!("checked on: {checked:?}");
}

#[test]
fn periodic_axes_and_no_slip_walls_match_the_reference() {
    let scene = periodic_channel_scene(0.55);
    let (mut world, gpu) = gpu_evaluation(&scene, 3);
    let params = reference_for(&scene);
    let cpu = evaluate(&params, &to_dvec3(&gpu.position), &to_dvec3(&gpu.velocity));
    let density_error =
        gpu.density.iter().zip(&cpu.density).map(|(&g, &c)| (g as f64 - c).abs() / c).fold(0.0, f64::max);
    assert!(density_error <= TOLERANCE, "periodic density relative error {density_error:e}");
    let acceleration_error = vector_error(&to_dvec3(&gpu.acceleration), &cpu.acceleration);
    assert!(acceleration_error <= TOLERANCE, "periodic acceleration error {acceleration_error:e}");
    // Particles at a periodic face have as many neighbours as those inside: the interior density
    // reaches the faces (it would drop by about half across a missing neighbourhood).
    let faces: Vec<f64> = (0..gpu.density.len())
        .filter(|&i| gpu.position[i][0] < 0.011 && (0.1..0.3).contains(&gpu.position[i][1]))
        .map(|i| gpu.density[i] as f64)
        .collect();
    assert!(!faces.is_empty() && faces.iter().all(|&rho| rho > 850.0), "densities at the x face: {faces:?}");
    // The no-slip drag is in the reference's acceleration: without it the two differ.
    let mut slip = params.clone();
    slip.no_slip = false;
    let without_drag = evaluate(&slip, &to_dvec3(&gpu.position), &to_dvec3(&gpu.velocity));
    assert!(vector_error(&without_drag.acceleration, &cpu.acceleration) > 10.0 * TOLERANCE);

    // One step: particles crossing the +x face re-enter at x = 0, as in the reference.
    world.step(1);
    let dt = world.read_state().last_step_dt as f64;
    let after = world.read_particles();
    let mut reference = ReferenceState::new(to_dvec3(&gpu.position), to_dvec3(&gpu.velocity));
    reference.advance(&params, &to_dvec3(&gpu.acceleration), dt);
    let mut by_id = vec![usize::MAX; gpu.id.len()];
    for (i, &id) in after.id.iter().enumerate() {
        by_id[id as usize] = i;
    }
    let periodic = params.periodic_box();
    for (k, &id) in gpu.id.iter().enumerate() {
        let x = after.position[by_id[id as usize]];
        let x = DVec3::new(x[0] as f64, x[1] as f64, x[2] as f64);
        assert!(x.cmpge(scene.domain.min).all() && x.cmple(scene.domain.max).all(), "particle {id} left: {x}");
        assert!(periodic.separation(x, reference.positions[k]).length() <= 1e-5, "particle {id} position");
    }
}

/// The block spun rigidly at Ω about its centre, with a shear along x that grows with z on top:
/// ω = 2Ω + (0, s, 0).
fn spun_block(scene: &Scene, spin: DVec3, shear: f64) -> tamshy::scene::InitialParticles {
    let mut initial = scene.spawn();
    let centre = DVec3::new(0.3, 0.25, 0.3);
    initial.velocities = initial
        .positions
        .iter()
        .map(|&x| spin.cross(x - centre) + DVec3::new(shear * (x.z - centre.z), 0.0, 0.0))
        .collect();
    initial
}

#[test]
fn vorticity_matches_the_reference_and_is_twice_a_rigid_spin() {
    use tamshy::sim::Vorticity;
    let ctx = common::gpu();
    let scene = block_scene(KernelKind::WendlandC2, Law::Wcsph, no_external);
    let (spin, shear) = (DVec3::new(0.5, 2.0, -1.0), 1.5);
    let world = World::with_particles(ctx, &scene, &spun_block(&scene, spin, shear)).unwrap_or_else(|e| panic!("{e}"));
    // The pass reads the sorted state, which evaluate() leaves and returns.
    let state = world.evaluate();
    let vorticity =
        Vorticity::new(&ctx.device, &world).unwrap_or_else(|e| panic!("{e}")).measure(&ctx.device, &ctx.queue);
    let gpu: Vec<DVec3> = to_dvec3(&vorticity);
    let positions = to_dvec3(&state.position);
    let cpu = tamshy::reference::vorticity(&reference_for(&scene), &positions, &to_dvec3(&state.velocity));
    let error = vector_error(&gpu, &cpu);
    assert!(error <= TOLERANCE, "vorticity error against the reference {error:e}");
    for (w, g) in vorticity.iter().zip(&gpu) {
        assert!((w[3] as f64 - g.length()).abs() <= 1e-6 * g.length().max(1.0), "|ω| is the length of ω");
    }
    // Away from the free surface (a spacing of kernel support inside the block) the discrete curl
    // of a linear field is the exact one, up to the jitter's irregularity.
    let exact = 2.0 * spin + DVec3::new(0.0, shear, 0.0);
    let h = scene.smoothing_length();
    let inside: Vec<DVec3> = positions
        .iter()
        .zip(&gpu)
        .filter(|(x, _)| (x.x - 0.05).min(0.55 - x.x).min(x.z - 0.05).min(0.55 - x.z).min(x.y).min(0.5 - x.y) > 1.2 * h)
        .map(|(_, w)| *w)
        .collect();
    assert!(inside.len() > 1000, "{} interior particles", inside.len());
    let mean = inside.iter().copied().sum::<DVec3>() / inside.len() as f64;
    let worst = inside.iter().map(|w| (*w - exact).length()).fold(0.0, f64::max);
    eprintln!("vorticity: error {error:.2e}; interior mean {mean:.4} (exact {exact}), worst deviation {worst:.3}");
    assert!((mean - exact).length() < 0.02 * exact.length(), "interior mean ω {mean} against {exact}");
    assert!(worst < 0.25 * exact.length(), "an interior particle's ω is off by {worst} of |{exact}|");
}
