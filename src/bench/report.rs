//! How benchmark results are shown and stored: a plain-text block per measured count (what
//! `tamshy bench-step` prints), and for a whole run the Markdown tables BENCHMARKS.md quotes, CSV
//! files and JSON.

use super::machine::Machine;
use super::measurement::{Measurement, Outcome};
use super::suite::SuiteReport;
use crate::sim::PassTimings;
use serde::Serialize;
use std::fmt::Write;

/// An integer with thin groups of three digits: 1 048 576.
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, digit) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(digit);
    }
    out
}

/// `part` as a percentage of `whole`.
fn percent(part: f64, whole: f64) -> f64 {
    100.0 * part / whole
}

/// The per-pass table of one profiled step, with each stage's share of the summed pass times.
fn passes_text(passes: Option<&PassTimings>, profiled_steps: u32, wall_ms_per_step: f64) -> String {
    let Some(passes) = passes else {
        return "  GPU time per pass: not measured (the adapter has no timestamp queries)\n".to_string();
    };
    let total = passes.total_seconds();
    let mut out = format!("  GPU time per pass (timestamp queries, median of {profiled_steps} profiled steps):\n");
    let _ = writeln!(out, "    {:<16} {:>10} {:>7}", "stage", "ms", "share");
    for stage in &passes.stages {
        let _ = writeln!(
            out,
            "    {:<16} {:>10.3} {:>6.1}%",
            stage.stage,
            1e3 * stage.seconds,
            percent(stage.seconds, total)
        );
    }
    let _ = writeln!(out, "    {:<16} {:>10.3} (wall clock per step: {wall_ms_per_step:.3} ms)", "sum", 1e3 * total);
    out
}

/// What one count's measurement found, as `tamshy bench-step` prints it.
pub fn measurement_text(m: &Measurement) -> String {
    let gpu = &m.gpu;
    let mut out = format!(
        "{}: {} particles (asked for {}), {:.1} neighbours per particle within h (spawned state, counted on the CPU)\n",
        m.scene,
        grouped(m.particles as u64),
        grouped(m.requested_particles as u64),
        m.neighbours_per_particle
    );
    let batches: Vec<String> = gpu.batch_ms_per_step.iter().map(|ms| format!("{ms:.3}")).collect();
    let _ = writeln!(
        out,
        "  GPU step: {:.3} ms (median of {} batches of {} steps after {} warm-up steps; batches: {})",
        gpu.ms_per_step,
        gpu.batch_ms_per_step.len(),
        gpu.steps_per_batch,
        gpu.warmup_steps,
        batches.join(" ")
    );
    let _ = writeln!(
        out,
        "  throughput: {:.3e} particle-steps/s, {:.3e} neighbour interactions/s",
        m.particle_steps_per_second, m.neighbour_interactions_per_second
    );
    let memory = &m.memory;
    let _ = writeln!(
        out,
        "  memory: {:.1} B per particle in all ({} B per particle of particle buffers + {} B of grid; target <= 150 B)",
        memory.bytes_per_particle,
        memory.per_particle_buffer_bytes,
        grouped(memory.grid_bytes)
    );
    if let Some(reference) = &m.reference {
        let _ = writeln!(
            out,
            "  CPU reference: {:.3} ms per step (median of {} steps), {:.3e} particle-steps/s; GPU / CPU = {:.2}",
            reference.timing.ms_per_step,
            reference.timing.step_ms.len(),
            reference.particle_steps_per_second,
            reference.gpu_speedup
        );
    }
    if let Some(render) = &m.render {
        let _ = writeln!(
            out,
            "  renderer: {:.2} frames/s with sprites, {:.2} with points, {:.2} with the liquid surface, at {}x{} (medians of {} frames)",
            render.frames_per_second,
            render.points_frames_per_second,
            render.surface_frames_per_second,
            render.width,
            render.height,
            render.frame_ms.len()
        );
    }
    out + &passes_text(gpu.passes.as_ref(), gpu.profiled_steps, gpu.ms_per_step)
}

/// `tamshy bench-step --json`: the machine, then the measurement's fields at the top level.
pub fn measurement_json(machine: &Machine, measurement: &Measurement) -> String {
    #[derive(Serialize)]
    struct Document<'a> {
        machine: &'a Machine,
        #[serde(flatten)]
        measurement: &'a Measurement,
    }
    serde_json::to_string_pretty(&Document { machine, measurement }).expect("figures serialise") + "\n"
}

fn optional(value: Option<f64>, format: impl Fn(f64) -> String) -> String {
    value.map_or_else(|| "—".to_string(), format)
}

