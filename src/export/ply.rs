//! PLY export (`frame_NNNNNN.ply`): a binary little-endian point cloud, one `vertex` per particle
//! in id order with the properties x, y, z (float, or double for a domain away from the file's
//! zero), vx, vy, vz, density, pressure, mass (float) and id (uint). Blender and Houdini import
//! it as points with those attributes. The header's comments give the scene, the frame, the
//! simulated time (`comment time_s T`) and the smoothing length (`comment smoothing_length_m H`).

use super::{ExportFrame, Positions};
use std::io::{BufWriter, Write};
use std::path::Path;

/// The per-particle properties after the position, in file order (all float, then `id`).
pub const ATTRIBUTES: [&str; 6] = ["vx", "vy", "vz", "density", "pressure", "mass"];

pub fn write(path: &Path, frame: &ExportFrame) -> std::io::Result<()> {
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    out.write_all(header(frame).as_bytes())?;
    for i in 0..frame.len() {
        match &frame.position {
            Positions::Single(p) => p[i].iter().try_for_each(|x| out.write_all(&x.to_le_bytes()))?,
            Positions::Double(p) => p[i].iter().try_for_each(|x| out.write_all(&x.to_le_bytes()))?,
        }
        let v = frame.velocity[i];
        for value in [v[0], v[1], v[2], frame.density[i], frame.pressure[i], frame.mass] {
            out.write_all(&value.to_le_bytes())?;
        }
        out.write_all(&frame.id[i].to_le_bytes())?;
    }
    out.flush()
}

fn header(frame: &ExportFrame) -> String {
    let coordinate = match frame.position {
        Positions::Single(_) => "float",
        Positions::Double(_) => "double",
    };
    // A comment runs to the end of its line: keep the scene's name on one.
    let scene: String = frame.scene.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    let mut text = String::from("ply\nformat binary_little_endian 1.0\n");
    text += &format!("comment Tamshy particles: {scene}, frame {}\n", frame.frame);
    text += &format!("comment time_s {}\n", frame.time);
    text += &format!("comment smoothing_length_m {}\n", frame.smoothing_length);
    text += &format!("element vertex {}\n", frame.len());
    for axis in ["x", "y", "z"] {
        text += &format!("property {coordinate} {axis}\n");
    }
    for name in ATTRIBUTES {
        text += &format!("property float {name}\n");
    }
    text += "property uint id\nend_header\n";
    text
}
