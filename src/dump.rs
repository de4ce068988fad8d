//! Particle dumps written by `tamshy run --dump DIR`, one file per dumped frame, particles in id
//! order (ids are the spawn order, stable across the run). Positions are in the scene file's
//! coordinates.
//!
//! CSV (`frame_000012.csv`): header `id,x,y,z,vx,vy,vz,density`, one row per particle.
//! Binary (`frame_000012.bin`), little-endian:
//!   bytes 0..8    magic `TAMSHY02`
//!   bytes 8..12   u32 particle count N
//!   bytes 12..16  u32 frame index
//!   bytes 16..24  f64 simulated time (s)
//!   bytes 24..28  u32 record size (32)
//!   bytes 28..32  u32 header size (56)
//!   bytes 32..56  f64 x, y, z of the origin: the domain's lower corner (m)
//!   then N records of 32 bytes: u32 id, f32 x, y, z relative to the origin, f32 vx, vy, vz,
//!   f32 density. (The origin keeps a domain far from the file's zero resolved: add it in f64.)

use crate::output::NumberedFiles;
use crate::sim::ParticleSnapshot;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const MAGIC: &[u8; 8] = b"TAMSHY02";
pub const RECORD_SIZE: u32 = 32;
pub const HEADER_SIZE: u32 = 56;

/// The dump files of a run, for `--overwrite` and the stale-file check.
pub const DUMP_FILES: NumberedFiles = NumberedFiles { prefix: "frame_", digits: 6, extensions: &["csv", "bin"] };

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum DumpFormat {
    Csv,
    Bin,
}

impl DumpFormat {
    fn extension(self) -> &'static str {
        match self {
            DumpFormat::Csv => "csv",
            DumpFormat::Bin => "bin",
        }
    }
}

/// Indices of the snapshot's particles in id order.
fn id_order(snapshot: &ParticleSnapshot) -> Vec<usize> {
    let mut order: Vec<usize> = (0..snapshot.id.len()).collect();
    order.sort_unstable_by_key(|&i| snapshot.id[i]);
    order
}

pub fn write_dump(dir: &Path, frame: u32, snapshot: &ParticleSnapshot, format: DumpFormat) -> std::io::Result<PathBuf> {
    let path = dir.join(format!("frame_{frame:06}.{}", format.extension()));
    let mut out = BufWriter::new(std::fs::File::create(&path)?);
    let order = id_order(snapshot);
    match format {
        DumpFormat::Csv => {
            writeln!(out, "id,x,y,z,vx,vy,vz,density")?;
            for i in order {
                let v = snapshot.velocity[i];
                writeln!(
                    out,
                    "{},{},{},{},{},{}",
                    snapshot.id[i],
                    csv_position(snapshot, i),
                    v[0],
                    v[1],
                    v[2],
                    snapshot.density[i]
                )?;
            }
        }
        DumpFormat::Bin => {
            out.write_all(MAGIC)?;
            out.write_all(&(snapshot.id.len() as u32).to_le_bytes())?;
            out.write_all(&frame.to_le_bytes())?;
            out.write_all(&snapshot.time.to_le_bytes())?;
            out.write_all(&RECORD_SIZE.to_le_bytes())?;
            out.write_all(&HEADER_SIZE.to_le_bytes())?;
            for coordinate in snapshot.origin.to_array() {
                out.write_all(&coordinate.to_le_bytes())?;
            }
            for i in order {
                out.write_all(&snapshot.id[i].to_le_bytes())?;
                for value in snapshot.position[i][..3].iter().chain(&snapshot.velocity[i][..3]) {
                    out.write_all(&value.to_le_bytes())?;
                }
                out.write_all(&snapshot.density[i].to_le_bytes())?;
            }
        }
    }
    out.flush()?;
    Ok(path)
}

/// `x,y,z` of particle `i` in the file's coordinates: the f32 values as the simulation holds them
/// when the domain starts at the origin, else origin + offset in f64.
fn csv_position(snapshot: &ParticleSnapshot, i: usize) -> String {
    if snapshot.origin == glam::DVec3::ZERO {
        let x = snapshot.position[i];
        format!("{},{},{}", x[0], x[1], x[2])
    } else {
        let x = snapshot.file_position(i);
        format!("{},{},{}", x.x, x.y, x.z)
    }
}
