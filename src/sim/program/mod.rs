//! The step as a program: the ordered list of its entries (each a named group of stages with a
//! repetition), and the named buffers they bind. It is plain data, built from a scene without a
//! device (`StepProgram::for_scene`), so it can be inspected and every stage's WGSL validated on
//! the CPU; `CompiledProgram` builds, encodes, labels and profiles it on a device. Adding or
//! removing a stage is one place: the entry list.
//!
//! - A `Stage` is one dispatch: its composed WGSL and entry point, its size (per item, the
//!   workgroup size read from the entry point, or a number of workgroups), and aliases where a
//!   WGSL binding name stands for a buffer of another name (a scan level's `scan_data`).
//! - A `ProgramEntry` groups stages under one name (the label of their dispatches and the stage
//!   the profiler times, e.g. `counting sort`), repeated once, a fixed number of times, or as an
//!   iteration loop decided on the GPU (`Repeat::Until`, see iteration.rs). A switchable entry is
//!   recorded only while switched on (the stir).
//! - `readouts` are entries outside the step, run on request (the statistics).

mod compiled;
mod compose;
pub mod iteration;
mod scene;

pub use compiled::{CompiledProgram, ProgramError};
pub use compose::Composer;
pub use iteration::{Convergence, LoopState};
pub use scene::{domain_boundary, scene_flags};

use super::buffers::BufferSpec;
use crate::gpu::binding::{check_binding, BindingError, Reflection};
use crate::gpu::compute::WORKGROUP_SIZE_CONSTANT;
use crate::gpu::Workgroups;
use std::collections::BTreeSet;

/// How many workgroups a stage dispatches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dispatch {
    /// One invocation per item; the workgroup size is the entry point's (its literal, or the
    /// WORKGROUP_SIZE pipeline constant of the context).
    Items(u32),
    /// One invocation per particle slot, as `Items`; in a program with open flow
    /// (`StepProgram::open_flow`), one per live particle: the counts are read on the GPU from
    /// `live_dispatch` (src/sim/flow.rs), so an empty slot launches nothing.
    Particles(u32),
    /// This many workgroups.
    Workgroups(u32),
}

/// One dispatch of the step.
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    /// The pipeline's label (e.g. `clear cell counts`).
    pub label: String,
    /// The composed WGSL (src/gpu/shader.rs).
    pub source: String,
    pub entry_point: String,
    pub dispatch: Dispatch,
    /// (WGSL binding name, buffer name) where the two differ.
    pub aliases: Vec<(String, String)>,
}

impl Dispatch {
    /// The workgroups for an entry point of `workgroup_size` invocations.
    pub fn workgroups(self, workgroup_size: u32) -> Workgroups {
        match self {
            Dispatch::Items(items) | Dispatch::Particles(items) => Workgroups::for_items(items, workgroup_size),
            Dispatch::Workgroups(count) => Workgroups::linear(count),
        }
    }
}

impl Stage {
    pub fn new(label: impl Into<String>, source: String, entry_point: &str, dispatch: Dispatch) -> Self {
        Self { label: label.into(), source, entry_point: entry_point.to_owned(), dispatch, aliases: Vec::new() }
    }

    /// Binds the WGSL binding `binding` to the buffer `buffer`.
    pub fn alias(mut self, binding: &str, buffer: impl Into<String>) -> Self {
        self.aliases.push((binding.to_owned(), buffer.into()));
        self
    }

    /// The buffer the WGSL binding `binding` is bound to.
    pub fn buffer_for<'a>(&'a self, binding: &'a str) -> &'a str {
        self.aliases.iter().find(|(from, _)| from == binding).map_or(binding, |(_, to)| to.as_str())
    }
}

/// How often an entry's stages run per step.
#[derive(Clone, Debug, PartialEq)]
pub enum Repeat {
    /// This many times in a row (1: once).
    Times(u32),
    /// As an iteration loop decided on the GPU.
    Until(Convergence),
}

/// Which part of the step an entry belongs to; `World::evaluate` runs the search and the solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The emitters: first in the step, so what they add is searched and solved with the rest.
    Flow,
    /// The neighbour search: cell keys, counting sort, reorder.
    Search,
    /// The pressure solver's entries: density, pressure, accelerations.
    Solve,
    /// The solver's entries that need this step's dt (DFSPH's solves): after the time step,
    /// before integration.
    Correct,
    /// Interaction that adds to the accelerations (the stir).
    Interaction,
    /// Time step and integration.
    Advance,
    /// Not part of the step (readouts).
    Readout,
}

/// A named group of stages.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgramEntry {
    pub name: String,
    pub part: Part,
    pub stages: Vec<Stage>,
    pub repeat: Repeat,
    /// Recorded only while switched on (`CompiledProgram::switch`); off at first.
    pub switchable: bool,
}

impl ProgramEntry {
    /// An entry whose stages run once per step.
    pub fn once(name: impl Into<String>, part: Part, stages: Vec<Stage>) -> Self {
        Self { name: name.into(), part, stages, repeat: Repeat::Times(1), switchable: false }
    }
}

