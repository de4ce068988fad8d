use super::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

const SPACING: f64 = 0.05;
const RHO0: f64 = 1000.0;

/// WCSPH water-like parameters with support 2 × spacing, no viscosity, no external forces, and a
/// domain far larger than any test cloud.
fn params(kernel: KernelKind) -> ReferenceParams {
    ReferenceParams {
        kernel,
        h: 2.0 * SPACING,
        mass: RHO0 * SPACING.powi(3),
        rest_density: RHO0,
        method: SolverMethod::Wcsph { sound_speed: 20.0 },
        clamp_negative_pressure: false,
        viscosity: Viscosity { kinematic: 0.0, artificial: 0.0 },
        gravity: DVec3::ZERO,
        fields: vec![],
        domain_min: DVec3::splat(-100.0),
        domain_max: DVec3::splat(100.0),
        restitution: 0.5,
        friction: 0.2,
        time: TimeControl { mode: StepMode::Adaptive, cfl: 0.4, dt_min: 1e-6, dt_max: 1.0, frame_interval: 0.01 },
        walls: crate::boundary::solids::SolidWalls::new(kernel, 2.0 * SPACING, SPACING, &[]),
        viscosity_calibration: 1.0,
        gradient_calibration: 1.0,
        periodic: [false; 3],
        no_slip: false,
        solids: vec![],
        scripts: vec![],
        solid_speed: 0.0,
        rest_constraint_diagonal: 1.0,
    }
}

/// An n³ cubic lattice of the given spacing, each point displaced by up to `jitter` × spacing.
fn lattice(n: usize, spacing: f64, jitter: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut offset = || jitter * spacing * rng.random_range(-1.0..1.0);
    let mut points = Vec::with_capacity(n * n * n);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let p = DVec3::new(x as f64, y as f64, z as f64) * spacing;
                points.push(p + DVec3::new(offset(), offset(), offset()));
            }
        }
    }
    points
}

fn random_velocities(n: usize, scale: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n).map(|_| DVec3::new(rng.random(), rng.random(), rng.random()) * 2.0 * scale - scale).collect()
}

