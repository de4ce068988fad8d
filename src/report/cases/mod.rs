//! The validation cases, one file each, behind one trait; each is a scene under
//! assets/scenes/validation/ that the report respaces per resolution and runs with each solver.

mod bodies;
mod cylinder_array;
mod dam_break;
mod energy;
mod hydrostatic;
mod momentum;
mod pipe;
mod poiseuille;
mod submerged_box;

use super::plot::{draw_png, Axis, Chart, Marker, Scale, Series};
use super::run::Run;
use super::{Mode, RunRecord};
use crate::scene::{catalogue, Scene, SolverMethod};
use anyhow::Result;
use std::path::{Path, PathBuf};

/// The resolutions and time-step factors a case runs at.
pub struct Plan {
    pub resolutions: &'static [u32],
    pub cfls: &'static [f64],
}

/// A bound the case's error should meet at the finest resolution of the quick plan.
pub struct Target {
    pub bound: f64,
    pub statement: &'static str,
}

/// A bound one of the case's metrics should meet at the finest resolution of the quick plan,
/// beside the headline error's.
pub struct MetricTarget {
    pub metric: &'static str,
    pub bound: f64,
    pub statement: &'static str,
}

/// One named figure of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    pub name: String,
    pub value: f64,
}

/// A sampled curve of a run, for the case's own plots.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// What a case measured on one run: its headline error, every figure behind it, and curves.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    pub error: f64,
    pub metrics: Vec<Metric>,
    pub curves: Vec<Curve>,
}

impl Measurement {
    pub fn curve(&self, name: &str) -> Option<&Curve> {
        self.curves.iter().find(|c| c.name == name)
    }
}

pub fn metric(name: &str, value: f64) -> Metric {
    Metric { name: name.to_owned(), value }
}

pub trait Case {
    /// File stem under assets/scenes/validation and the `case` column of results.csv.
    fn id(&self) -> &'static str;
    fn title(&self) -> &'static str;
    /// What a resolution counts, e.g. "particles per column width a".
    fn resolution_meaning(&self) -> &'static str;
    /// How the headline error is defined.
    fn error_definition(&self) -> &'static str;
    fn target(&self) -> Option<Target>;
    /// Bounds on named metrics, listed with the target.
    fn metric_targets(&self) -> Vec<MetricTarget> {
        Vec::new()
    }
    fn plan(&self, mode: Mode) -> Plan;
    /// The length the resolution divides into the particle spacing.
    fn length(&self, base: &Scene) -> f64;
    /// The base scene at `spacing`: by default a periodic axis keeps its number of layers (and
    /// so changes length); a case whose geometry is fixed in the period keeps it.
    fn respaced(&self, base: &Scene, spacing: f64) -> Scene {
        base.with_spacing(spacing)
    }
    /// Runs the simulation to the times it needs and measures.
    fn measure(&self, run: &mut Run) -> Result<Measurement>;
    /// The case's own plots into `dir` from the finest successful run of each solver; returns
    /// the files written.
    fn plots(&self, finest: &[&RunRecord], dir: &Path) -> Result<Vec<PathBuf>>;
}

/// Every case, in report order.
pub fn all() -> Vec<Box<dyn Case>> {
    vec![
        Box::new(hydrostatic::Hydrostatic),
        Box::new(submerged_box::SubmergedBox),
        Box::new(bodies::Bodies),
        Box::new(dam_break::DamBreak),
        Box::new(poiseuille::Poiseuille),
        Box::new(pipe::Pipe),
        Box::new(cylinder_array::CylinderArray),
        Box::new(momentum::Momentum),
        Box::new(energy::Energy),
    ]
}

/// The case's scene file as written.
pub fn base_scene(case: &dyn Case) -> Result<Scene> {
    Ok(Scene::load(&catalogue::resolve(&format!("validation/{}", case.id())))?)
}

/// The base scene at `resolution` (spacing = length / resolution), with the solver method named
/// `solver` at the scene's sound speed and the CFL number `cfl`.
pub fn scene_for(case: &dyn Case, base: &Scene, resolution: u32, solver: &str, cfl: f64) -> Result<Scene> {
    let mut scene = case.respaced(base, case.length(base) / resolution as f64);
    scene.solver.method = SolverMethod::named(solver, base.sound_speed())
        .ok_or_else(|| anyhow::anyhow!("no solver method `{solver}` (known: {:?})", SolverMethod::NAMES))?;
    scene.time.cfl = cfl;
    scene.check_spawn(&format!("validation/{}.toml", case.id()))?;
    Ok(scene)
}

/// A series without point labels.
fn series(label: impl Into<String>, points: Vec<(f64, f64)>, marker: Marker) -> Series {
    Series { label: label.into(), points, point_labels: vec![], marker }
}

fn linear(label: &str) -> Axis {
    Axis { label: label.to_owned(), scale: Scale::Linear, range: None }
}

/// The curve `name` of each finest run, as one series per solver.
fn finest_curves(finest: &[&RunRecord], name: &str, marker: Marker) -> Vec<Series> {
    finest
        .iter()
        .filter_map(|record| {
            let curve = record.outcome.as_ref().ok()?.curve(name)?;
            Some(series(record.label(), curve.points.clone(), marker))
        })
        .collect()
}

/// Draws `chart` into `dir/file` at the report's plot size and returns the path.
fn draw(chart: &Chart, dir: &Path, file: &str) -> Result<PathBuf> {
    let path = dir.join(file);
    draw_png(chart, &path, super::PLOT_SIZE)?;
    Ok(path)
}
