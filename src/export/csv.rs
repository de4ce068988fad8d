//! CSV export (`frame_NNNNNN.csv`): the header `id,time,x,y,z,vx,vy,vz,density,pressure,mass`,
//! then one row per particle in id order. Numbers are written in the shortest form that reads
//! back to the same f32 (f64 for far-domain positions and the time), so nothing is lost.

use super::ExportFrame;
use std::io::{BufWriter, Write};
use std::path::Path;

pub const HEADER: &str = "id,time,x,y,z,vx,vy,vz,density,pressure,mass";

pub fn write(path: &Path, frame: &ExportFrame) -> std::io::Result<()> {
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "{HEADER}")?;
    for i in 0..frame.len() {
        let v = frame.velocity[i];
        write!(out, "{},{},", frame.id[i], frame.time)?;
        match &frame.position {
            super::Positions::Single(p) => write!(out, "{},{},{}", p[i][0], p[i][1], p[i][2])?,
            super::Positions::Double(p) => write!(out, "{},{},{}", p[i][0], p[i][1], p[i][2])?,
        }
        writeln!(out, ",{},{},{},{},{},{}", v[0], v[1], v[2], frame.density[i], frame.pressure[i], frame.mass)?;
    }
    out.flush()
}
