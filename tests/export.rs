//! The particle exports read by parsers that share nothing with Tamshy's writers: VTK's `.vtu`
//! by vtkio, its `.pvd` collection and field data by roxmltree (a generic XML parser), PLY by
//! ply-rs, CSV by splitting lines. Each must hold the World's particles exactly (the same f32
//! bits, in id order), the particle mass, the simulated time and h; and `tamshy run --export`
//! writes the frames `--every` asks for, with a collection ParaView opens as one series.

mod common;

use common::{assert_clean_failure, column, gpu, stderr, tamshy};
use ply_rs::ply::{Property, PropertyAccess};
use std::path::{Path, PathBuf};
use tamshy::export::{ExportFormat, ExportFrame, ExportOptions, Exporter};
use tamshy::scene::Scene;
use tamshy::sim::World;
use vtkio::model::{Attribute, CellType, DataSet, VertexNumbers};

/// The column, stepped 20 steps so velocity, density and pressure are not their initial values,
/// with its domain's lower corner at `origin`.
fn stepped(origin: [f64; 3]) -> (Scene, ExportFrame) {
    let add = |p: [f64; 3]| [p[0] + origin[0], p[1] + origin[1], p[2] + origin[2]];
    let scene = column()
        .set("domain.min", origin)
        .set("domain.max", add([0.4, 0.25, 0.1]))
        .clear_blocks()
        .add_box(origin, add([0.1, 0.2, 0.1]))
        .scene()
        .unwrap();
    let mut world = World::new(gpu(), &scene).unwrap();
    world.step(20);
    let frame = ExportFrame::new(&scene, 3, &world.read_particles());
    (scene, frame)
}

fn export(frame: &ExportFrame, format: ExportFormat, name: &str) -> std::path::PathBuf {
    let dir = common::temp_dir(name);
    let options = ExportOptions { format, dir, every: 1, overwrite: false, with_state: false };
    let mut exporter = Exporter::create(&options, 0.0).unwrap();
    exporter.write(frame).unwrap()
}

fn bits(values: impl IntoIterator<Item = f32>) -> Vec<u32> {
    values.into_iter().map(f32::to_bits).collect()
}

fn flat_velocity(frame: &ExportFrame) -> Vec<f32> {
    frame.velocity.iter().flatten().copied().collect()
}

fn flat_position(frame: &ExportFrame) -> Vec<f64> {
    (0..frame.len()).flat_map(|i| frame.position_f64(i)).collect()
}

#[test]
fn the_frame_is_in_id_order_and_carries_mass_time_and_h() {
    let (scene, frame) = stepped([0.0; 3]);
    assert!(frame.len() > 1000);
    assert_eq!(frame.id, (0..frame.len() as u32).collect::<Vec<_>>());
    assert_eq!(frame.mass, scene.particle_mass() as f32);
    assert!(frame.time > 0.0 && frame.smoothing_length == scene.smoothing_length());
    assert!(frame.velocity.iter().any(|v| v[1] != 0.0), "the fluid moved");
}