/// The step and its readouts, with every buffer they bind.
#[derive(Clone, Debug, PartialEq)]
pub struct StepProgram {
    pub entries: Vec<ProgramEntry>,
    pub readouts: Vec<ProgramEntry>,
    pub buffers: Vec<BufferSpec>,
    /// Invocations per workgroup of the particle passes (the WORKGROUP_SIZE pipeline constant).
    pub workgroup_size: u32,
    /// The particle passes run over the live particles, a count the GPU keeps (emitters and
    /// drains, src/sim/flow.rs): `Dispatch::Particles` stages and the iteration loops' bodies
    /// are dispatched indirectly, from `live_dispatch`, and the loops' means are over them.
    pub open_flow: bool,
}

impl StepProgram {
    pub fn new(workgroup_size: u32) -> Self {
        Self { entries: Vec::new(), readouts: Vec::new(), buffers: Vec::new(), workgroup_size, open_flow: false }
    }

    pub fn add_buffer(&mut self, spec: BufferSpec) {
        self.buffers.push(spec);
    }

    pub fn add_buffers(&mut self, specs: impl IntoIterator<Item = BufferSpec>) {
        self.buffers.extend(specs);
    }

    /// Adds `entry` to the step; an iteration loop also brings its control buffers (iteration.rs).
    pub fn add_entry(&mut self, entry: ProgramEntry) {
        self.add_loop_buffers(&entry);
        self.entries.push(entry);
    }

    /// Adds `entry` as a readout, run on request outside the step.
    pub fn add_readout(&mut self, entry: ProgramEntry) {
        self.add_loop_buffers(&entry);
        self.readouts.push(entry);
    }

    fn add_loop_buffers(&mut self, entry: &ProgramEntry) {
        if let Repeat::Until(convergence) = &entry.repeat {
            self.buffers.extend(convergence.buffers(self.workgroup_size));
        }
    }

    pub fn buffer(&self, name: &str) -> Option<&BufferSpec> {
        self.buffers.iter().find(|b| b.name == name)
    }

    pub fn entry(&self, name: &str) -> Option<&ProgramEntry> {
        self.entries.iter().chain(&self.readouts).find(|e| e.name == name)
    }

    /// Every stage of the step and the readouts with its entry, the loops' control stages included.
    pub fn stages(&self) -> Vec<(&ProgramEntry, Stage)> {
        let mut stages = Vec::new();
        for entry in self.entries.iter().chain(&self.readouts) {
            stages.extend(entry.stages.iter().map(|stage| (entry, loop_aliases(entry, stage.clone()))));
            if let Repeat::Until(convergence) = &entry.repeat {
                stages.extend(convergence.control_stages(self.open_flow).into_iter().map(|stage| (entry, stage)));
            }
        }
        stages
    }

    /// `stage` of `entry` parses and validates, and every binding it uses has its buffer.
    fn check_stage(&self, entry: &ProgramEntry, stage: &Stage) -> Result<Reflection, BindingError> {
        let label = format!("{} / {}", entry.name, stage.label);
        let reflection = Reflection::of(&label, &stage.source)?;
        for binding in reflection.bindings_used_by(&[&stage.entry_point])? {
            let name = stage.buffer_for(&binding.name);
            let spec =
                self.buffer(name).ok_or_else(|| BindingError(format!("{label}: no buffer is named `{name}`")))?;
            check_binding(&label, &binding, &spec.shape())?;
        }
        Ok(reflection)
    }

    /// Checks the program on the CPU, as building it on a device would: unique buffer names; for
    /// every stage WGSL that parses and validates, an entry point that exists, and for every
    /// binding it uses a buffer of that name (or alias) of the declared kind and layout; and loop
    /// bodies that fit their loops (`Convergence::check_body`).
    pub fn check(&self) -> Result<(), BindingError> {
        let mut names = BTreeSet::new();
        for buffer in &self.buffers {
            if !names.insert(buffer.name.as_str()) {
                return Err(BindingError(format!("two buffers are named `{}`", buffer.name)));
            }
        }
        for entry in self.entries.iter().chain(&self.readouts) {
            let mut body = Vec::new();
            for stage in &entry.stages {
                let reflection = self.check_stage(entry, &loop_aliases(entry, stage.clone()))?;
                let size =
                    reflection.workgroup_size(&stage.entry_point, (WORKGROUP_SIZE_CONSTANT, self.workgroup_size))?;
                body.push((stage.dispatch.workgroups(size), size));
            }
            if let Repeat::Until(convergence) = &entry.repeat {
                for stage in convergence.control_stages(self.open_flow) {
                    self.check_stage(entry, &stage)?;
                }
                convergence.check_body(&body, self.workgroup_size).map_err(BindingError)?;
            }
        }
        Ok(())
    }
}

/// A loop body's stages bind the loop's error partials under the loop's own name.
fn loop_aliases(entry: &ProgramEntry, stage: Stage) -> Stage {
    match &entry.repeat {
        Repeat::Until(convergence) => convergence.alias_body(stage),
        Repeat::Times(_) => stage,
    }
}
