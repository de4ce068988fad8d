//! The step program's machinery on the GPU, with stages of the tests' own: iteration loops whose
//! end is decided on the GPU (the iterations run, the tolerance, the minimum and the maximum, a
//! loop starting afresh every step, a count no workgroup size divides), fixed repetitions, and
//! buffers bound by name whatever order the WGSL declares them in.

mod common;

use tamshy::gpu::readback::read_pod;
use tamshy::gpu::shader::{compose_texts, embedded, Flags, ModuleText};
use tamshy::sim::buffers::{BufferSpec, BufferTable, Extent};
use tamshy::sim::program::{
    CompiledProgram, Convergence, Dispatch, LoopState, Part, ProgramEntry, Repeat, Stage, StepProgram,
};

/// The values the test stages change, and their count.
const VALUES: &str = "
struct Count { n: u32, _pad0: u32, _pad1: u32, _pad2: u32 }
@group(0) @binding(auto) var<uniform> count: Count;
@group(0) @binding(auto) var<storage, read_write> value: array<f32>;
";

/// Halves every value and reports |value| as the iteration's error.
const HALVE: &str = "
@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    var error = 0.0;
    if (i < count.n) {
        value[i] = 0.5 * value[i];
        error = abs(value[i]);
    }
    report_iteration_error(wid, nwg, lid, error);
}
";

/// Adds one to every value.
const INCREMENT: &str = "
@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = global_index(wid, nwg, lid);
    if (i < count.n) {
        value[i] = value[i] + 1.0;
    }
}
";

const N: u32 = 1001;

/// The embedded `modules`, then the test's own texts.
fn source(modules: &[&str], own: &[&str]) -> String {
    let mut texts = embedded(modules).unwrap();
    texts.extend(own.iter().map(|&text| ModuleText { name: "test", text }));
    compose_texts(&texts, tamshy::sim::flow::closed(&mut Flags::new())).unwrap()
}

fn initial_values() -> Vec<f32> {
    (0..N).map(|i| 1.0 + (i % 7) as f32).collect()
}

fn program_with(entry: ProgramEntry) -> StepProgram {
    let mut program = StepProgram::new(common::gpu().workgroup_size);
    program.add_buffer(BufferSpec::uniform("count", &[N, 0, 0, 0]));
    program.add_buffer(BufferSpec::array("value", 4, N as u64, Extent::Particles));
    program.add_entry(entry);
    program.check().unwrap();
    program
}

fn halving_loop(max_iterations: u32, min_iterations: u32, tolerance: f32) -> StepProgram {
    let body = Stage::new(
        "halve",
        source(&["core/common", "core/iteration_error"], &[VALUES, HALVE]),
        "main",
        Dispatch::Items(N),
    );
    let convergence = Convergence { name: "halving".into(), max_iterations, min_iterations, tolerance, error_items: N };
    program_with(ProgramEntry {
        name: "halving".into(),
        part: Part::Solve,
        stages: vec![body],
        repeat: Repeat::Until(convergence),
        switchable: false,
    })
}

/// Builds the program, uploads the initial values, runs it `runs` times (one submission each, as
/// steps would be) and returns the values and the loop state.
fn run(program: &StepProgram, runs: u32) -> (Vec<f32>, Option<LoopState>, CompiledProgram) {
    let ctx = common::gpu();
    let table = BufferTable::allocate(&ctx.device, &program.buffers);
    ctx.queue.write_buffer(table.buffer("value"), 0, bytemuck::cast_slice(&initial_values()));
    let compiled = CompiledProgram::build(&ctx.device, &ctx.queue, program, &table).unwrap();
    for _ in 0..runs {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            compiled.encode(&mut pass, |_| true);
        }
        ctx.queue.submit([encoder.finish()]);
    }
    let values = read_pod(&ctx.device, &ctx.queue, table.buffer("value"), N as usize);
    let state = table.get("halving_state").map(|b| read_pod::<LoopState>(&ctx.device, &ctx.queue, b, 1)[0]);
    (values, state, compiled)
}

fn mean(values: &[f32]) -> f64 {
    values.iter().map(|&v| v as f64).sum::<f64>() / values.len() as f64
}

/// Iterations the halving loop needs from `start` to reach `tolerance`, within [min, max].
fn expected_iterations(start: f64, tolerance: f64, min: u32, max: u32) -> u32 {
    let mut k = 0;
    let mut error = start;
    while k < max && (k < min || error > tolerance) {
        error *= 0.5;
        k += 1;
    }
    k
}

