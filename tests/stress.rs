//! Every case of the stability suite reaches its verdict: stable cases stay finite with no
//! particle lost and their density error bounded, the rest stop with a diagnostic or are refused
//! with a message, and none fails silently. No test asserts a timing.

mod common;

use tamshy::sim::DtLimit;
use tamshy::stress::{cases, run_case, Outcome, Verdict};

fn outcome(name: &str) -> Outcome {
    let case = cases::all().into_iter().find(|c| c.name == name).unwrap_or_else(|| panic!("no case {name}"));
    let outcome = run_case(common::gpu(), &case);
    eprintln!(
        "{name}: {} in {:.1} s, {} steps, max density error {:.4}, max speed {:.3}, dt {:?}, {}",
        outcome.verdict.label(),
        outcome.wall_seconds,
        outcome.steps,
        outcome.max_density_error,
        outcome.max_speed,
        outcome.dt_range,
        outcome.verdict.message()
    );
    assert!(outcome.passed(), "{name}: {:?}, expected {:?}", outcome.verdict, outcome.expect);
    if outcome.verdict == Verdict::Stable {
        assert_eq!(outcome.particles_lost, 0);
        assert!(
            (outcome.simulated - case.duration).abs() < 1e-6 * case.duration.max(1.0),
            "{name} ran to {}",
            outcome.simulated
        );
    }
    outcome
}

fn message(outcome: &Outcome) -> &str {
    outcome.verdict.message()
}

macro_rules! stable {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            outcome(stringify!($name));
        }
    )*};
}

stable!(
    sesph_stiff_100x,
    sesph_stiff_10000x,
    tait_c0_100vmax,
    fixed_dt_at_cfl,
    on_cell_faces,
    coincident_pair,
    thrown_100ms_c0_2000,
    stir_max_2s,
    dfsph_steps_10x_wcsph,
    dfsph_thrown_100ms,
    dfsph_heavy_body_10ms,
    pbf_steps_10x_wcsph,
    pbf_thrown_100ms,
    inviscid,
    one_particle,
    two_particles,
    domain_1mm,
    domain_100m,
    fills_the_box,
    one_point,
    one_cell,
    impact_thin_wall,
    sharp_corner,
);

/// The jet fills the slots and is refused from then on, the counts balancing at every sample
/// (the suite checks that); 1 024 particles plus 36 layers of 13 fit in 1 500.
#[test]
fn emitter_at_capacity() {
    let outcome = outcome("emitter_at_capacity");
    let (alive, flow) = outcome.flow.expect("the case has open flow");
    assert_eq!((alive, flow.emitted, flow.drained), (1024 + 36 * 13, 36 * 13, 0), "{flow:?}");
    assert!(flow.refused >= 13 * 10, "the full buffers refused layers for a while: {flow:?}");
}

#[test]
fn fixed_dt_above_cfl() {
    let outcome = outcome("fixed_dt_above_cfl");
    assert!(message(&outcome).contains("time.dt") && message(&outcome).contains("CFL bound"), "{}", message(&outcome));
}

#[test]
fn dt_max_10x_cfl() {
    let outcome = outcome("dt_max_10x_cfl");
    // λ h / c0 at rest; moving fluid only lowers it.
    let c0 = 10.0 * (2.0f64 * 9.81 * 0.2).sqrt();
    let cfl = 0.3 * 2.0 * 0.1 / 8.0 / c0;
    assert!(outcome.dt_range.1 <= cfl * (1.0 + 1e-5), "dt {:?} above the CFL bound {cfl:e}", outcome.dt_range);
    assert_ne!(outcome.dt_limit, Some(DtLimit::DtMax));
}

#[test]
fn viscous_dt_dominates() {
    let outcome = outcome("viscous_dt_dominates");
    // At rest the viscous bound is far below the CFL and force bounds: the first steps take it
    // exactly, and no step exceeds it.
    let h = 2.0 * 0.1 / 8.0;
    let viscous = 0.125 * (0.5 * h) * (0.5 * h) / 1.0;
    assert!((outcome.dt_range.1 / viscous - 1.0).abs() < 1e-5, "dt {:?} vs {viscous:e}", outcome.dt_range);
}

#[test]
fn thrown_100ms_mach5() {
    let outcome = outcome("thrown_100ms_mach5");
    assert!(message(&outcome).contains("max_mach"), "{}", message(&outcome));
    assert!(message(&outcome).contains("dt_min"), "{}", message(&outcome));
}

#[test]
fn over_memory() {
    let outcome = outcome("over_memory");
    let text = message(&outcome);
    assert!(text.contains("needs") && text.contains("GiB") && text.contains("at most"), "{text}");
}

#[test]
fn long_run_20s() {
    let outcome = outcome("long_run_20s");
    assert!(outcome.energy_end < outcome.energy_start, "energy {} -> {}", outcome.energy_start, outcome.energy_end);
}

#[test]
fn every_case_has_a_test() {
    let source = include_str!("stress.rs");
    for case in cases::all() {
        assert!(
            source.contains(&format!("{},", case.name)) || source.contains(&format!("fn {}()", case.name)),
            "{}",
            case.name
        );
    }
}
