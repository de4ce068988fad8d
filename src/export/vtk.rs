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
//!
//! The field data also holds the World's checkpoint (src/sim/checkpoint.rs), so that any frame
//! can be continued by `tamshy run --resume`: `tamshy.frame`, `tamshy.row_interval` (the run's
//! seconds per frame, 0 for a run of `--steps`) and `tamshy.fingerprint` (ascii),
//! and per saved buffer `tamshy.state.NAME`, its raw bytes as UInt8 tuples of one element each,
//! in the GPU's storage order. `read_checkpoint` reads them back with a generic XML parser.

use super::{ExportFrame, Positions};
use crate::sim::checkpoint::{Checkpoint, SavedBuffer};
use anyhow::{bail, Context, Result};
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
    if let Some((checkpoint, row_interval)) = &frame.checkpoint {
        write_checkpoint(&mut out, frame.frame, *row_interval, checkpoint)?;
    }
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
    ascii_value(out, "Float64", name, format!("{value:e}"))
}

fn ascii_value(out: &mut impl Write, kind: &str, name: &str, value: String) -> std::io::Result<()> {
    writeln!(
        out,
        r#"      <DataArray type="{kind}" Name="{name}" NumberOfTuples="1" format="ascii">{value}</DataArray>"#
    )
}

const FRAME: &str = "tamshy.frame";
const ROW_INTERVAL: &str = "tamshy.row_interval";
const FINGERPRINT: &str = "tamshy.fingerprint";
const STATE_PREFIX: &str = "tamshy.state.";

/// The checkpoint's field arrays (see the module comment).
fn write_checkpoint(
    out: &mut impl Write,
    frame: u32,
    row_interval: f64,
    checkpoint: &Checkpoint,
) -> std::io::Result<()> {
    ascii_value(out, "UInt32", FRAME, frame.to_string())?;
    field_value(out, ROW_INTERVAL, row_interval)?;
    ascii_value(out, "UInt64", FINGERPRINT, checkpoint.fingerprint.to_string())?;
    for buffer in &checkpoint.buffers {
        let name = format!("{STATE_PREFIX}{}", buffer.name);
        let tuples = buffer.bytes.len() / buffer.element_bytes.max(1) as usize;
        let attributes = format!(r#"NumberOfComponents="{}" NumberOfTuples="{tuples}""#, buffer.element_bytes);
        data_array_with(out, "UInt8", &name, &attributes, &buffer.bytes)?;
    }
    Ok(())
}

/// What `tamshy run --resume FILE` continues from: the frame, its time, the exporting run's
/// seconds per frame (0 for `--steps`) and the checkpoint.
pub struct Resumable {
    pub frame: u32,
    pub time: f64,
    pub row_interval: f64,
    pub checkpoint: Checkpoint,
}

/// Reads the checkpoint a `.vtu` of `tamshy run --export vtk` holds. Anything else (another
/// program's VTK file, a truncated or edited one) is refused, saying what is missing or wrong.
pub fn read_checkpoint(path: &Path) -> Result<Resumable> {
    let shown = path.display();
    let bytes = std::fs::read(path).with_context(|| format!("--resume {shown}: cannot read it"))?;
    let Ok(text) = String::from_utf8(bytes) else {
        bail!("--resume {shown}: not a text file (a .vtu of tamshy run --export vtk --with-state is; PLY and CSV frames carry no state)")
    };
    let document = roxmltree::Document::parse(&text).with_context(|| {
        format!("--resume {shown}: not an XML file (a .vtu of tamshy run --export vtk --with-state is)")
    })?;
    let field = document
        .descendants()
        .find(|n| n.has_tag_name("FieldData"))
        .filter(|n| n.parent().is_some_and(|p| p.has_tag_name("UnstructuredGrid")));
    let Some(field) = field else {
        bail!("--resume {shown}: has no unstructured grid with field data; resume from a .vtu of tamshy run --export vtk --with-state")
    };
    let arrays: Vec<_> = field.children().filter(|n| n.has_tag_name("DataArray")).collect();
    let ascii = |name: &str| -> Result<String> {
        let node = arrays.iter().find(|n| n.attribute("Name") == Some(name));
        let Some(text) = node.and_then(|n| n.text()) else {
            bail!("--resume {shown}: has no field `{name}`; resume from a .vtu of tamshy run --export vtk --with-state")
        };
        Ok(text.trim().to_owned())
    };
    let number_error = |name: &str| format!("--resume {shown}: the field `{name}` is not a number");
    let frame: u32 = ascii(FRAME)?.parse().with_context(|| number_error(FRAME))?;
    let fingerprint: u64 = ascii(FINGERPRINT)?.parse().with_context(|| number_error(FINGERPRINT))?;
    let time: f64 = ascii("TimeValue")?.parse().with_context(|| number_error("TimeValue"))?;
    let row_interval: f64 = ascii(ROW_INTERVAL)?.parse().with_context(|| number_error(ROW_INTERVAL))?;
    let mut buffers = Vec::new();
    for node in &arrays {
        let Some(name) = node.attribute("Name").and_then(|n| n.strip_prefix(STATE_PREFIX)) else { continue };
        let field = format!("--resume {shown}: the field `{STATE_PREFIX}{name}`");
        let element_bytes: u32 = node.attribute("NumberOfComponents").and_then(|c| c.parse().ok()).unwrap_or(0);
        let bytes = decode_block(node.text().unwrap_or("")).with_context(|| field.clone())?;
        if element_bytes == 0 || bytes.len() % element_bytes as usize != 0 {
            bail!("{field} has {} bytes, not whole elements of {element_bytes}", bytes.len());
        }
        buffers.push(SavedBuffer { name: name.to_owned(), element_bytes, bytes });
    }
    Ok(Resumable { frame, time, row_interval, checkpoint: Checkpoint { fingerprint, buffers } })
}

/// The values of one binary array: base64 of a UInt32 byte count and that many bytes.
fn decode_block(text: &str) -> Result<Vec<u8>> {
    let block = base64::engine::general_purpose::STANDARD.decode(text.trim()).context("not base64")?;
    let Some((size, bytes)) = block.split_first_chunk::<4>() else { bail!("shorter than its byte count") };
    let size = u32::from_le_bytes(*size) as usize;
    if size != bytes.len() {
        bail!("says {size} bytes and holds {}", bytes.len());
    }
    Ok(bytes.to_vec())
}

/// One binary DataArray: the UInt32 byte count and the values, base64-encoded as one block.
fn data_array(out: &mut impl Write, kind: &str, name: &str, components: u32, bytes: &[u8]) -> std::io::Result<()> {
    data_array_with(out, kind, name, &format!(r#"NumberOfComponents="{components}""#), bytes)
}

fn data_array_with(
    out: &mut impl Write,
    kind: &str,
    name: &str,
    attributes: &str,
    bytes: &[u8],
) -> std::io::Result<()> {
    let size = u32::try_from(bytes.len())
        .map_err(|_| std::io::Error::other(format!("the array {name} has more than 4 GiB, past a UInt32 header")))?;
    let mut block = Vec::with_capacity(4 + bytes.len());
    block.extend_from_slice(&size.to_le_bytes());
    block.extend_from_slice(bytes);
    let encoded = base64::engine::general_purpose::STANDARD.encode(&block);
    writeln!(
        out,
        r#"        <DataArray type="{kind}" Name="{name}" {attributes} format="binary">{encoded}</DataArray>"#
    )
}