fn halved(times: u32) -> Vec<f32> {
    initial_values().iter().map(|&v| v * 0.5f32.powi(times as i32)).collect()
}

#[test]
fn a_loop_stops_on_the_gpu_once_the_mean_error_is_below_the_tolerance() {
    let start = mean(&initial_values());
    let expected = expected_iterations(start, 0.01, 1, 50);
    assert_eq!(expected, 9, "the tolerance is not borderline: {start} / 2^9 < 0.01 < {start} / 2^8");
    let (values, state, compiled) = run(&halving_loop(50, 1, 0.01), 1);
    let state = state.unwrap();
    assert_eq!((state.iterations, state.done, state.converged), (9, 1, 1), "{state:?}");
    assert!((state.error as f64 - start / 512.0).abs() < 1e-6, "{state:?}");
    assert_eq!(values, halved(9), "the 41 recorded iterations after convergence did nothing");
    // begin, then 50 × (body + check), all labelled with the entry's name.
    assert_eq!(compiled.dispatch_labels(), vec!["halving".to_string(); 1 + 2 * 50]);
}

#[test]
fn a_loop_runs_at_least_its_minimum_and_at_most_its_maximum() {
    let (values, state, _) = run(&halving_loop(4, 1, 0.01), 1);
    let state = state.unwrap();
    assert_eq!((state.iterations, state.done, state.converged), (4, 1, 0), "stopped at the maximum, not converged");
    assert_eq!(values, halved(4));
    let (values, state, _) = run(&halving_loop(50, 12, 0.01), 1);
    assert_eq!((state.unwrap().iterations, state.unwrap().converged), (12, 1), "converged at 9, ran its minimum 12");
    assert_eq!(values, halved(12));
}

#[test]
fn every_step_starts_the_loop_afresh() {
    // The first run needs 9 halvings; the second starts below the tolerance and runs its minimum, 1.
    let (values, state, _) = run(&halving_loop(50, 1, 0.01), 2);
    assert_eq!(state.unwrap().iterations, 1);
    assert_eq!(values, halved(10));
}

#[test]
fn a_fixed_repetition_runs_its_stages_that_many_times() {
    let stage = Stage::new("increment", source(&["core/common"], &[VALUES, INCREMENT]), "main", Dispatch::Items(N));
    let entry = ProgramEntry {
        name: "thrice".into(),
        part: Part::Solve,
        stages: vec![stage],
        repeat: Repeat::Times(3),
        switchable: false,
    };
    let (values, _, compiled) = run(&program_with(entry), 2);
    let expected: Vec<f32> = initial_values().iter().map(|v| v + 6.0).collect();
    assert_eq!(values, expected);
    assert_eq!(compiled.dispatch_labels().len(), 3);
}

/// Writes 1 to `first` and 2 to `second`, the two declared in the given order.
fn writer(first_declared: &str, second_declared: &str) -> String {
    let body = format!(
        "
@group(0) @binding(auto) var<storage, read_write> {first_declared}: array<f32>;
@group(0) @binding(auto) var<storage, read_write> {second_declared}: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {{
    if (id.x < arrayLength(&first)) {{
        first[id.x] = 1.0;
        second[id.x] = 2.0;
    }}
}}
"
    );
    source(&[], &[&body])
}

#[test]
fn buffers_are_bound_by_name_whatever_the_declaration_order() {
    let ctx = common::gpu();
    for (a, b) in [("first", "second"), ("second", "first")] {
        let mut program = StepProgram::new(ctx.workgroup_size);
        program.add_buffer(BufferSpec::array("first", 4, 64, Extent::Fixed));
        program.add_buffer(BufferSpec::array("second", 4, 64, Extent::Fixed));
        let stage = Stage::new("write", writer(a, b), "main", Dispatch::Items(64));
        program.add_entry(ProgramEntry::once("write", Part::Solve, vec![stage]));
        program.check().unwrap();
        let table = BufferTable::allocate(&ctx.device, &program.buffers);
        let compiled = CompiledProgram::build(&ctx.device, &ctx.queue, &program, &table).unwrap();
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            compiled.encode(&mut pass, |_| true);
        }
        ctx.queue.submit([encoder.finish()]);
        let first: Vec<f32> = read_pod(&ctx.device, &ctx.queue, table.buffer("first"), 64);
        let second: Vec<f32> = read_pod(&ctx.device, &ctx.queue, table.buffer("second"), 64);
        assert!(first.iter().all(|&v| v == 1.0) && second.iter().all(|&v| v == 2.0), "declared {a}, {b}");
    }
}

