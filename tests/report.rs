//! The validation report: small runs of the cases whose errors must stay below bounds that the
//! current code meets with a margin (so a regression in the physics fails here), and the command
//! writing its table, CSV and plots. The metric functions themselves are unit-tested in
//! src/report (metrics.rs, analytic.rs, refdata.rs, cases/energy.rs).

mod common;

use common::{tamshy, temp_dir};
use tamshy::report::{run_single, RunRecord};
use tamshy::scene::SolverMethod;

fn run(case: &str, solver: &str, resolution: u32) -> RunRecord {
    let record = run_single(common::gpu(), case, solver, resolution, 0.4).unwrap_or_else(|e| panic!("{e:#}"));
    if let Err(message) = &record.outcome {
        panic!("{case} {solver} n={resolution} failed: {message}");
    }
    eprintln!("{case} {solver} n={resolution}: error {:.4e}, {} steps", record.error(), record.steps);
    assert_eq!(record.mass_error, 0.0, "{case}: particles lost or not finite");
    record
}

#[test]
fn a_coarse_hydrostatic_tank_settles_to_the_hydrostatic_pressure_away_from_the_walls() {
    // Measured at n = 10 (the pressure solvers): interior 9.3 %, all 53-54 %, kinetic residual 3e-5.
    // PBF has no pressure to hold: what it reports (its multipliers over a step) is checked only by
    // the report; its promise is the density, measured at n = 10 at a mean |ρ/ρ0 − 1| of 0.30 %
    // with a kinetic residual of 1.3e-3 (its projection's velocity noise).
    for solver in SolverMethod::NAMES {
        let record = run("hydrostatic", solver, 10);
        if solver == "pbf" {
            assert!(record.metric("density_error_mean") < 0.006, "density {}", record.metric("density_error_mean"));
            assert!(record.metric("kinetic_residual") < 3e-3, "not settled: {}", record.metric("kinetic_residual"));
            continue;
        }
        assert!(record.metric("pressure_l2_interior") < 0.15, "interior {}", record.metric("pressure_l2_interior"));
        assert!(record.error() < 0.65, "pressure L2 {}", record.error());
        assert!(record.metric("kinetic_residual") < 1e-3, "not settled: {}", record.metric("kinetic_residual"));
    }
}

#[test]
fn a_coarse_submerged_box_feels_the_buoyancy_and_its_probes_the_depth() {
    // Measured at n = 10 (WCSPH, c0 = 40 m/s): the force 5.0 % above ρ0 g V, the probes within
    // 12 % (the side faces; top 6.4 %, bottom 2.1 %).
    let record = run("submerged_box", "wcsph", 10);
    assert!(record.error() < 0.08, "buoyancy error {}", record.error());
    assert!(record.metric("probe_bottom_error") < 0.05, "bottom probe {}", record.metric("probe_bottom_error"));
    assert!(record.metric("probe_max_error") < 0.15, "worst probe {}", record.metric("probe_max_error"));
}

#[test]
fn a_coarse_dam_break_front_follows_the_experiments() {
    // Measured at n = 8: 6.8 % (SESPH) and 7.9 % (WCSPH) RMS against Martin & Moyce.
    let record = run("dam_break", "wcsph", 8);
    assert!(record.error() < 0.12, "front RMS {}", record.error());
    assert!(record.metric("front_rel_rms_ko") < 0.12, "against Koshizuka & Oka {}", record.metric("front_rel_rms_ko"));
    assert!(record.metric("height_rel_rms_mm") < 0.15, "column height {}", record.metric("height_rel_rms_mm"));
}

#[test]
fn a_coarse_poiseuille_channel_converges_at_second_order() {
    // Measured: 2.19 % at n = 8 and 0.98 % at n = 12 (order 2.0).
    let coarse = run("poiseuille", "wcsph", 8);
    let fine = run("poiseuille", "wcsph", 12);
    assert!(coarse.error() < 0.03 && fine.error() < 0.015, "{} then {}", coarse.error(), fine.error());
    let order = (coarse.error() / fine.error()).ln() / (12.0f64 / 8.0).ln();
    assert!(order > 1.5, "order {order}");
}

#[test]
fn a_coarse_cylinder_array_holds_the_fluid_up_and_passes_the_right_flow() {
    // Measured at n = 12 (WCSPH): the drag 0.45 % off M f, 0.56 % off the momentum balance,
    // spread 2.4 % over the last quarter, the array drag 6.1 % above Sangani & Acrivos'.
    let record = run("cylinder_array", "wcsph", 12);
    assert!(record.error() < 0.03, "drag against M f {}", record.error());
    assert!(record.metric("momentum_balance_error") < 0.02, "balance {}", record.metric("momentum_balance_error"));
    assert!(record.metric("drag_unsteadiness") < 0.05, "unsteady {}", record.metric("drag_unsteadiness"));
    assert!(record.metric("array_drag_error") < 0.12, "array drag {}", record.metric("array_drag_error"));
}

