//! What `tamshy report` writes: results.csv (one row per run), the plots, and report.md (the
//! tables, convergence orders and targets, with the plots inline).

use super::cases::{self, Case};
use super::metrics::convergence_order;
use super::plot::{draw_png, Axis, Chart, Marker, Scale, Series};
use super::{Mode, Report, RunRecord, PLOT_SIZE};
use crate::bench::report::csv_field;
use crate::scene::SolverMethod;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes everything into `dir` (created if missing); returns the files written.
pub fn write_report(report: &Report, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut written = Vec::new();
    let csv = dir.join("results.csv");
    std::fs::write(&csv, results_csv(&report.records)).with_context(|| format!("cannot write {}", csv.display()))?;
    written.push(csv);
    let mut markdown = header(report);
    for case in cases::all() {
        let records: Vec<&RunRecord> = report.records.iter().filter(|r| r.case == case.id()).collect();
        if records.is_empty() {
            continue;
        }
        let mut plots = vec![error_against_time(case.as_ref(), &records, dir)?];
        plots.extend(case.plots(&finest(case.as_ref(), report.mode, &records), dir)?);
        markdown.push_str(&case_section(case.as_ref(), &records, &plots));
        written.extend(plots);
    }
    let path = dir.join("report.md");
    std::fs::write(&path, markdown).with_context(|| format!("cannot write {}", path.display()))?;
    written.push(path);
    Ok(written)
}

/// A number in a table: 4 significant digits, "–" when there is none.
fn cell(value: f64) -> String {
    if !value.is_finite() {
        return "–".into();
    }
    if value == 0.0 || (1e-3..1e4).contains(&value.abs()) {
        format!("{value:.4}").trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{value:.3e}")
    }
}

/// The metric names of `records`, in order of first appearance.
fn metric_names(records: &[&RunRecord]) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for metric in records.iter().filter_map(|r| r.outcome.as_ref().ok()).flat_map(|m| &m.metrics) {
        if !names.contains(&metric.name) {
            names.push(metric.name.clone());
        }
    }
    names
}

fn status(record: &RunRecord) -> String {
    match &record.outcome {
        Ok(_) => "ok".into(),
        Err(message) => format!("failed: {message}"),
    }
}

fn results_csv(records: &[RunRecord]) -> String {
    let all: Vec<&RunRecord> = records.iter().collect();
    let names = metric_names(&all);
    let mut out =
        String::from("case,solver,resolution,cfl,particles,steps,wall_s,gpu_ms_per_step,mass_error,error,status");
    for name in &names {
        let _ = write!(out, ",{name}");
    }
    out.push('\n');
    for r in records {
        let gpu = r.gpu_step_seconds.map_or(String::new(), |s| format!("{:.6}", 1e3 * s));
        let status = csv_field(&status(r));
        let _ = write!(
            out,
            "{},{},{},{},{},{},{:.3},{gpu},{:e},{:e},{status}",
            r.case,
            r.solver.name(),
            r.resolution,
            r.cfl,
            r.particles,
            r.steps,
            r.wall_seconds,
            r.mass_error,
            r.error()
        );
        for name in &names {
            let value = r.metric(name);
            let _ = if value.is_finite() { write!(out, ",{value:e}") } else { write!(out, ",") };
        }
        out.push('\n');
    }
    out
}

/// The series of a case, in run order: one per solver and CFL number.
fn series_labels(records: &[&RunRecord]) -> Vec<String> {
    let mut labels: Vec<String> = Vec::new();
    for r in records {
        if !labels.contains(&r.series_label()) {
            labels.push(r.series_label());
        }
    }
    labels
}

fn error_against_time(case: &dyn Case, records: &[&RunRecord], dir: &Path) -> Result<PathBuf> {
    let series = series_labels(records)
        .into_iter()
        .map(|label| {
            let runs: Vec<&&RunRecord> =
                records.iter().filter(|r| r.series_label() == label && r.error().is_finite()).collect();
            Series {
                points: runs.iter().map(|r| (r.wall_seconds, r.error())).collect(),
                point_labels: runs.iter().map(|r| format!("n={}", r.resolution)).collect(),
                marker: Marker::LineAndPoints,
                label,
            }
        })
        .collect();
    let chart = Chart {
        title: format!("{}: error against wall time", case.title()),
        x: Axis { label: "wall time (s)".into(), scale: Scale::Log, range: None },
        y: Axis { label: "error".into(), scale: Scale::Log, range: None },
        series,
    };
    let path = dir.join(format!("error_vs_time_{}.png", case.id()));
    draw_png(&chart, &path, PLOT_SIZE)?;
    Ok(path)
}

