//! Particle exports written by `tamshy run --export FORMAT --out DIR`: one file per exported
//! frame (`frame_NNNNNN.vtu`, `.ply` or `.csv`, NNNNNN the statistics row), in formats that
//! post-processors read as they are: VTK XML unstructured grids with a `.pvd` time collection for
//! ParaView (vtk.rs), binary PLY point clouds for Blender and Houdini (ply.rs), CSV for scripts
//! (csv.rs).
//!
//! Every format carries the same per-particle fields, particles in id order (the spawn order,
//! stable across the run): position in the scene file's coordinates, velocity, density and
//! pressure of the last step, mass, id; and per frame the simulated time and the smoothing
//! length h. Positions are the f32 values the simulation holds where the domain starts at the
//! file's zero, and stored as f32; elsewhere they are origin + offset computed and stored in f64,
//! so that a far domain keeps its resolution.

pub mod csv;
pub mod ply;
pub mod vtk;

use crate::output::{prepare_directory, NumberedFiles};
use crate::scene::Scene;
use crate::sim::{Checkpoint, ParticleSnapshot, World};
use anyhow::{bail, Context, Result};
use std::path::PathBuf;

/// The files of an export: the numbered frames and VTK's time collection.
pub const EXPORT_FILES: NumberedFiles = NumberedFiles {
    prefix: "frame_",
    digits: 6,
    extensions: &["vtu", "ply", "csv"],
    companions: &[vtk::COLLECTION_FILE],
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// VTK XML unstructured grid (.vtu, binary base64) and a .pvd time collection: ParaView.
    Vtk,
    /// Binary little-endian PLY point cloud with attributes: Blender, Houdini, MeshLab.
    Ply,
    /// Comma-separated values with a header row: scripts, spreadsheets.
    Csv,
}

impl ExportFormat {
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Vtk => "vtu",
            ExportFormat::Ply => "ply",
            ExportFormat::Csv => "csv",
        }
    }
}

/// Positions as a format stores them (see the module comment for which).
pub enum Positions {
    /// The simulation's own f32 values (the domain starts at the file's zero).
    Single(Vec<[f32; 3]>),
    /// origin + offset in f64 (a domain away from the file's zero).
    Double(Vec<[f64; 3]>),
}

/// One frame's particles in id order, with what a post-processor needs beside them.
pub struct ExportFrame {
    pub scene: String,
    /// The statistics row this frame is (0 = the initial state).
    pub frame: u32,
    pub time: f64,
    pub smoothing_length: f64,
    pub mass: f32,
    pub id: Vec<u32>,
    pub position: Positions,
    pub velocity: Vec<[f32; 3]>,
    pub density: Vec<f32>,
    pub pressure: Vec<f32>,
    /// The World's whole state, which a VTK export carries so that the frame can be resumed,
    /// with the run's seconds per row (0 for a run of `--steps`).
    pub checkpoint: Option<(Checkpoint, f64)>,
}

impl ExportFrame {
    pub fn new(scene: &Scene, frame: u32, snapshot: &ParticleSnapshot) -> Self {
        let mut order: Vec<usize> = (0..snapshot.id.len()).collect();
        order.sort_unstable_by_key(|&i| snapshot.id[i]);
        let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
        let position = if snapshot.origin == glam::DVec3::ZERO {
            Positions::Single(order.iter().map(|&i| xyz(snapshot.position[i])).collect())
        } else {
            Positions::Double(order.iter().map(|&i| snapshot.file_position(i).to_array()).collect())
        };
        Self {
            scene: scene.name.clone(),
            frame,
            time: snapshot.time,
            smoothing_length: scene.smoothing_length(),
            mass: scene.particle_mass() as f32,
            id: order.iter().map(|&i| snapshot.id[i]).collect(),
            position,
            velocity: order.iter().map(|&i| xyz(snapshot.velocity[i])).collect(),
            density: order.iter().map(|&i| snapshot.density[i]).collect(),
            pressure: order.iter().map(|&i| snapshot.pressure[i]).collect(),
            checkpoint: None,
        }
    }

    pub fn len(&self) -> usize {
        self.id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Particle `i`'s position (in id order) as f64, whichever precision is stored.
    pub fn position_f64(&self, i: usize) -> [f64; 3] {
        match &self.position {
            Positions::Single(p) => p[i].map(f64::from),
            Positions::Double(p) => p[i],
        }
    }
}

/// What a run exports, where and how often.
#[derive(Clone, Debug)]
pub struct ExportOptions {
    pub format: ExportFormat,
    pub dir: PathBuf,
    /// Export every this many frames (rows), starting with frame 0.
    pub every: u32,
    /// Replace the files an earlier export left in `dir` (otherwise they are refused).
    pub overwrite: bool,
    /// Also write the World's whole state into every frame, for `--resume` (VTK only).
    pub with_state: bool,
}

/// The export of one run: its options and (for VTK) the frames written so far.
pub struct Exporter {
    options: ExportOptions,
    /// Simulated seconds per frame (row), or 0 where the rows are counted in steps: what a state
    /// records so that a resumed run goes on with the same rows.
    row_interval: f64,
    /// (time, file name) of every frame written, for VTK's collection.
    written: Vec<(f64, String)>,
}

impl Exporter {
    /// Makes the directory ready (created if missing; an earlier export's files refused, or
    /// removed with `overwrite`) before any simulation work, for a run of `row_interval`
    /// simulated seconds per frame (0: frames counted in steps).
    pub fn create(options: &ExportOptions, row_interval: f64) -> Result<Self> {
        if options.with_state && options.format != ExportFormat::Vtk {
            bail!("--with-state: only VTK frames carry the state (use --export vtk)");
        }
        prepare_directory(&options.dir, "--out", Some(EXPORT_FILES), options.overwrite)?;
        let options = ExportOptions { every: options.every.max(1), ..options.clone() };
        Ok(Self { options, row_interval, written: Vec::new() })
    }

    /// Whether frame `frame` is one the run exports (frame 0 and every `every`-th after it).
    pub fn is_due(&self, frame: u32) -> bool {
        frame.is_multiple_of(self.options.every)
    }

    /// Writes `world`'s particles as frame `frame`, with its state if the options ask for it.
    pub fn write_world(&mut self, world: &World, frame: u32) -> Result<PathBuf> {
        let mut exported = ExportFrame::new(world.scene(), frame, &world.read_particles());
        if self.options.with_state {
            exported.checkpoint = Some((world.checkpoint(), self.row_interval));
        }
        self.write(&exported)
    }

    /// Writes `frame` and, for VTK, rewrites the collection so that it lists every frame so far
    /// (a run that stops early still leaves a complete series).
    pub fn write(&mut self, frame: &ExportFrame) -> Result<PathBuf> {
        let format = self.options.format;
        let name = format!("frame_{:06}.{}", frame.frame, format.extension());
        let path = self.options.dir.join(&name);
        let written = match format {
            ExportFormat::Vtk => vtk::write_unstructured_grid(&path, frame),
            ExportFormat::Ply => ply::write(&path, frame),
            ExportFormat::Csv => csv::write(&path, frame),
        };
        written.with_context(|| format!("cannot write {}", path.display()))?;
        if format == ExportFormat::Vtk {
            self.written.push((frame.time, name));
            let collection = self.options.dir.join(vtk::COLLECTION_FILE);
            vtk::write_collection(&collection, &self.written)
                .with_context(|| format!("cannot write {}", collection.display()))?;
        }
        Ok(path)
    }
}