#[test]
fn vtk_read_by_vtkio_holds_every_particle_exactly() {
    for (origin, name) in [([0.0; 3], "vtk-origin"), ([1e6, -2.0, 3.0], "vtk-far")] {
        let (_, frame) = stepped(origin);
        let path = export(&frame, ExportFormat::Vtk, name);
        let vtk = vtkio::Vtk::import(&path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else { panic!("not an unstructured grid") };
        assert_eq!(pieces.len(), 1);
        let piece = pieces.into_iter().next().unwrap().into_loaded_piece_data(None).unwrap();
        let n = frame.len();
        let points: Vec<f64> = piece.points.cast_into().unwrap();
        assert_eq!(points, flat_position(&frame), "{name}: points");
        let VertexNumbers::XML { connectivity, offsets } = piece.cells.cell_verts else { panic!("legacy cells") };
        assert_eq!(connectivity, (0..n as u64).collect::<Vec<_>>());
        assert_eq!(offsets, (1..=n as u64).collect::<Vec<_>>());
        assert!(piece.cells.types.len() == n && piece.cells.types.iter().all(|&t| t == CellType::Vertex));
        let array = |wanted: &str| {
            let found = piece.data.point.iter().find(|a| a.name() == wanted);
            let Some(Attribute::DataArray(array)) = found else { panic!("{name}: no point array {wanted}") };
            array.clone()
        };
        assert_eq!(array("id").data.into_vec::<u32>().unwrap(), frame.id);
        let velocity = array("velocity");
        assert_eq!(velocity.elem.num_comp(), 3);
        assert_eq!(bits(velocity.data.into_vec::<f32>().unwrap()), bits(flat_velocity(&frame)));
        assert_eq!(bits(array("density").data.into_vec::<f32>().unwrap()), bits(frame.density.clone()));
        assert_eq!(bits(array("pressure").data.into_vec::<f32>().unwrap()), bits(frame.pressure.clone()));
        assert_eq!(array("mass").data.into_vec::<f32>().unwrap(), vec![frame.mass; n]);

        // vtkio leaves out field data: read the time and h with a generic XML parser.
        let text = std::fs::read_to_string(&path).unwrap();
        let xml = roxmltree::Document::parse(&text).unwrap();
        let field = |wanted: &str| -> f64 {
            let node = xml.descendants().find(|n| n.attribute("Name") == Some(wanted)).unwrap();
            assert_eq!(node.parent().unwrap().tag_name().name(), "FieldData");
            node.text().unwrap().trim().parse().unwrap()
        };
        assert_eq!(field("TimeValue"), frame.time);
        assert_eq!(field("SmoothingLength"), frame.smoothing_length);
    }
}

#[test]
fn ply_read_by_ply_rs_holds_every_particle_exactly() {
    for (origin, name, coordinate) in [([0.0; 3], "ply-origin", "Float"), ([1e6, -2.0, 3.0], "ply-far", "Double")] {
        let (_, frame) = stepped(origin);
        let path = export(&frame, ExportFormat::Ply, name);
        let mut file = std::fs::File::open(&path).unwrap();
        let ply = ply_rs::parser::Parser::<ply_rs::ply::DefaultElement>::new().read_ply(&mut file).unwrap();
        assert_eq!(ply.header.encoding, ply_rs::ply::Encoding::BinaryLittleEndian);
        let comments = ply.header.comments.join("\n");
        assert!(comments.contains(&format!("time_s {}", frame.time)), "{comments}");
        assert!(comments.contains(&format!("smoothing_length_m {}", frame.smoothing_length)), "{comments}");
        let vertex = &ply.header.elements["vertex"];
        assert_eq!(vertex.count, frame.len());
        assert!(format!("{:?}", vertex.properties["x"].data_type).contains(coordinate), "{name}");
        let vertices = &ply.payload["vertex"];
        assert_eq!(vertices.len(), frame.len());
        for (i, v) in vertices.iter().enumerate() {
            let coordinate = |axis: &str| match v[axis] {
                Property::Float(x) => x as f64,
                Property::Double(x) => x,
                ref other => panic!("{axis}: {other:?}"),
            };
            assert_eq!([coordinate("x"), coordinate("y"), coordinate("z")], frame.position_f64(i), "{name} {i}");
            let float = |key: &str| v.get_float(&key.to_string()).unwrap_or_else(|| panic!("{key}"));
            let expected = [frame.velocity[i][0], frame.velocity[i][1], frame.velocity[i][2]];
            assert_eq!(bits([float("vx"), float("vy"), float("vz")]), bits(expected));
            assert_eq!(float("density").to_bits(), frame.density[i].to_bits());
            assert_eq!(float("pressure").to_bits(), frame.pressure[i].to_bits());
            assert_eq!(float("mass"), frame.mass);
            assert_eq!(v.get_uint(&"id".to_string()), Some(frame.id[i]));
        }
    }
}

#[test]
fn csv_rows_read_back_to_the_same_values() {
    let (_, frame) = stepped([1e6, -2.0, 3.0]);
    let path = export(&frame, ExportFormat::Csv, "csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("id,time,x,y,z,vx,vy,vz,density,pressure,mass"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), frame.len());
    for (i, row) in rows.iter().enumerate() {
        let f32_at = |k: usize| row[k].parse::<f32>().unwrap().to_bits();
        assert_eq!(row[0].parse::<u32>().unwrap(), frame.id[i]);
        assert_eq!(row[1].parse::<f64>().unwrap(), frame.time);
        let position: Vec<f64> = row[2..5].iter().map(|x| x.parse().unwrap()).collect();
        assert_eq!(position, frame.position_f64(i));
        assert_eq!([f32_at(5), f32_at(6), f32_at(7)], frame.velocity[i].map(f32::to_bits));
        assert_eq!(
            [f32_at(8), f32_at(9), f32_at(10)],
            [frame.density[i], frame.pressure[i], frame.mass].map(f32::to_bits)
        );
    }
}

#[test]
fn tamshy_run_exports_every_kth_frame_the_last_and_a_collection_paraview_opens() {
    let dir = common::temp_dir("run-vtk");
    let out = dir.join("vtk");
    let run = ["run", "hydrostatic", "--particles", "800", "--steps", "30", "--export", "vtk", "--every", "2"];
    let mut args = run.to_vec();
    args.extend(["--out", out.to_str().unwrap()]);
    let output = tamshy(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    // Frames 0 and 2 by --every, and the last, 3: the state the run ends in.
    assert_eq!(names, ["frame_000000.vtu", "frame_000002.vtu", "frame_000003.vtu", "particles.pvd"]);

    let text = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    let pvd = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(pvd.root_element().attribute("type"), Some("Collection"));
    let sets: Vec<(f64, &str)> = pvd
        .descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| (n.attribute("timestep").unwrap().parse().unwrap(), n.attribute("file").unwrap()))
        .collect();
    let files: Vec<&str> = sets.iter().map(|s| s.1).collect();
    assert_eq!(files, ["frame_000000.vtu", "frame_000002.vtu", "frame_000003.vtu"]);
    assert!(sets[0].0 == 0.0 && sets[1].0 > 0.0 && sets[2].0 > sets[1].0, "{sets:?}");
    for (time, file) in &sets {
        let vtu = std::fs::read_to_string(out.join(file)).unwrap();
        let vtu = roxmltree::Document::parse(&vtu).unwrap();
        let value = vtu.descendants().find(|n| n.attribute("Name") == Some("TimeValue")).unwrap();
        assert_eq!(value.text().unwrap().parse::<f64>().unwrap(), *time, "{file}");
        vtkio::Vtk::import(out.join(file)).unwrap();
    }

    // A second export into the same directory is refused, naming the files; --overwrite
    // replaces them, the collection included, and leaves other files alone.
    std::fs::write(out.join("notes.txt"), b"mine").unwrap();
    assert_clean_failure(&tamshy(&args), &["--out", "already holds 4 files", "--overwrite"]);
    let mut ply = run.to_vec();
    ply[7] = "ply";
    ply.extend(["--out", out.to_str().unwrap(), "--overwrite"]);
    let output = tamshy(&ply);
    assert!(output.status.success(), "{}", stderr(&output));
    let mut names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["frame_000000.ply", "frame_000002.ply", "frame_000003.ply", "notes.txt"]);
}

#[test]
fn export_options_are_refused_without_what_they_need() {
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--export", "vtk"]), &["--out"]);
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--out", "x"]), &["--export"]);
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--every", "2"]), &["--export"]);
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--export", "obj", "--out", "x"]), &["obj", "vtk, ply, csv"]);
    let output = tamshy(&["run", "hydrostatic", "--export", "csv", "--out", "x", "--every", "0"]);
    assert_clean_failure(&output, &["--every", "0"]);
}

/// The files `tamshy run` exported into `dir`, by name.
fn exported(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    names
}

/// Runs `run` (an `--export vtk --with-state` run) into `dir/whole`, then resumed from its frame
/// 2 into `dir/resumed`, each writing the CSV of `table` (`--stats`, `--probes`) to a file of its
/// own: returns the two files.
fn run_whole_and_resumed(dir: &Path, run: &[&str], table: &str) -> (PathBuf, PathBuf) {
    let (whole, resumed) = (dir.join("whole"), dir.join("resumed"));
    let (whole_rows, resumed_rows) = (dir.join("whole.csv"), dir.join("resumed.csv"));
    let mut args = run.to_vec();
    args.extend(["--out", whole.to_str().unwrap(), table, whole_rows.to_str().unwrap()]);
    let output = tamshy(&args);
    assert!(output.status.success(), "{}: {}", run[1], stderr(&output));
    let from = whole.join("frame_000002.vtu");
    let mut args = run.to_vec();
    args.extend(["--out", resumed.to_str().unwrap(), "--resume", from.to_str().unwrap()]);
    args.extend([table, resumed_rows.to_str().unwrap()]);
    let output = tamshy(&args);
    assert!(output.status.success(), "{}: {}", run[1], stderr(&output));
    (whole_rows, resumed_rows)
}

#[test]
fn a_run_resumed_from_an_exported_frame_continues_bit_for_bit() {
    // One scene per solver family: WCSPH, DFSPH (warm starts carried between steps) and PBF
    // (the predicted positions and last dt carried), each with its time step adapting; and a
    // mesh body, whose distance grid the checkpoint's fingerprint covers (each process builds
    // it again, and until 22 December its last digits differed from one build to the next).
    for (scene, particles) in
        [("hydrostatic", "800"), ("dam_break_large", "1200"), ("dam_break_pbf", "1200"), ("floating_ring", "1500")]
    {
        let dir = common::temp_dir(&format!("resume-{scene}"));
        let (whole, resumed) = (dir.join("whole"), dir.join("resumed"));
        let run = ["run", scene, "--particles", particles, "--time", "0.1", "--export", "vtk", "--with-state"];
        let (whole_stats, resumed_stats) = run_whole_and_resumed(&dir, &run, "--stats");
        // The statistics rows after the resumed frame's are the uninterrupted run's; that frame's
        // own row repeats it with no steps since (the steps before belong to the first run).
        let rows = |path: &std::path::Path| {
            std::fs::read_to_string(path).unwrap().lines().skip(1).map(str::to_owned).collect::<Vec<_>>()
        };
        let (all, after) = (rows(&whole_stats), rows(&resumed_stats));
        assert_eq!(all[3..], after[1..], "{scene}: rows after the resumed frame");
        assert_eq!(after[0].split(',').nth(2), Some("0"), "{scene}: the resumed frame's substeps: {}", after[0]);
        assert_eq!(all[2].split(',').nth(3), after[0].split(',').nth(3), "{scene}: the resumed frame's step count");
        let names = exported(&resumed);
        assert_eq!(names.first().map(String::as_str), Some("frame_000002.vtu"), "{scene}: {names:?}");
        assert_eq!(names.len(), exported(&whole).len() - 2, "{scene}: frames 2 to the end and the collection");
        for name in names.iter().filter(|n| n.ends_with(".vtu")) {
            let (a, b) = (std::fs::read(whole.join(name)).unwrap(), std::fs::read(resumed.join(name)).unwrap());
            assert!(a == b, "{scene}: {name} differs from the uninterrupted run's");
        }
    }
}

#[test]
fn resuming_is_refused_for_another_scene_a_file_without_the_state_or_an_earlier_end() {
    let dir = common::temp_dir("resume-refused");
    let out = dir.join("vtk");
    let run = ["run", "hydrostatic", "--particles", "800", "--time", "0.05", "--export", "vtk", "--out"];
    let mut args = run.to_vec();
    args.extend([out.to_str().unwrap(), "--with-state"]);
    let output = tamshy(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    let frame = out.join("frame_000001.vtu");
    let from = frame.to_str().unwrap();
    let resume = |extra: &[&str]| {
        let mut args = vec!["run", "--resume", from];
        args.extend(extra);
        tamshy(&args)
    };
    assert_clean_failure(
        &resume(&["hydrostatic", "--particles", "2000"]),
        &["--resume", "another scene or particle count"],
    );
    assert_clean_failure(&resume(&["dam_break", "--particles", "800"]), &["another scene or particle count"]);
    assert_clean_failure(
        &resume(&["hydrostatic", "--particles", "800", "--time", "0.01"]),
        &["--time 0.01", "does not end after"],
    );
    assert_clean_failure(&resume(&["hydrostatic", "--particles", "800", "--steps", "10"]), &["--steps", "--resume"]);

    // A file without Tamshy's state, or with it damaged, is refused naming what is wrong.
    let foreign = dir.join("foreign.vtu");
    let text = std::fs::read_to_string(&frame).unwrap();
    let start = text.find(r#"<DataArray type="UInt32" Name="tamshy.frame""#).unwrap();
    let end = text.find("</FieldData>").unwrap();
    std::fs::write(&foreign, format!("{}{}", &text[..start], &text[end..])).unwrap();
    let output = tamshy(&["run", "hydrostatic", "--particles", "800", "--resume", foreign.to_str().unwrap()]);
    assert_clean_failure(&output, &["no field `tamshy.frame`", "--export vtk"]);
    let damaged = dir.join("damaged.vtu");
    let at = text.find(r#"Name="tamshy.state.velocity""#).unwrap();
    let cut = text[at..].find("format=\"binary\">").unwrap() + at + 20;
    std::fs::write(&damaged, format!("{}{}", &text[..cut], &text[cut + 8..])).unwrap();
    let output = tamshy(&["run", "hydrostatic", "--particles", "800", "--resume", damaged.to_str().unwrap()]);
    assert_clean_failure(&output, &["tamshy.state.velocity", "says"]);
    let lean = dir.join("lean");
    let mut args = run.to_vec();
    args.push(lean.to_str().unwrap());
    assert!(tamshy(&args).status.success());
    let output = tamshy(&[
        "run",
        "hydrostatic",
        "--particles",
        "800",
        "--resume",
        lean.join("frame_000001.vtu").to_str().unwrap(),
    ]);
    assert_clean_failure(&output, &["no field `tamshy.frame`", "--with-state"]);
    let ply_dir = dir.join("ply");
    let mut args = run.to_vec();
    args[7] = "ply";
    args.extend([ply_dir.to_str().unwrap(), "--with-state"]);
    assert_clean_failure(&tamshy(&args), &["--with-state", "only VTK"]);
    assert_clean_failure(&tamshy(&["run", "hydrostatic", "--with-state"]), &["--export"]);
    let steps_dir = dir.join("steps");
    let steps = ["run", "hydrostatic", "--particles", "800", "--steps", "20", "--export", "vtk", "--with-state"];
    assert!(tamshy(&[&steps[..], &["--out", steps_dir.to_str().unwrap()]].concat()).status.success());
    let from_steps = steps_dir.join("frame_000001.vtu");
    let output = tamshy(&["run", "hydrostatic", "--particles", "800", "--resume", from_steps.to_str().unwrap()]);
    assert_clean_failure(&output, &["a run of --steps"]);
    let mut into_source = vec!["run", "hydrostatic", "--particles", "800", "--time", "0.1", "--resume", from];
    into_source.extend(["--export", "vtk", "--with-state", "--overwrite", "--out", out.to_str().unwrap()]);
    assert_clean_failure(&tamshy(&into_source), &["holds the frame --resume continues from", "another directory"]);
    assert!(frame.exists(), "the refused run deleted the frame");
    let ply_frame = ply_dir.join("frame_000000.ply");
    let mut ply_run = run.to_vec();
    ply_run[7] = "ply";
    ply_run.push(ply_dir.to_str().unwrap());
    assert!(tamshy(&ply_run).status.success());
    let output = tamshy(&["run", "hydrostatic", "--particles", "800", "--resume", ply_frame.to_str().unwrap()]);
    assert_clean_failure(&output, &["not a text file", "PLY and CSV frames carry no state"]);
    let csv = dir.join("frame.csv");
    std::fs::write(&csv, "id,time\n0,0\n").unwrap();
    let output = tamshy(&["run", "hydrostatic", "--resume", csv.to_str().unwrap()]);
    assert_clean_failure(&output, &["--resume", "not an XML file"]);
}

#[test]
fn a_resumed_run_measures_its_first_frame_as_the_uninterrupted_run_did() {
    // The probes and the loads read the last step's sorted particles and the grid they were
    // sorted into, so the checkpoint carries the grid too: the resumed frame's row is measured on
    // the state the first run measured it on.
    let dir = common::temp_dir("resume-probes");
    let run = ["run", "submerged_box", "--particles", "1500", "--time", "0.1", "--export", "vtk", "--with-state"];
    let (whole_probes, resumed_probes) = run_whole_and_resumed(&dir, &run, "--probes");
    let rows =
        |path: &std::path::Path| std::fs::read_to_string(path).unwrap().lines().map(str::to_owned).collect::<Vec<_>>();
    let (all, after) = (rows(&whole_probes), rows(&resumed_probes));
    // Header, then frames 0 and 1 before the resumed frame 2.
    assert_eq!(all[0], after[0], "the header");
    assert_eq!(all[3..], after[1..], "the probe rows from the resumed frame on");
}