/// For each solver, the finest successful run at the plan's last CFL number.
fn finest<'a>(case: &dyn Case, mode: Mode, records: &[&'a RunRecord]) -> Vec<&'a RunRecord> {
    let cfl = case.plan(mode).cfls.last().copied();
    SolverMethod::NAMES
        .iter()
        .filter_map(|&solver| {
            records
                .iter()
                .filter(|r| r.solver.name() == solver && Some(r.cfl) == cfl && r.outcome.is_ok())
                .max_by_key(|r| r.resolution)
                .copied()
        })
        .collect()
}

fn header(report: &Report) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Validation report ({})\n", report.mode.name());
    let _ = writeln!(out, "- adapter: {}", report.adapter);
    let _ = writeln!(out, "- runs: {}, total wall time {:.1} s", report.records.len(), report.wall_seconds);
    let _ = writeln!(
        out,
        "- wall time is the time spent stepping, readbacks for measuring excluded; GPU ms/step is the median \
         of three steps timed with timestamp queries after the run (blank where the adapter has none)"
    );
    let _ = writeln!(out, "- mass error: the fraction of particles not finite and inside the box at the end\n");
    out.push_str(&targets(report));
    out.push_str(&incompressible_against_wcsph(report));
    out
}

/// Per case, whether each solver without a sound speed (DFSPH, PBF) reaches the error of WCSPH's
/// finest run in less wall time: its fastest run at that error or better, against WCSPH's.
fn incompressible_against_wcsph(report: &Report) -> String {
    let mut out = String::from(
        "## The same error for less wall time?\n\nFor each case, WCSPH's finest run against the fastest run of \
         each incompressible solver whose error is at most WCSPH's (any resolution, the plan's last CFL \
         number). It holds where that run took less wall time.\n\n\
         | case | solver | WCSPH's finest run | the fastest run at that error or better | holds |\n|---|---|---|---|---|\n",
    );
    for case in cases::all() {
        let cfl = case.plan(report.mode).cfls.last().copied();
        let runs = |solver: &str| -> Vec<&RunRecord> {
            report
                .records
                .iter()
                .filter(|r| r.case == case.id() && r.solver.name() == solver && Some(r.cfl) == cfl)
                .collect()
        };
        let wcsph = runs("wcsph");
        if wcsph.is_empty() {
            continue;
        }
        let reference = wcsph.iter().filter(|r| r.error().is_finite()).max_by_key(|r| r.resolution);
        for method in SolverMethod::NAMES
            .into_iter()
            .filter(|&name| SolverMethod::named(name, 1.0).is_some_and(|m| !m.has_sound_speed()))
        {
            let candidates = runs(method);
            if candidates.is_empty() {
                continue;
            }
            let Some(reference) = reference else {
                let _ = writeln!(out, "| {} | {method} | no finished run | – | – |", case.title());
                continue;
            };
            let (e, t) = (reference.error(), reference.wall_seconds);
            let fastest = candidates
                .iter()
                .filter(|r| r.error().is_finite() && r.error() <= e)
                .min_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
            let (found, holds) = match fastest {
                Some(r) => (
                    format!(
                        "n = {}: {} in {} s ({:.2}x WCSPH's time)",
                        r.resolution,
                        cell(r.error()),
                        cell(r.wall_seconds),
                        r.wall_seconds / t
                    ),
                    yes_no(r.wall_seconds < t),
                ),
                None => {
                    let best = candidates
                        .iter()
                        .filter(|r| r.error().is_finite())
                        .map(|r| r.error())
                        .fold(f64::INFINITY, f64::min);
                    let failed = candidates.iter().filter(|r| r.outcome.is_err()).count();
                    let mut text = format!("none (its best: {})", cell(best));
                    if failed > 0 {
                        let _ = write!(text, "; {failed} of {} runs failed", candidates.len());
                    }
                    (text, "no")
                }
            };
            let _ = writeln!(
                out,
                "| {} | {method} | n = {}: {} in {} s | {found} | {holds} |",
                case.title(),
                reference.resolution,
                cell(e),
                cell(t)
            );
        }
    }
    out.push('\n');
    out
}

