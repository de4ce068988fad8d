//! A `StepProgram` built on a device: one pipeline per stage (its layout read from its WGSL),
//! bound by name from a `BufferTable`, with its dispatch size resolved. It records the step into
//! a compute pass, lists the labels of the dispatches it records, and gives the profiler one
//! stage per entry. A switchable entry is built the first time it is switched on.

use super::{Dispatch, Part, ProgramEntry, Repeat, Stage, StepProgram};
use crate::gpu::binding::{BindingError, Reflection};
use crate::gpu::compute::{BoundPass, ComputeKernel};
use crate::sim::buffers::BufferTable;
use crate::sim::profile::Stage as ProfiledStage;
use std::collections::HashMap;
use std::fmt;

/// A program whose WGSL or bindings do not fit together (a bug in the shaders or the program:
/// `StepProgram::check` finds the same on the CPU).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProgramError(pub String);

impl fmt::Display for ProgramError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ProgramError {}

impl From<BindingError> for ProgramError {
    fn from(error: BindingError) -> Self {
        ProgramError(error.0)
    }
}

/// A body stage of an iteration loop: dispatched with the counts at `offset` of the loop's
/// indirect buffer.
struct IndirectPass {
    kernel: ComputeKernel,
    group: wgpu::BindGroup,
    offset: u64,
}

/// An iteration loop's passes: the control stages around the body's indirect dispatches.
struct LoopBody {
    begin: BoundPass,
    passes: Vec<IndirectPass>,
    check: BoundPass,
    iterations: u32,
    arguments: wgpu::Buffer,
}

enum Body {
    Repeated { passes: Vec<BoundPass>, times: u32 },
    Loop(Box<LoopBody>),
}

impl Body {
    fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        match self {
            Body::Repeated { passes, times } => {
                for _ in 0..*times {
                    passes.iter().for_each(|p| p.encode(pass));
                }
            }
            Body::Loop(body) => {
                let LoopBody { begin, passes, check, iterations, arguments } = body.as_ref();
                begin.encode(pass);
                for _ in 0..*iterations {
                    for stage in passes {
                        stage.kernel.dispatch_indirect(pass, &stage.group, arguments, stage.offset);
                    }
                    check.encode(pass);
                }
            }
        }
    }

    fn dispatch_count(&self) -> usize {
        match self {
            Body::Repeated { passes, times } => passes.len() * *times as usize,
            Body::Loop(body) => 1 + (body.passes.len() + 1) * body.iterations as usize,
        }
    }
}

struct CompiledEntry {
    spec: ProgramEntry,
    /// None: a switchable entry not switched on yet.
    body: Option<Body>,
    on: bool,
}

impl CompiledEntry {
    fn recorded(&self) -> Option<&Body> {
        self.body.as_ref().filter(|_| self.on)
    }
}

/// Builds stages, sharing one shader module per distinct source.
struct Builder<'a> {
    device: &'a wgpu::Device,
    queue: &'a wgpu::Queue,
    table: &'a BufferTable,
    workgroup_size: u32,
    modules: HashMap<String, (Reflection, wgpu::ShaderModule)>,
    /// `live_dispatch` in a program with open flow.
    live: Option<wgpu::Buffer>,
}

/// `live_dispatch` in a program with open flow, which its passes over the particles read.
fn live_buffer(table: &BufferTable, open_flow: bool) -> Option<wgpu::Buffer> {
    open_flow.then(|| table.buffer(crate::sim::flow::LIVE_DISPATCH).clone())
}

/// Where in `live_dispatch` (src/sim/flow.rs) the counts for passes of `size` invocations are:
/// the particle passes' size first, then the sort's literal 256.
fn live_offset(size: u32, workgroup_size: u32, label: &str) -> Result<u64, ProgramError> {
    match size {
        _ if size == workgroup_size => Ok(0),
        crate::sim::flow::SORT_WORKGROUP => Ok(12),
        _ => Err(ProgramError(format!(
            "{label}: a pass over the live particles must have workgroups of {workgroup_size} or {}, not {size}",
            crate::sim::flow::SORT_WORKGROUP
        ))),
    }
}