/// The machine, the per-count table, the per-pass table, the scaling fit and the comparison
/// with the CPU reference, in Markdown.
pub fn suite_markdown(report: &SuiteReport) -> String {
    let machine = &report.machine;
    let mut out = String::new();
    let _ = writeln!(out, "| Machine | |\n|---|---|");
    let _ = writeln!(out, "| Adapter | {} |", machine.adapter);
    let _ = writeln!(out, "| GPU | {} ({}, {}) |", machine.gpu_name, machine.backend, machine.device_type);
    let _ = writeln!(out, "| Driver | {} |", machine.driver);
    let _ = writeln!(out, "| Timestamp queries | {} |", if machine.timestamps { "yes" } else { "no" });
    let _ = writeln!(out, "| Workgroup size (particle passes) | {} |", machine.workgroup_size);
    let _ = writeln!(out, "| CPU | {}, {} threads |", machine.cpu, machine.cpu_threads);
    let _ = writeln!(out, "| Date | {} |", machine.date);
    let _ = writeln!(out, "| Scene | {} |\n", report.scene);
    out += &step_table(report);
    out += &passes_table(report);
    out += &scaling_text(report);
    out += &reference_text(report);
    out
}

fn step_table(report: &SuiteReport) -> String {
    let mut out = String::from(
        "| N asked | particles | neighbours / particle | GPU ms / step | particle-steps / s | neighbour \
         interactions / s | CPU ref ms / step | CPU particle-steps / s | GPU / CPU | B / particle | render fps \
         1280×720 (sprites / points / surface) |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for outcome in &report.outcomes {
        match outcome {
            Outcome::Measured(m) => {
                let reference = m.reference.as_ref();
                let _ = writeln!(
                    out,
                    "| {} | {} | {:.1} | {:.2} | {:.3e} | {:.3e} | {} | {} | {} | {:.1} | {} |",
                    grouped(m.requested_particles as u64),
                    grouped(m.particles as u64),
                    m.neighbours_per_particle,
                    m.gpu.ms_per_step,
                    m.particle_steps_per_second,
                    m.neighbour_interactions_per_second,
                    optional(reference.map(|r| r.timing.ms_per_step), |v| format!("{v:.2}")),
                    optional(reference.map(|r| r.particle_steps_per_second), |v| format!("{v:.3e}")),
                    optional(reference.map(|r| r.gpu_speedup), |v| format!("{v:.2}")),
                    m.memory.bytes_per_particle,
                    m.render.as_ref().map_or_else(
                        || "—".to_string(),
                        |r| {
                            let (sprites, points) = (r.frames_per_second, r.points_frames_per_second);
                            format!("{sprites:.2} / {points:.2} / {:.2}", r.surface_frames_per_second)
                        }
                    ),
                );
            }
            Outcome::Skipped(s) => {
                let _ = writeln!(
                    out,
                    "| {} | skipped: {} | | | | | | | | | |",
                    grouped(s.requested_particles as u64),
                    s.reason
                );
            }
        }
    }
    out + "\n"
}

fn passes_table(report: &SuiteReport) -> String {
    let profiled: Vec<(&Measurement, &PassTimings)> =
        report.measured().filter_map(|m| Some((m, m.gpu.passes.as_ref()?))).collect();
    let Some((_, first)) = profiled.first() else {
        return "GPU time per pass: not measured (the adapter has no timestamp queries).\n\n".to_string();
    };
    let mut out = String::from("GPU time per pass, ms (share of the summed passes), median of the profiled steps:\n\n");
    let header: Vec<String> = profiled.iter().map(|(m, _)| grouped(m.particles as u64)).collect();
    let _ = writeln!(out, "| stage | {} |", header.join(" | "));
    let _ = writeln!(out, "|---|{}", "---:|".repeat(profiled.len()));
    for stage in &first.stages {
        let cells: Vec<String> = profiled
            .iter()
            .map(|(_, passes)| {
                optional(passes.seconds_of(&stage.stage), |s| {
                    format!("{:.3} ({:.1} %)", 1e3 * s, percent(s, passes.total_seconds()))
                })
            })
            .collect();
        let _ = writeln!(out, "| {} | {} |", stage.stage, cells.join(" | "));
    }
    let sums: Vec<String> = profiled.iter().map(|(_, p)| format!("{:.3}", 1e3 * p.total_seconds())).collect();
    let _ = writeln!(out, "| sum of passes | {} |", sums.join(" | "));
    let walls: Vec<String> = profiled.iter().map(|(m, _)| format!("{:.3}", m.gpu.ms_per_step)).collect();
    let _ = writeln!(out, "| wall clock per step | {} |", walls.join(" | "));
    out + "\n"
}