/// The cases' targets, each with what this report measured.
fn targets(report: &Report) -> String {
    let mut out = String::from("## Targets\n\n| target | solver | measured | met |\n|---|---|---|---|\n");
    for case in cases::all() {
        let records: Vec<&RunRecord> = report.records.iter().filter(|r| r.case == case.id()).collect();
        if records.is_empty() {
            continue;
        }
        let resolution = case.plan(Mode::Quick).resolutions.last().copied();
        let cfl = case.plan(report.mode).cfls.last().copied();
        // One row per solver: its finest run's `value` against `bound`, shown by `shown`.
        let mut rows =
            |statement: &str, bound: f64, value: &dyn Fn(&RunRecord) -> f64, shown: &dyn Fn(f64) -> String| {
                for solver in SolverMethod::NAMES {
                    let run = records
                        .iter()
                        .find(|r| r.solver.name() == solver && Some(r.resolution) == resolution && Some(r.cfl) == cfl);
                    let (measured, met) = match run {
                        Some(r) if value(r).is_finite() => {
                            (format!("{} at n = {}", shown(value(r)), r.resolution), yes_no(value(r) <= bound))
                        }
                        Some(r) => (status(r), "no"),
                        None => ("not run".into(), "–"),
                    };
                    let _ = writeln!(out, "| {statement} | {solver} | {measured} | {met} |");
                }
            };
        if let Some(target) = case.target() {
            rows(target.statement, target.bound, &|r| r.error(), &percent);
        }
        for target in case.metric_targets() {
            rows(target.statement, target.bound, &|r| r.metric(target.metric), &|v| {
                format!("{} = {v:.3}", target.metric)
            });
        }
        for label in series_labels(&records) {
            let errors: Vec<f64> = records.iter().filter(|r| r.series_label() == label).map(|r| r.error()).collect();
            let decreasing = errors.len() >= 2 && errors.windows(2).all(|w| w[1] < w[0]);
            let shown: Vec<String> = errors.iter().map(|&e| cell(e)).collect();
            let _ = writeln!(
                out,
                "| {}: error decreasing with resolution | {label} | {} | {} |",
                case.title(),
                shown.join(" → "),
                yes_no(decreasing)
            );
        }
    }
    out.push('\n');
    out
}

fn percent(value: f64) -> String {
    format!("{:.2}%", 100.0 * value)
}

fn yes_no(ok: bool) -> &'static str {
    if ok {
        "yes"
    } else {
        "no"
    }
}

fn case_section(case: &dyn Case, records: &[&RunRecord], plots: &[PathBuf]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "## {}\n", case.title());
    let _ = writeln!(out, "- scene: assets/scenes/validation/{}.toml", case.id());
    let _ = writeln!(out, "- resolution n: {}", case.resolution_meaning());
    let _ = writeln!(out, "- error: {}\n", case.error_definition());
    let names = metric_names(records);
    let mut head = String::from("| solver | CFL | n | particles | steps | wall s | GPU ms/step | mass error | error |");
    let mut rule = String::from("|---|---|---|---|---|---|---|---|---|");
    for name in &names {
        let _ = write!(head, " {name} |");
        rule.push_str("---|");
    }
    let _ = writeln!(out, "{head}\n{rule}");
    for r in records {
        let gpu = r.gpu_step_seconds.map_or("–".into(), |s| cell(1e3 * s));
        let error = match &r.outcome {
            Ok(m) => cell(m.error),
            Err(message) => format!("failed: {}", message.chars().take(160).collect::<String>()),
        };
        let _ = write!(
            out,
            "| {} | {} | {} | {} | {} | {} | {gpu} | {} | {error} |",
            r.solver.name(),
            r.cfl,
            r.resolution,
            r.particles,
            r.steps,
            cell(r.wall_seconds),
            cell(r.mass_error)
        );
        for name in &names {
            let _ = write!(out, " {} |", cell(r.metric(name)));
        }
        out.push('\n');
    }
    out.push_str("\nConvergence order p (error ∝ n^−p, least-squares over the resolutions): ");
    let orders: Vec<String> = series_labels(records)
        .into_iter()
        .map(|label| {
            let runs: Vec<&&RunRecord> = records.iter().filter(|r| r.series_label() == label).collect();
            let n: Vec<f64> = runs.iter().map(|r| r.resolution as f64).collect();
            let e: Vec<f64> = runs.iter().map(|r| r.error()).collect();
            format!("{label}: {}", convergence_order(&n, &e).map_or("–".into(), |p| format!("{p:.2}")))
        })
        .collect();
    let _ = writeln!(out, "{}.\n", orders.join("; "));
    for plot in plots {
        let name = plot.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let _ = writeln!(out, "![{name}]({name})\n");
    }
    out
}
