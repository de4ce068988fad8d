//! Dam break (Martin & Moyce 1952): the surge front and the residual column height against the
//! experiments, up to T = t √(2g/a) = 3.
//!
//! Front: among the particles within h of the floor, the one farthest from the back wall that is
//! connected to it through gaps shorter than h (so a detached splash does not count), plus half a
//! spacing (a particle stands for the fluid up to s/2 around its centre): Z = x_front / a.
//! Height: the same along y among the particles within h of the back wall: H = h_column / (2a).
//! At t = 0 both measures give the column exactly (Z = 1, H = 1).

use super::{draw, finest_curves, linear, metric, series, Case, Curve, Measurement, Plan, Target};
use crate::report::metrics::{connected_reach, relative_rms, rms_difference};
use crate::report::plot::{Chart, Marker};
use crate::report::refdata::{koshizuka_oka_front, martin_moyce_front, martin_moyce_height};
use crate::report::run::{Run, Snapshot};
use crate::report::{Mode, RunRecord};
use crate::scene::Scene;
use anyhow::Result;
use std::path::{Path, PathBuf};

pub struct DamBreak;

/// The comparison runs to T = 3.
const LAST_T: f64 = 3.0;

/// The column width a.
fn column_width(scene: &Scene) -> f64 {
    let (min, max) = scene.fluid.blocks[0].shape.bounding_box();
    max.x - min.x
}

/// T = t √(2g/a) per second.
fn t_scale(scene: &Scene) -> f64 {
    (2.0 * -scene.forces.gravity.y / column_width(scene)).sqrt()
}

/// (Z, H) of a snapshot.
fn front_and_height(scene: &Scene, snapshot: &Snapshot) -> (f64, f64) {
    let (h, half) = (scene.smoothing_length(), 0.5 * scene.fluid.spacing);
    let (min, a) = (scene.domain.min, column_width(scene));
    let floor_band = snapshot.position.iter().filter(|x| x.y - min.y < h).map(|x| x.x);
    let wall_band = snapshot.position.iter().filter(|x| x.x - min.x < h).map(|x| x.y);
    let front = connected_reach(floor_band, min.x, h) + half - min.x;
    let height = connected_reach(wall_band, min.y, h) + half - min.y;
    (front / a, height / (2.0 * a))
}

/// Where a series of (T, value) has the reference's T, the value there (the runs sample
/// exactly at the tabulated times).
fn at_times(curve: &[(f64, f64)], reference: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    reference
        .iter()
        .filter_map(|&(t, expected)| {
            let simulated = curve.iter().find(|(ct, _)| (ct - t).abs() < 1e-9)?;
            Some((simulated.1, expected))
        })
        .unzip()
}

/// The curve's value at `t` by linear interpolation, its first value before its start and its
/// last after its end.
fn interpolate(curve: &[(f64, f64)], t: f64) -> f64 {
    match curve.iter().position(|&(ct, _)| ct >= t) {
        Some(0) => curve[0].1,
        Some(k) => {
            let ((t0, v0), (t1, v1)) = (curve[k - 1], curve[k]);
            v0 + (v1 - v0) * (t - t0) / (t1 - t0)
        }
        None => curve.last().map_or(f64::NAN, |p| p.1),
    }
}