fn relative_error(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

#[test]
fn interior_lattice_density_equals_rest_density() {
    for kind in KernelKind::ALL {
        for support in [2.0, 3.0] {
            let mut p = params(kind);
            p.h = support * SPACING;
            // Enough layers that the centre particle's support lies wholly inside the lattice.
            let reach = support.ceil() as usize + 1;
            let n = 2 * reach + 1;
            let points = lattice(n, SPACING, 0.0, 0);
            let centre = (reach * n + reach) * n + reach;
            let kernel = kind.with_support(p.h);
            let lattice_sum: f64 = points.iter().map(|&x| kernel.w(x.distance(points[centre]))).sum();
            p.mass = RHO0 / lattice_sum;
            let eval = evaluate(&p, &points, &vec![DVec3::ZERO; points.len()]);
            let err = relative_error(eval.density[centre], RHO0);
            assert!(err < 1e-12, "{kind:?} support {support}: ρ = {} ({err:e})", eval.density[centre]);
        }
    }
}

#[test]
fn internal_forces_conserve_momentum() {
    for kind in KernelKind::ALL {
        let mut p = params(kind);
        p.viscosity = Viscosity { kinematic: 1e-3, artificial: 0.1 };
        let points = lattice(9, SPACING, 0.3, 1);
        let velocities = random_velocities(points.len(), 1.0, 2);
        let eval = evaluate(&p, &points, &velocities);
        let total: DVec3 = eval.internal_force.iter().sum();
        let magnitude: f64 = eval.internal_force.iter().map(|f| f.length()).sum();
        assert!(magnitude > 0.0);
        assert!(total.length() < 1e-10 * magnitude, "{kind:?}: |ΣF| = {} of Σ|F| = {magnitude}", total.length());
    }
}

#[test]
fn grid_and_brute_force_evaluations_are_identical() {
    // 13³ = 2197 particles is above the brute-force threshold, so `evaluate` uses the grid.
    let mut p = params(KernelKind::CubicSpline);
    p.viscosity = Viscosity { kinematic: 1e-3, artificial: 0.1 };
    let points = lattice(13, SPACING, 0.3, 4);
    assert!(points.len() >= BRUTE_FORCE_BELOW);
    let velocities = random_velocities(points.len(), 1.0, 5);
    let brute = evaluate_with(&p, &NeighbourList::brute_force(&points, p.h), &points, &velocities);
    assert_eq!(evaluate(&p, &points, &velocities), brute);
}

#[test]
fn pressure_laws_match_hand_computed_values() {
    let mut p = params(KernelKind::Muller);
    p.method = SolverMethod::Sesph { stiffness: 2.0 };
    assert_eq!(p.pressure_at(1100.0), 200.0);
    assert_eq!(p.pressure_at(990.0), -20.0);
    assert_eq!(p.sound_speed(), 2f64.sqrt());

    // B = 1000 · 10² / 7; 1.01^7 = 1.07213535210701, 0.99^7 = 0.93206534790699.
    p.method = SolverMethod::Wcsph { sound_speed: 10.0 };
    assert!(relative_error(p.pressure_at(1010.0), 1030.505030100143) < 1e-13);
    assert!(relative_error(p.pressure_at(990.0), -970.4950299001429) < 1e-13);
    assert_eq!(p.pressure_at(1000.0), 0.0);
    assert_eq!(p.sound_speed(), 10.0);

    p.clamp_negative_pressure = true;
    assert_eq!(p.pressure_at(990.0), 0.0);
    assert!(relative_error(p.pressure_at(1010.0), 1030.505030100143) < 1e-13);
}

#[test]
fn compressed_pair_repels_with_the_symmetric_pressure_force() {
    let kernel = KernelKind::WendlandC2.with_support(params(KernelKind::WendlandC2).h);
    let r = 0.3 * params(KernelKind::WendlandC2).h;
    // a_0 = −m (2p/ρ²) W'(r) x̂_01 with x̂_01 = −x̂, for both pair forms at equal densities.
    for law in [SolverMethod::Sesph { stiffness: 400.0 }, SolverMethod::Wcsph { sound_speed: 20.0 }] {
        let mut p = params(KernelKind::WendlandC2);
        p.method = law;
        p.mass = 2.0 * RHO0 / kernel.w(0.0); // heavy enough that even a pair exceeds ρ0
        let points = [DVec3::ZERO, DVec3::new(r, 0.0, 0.0)];
        let eval = evaluate(&p, &points, &[DVec3::ZERO; 2]);
        let rho = p.mass * (kernel.w(0.0) + kernel.w(r));
        let pressure = p.pressure_at(rho);
        assert!(pressure > 0.0, "the pair is compressed");
        let expected = 2.0 * p.mass * pressure / (rho * rho) * kernel.dw(r);
        assert_eq!(eval.density, vec![rho, rho]);
        assert!(eval.acceleration[0].x < 0.0, "particle 0 is pushed away from particle 1");
        assert!(relative_error(eval.acceleration[0].x, expected) < 1e-14, "{law:?}");
        assert_eq!(eval.acceleration[0], -eval.acceleration[1]);
    }
}

#[test]
fn viscosities_damp_relative_motion() {
    let mut p = params(KernelKind::Muller);
    p.method = SolverMethod::Sesph { stiffness: 400.0 };
    p.clamp_negative_pressure = true; // a lone pair is below rest density: no pressure force.
    let points = [DVec3::ZERO, DVec3::new(0.5 * p.h, 0.0, 0.0)];
    let approaching = [DVec3::new(1.0, 0.0, 0.0), DVec3::new(-1.0, 0.0, 0.0)];
    let receding = [-approaching[0], -approaching[1]];

    p.viscosity = Viscosity { kinematic: 1e-3, artificial: 0.0 };
    assert!(evaluate(&p, &points, &approaching).acceleration[0].x < 0.0);
    assert!(evaluate(&p, &points, &receding).acceleration[0].x > 0.0);

    // Artificial viscosity only acts on approaching pairs.
    p.viscosity = Viscosity { kinematic: 0.0, artificial: 0.5 };
    assert!(evaluate(&p, &points, &approaching).acceleration[0].x < 0.0);
    assert_eq!(evaluate(&p, &points, &receding).acceleration[0], DVec3::ZERO);
}

#[test]
fn coincident_particles_count_in_density_but_exert_no_force() {
    let p = params(KernelKind::CubicSpline);
    let points = [DVec3::ONE, DVec3::ONE];
    let eval = evaluate(&p, &points, &[DVec3::ZERO, DVec3::X]);
    let w0 = KernelKind::CubicSpline.with_support(p.h).w(0.0);
    assert_eq!(eval.density, vec![2.0 * p.mass * w0; 2]);
    assert_eq!(eval.acceleration, vec![DVec3::ZERO; 2]);
}

#[test]
fn force_fields_act_where_they_should() {
    let mut p = params(KernelKind::Muller);
    p.gravity = DVec3::new(0.0, 0.0, -9.81);
    p.fields = vec![
        ForceField::Uniform { acceleration: DVec3::X, region: Some((DVec3::ZERO, DVec3::ONE)) },
        ForceField::Point { center: DVec3::new(5.0, 0.0, 0.0), strength: 2.0, radius: 1.0 },
    ];
    // The region is inclusive: its corner is inside.
    assert_eq!(p.external_acceleration(DVec3::ONE, DVec3::ZERO), DVec3::new(1.0, 0.0, -9.81));
    assert_eq!(p.external_acceleration(DVec3::new(1.0 + 1e-9, 0.5, 0.5), DVec3::ZERO), p.gravity);
    // Half-way to the rim the pull is half the strength, toward the centre.
    let a = p.external_acceleration(DVec3::new(4.5, 0.0, 0.0), DVec3::ZERO);
    assert!((a - DVec3::new(1.0, 0.0, -9.81)).length() < 1e-15);
    assert_eq!(p.external_acceleration(DVec3::new(5.0, 0.0, 0.0), DVec3::ZERO), p.gravity);
    assert_eq!(p.external_acceleration(DVec3::new(6.0, 0.0, 0.0), DVec3::ZERO), p.gravity);
    // A damping field opposes the velocity, in its region only.
    p.fields = vec![ForceField::Damping { rate: 4.0, region: Some((DVec3::ZERO, DVec3::ONE)) }];
    let v = DVec3::new(0.5, -1.0, 0.0);
    assert_eq!(p.external_acceleration(DVec3::splat(0.5), v), p.gravity - 4.0 * v);
    assert_eq!(p.external_acceleration(DVec3::splat(2.0), v), p.gravity);
}

#[test]
fn particle_outside_a_wall_is_put_back_with_restitution() {
    let mut p = params(KernelKind::Muller);
    p.domain_min = DVec3::ZERO;
    p.domain_max = DVec3::ONE;
    let mut state = ReferenceState::new(
        vec![DVec3::new(1.2, 0.5, 0.5), DVec3::new(-0.1, 1.5, 0.5), DVec3::new(0.5, -0.1, 0.5), DVec3::splat(0.5)],
        vec![DVec3::new(2.0, 1.0, -1.0), DVec3::new(-1.0, 4.0, 0.0), DVec3::new(0.0, 1.0, 3.0), DVec3::ONE],
    );
    let report = state.advance(&p, &[DVec3::ZERO; 4], 0.0);
    // Particles 0 and 1 (two walls at once, counted once) head outward; particle 2 is outside
    // but already moving back in, so it is clamped without reflection; particle 3 is inside.
    assert_eq!(report.corrected, 3);
    assert_eq!(state.positions[0], DVec3::new(1.0, 0.5, 0.5));
    assert_eq!(state.velocities[0], DVec3::new(-1.0, 0.8, -0.8));
    assert_eq!(state.positions[1], DVec3::new(0.0, 1.0, 0.5));
    // x wall: x reflected, y and z keep 0.8; then the y wall: y reflected, x and z keep 0.8 again.
    assert_eq!(state.velocities[1], DVec3::new(0.5 * 0.8, -0.5 * 4.0 * 0.8, 0.0));
    assert_eq!(state.positions[2], DVec3::new(0.5, 0.0, 0.5));
    assert_eq!(state.velocities[2], DVec3::new(0.0, 1.0, 3.0 * 0.8));
    assert_eq!((state.positions[3], state.velocities[3]), (DVec3::splat(0.5), DVec3::ONE));

    // Through a full step: a lone particle driven through the floor.
    let mut lone = ReferenceState::new(vec![DVec3::new(0.5, 0.5, 1e-6)], vec![DVec3::new(0.0, 0.0, -1.0)]);
    p.time.mode = StepMode::Fixed { dt: 1e-3 };
    // A lone particle is far below rest density; clamping keeps the wall from pulling it in.
    p.clamp_negative_pressure = true;
    let report = lone.step(&p);
    assert_eq!(report.corrected, 1);
    assert_eq!(lone.positions[0].z, 0.0);
    assert_eq!(lone.velocities[0].z, 0.5);
}

#[test]
fn stable_dt_picks_the_binding_condition() {
    let mut p = params(KernelKind::Muller); // h = 0.1, c0 = 20, λ = 0.4
    let at_rest = [DVec3::ZERO; 2];

    // CFL: 0.4 · 0.1 / (20 + 5).
    let moving = [DVec3::X, DVec3::new(0.0, 5.0, 0.0)];
    assert!(relative_error(stable_dt(&p, &moving, &at_rest), 0.0016) < 1e-14);

    // Viscous: 0.125 · 0.05² / 1 = 0.0003125 < CFL 0.002.
    p.viscosity.kinematic = 1.0;
    assert!(relative_error(stable_dt(&p, &at_rest, &at_rest), 0.0003125) < 1e-14);

    // Force: 0.25 √(0.1 / 1e5) = 0.00025 < CFL 0.002 < viscous 0.3125.
    p.viscosity.kinematic = 1e-3;
    let pushed = [DVec3::ZERO, DVec3::new(0.0, -1e5, 0.0)];
    assert!(relative_error(stable_dt(&p, &at_rest, &pushed), 0.00025) < 1e-14);

    // Clamped to [dt_min, dt_max]; a fixed dt is taken as given.
    p.time.dt_max = 1e-4;
    assert_eq!(stable_dt(&p, &at_rest, &at_rest), 1e-4);
    p.time.dt_max = 1.0;
    p.time.dt_min = 0.01;
    assert_eq!(stable_dt(&p, &at_rest, &pushed), 0.01);
    p.time.mode = StepMode::Fixed { dt: 0.5 };
    assert_eq!(stable_dt(&p, &moving, &pushed), 0.5);
}

#[test]
fn lone_particle_falls_freely() {
    let mut p = params(KernelKind::WendlandC2);
    let g = DVec3::new(0.0, 0.0, -9.81);
    p.gravity = g;
    let dt = 1e-3;
    p.time.mode = StepMode::Fixed { dt };
    let x0 = DVec3::new(0.0, 0.0, 10.0);
    let mut state = ReferenceState::new(vec![x0], vec![DVec3::ZERO]);
    let steps = 100;
    for _ in 0..steps {
        assert_eq!(state.step(&p), StepReport { dt, corrected: 0 });
    }
    let t = steps as f64 * dt;
    assert!(relative_error(state.time, t) < 1e-13);
    assert!((state.velocities[0] - g * t).length() < 1e-12);
    // Symplectic Euler: x_n = x0 + g dt² n(n+1)/2.
    let n = steps as f64;
    assert!((state.positions[0] - (x0 + g * dt * dt * n * (n + 1.0) / 2.0)).length() < 1e-12);
}

#[test]
fn both_pair_forms_give_the_full_pressure_gradient() {
    // A linear pressure p = p0 + b y on a rest lattice: −m Σ_j w(p_i, p_j) ∇W_ij ≈ −(b/ρ0) ŷ at an
    // interior particle for either solver (the seed's averaged pair would give half of it).
    let (p0, b) = (2000.0, 5000.0);
    for law in [SolverMethod::Sesph { stiffness: 400.0 }, SolverMethod::Wcsph { sound_speed: 20.0 }] {
        let mut p = params(KernelKind::WendlandC2);
        p.method = law;
        let kernel = KernelKind::WendlandC2.with_support(p.h);
        let points = lattice(9, SPACING, 0.0, 1);
        let volume_sum: f64 = points.iter().map(|x| kernel.w(x.distance(points[364]))).sum();
        let mass = RHO0 / volume_sum;
        let centre = points[364]; // (4, 4, 4) of the 9³ lattice
        let pressure = |x: DVec3| p0 + b * x.y;
        let a: DVec3 = points
            .iter()
            .filter(|x| **x != centre)
            .map(|&x| {
                let x_ij = centre - x;
                let r = x_ij.length();
                let grad = x_ij * (kernel.dw(r) / r);
                -grad * (mass * p.pair_pressure(pressure(centre), RHO0, pressure(x), RHO0))
            })
            .sum();
        assert!(relative_error(-a.y, b / RHO0) < 0.05, "{law:?}: {} for {}", -a.y, b / RHO0);
        assert!(a.x.abs() < 1e-9 && a.z.abs() < 1e-9);
    }
}
