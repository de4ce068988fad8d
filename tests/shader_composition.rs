//! Every shader the step can be composed into is valid WGSL whose bindings meet the buffer table,
//! checked on the CPU with naga (the parser and validator wgpu uses), so a shader error shows in
//! `cargo test` without a GPU run. The compositions: every shipped scene, every run of both
//! report plans, and each scene feature switched on and off from the dam break; each distinct
//! stage source once, with its WORKGROUP_SIZE pipeline constant set to every allowed size.

use std::collections::BTreeSet;
use tamshy::gpu::binding::Reflection;
use tamshy::gpu::WORKGROUP_SIZES;
use tamshy::kernel::KernelKind;
use tamshy::report::{planned_scenes, Mode};
use tamshy::scene::{ForceField, GridKind, IterativeSolve, PositionBased, Scene, SolverMethod};
use tamshy::sim::program::{scene_flags, StepProgram};
use wgpu::naga;

fn shipped_scenes() -> Vec<(String, Scene)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes");
    let mut scenes = Vec::new();
    for dir in [root.clone(), root.join("validation")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
                scenes.push((path.display().to_string(), scene));
            }
        }
    }
    assert!(scenes.len() >= 8, "the shipped and validation scenes");
    scenes
}

/// The dam break with one feature changed at a time, each one both ways.
fn feature_variants() -> Vec<(String, Scene)> {
    let base = Scene::load(&tamshy::scene::catalogue::resolve("dam_break")).unwrap();
    let mut variants = Vec::new();
    let mut push = |label: &str, edit: &dyn Fn(&mut Scene)| {
        let mut scene = base.clone();
        edit(&mut scene);
        variants.push((format!("dam break, {label}"), scene));
    };
    for kernel in KernelKind::ALL {
        push(kernel.name(), &|s| s.solver.kernel = kernel);
    }
    push("sesph", &|s| s.solver.method = SolverMethod::Sesph { stiffness: 1225.0 });
    let dfsph = |s: &mut Scene| {
        s.solver.method = SolverMethod::Dfsph(IterativeSolve::default());
        s.viscosity.artificial = 0.0;
    };
    push("dfsph", &dfsph);
    push("dfsph, all periodic", &|s| {
        dfsph(s);
        s.domain.periodic = [true; 3];
    });
    push("dfsph, no-slip walls", &|s| {
        dfsph(s);
        s.viscosity.kinematic = 1e-3;
        s.domain.no_slip = true;
    });
    let pbf = |s: &mut Scene| {
        s.solver.method = SolverMethod::Pbf(PositionBased::default());
        s.viscosity.artificial = 0.0;
    };
    push("pbf", &pbf);
    push("pbf, all periodic", &|s| {
        pbf(s);
        s.domain.periodic = [true; 3];
    });
    push("pbf, no-slip walls, tensile term, vorticity confinement, no xsph", &|s| {
        s.solver.method = SolverMethod::Pbf(PositionBased {
            tensile_strength: 0.1,
            xsph: 0.0,
            vorticity_confinement: 0.05,
            ..PositionBased::default()
        });
        s.viscosity.artificial = 0.0;
        s.viscosity.kinematic = 1e-3;
        s.domain.no_slip = true;
    });
    push("unclamped", &|s| s.solver.clamp_negative_pressure = false);
    push("hash grid", &|s| s.domain.grid = GridKind::Hash);
    push("laplacian viscosity", &|s| s.viscosity.kinematic = 1e-3);
    push("no viscosity", &|s| s.viscosity.artificial = 0.0);
    push("force fields", &|s| s.forces.fields = vec![ForceField::Damping { rate: 1.0, region: None }]);
    push("periodic z", &|s| s.domain.periodic = [false, false, true]);
    push("all periodic", &|s| s.domain.periodic = [true; 3]);
    push("no-slip walls", &|s| {
        s.viscosity.kinematic = 1e-3;
        s.domain.no_slip = true;
    });
    variants
}

/// The stage's module with WORKGROUP_SIZE set to `size`, validated again as a pipeline would be.
fn validate_with_workgroup_size(label: &str, source: &str, entry: &str, size: u32) {
    let reflection = Reflection::of(label, source).unwrap();
    let mut constants = naga::back::PipelineConstants::default();
    if reflection.declares_override("WORKGROUP_SIZE") {
        constants.insert("WORKGROUP_SIZE".to_owned(), size as f64);
    }
    naga::back::pipeline_constants::process_overrides(
        reflection.module(),
        reflection.info(),
        Some((naga::ShaderStage::Compute, entry)),
        &constants,
    )
    .unwrap_or_else(|e| panic!("{label} with WORKGROUP_SIZE = {size}: {e}"));
}

#[test]
fn every_composition_of_the_shipped_scenes_and_the_report_validates() {
    let mut scenes = shipped_scenes();
    scenes.extend(planned_scenes(Mode::Quick).unwrap());
    scenes.extend(planned_scenes(Mode::Full).unwrap());
    scenes.extend(feature_variants());
    let mut flag_sets = BTreeSet::new();
    let mut sources = BTreeSet::new();
    let mut checked = 0;
    for (label, scene) in &scenes {
        let flags: Vec<&str> = scene_flags(scene).enabled().collect();
        flag_sets.insert(flags.join(" "));
        // A small count: the WGSL does not depend on it, and the program is cheap to build.
        let program = StepProgram::for_scene(scene, 1000, 256).unwrap_or_else(|e| panic!("{label}: {e}"));
        program.check().unwrap_or_else(|e| panic!("{label}: {e}"));
        for (entry, stage) in program.stages() {
            if sources.insert((stage.source.clone(), stage.entry_point.clone())) {
                let stage_label = format!("{label}: {} / {}", entry.name, stage.label);
                for size in WORKGROUP_SIZES {
                    validate_with_workgroup_size(&stage_label, &stage.source, &stage.entry_point, size);
                }
                checked += 1;
            }
        }
    }
    eprintln!("{} scenes, {} flag combinations, {checked} distinct stage sources", scenes.len(), flag_sets.len());
    assert!(flag_sets.len() >= 12, "the variants reach many combinations: {flag_sets:#?}");
}

#[test]
fn what_a_scene_does_not_use_is_not_composed() {
    let dam = Scene::load(&tamshy::scene::catalogue::resolve("dam_break")).unwrap();
    let program = StepProgram::for_scene(&dam, 1000, 256).unwrap();
    let forces = &program.entry("forces").unwrap().stages[0].source;
    for absent in
        ["fn field_acceleration", "viscosity_sum", "fn boundary_drag", "fn nearest_image", "periodic_correct("]
    {
        assert!(!forces.contains(absent), "the dam break's forces pass contains `{absent}`");
    }
    let entries: Vec<&str> = program.entries.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(entries, ["cell_key", "counting sort", "reorder", "density", "forces", "stir", "timestep", "integrate"]);
    assert!(program.entry("stir").unwrap().switchable, "the stir is recorded only while stirring");
}