#[test]
fn a_coarse_pipe_holds_its_poiseuille_flow() {
    // Measured at n = 4 (WCSPH): the profile 8.3 % (L2) off Hagen-Poiseuille, the flow 10 % fast.
    // With the spawn keeping a container's points half a spacing off its wall the flow ran 3.1
    // times too fast at n = 8.
    let record = run("pipe", "wcsph", 4);
    assert!(record.error() < 0.15, "profile L2 {}", record.error());
    assert!(record.metric("flow_error").abs() < 0.2, "flow {}", record.metric("flow_error"));
}

#[test]
fn momentum_is_conserved_where_no_external_force_acts() {
    // Measured at n = 12 (SESPH): a drift of 9.1e-8 (2.3e-8 before the sphere had its own wall
    // table), with the sphere trading 2.7 % of the momentum with the water.
    let record = run("momentum", "sesph", 12);
    assert!(record.error() < 1e-6, "momentum drift {:e}", record.error());
    assert!(record.metric("body_momentum_traded") > 0.01, "traded {}", record.metric("body_momentum_traded"));
}

#[test]
fn a_neutrally_buoyant_sphere_stays_within_a_spacing_of_its_start() {
    // The bodies case at n = 10 (1 798 particles, SESPH; 3.5 s, its sphere judged over the first
    // 2 s): its sphere of water's density at mid-depth (r = 0.05 m, two spacings) moved at most
    // 0.43 spacings from its start (every solver 0.27-0.49; at n = 20, four spacings,
    // 0.39-0.67). The target is one spacing.
    let record = run("bodies", "sesph", 10);
    let drift = record.metric("ball_drift_spacings");
    assert!(drift < 1.0, "the neutral sphere moved {drift} spacings from its start");
}

#[test]
fn the_report_command_writes_the_table_the_csv_and_the_plots() {
    let out = temp_dir("report");
    let output = tamshy(&["report", "--quick", "--case", "momentum", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", common::stderr(&output));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("validation report (quick) on "), "{stdout}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[0]
        .starts_with("case,solver,resolution,cfl,particles,steps,wall_s,gpu_ms_per_step,mass_error,error,status"));
    let solvers = SolverMethod::NAMES.len();
    assert_eq!(rows.len(), 1 + solvers * 3, "{solvers} solvers at three resolutions:\n{csv}");
    // Column 11 is the status; the metrics after it are numbers, so the row splits on commas.
    assert!(rows[1..].iter().all(|r| r.starts_with("momentum,") && r.split(',').nth(10) == Some("ok")), "{csv}");
    // DFSPH's and PBF's bodies take the exact reaction of their solves, so DFSPH keeps the momentum
    // as the state equations do (measured: 1.1-4.9e-8; with the reported pressure's reaction it
    // was 3e-4 to 1.7e-3), and PBF to the rounding of the positions its velocities are taken from
    // (measured 1.0-1.7e-6, and 1.1-1.3e-6 with no body in the box; with the reported pressure's
    // reaction 5.7e-3 to 1.2e-2).
    for (solver, bound) in [("dfsph", 1e-6), ("pbf", 1e-5)] {
        for row in rows[1..].iter().filter(|r| r.starts_with(&format!("momentum,{solver},"))) {
            let drift: f64 = row.split(',').nth(9).unwrap().parse().unwrap();
            assert!(drift < bound, "{solver}'s momentum drift {drift:e}: {row}");
        }
    }
    let markdown = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in ["## Targets", "## Momentum in a periodic box", "Convergence order", "![error_vs_time_momentum.png]"]
    {
        assert!(markdown.contains(needle), "report.md lacks {needle:?}");
    }
    for plot in ["error_vs_time_momentum.png", "momentum_drift.png"] {
        let file = std::fs::File::open(out.join(plot)).unwrap_or_else(|e| panic!("{plot}: {e}"));
        let info =
            png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap_or_else(|e| panic!("{plot}: {e}"));
        assert_eq!((info.info().width, info.info().height), (960, 640), "{plot}");
    }
}

#[test]
fn the_report_refuses_an_unknown_case_and_needs_an_output_directory() {
    let out = temp_dir("report-none");
    let output = tamshy(&["report", "--case", "no_such_case", "--out", out.to_str().unwrap()]);
    common::assert_clean_failure(&output, &["no validation case matches `no_such_case`"]);
    let output = tamshy(&["report", "--solver", "sph", "--out", out.to_str().unwrap()]);
    common::assert_clean_failure(&output, &["sph", "sesph", "wcsph", "dfsph", "pbf"]);
    let output = tamshy(&["report"]);
    assert!(!output.status.success());
    assert!(common::stderr(&output).contains("--out"), "{}", common::stderr(&output));
}

#[test]
fn the_report_runs_one_solver_when_asked() {
    let out = temp_dir("report-pbf");
    let output =
        tamshy(&["report", "--quick", "--case", "momentum", "--solver", "pbf", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", common::stderr(&output));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 3, "PBF's three resolutions:\n{csv}");
    assert!(rows.iter().all(|r| r.starts_with("momentum,pbf,")), "{csv}");
}