#[test]
fn a_binding_without_its_buffer_or_of_another_layout_is_refused_by_name() {
    let ctx = common::gpu();
    let stage = Stage::new("write", writer("first", "second"), "main", Dispatch::Items(64));
    let mut missing = StepProgram::new(ctx.workgroup_size);
    missing.add_buffer(BufferSpec::array("first", 4, 64, Extent::Fixed));
    missing.add_entry(ProgramEntry::once("write", Part::Solve, vec![stage.clone()]));
    let error = missing.check().unwrap_err().to_string();
    assert!(error.contains("no buffer is named `second`"), "{error}");
    let table = BufferTable::allocate(&ctx.device, &missing.buffers);
    let built = CompiledProgram::build(&ctx.device, &ctx.queue, &missing, &table).err().unwrap().to_string();
    assert!(built.contains("`second`"), "the device build refuses it too: {built}");

    let mut wrong = StepProgram::new(ctx.workgroup_size);
    wrong.add_buffer(BufferSpec::array("first", 4, 64, Extent::Fixed));
    wrong.add_buffer(BufferSpec::array("second", 16, 16, Extent::Fixed));
    wrong.add_entry(ProgramEntry::once("write", Part::Solve, vec![stage.clone()]));
    let error = wrong.check().unwrap_err().to_string();
    assert!(error.contains("`second`") && error.contains("4-byte") && error.contains("16-byte"), "{error}");

    let mut aliased = StepProgram::new(ctx.workgroup_size);
    aliased.add_buffer(BufferSpec::array("first", 4, 64, Extent::Fixed));
    aliased.add_buffer(BufferSpec::array("other", 4, 64, Extent::Fixed));
    aliased.add_entry(ProgramEntry::once("write", Part::Solve, vec![stage.alias("second", "other")]));
    aliased.check().unwrap();

    let mut twice = StepProgram::new(ctx.workgroup_size);
    twice.add_buffer(BufferSpec::array("first", 4, 64, Extent::Fixed));
    twice.add_buffer(BufferSpec::array("first", 4, 64, Extent::Fixed));
    assert!(twice.check().unwrap_err().to_string().contains("two buffers are named `first`"));
}

#[test]
fn a_loop_body_that_does_not_fit_its_loop_is_refused_before_the_gpu() {
    // The error reduction is as wide as the particle passes' workgroups: a body stage of a literal
    // size of its own would sum the wrong invocations.
    let fixed = HALVE.replace("@workgroup_size(WORKGROUP_SIZE)", "@workgroup_size(64)");
    let body = Stage::new(
        "halve",
        source(&["core/common", "core/iteration_error"], &[VALUES, &fixed]),
        "main",
        Dispatch::Items(N),
    );
    let convergence =
        Convergence { name: "halving".into(), max_iterations: 5, min_iterations: 1, tolerance: 0.01, error_items: N };
    let mut program = StepProgram::new(256);
    program.add_buffer(BufferSpec::uniform("count", &[N, 0, 0, 0]));
    program.add_buffer(BufferSpec::array("value", 4, N as u64, Extent::Particles));
    let entry = |stages, convergence| ProgramEntry {
        name: "halving".into(),
        part: Part::Solve,
        stages,
        repeat: Repeat::Until(convergence),
        switchable: false,
    };
    let mut literal = program.clone();
    literal.add_entry(entry(vec![body], convergence.clone()));
    let error = literal.check().unwrap_err().to_string();
    assert!(error.contains("workgroups of 64") && error.contains("WORKGROUP_SIZE"), "{error}");

    // A body over more items than the loop's error partials were sized for.
    let halve = Stage::new(
        "halve",
        source(&["core/common", "core/iteration_error"], &[VALUES, HALVE]),
        "main",
        Dispatch::Items(N),
    );
    let mut short = program.clone();
    short.add_entry(entry(vec![halve.clone()], Convergence { error_items: 10, ..convergence.clone() }));
    let error = short.check().unwrap_err().to_string();
    assert!(error.contains("error_items is too small"), "{error}");

    let mut long = program;
    long.add_entry(entry(vec![halve; 9], convergence));
    assert!(long.check().unwrap_err().to_string().contains("at most 8 stages"));
}
