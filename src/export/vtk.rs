//! VTK export for ParaView: one XML unstructured grid per frame (`frame_NNNNNN.vtu`) and a time
//! collection (`particles.pvd`) that lists them with their simulated times, so ParaView opens the
//! run as one series with its real time axis.
//!
//! A `.vtu` holds the particles in id order as points, each also a VTK_VERTEX cell (so every
//! representation shows them), with the point arrays `id` (UInt32), `velocity` (Float32 × 3),
//! `density`, `pressure` and `mass` (Float32), and the field data `TimeValue` (s, which
//! ParaView reads as the frame's time) and `SmoothingLength` (m). Arrays are binary: a UInt32
//! byte count then the little-endian values, base64-encoded together (VTK's `format="binary"`
//! with `header_type="UInt32"`). Points are Float32, or Float64 for a domain away from the
//! file's zero (see the module above).

use super::{ExportFrame, Positions};
use base64::Engine;
use std::io::{BufWriter, Write};
use std::path::Path;

pub const COLLECTION_FILE: &str = "particles.pvd";

/// VTK's cell type of a single point.
const VTK_VERTEX: u8 = 1;

pub fn write_unstructured_grid(path: &Path, frame: &ExportFrame) -> std::io::Result<()> {
    let n = frame.len();
    if n > i32::MAX as usize {
        return Err(std::io::Error::other(format!("{n} particles are more than a .vtu's Int32 cell indices hold")));
    }
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(out, r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt32">"#)?;
    writeln!(out, "  <UnstructuredGrid>")?;
    writeln!(out, "    <FieldData>")?;
    field_value(&mut out, "TimeValue", frame.time)?;
    field_value(&mut out, "SmoothingLength", frame.smoothing_length)?;
    writeln!(out, "    </FieldData>")?;
    writeln!(out, r#"    <Piece NumberOfPoints="{n}" NumberOfCells="{n}">"#)?;
    writeln!(out, r#"      <PointData Scalars="density" Vectors="velocity">"#)?;
    data_array(&mut out, "UInt32", "id", 1, &bytes_of(&frame.id))?;
    data_array(&mut out, "Float32", "velocity", 3, &bytes_of(&frame.velocity))?;
    data_array(&mut out, "Float32", "density", 1, &bytes_of(&frame.density))?;
    data_array(&mut out, "Float32", "pressure", 1, &bytes_of(&frame.pressure))?;
    data_array(&mut out, "Float32", "mass", 1, &bytes_of(&vec![frame.mass; n]))?;
    writeln!(out, "      </PointData>")?;
    writeln!(out, "      <Points>")?;
    match &frame.position {
        Positions::Single(p) => data_array(&mut out, "Float32", "position", 3, &bytes_of(p))?,
        Positions::Double(p) => data_array(&mut out, "Float64", "position", 3, &bytes_of(p))?,
    }
    writeln!(out, "      </Points>")?;
    writeln!(out, "      <Cells>")?;
    let connectivity: Vec<i32> = (0..n as i32).collect();
    let offsets: Vec<i32> = (1..=n as i32).collect();
    data_array(&mut out, "Int32", "connectivity", 1, &bytes_of(&connectivity))?;
    data_array(&mut out, "Int32", "offsets", 1, &bytes_of(&offsets))?;
    data_array(&mut out, "UInt8", "types", 1, &vec![VTK_VERTEX; n])?;
    writeln!(out, "      </Cells>")?;
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </UnstructuredGrid>")?;
    writeln!(out, "</VTKFile>")?;
    out.flush()
}

/// The collection of `frames` ((time, file name) in order): ParaView's series file.
pub fn write_collection(path: &Path, frames: &[(f64, String)]) -> std::io::Result<()> {
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(out, r#"<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">"#)?;
    writeln!(out, "  <Collection>")?;
    for (time, file) in frames {
        writeln!(out, r#"    <DataSet timestep="{time}" group="" part="0" file="{file}"/>"#)?;
    }
    writeln!(out, "  </Collection>")?;
    writeln!(out, "</VTKFile>")?;
    out.flush()
}

/// Little-endian bytes of `values` (every target Tamshy runs on is little-endian; the assertion
/// keeps a big-endian build from writing files that say otherwise).
fn bytes_of<T: bytemuck::Pod>(values: &[T]) -> Vec<u8> {
    const { assert!(cfg!(target_endian = "little"), "the VTK writer assumes a little-endian host") };
    bytemuck::cast_slice(values).to_vec()
}

fn field_value(out: &mut impl Write, name: &str, value: f64) -> std::io::Result<()> {
    writeln!(
        out,
        r#"      <DataArray type="Float64" Name="{name}" NumberOfTuples="1" format="ascii">{value:e}</DataArray>"#
    )
}

/// One binary DataArray: the UInt32 byte count and the values, base64-encoded as one block.
fn data_array(out: &mut impl Write, kind: &str, name: &str, components: u32, bytes: &[u8]) -> std::io::Result<()> {
    let size = u32::try_from(bytes.len())
        .map_err(|_| std::io::Error::other(format!("the array {name} has more than 4 GiB, past a UInt32 header")))?;
    let mut block = Vec::with_capacity(4 + bytes.len());
    block.extend_from_slice(&size.to_le_bytes());
    block.extend_from_slice(bytes);
    let encoded = base64::engine::general_purpose::STANDARD.encode(&block);
    writeln!(
        out,
        r#"        <DataArray type="{kind}" Name="{name}" NumberOfComponents="{components}" format="binary">{encoded}</DataArray>"#
    )
}