/// The shift ΔT in [0, 1] (steps of 0.005) that brings the simulated front closest to the
/// reference when the experiment is taken to start ΔT late, Z_exp(T) ≈ Z(T − ΔT) (the gate's
/// release time, which the simulation, starting from a column at rest with no gate, lacks), and
/// the RMS relative error at that shift. The front is Z = 1 before the release.
fn fit_delay(front: &[(f64, f64)], reference: &[(f64, f64)]) -> (f64, f64) {
    let mut curve = vec![(0.0, 1.0)];
    curve.extend(front.iter().copied().filter(|p| p.0 > 0.0));
    (0..=200)
        .map(|k| {
            let delay = 0.005 * k as f64;
            let (simulated, expected): (Vec<f64>, Vec<f64>) =
                reference.iter().map(|&(t, z)| (interpolate(&curve, (t - delay).max(0.0)), z)).unzip();
            (delay, relative_rms(&simulated, &expected))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the shifts are not empty")
}

fn within_t(table: Vec<(f64, f64)>, factor: f64) -> Vec<(f64, f64)> {
    table.into_iter().filter(|&(t, _)| t * factor <= LAST_T + 1e-9).collect()
}

impl Case for DamBreak {
    fn id(&self) -> &'static str {
        "dam_break"
    }

    fn title(&self) -> &'static str {
        "Dam break (Martin & Moyce 1952)"
    }

    fn resolution_meaning(&self) -> &'static str {
        "particles per column width a"
    }

    fn error_definition(&self) -> &'static str {
        "RMS relative error of the surge front Z = x_front / a against Martin & Moyce's Table 2 at \
         their tabulated T = t √(2g/a) ≤ 3 (front: the farthest floor particle, within h of the floor, \
         connected to the back wall through gaps < h, plus s/2)"
    }

    fn target(&self) -> Option<Target> {
        Some(Target { bound: 0.05, statement: "dam-break front within 5% RMS of Martin & Moyce over T ≤ 3" })
    }

    fn plan(&self, mode: Mode) -> Plan {
        match mode {
            Mode::Quick => Plan { resolutions: &[8, 12, 16], cfls: &[0.4] },
            Mode::Full => Plan { resolutions: &[24, 48, 96, 192], cfls: &[0.2, 0.4] },
        }
    }

    fn length(&self, base: &Scene) -> f64 {
        column_width(base)
    }

    fn measure(&self, run: &mut Run) -> Result<Measurement> {
        let scene = run.scene().clone();
        let scale = t_scale(&scene);
        let front_table = within_t(martin_moyce_front().pairs("T", "Z")?, 1.0);
        let height_table = within_t(martin_moyce_height().pairs("tau", "H")?, std::f64::consts::SQRT_2);
        let ko_table = within_t(koshizuka_oka_front().pairs("T", "Z")?, 1.0);
        // Every tabulated T, the heights' τ as T = √2 τ.
        let mut times: Vec<f64> = front_table.iter().chain(&ko_table).map(|p| p.0).collect();
        times.extend(height_table.iter().map(|p| p.0 * std::f64::consts::SQRT_2));
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let (mut front, mut height) = (vec![], vec![]);
        for t_dimensionless in times {
            if t_dimensionless > 0.0 {
                run.advance_to(t_dimensionless / scale)?;
            }
            let (z, h) = front_and_height(&scene, &run.snapshot());
            front.push((t_dimensionless, z));
            height.push((t_dimensionless / std::f64::consts::SQRT_2, h));
        }
        let (z_mm, z_ref) = at_times(&front, &front_table);
        let (z_ko, z_ko_ref) = at_times(&front, &ko_table);
        let (h_mm, h_ref) = at_times(&height, &height_table);
        let error = relative_rms(&z_mm, &z_ref);
        let (delay_mm, delayed_mm) = fit_delay(&front, &front_table);
        let (delay_ko, delayed_ko) = fit_delay(&front, &ko_table);
        Ok(Measurement {
            error,
            metrics: vec![
                metric("front_rel_rms_mm", error),
                metric("front_rms_mm", rms_difference(&z_mm, &z_ref)),
                metric("front_rel_rms_ko", relative_rms(&z_ko, &z_ko_ref)),
                metric("front_delay_mm", delay_mm),
                metric("front_rel_rms_mm_delayed", delayed_mm),
                metric("front_delay_ko", delay_ko),
                metric("front_rel_rms_ko_delayed", delayed_ko),
                metric("height_rel_rms_mm", relative_rms(&h_mm, &h_ref)),
            ],
            curves: vec![
                Curve { name: "front".into(), points: front },
                Curve { name: "height".into(), points: height },
            ],
        })
    }

    fn plots(&self, finest: &[&RunRecord], dir: &Path) -> Result<Vec<PathBuf>> {
        let mut fronts = vec![
            series("Martin & Moyce 1952", within_t(martin_moyce_front().pairs("T", "Z")?, 1.0), Marker::Points),
            series("Koshizuka & Oka 1996", within_t(koshizuka_oka_front().pairs("T", "Z")?, 1.0), Marker::Points),
        ];
        fronts.extend(finest_curves(finest, "front", Marker::Line));
        let front_chart = Chart {
            title: "Dam break: surge front (finest runs)".into(),
            x: linear("T = t √(2g/a)"),
            y: linear("Z = x_front / a"),
            series: fronts,
        };
        let measured_heights = within_t(martin_moyce_height().pairs("tau", "H")?, std::f64::consts::SQRT_2);
        let mut heights = vec![series("Martin & Moyce 1952", measured_heights, Marker::Points)];
        heights.extend(finest_curves(finest, "height", Marker::Line));
        let height_chart = Chart {
            title: "Dam break: residual column height (finest runs)".into(),
            x: linear("τ = t √(g/a)"),
            y: linear("H = h / (2a)"),
            series: heights,
        };
        Ok(vec![draw(&front_chart, dir, "dam_break_front.png")?, draw(&height_chart, dir, "dam_break_height.png")?])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fitted_delay_undoes_a_shifted_front() {
        let front: Vec<(f64, f64)> = (1..=60).map(|k| 0.05 * k as f64).map(|t| (t, 1.0 + t * t)).collect();
        let late: Vec<(f64, f64)> =
            [0.5, 1.0, 1.5, 2.0, 2.5].iter().map(|&t: &f64| (t, 1.0 + (t - 0.2) * (t - 0.2))).collect();
        let (delay, error) = fit_delay(&front, &late);
        assert!((delay - 0.2).abs() < 1e-9, "{delay}");
        assert!(error < 1e-3, "{error}");
        assert!(
            relative_rms(
                &late.iter().map(|p| interpolate(&front, p.0)).collect::<Vec<_>>(),
                &late.iter().map(|p| p.1).collect::<Vec<_>>()
            ) > 0.05
        );
    }
}