impl Builder<'_> {
    fn kernel(&mut self, entry: &ProgramEntry, stage: &Stage) -> Result<ComputeKernel, ProgramError> {
        let label = format!("{} / {}", entry.name, stage.label);
        if !self.modules.contains_key(&stage.source) {
            let reflection = Reflection::of(&label, &stage.source)?;
            let module = self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(&stage.label),
                source: wgpu::ShaderSource::Wgsl(stage.source.as_str().into()),
            });
            self.modules.insert(stage.source.clone(), (reflection, module));
        }
        let (reflection, module) = &self.modules[&stage.source];
        let kernel = ComputeKernel::from_module(
            self.device,
            &stage.label,
            reflection,
            module,
            &stage.entry_point,
            self.workgroup_size,
        )?;
        Ok(kernel)
    }

    fn group(&self, kernel: &ComputeKernel, stage: &Stage) -> Result<wgpu::BindGroup, ProgramError> {
        Ok(kernel.bind(self.device, |name| self.table.named(stage.buffer_for(name)))?)
    }

    fn bound(&mut self, entry: &ProgramEntry, stage: &Stage) -> Result<BoundPass, ProgramError> {
        let kernel = self.kernel(entry, stage)?;
        let group = self.group(&kernel, stage)?;
        let size = stage.dispatch.workgroups(kernel.workgroup_size());
        let indirect = match (&self.live, stage.dispatch) {
            (Some(live), Dispatch::Particles(_)) => {
                Some((live.clone(), live_offset(kernel.workgroup_size(), self.workgroup_size, &kernel.label)?))
            }
            _ => None,
        };
        Ok(BoundPass { kernel, group, size, indirect })
    }

    fn body(&mut self, entry: &ProgramEntry) -> Result<Body, ProgramError> {
        match &entry.repeat {
            Repeat::Times(times) => {
                let passes = entry.stages.iter().map(|stage| self.bound(entry, stage)).collect::<Result<_, _>>()?;
                Ok(Body::Repeated { passes, times: *times })
            }
            Repeat::Until(convergence) => {
                let mut passes = Vec::new();
                let mut body = Vec::new();
                // Each dispatch's full size, with its workgroup size where it runs over the particles.
                let mut sizes = Vec::new();
                for (index, stage) in entry.stages.iter().enumerate() {
                    let stage = convergence.alias_body(stage.clone());
                    let kernel = self.kernel(entry, &stage)?;
                    let group = self.group(&kernel, &stage)?;
                    let (size, workgroup) =
                        (stage.dispatch.workgroups(kernel.workgroup_size()), kernel.workgroup_size());
                    body.push((size, workgroup));
                    let per_particle = matches!(stage.dispatch, Dispatch::Particles(_));
                    sizes.push((size, if per_particle { workgroup } else { 0 }));
                    passes.push(IndirectPass { kernel, group, offset: 12 * index as u64 });
                }
                convergence.check_body(&body, self.workgroup_size).map_err(ProgramError)?;
                let control = convergence.control(&sizes);
                self.queue.write_buffer(
                    self.table.buffer(&convergence.control_buffer()),
                    0,
                    bytemuck::bytes_of(&control),
                );
                let control_stages = convergence.control_stages(self.live.is_some());
                let [begin, check] = <[Stage; 2]>::try_from(control_stages).expect("two control stages");
                Ok(Body::Loop(Box::new(LoopBody {
                    begin: self.bound(entry, &begin)?,
                    passes,
                    check: self.bound(entry, &check)?,
                    iterations: convergence.max_iterations,
                    arguments: self.table.buffer(&convergence.dispatch_buffer()).clone(),
                })))
            }
        }
    }

    fn entry(&mut self, spec: &ProgramEntry) -> Result<CompiledEntry, ProgramError> {
        let body = if spec.switchable { None } else { Some(self.body(spec)?) };
        Ok(CompiledEntry { spec: spec.clone(), body, on: !spec.switchable })
    }
}

/// The step's and the readouts' pipelines, bound and sized.
pub struct CompiledProgram {
    entries: Vec<CompiledEntry>,
    readouts: Vec<CompiledEntry>,
    workgroup_size: u32,
    open_flow: bool,
}

impl CompiledProgram {
    /// Builds every entry of `program` (switchable ones when first switched on), bound to `table`.
    pub fn build(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        program: &StepProgram,
        table: &BufferTable,
    ) -> Result<Self, ProgramError> {
        let live = live_buffer(table, program.open_flow);
        let mut builder =
            Builder { device, queue, table, workgroup_size: program.workgroup_size, modules: HashMap::new(), live };
        let entries = program.entries.iter().map(|e| builder.entry(e)).collect::<Result<_, _>>()?;
        let readouts = program.readouts.iter().map(|e| builder.entry(e)).collect::<Result<_, _>>()?;
        Ok(Self { entries, readouts, workgroup_size: program.workgroup_size, open_flow: program.open_flow })
    }

    /// Switches the switchable entry `name` on or off, building it the first time it goes on.
    pub fn switch(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        table: &BufferTable,
        name: &str,
        on: bool,
    ) -> Result<(), ProgramError> {
        let workgroup_size = self.workgroup_size;
        let live = live_buffer(table, self.open_flow);
        let entry = self
            .entries
            .iter_mut()
            .find(|e| e.spec.name == name && e.spec.switchable)
            .ok_or_else(|| ProgramError(format!("the program has no switchable entry `{name}`")))?;
        if on && entry.body.is_none() {
            let mut builder = Builder { device, queue, table, workgroup_size, modules: HashMap::new(), live };
            entry.body = Some(builder.body(&entry.spec)?);
        }
        entry.on = on;
        Ok(())
    }

    pub fn is_on(&self, name: &str) -> bool {
        self.entries.iter().any(|e| e.spec.name == name && e.recorded().is_some())
    }

    /// Records the entries of the step whose part `parts` accepts.
    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>, parts: impl Fn(Part) -> bool) {
        for entry in self.entries.iter().filter(|e| parts(e.spec.part)) {
            if let Some(body) = entry.recorded() {
                body.encode(pass);
            }
        }
    }

    /// Records the readout `name`.
    pub fn encode_readout(&self, pass: &mut wgpu::ComputePass<'_>, name: &str) {
        let readout = self.readouts.iter().find(|e| e.spec.name == name);
        if let Some(body) = readout.and_then(CompiledEntry::recorded) {
            body.encode(pass);
        }
    }

    /// The label of every dispatch one step records, in order: each is its entry's name.
    pub fn dispatch_labels(&self) -> Vec<String> {
        self.entries
            .iter()
            .filter_map(|e| e.recorded().map(|body| (e, body)))
            .flat_map(|(e, body)| std::iter::repeat_n(e.spec.name.clone(), body.dispatch_count()))
            .collect()
    }

    /// The step's recorded entries as the profiler's stages, in order.
    pub(crate) fn profiled_stages(&self) -> Vec<ProfiledStage<'_>> {
        self.entries
            .iter()
            .filter_map(|e| e.recorded().map(|body| (e, body)))
            .map(|(e, body)| ProfiledStage { name: &e.spec.name, encode: Box::new(move |p| body.encode(p)) })
            .collect()
    }
}