fn scaling_text(report: &SuiteReport) -> String {
    let measured: Vec<&Measurement> = report.measured().collect();
    let (Some(smallest), Some(largest)) = (measured.first(), measured.last()) else {
        return "Scaling: nothing was measured.\n\n".to_string();
    };
    let fit = |exponent: Option<f64>| optional(exponent, |k| format!("N^{k:.2}"));
    format!(
        "Scaling (least squares of ln ms per step against ln N, {} to {} particles, {} counts): GPU step ∝ {}, \
         CPU reference step ∝ {}.\n\n",
        grouped(smallest.particles as u64),
        grouped(largest.particles as u64),
        measured.len(),
        fit(report.gpu_exponent),
        fit(report.reference_exponent)
    )
}

fn reference_text(report: &SuiteReport) -> String {
    let ratios: Vec<(u32, f64)> =
        report.measured().filter_map(|m| Some((m.particles, m.reference.as_ref()?.gpu_speedup))).collect();
    if ratios.is_empty() {
        return "First bar (GPU particle-steps/s above the CPU reference's): not measured.\n".to_string();
    }
    let listed: Vec<String> = ratios.iter().map(|(n, r)| format!("{r:.2}× at {}", grouped(*n as u64))).collect();
    let missed: Vec<String> = ratios.iter().filter(|(_, r)| *r <= 1.0).map(|(n, _)| grouped(*n as u64)).collect();
    let verdict = if missed.is_empty() {
        "met at every count measured".to_string()
    } else {
        format!("NOT met at {}", missed.join(", "))
    };
    format!(
        "First bar (GPU particle-steps/s above the CPU reference's, same N, same run): {verdict}; GPU / CPU = {}.\n",
        listed.join(", ")
    )
}

/// Quotes a CSV field that holds a comma, quote or line break.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

pub const STEP_CSV_HEADER: &str = "requested_particles,status,particles,neighbours_per_particle,gpu_ms_per_step,\
particle_steps_per_second,neighbour_interactions_per_second,reference_ms_per_step,reference_particle_steps_per_second,\
gpu_speedup,bytes_per_particle,render_fps,points_render_fps,surface_render_fps,reason";

/// One row per requested count (`STEP_CSV_HEADER`); a skipped count has only its reason.
pub fn step_csv(report: &SuiteReport) -> String {
    let mut out = format!("{STEP_CSV_HEADER}\n");
    let value = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    for outcome in &report.outcomes {
        match outcome {
            Outcome::Measured(m) => {
                let reference = m.reference.as_ref();
                let _ = writeln!(
                    out,
                    "{},measured,{},{},{},{},{},{},{},{},{},{},{},{},",
                    m.requested_particles,
                    m.particles,
                    m.neighbours_per_particle,
                    m.gpu.ms_per_step,
                    m.particle_steps_per_second,
                    m.neighbour_interactions_per_second,
                    value(reference.map(|r| r.timing.ms_per_step)),
                    value(reference.map(|r| r.particle_steps_per_second)),
                    value(reference.map(|r| r.gpu_speedup)),
                    m.memory.bytes_per_particle,
                    value(m.render.as_ref().map(|r| r.frames_per_second)),
                    value(m.render.as_ref().map(|r| r.points_frames_per_second)),
                    value(m.render.as_ref().map(|r| r.surface_frames_per_second)),
                );
            }
            Outcome::Skipped(s) => {
                let _ = writeln!(out, "{},skipped,,,,,,,,,,,,,{}", s.requested_particles, csv_field(&s.reason));
            }
        }
    }
    out
}

/// One row per measured count and stage: `particles,stage,gpu_ms`.
pub fn passes_csv(report: &SuiteReport) -> String {
    let mut out = String::from("particles,stage,gpu_ms\n");
    for m in report.measured() {
        for stage in m.gpu.passes.iter().flat_map(|p| &p.stages) {
            let _ = writeln!(out, "{},{},{}", m.particles, csv_field(&stage.stage), 1e3 * stage.seconds);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_grouped_in_threes() {
        assert_eq!(grouped(0), "0");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(16_384), "16 384");
        assert_eq!(grouped(1_048_576), "1 048 576");
    }

    #[test]
    fn csv_fields_with_commas_are_quoted() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a, b"), "\"a, b\"");
        assert_eq!(csv_field("say \"x\", y"), "\"say \"\"x\"\", y\"");
    }
}
