//! The world: the scene's step program built on a device, its buffers, and the host's view of
//! them.
//!
//! One step, all on the GPU, as the program lists it (src/sim/program/scene.rs): the neighbour
//! search (cell keys → stable counting sort → reorder into cell order) → the pressure solver's
//! entries (SESPH / WCSPH: density & pressure, then forces with the maxima for dt) → the stir
//! while one is active → time step → integrate & boundary corrections. Many steps are recorded
//! into one compute pass; the host reads the small step state or the statistics only when it
//! asks. The World builds, encodes, labels and profiles whatever the program lists.

use super::buffers::BufferTable;
use super::checkpoint::{self, Checkpoint, SavedBuffer};
use super::fault::{Fault, FaultReport, ParticleReport};
use super::flow::{live_arguments, Population, LIVE_DISPATCH, POPULATION};
use super::measure::{self, ProbeReading};
use super::memory::{MemoryEstimate, SimError};
use super::params::{SimParams, StepState};
use super::profile::{time_stages, PassTimings};
use super::program::{CompiledProgram, Convergence, LoopState, Part, Repeat, StepProgram};
use super::stats::{FrameStats, PARTIAL_STRIDE};
use super::stir::{StirForce, StirParams};
use crate::boundary::solids::{
    any_body, BodyState, BodyStateGpu, SolidLoad, BODY_IMPULSES, BODY_IMPULSE_COUNTS, BODY_IMPULSE_RESOLUTION,
    BODY_STATE,
};
use crate::gpu::binding::NamedBuffer;
use crate::gpu::readback::{read_buffer, read_pod, AsyncReadback};
use crate::gpu::GpuContext;
use crate::scene::{InitialParticles, Scene};
use std::borrow::Cow;

/// Most steps recorded into one submission by `advance_to`.
const MAX_STEPS_PER_SUBMIT: u32 = 256;

/// The step state's and the population's sizes, the head of a statistics read.
const STATE_BYTES: u64 = std::mem::size_of::<StepState>() as u64;
const POPULATION_BYTES: u64 = std::mem::size_of::<Population>() as u64;

/// The switchable entry of the stir pass.
const STIR: &str = "stir";

/// Particle data read back in the current (cell-sorted) order.
#[derive(Clone, Debug, Default)]
pub struct ParticleSnapshot {
    pub time: f64,
    pub id: Vec<u32>,
    /// Relative to the domain's lower corner, as the simulation stores them; add `origin` (or use
    /// [`ParticleSnapshot::file_position`]) for the scene file's coordinates.
    pub position: Vec<[f32; 4]>,
    pub velocity: Vec<[f32; 4]>,
    /// Density of the last step (computed before its integration).
    pub density: Vec<f32>,
    /// Pressure of the last step, from that density.
    pub pressure: Vec<f32>,
    /// The scene's origin: the domain's lower corner in the scene file's coordinates.
    pub origin: glam::DVec3,
}

impl ParticleSnapshot {
    /// Particle `i`'s position in the scene file's coordinates, in f64 so a far origin keeps the
    /// f32 offset's resolution.
    pub fn file_position(&self, i: usize) -> glam::DVec3 {
        let p = self.position[i];
        self.origin + glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
    }
}

/// One evaluation of density, pressure and acceleration, with the inputs it used, all in the
/// sorted order the GPU computed them in.
#[derive(Clone, Debug, Default)]
pub struct GpuEvaluation {
    pub id: Vec<u32>,
    pub position: Vec<[f32; 4]>,
    pub velocity: Vec<[f32; 4]>,
    pub density: Vec<f32>,
    pub pressure: Vec<f32>,
    pub acceleration: Vec<[f32; 4]>,
}

pub struct World {
    device: wgpu::Device,
    queue: wgpu::Queue,
    scene: Scene,
    params: SimParams,
    particle_count: u32,
    /// Invocations per workgroup of the particle passes.
    workgroup_size: u32,
    memory: MemoryEstimate,
    program: StepProgram,
    buffers: BufferTable,
    compiled: CompiledProgram,
    statistics_readback: AsyncReadback,
    last_stats: Option<FrameStats>,
}

/// The step's iteration loops, in step order.
fn loop_conditions(program: &StepProgram) -> impl Iterator<Item = &Convergence> {
    program.entries.iter().filter_map(|entry| match &entry.repeat {
        Repeat::Until(convergence) => Some(convergence),
        Repeat::Times(_) => None,
    })
}

fn vec4s(points: &[glam::DVec3], w: f32) -> Vec<[f32; 4]> {
    points.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32, w]).collect()
}

impl World {
    /// Builds the step for `scene`: spawns its particles, checks the memory they need against the
    /// adapter, allocates the buffers and compiles only the passes and terms the scene uses.
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self, SimError> {
        let initial = scene.particle_count() as u32;
        let slots = scene.particle_slots(initial as usize) as u32;
        let program = StepProgram::for_scene(scene, slots, ctx.workgroup_size)?;
        Self::build(ctx, scene, (initial, slots), program, || Cow::Owned(scene.spawn()))
    }

    /// Like `new`, with the initial particles given instead of spawned from the scene's blocks
    /// (for adversarial packings: coincident particles, all in one cell). The particle mass is
    /// still the scene's.
    pub fn with_particles(ctx: &GpuContext, scene: &Scene, initial: &InitialParticles) -> Result<Self, SimError> {
        let count = u32::try_from(initial.positions.len()).unwrap_or(u32::MAX);
        let slots = u32::try_from(scene.particle_slots(count as usize)).unwrap_or(u32::MAX);
        let program = StepProgram::for_scene(scene, slots, ctx.workgroup_size)?;
        Self::build(ctx, scene, (count, slots), program, || Cow::Borrowed(initial))
    }

    /// Checks `program`'s memory for `slots` particles against the adapter before `initial`
    /// makes the `count` it starts with (spawning millions is not free), then allocates, uploads
    /// and compiles.
    fn build<'a>(
        ctx: &GpuContext,
        scene: &Scene,
        (count, slots): (u32, u32),
        program: StepProgram,
        initial: impl FnOnce() -> Cow<'a, InitialParticles>,
    ) -> Result<Self, SimError> {
        let particle_count = slots;
        let memory = MemoryEstimate {
            from_capacity: scene.flow.capacity.is_some_and(|capacity| capacity as u32 == slots),
            ..MemoryEstimate::of(&program.buffers, particle_count)
        };
        memory.check(&ctx.limits)?;
        let initial = initial();
        let device = ctx.device.clone();
        let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let buffers = BufferTable::allocate(&device, &program.buffers);
        let upload = |name: &str, bytes: &[u8]| ctx.queue.write_buffer(buffers.buffer(name), 0, bytes);
        upload("position", bytemuck::cast_slice(&vec4s(&initial.positions, 1.0)));
        upload("velocity", bytemuck::cast_slice(&vec4s(&initial.velocities, 0.0)));
        let ids: Vec<u32> = (0..count).collect();
        upload("particle_id", bytemuck::cast_slice(&ids));
        upload(POPULATION, bytemuck::bytes_of(&Population::initial(count, ctx.workgroup_size)));
        if scene.flow.is_open() {
            upload(LIVE_DISPATCH, bytemuck::cast_slice(&live_arguments(count, ctx.workgroup_size)));
        }
        let partials = buffers.buffer("statistics_partials").size();
        let loops = (loop_conditions(&program).count() * std::mem::size_of::<LoopState>()) as u64;
        let statistics_readback = AsyncReadback::new(&device, STATE_BYTES + POPULATION_BYTES + loops + partials);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(SimError::OutOfMemory { estimate: memory, message: error.to_string() });
        }
        let compiled = CompiledProgram::build(&device, &ctx.queue, &program, &buffers)
            .map_err(|e| SimError::Program(e.to_string()))?;
        let world = Self {
            device,
            queue: ctx.queue.clone(),
            scene: scene.clone(),
            params: SimParams::new(scene, particle_count),
            particle_count,
            workgroup_size: ctx.workgroup_size,
            memory,
            program,
            buffers,
            compiled,
            statistics_readback,
            last_stats: None,
        };
        // Density and pressure of the initial state, so that statistics and renderers see real
        // values before the first step (the step recomputes them anyway).
        world.evaluate_in_place();
        Ok(world)
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The particle slots the buffers hold: every particle of a closed scene, `flow.capacity` in
    /// a scene with emitters or drains (`population` says how many are alive).
    pub fn particle_count(&self) -> u32 {
        self.particle_count
    }

    /// The particle population now (alive, emitted, drained), waiting for the GPU; a closed
    /// scene's is its slots, all alive.
    pub fn population(&self) -> Population {
        if !self.scene.flow.is_open() {
            return Population::initial(self.particle_count, self.workgroup_size);
        }
        read_pod(&self.device, &self.queue, self.buffers.buffer(POPULATION), 1)[0]
    }

    /// Invocations per workgroup of the particle passes (from the context it was built on).
    pub fn workgroup_size(&self) -> u32 {
        self.workgroup_size
    }

    pub fn memory(&self) -> &MemoryEstimate {
        &self.memory
    }

    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// The program this World runs.
    pub fn program(&self) -> &StepProgram {
        &self.program
    }

    /// The WGSL the first stage of the program's entry `entry` was compiled from (after the
    /// scene's flags were applied).
    pub fn shader_source(&self, entry: &str) -> Option<&str> {
        self.program.entry(entry).and_then(|e| e.stages.first()).map(|stage| stage.source.as_str())
    }

    /// Labels of the dispatches one step records, in order (each its entry's name).
    pub fn step_dispatches(&self) -> Vec<String> {
        self.compiled.dispatch_labels()
    }

    /// Runs one step with each entry in its own compute pass between GPU timestamps and returns
    /// the GPU time of each (waiting for them); `None` when the adapter has no timestamp queries.
    /// The step is a real one: the state advances as with `step(1)`.
    pub fn profile_step(&self) -> Option<PassTimings> {
        if self.particle_count == 0 {
            return Some(PassTimings { stages: vec![] });
        }
        time_stages(&self.device, &self.queue, &self.compiled.profiled_stages())
    }

    /// The buffer named `name` in the program's table (what renderers and tests read directly).
    pub fn buffer(&self, name: &str) -> Option<&wgpu::Buffer> {
        self.buffers.get(name)
    }

    /// The buffer named `name` with its shape, for binding by name (the renderer's layers).
    pub fn named_buffer(&self, name: &str) -> Option<NamedBuffer<'_>> {
        self.buffers.named(name)
    }

    pub fn position_buffer(&self) -> &wgpu::Buffer {
        self.buffers.buffer("position")
    }

    pub fn velocity_buffer(&self) -> &wgpu::Buffer {
        self.buffers.buffer("velocity")
    }

    pub fn density_buffer(&self) -> &wgpu::Buffer {
        self.buffers.buffer("density")
    }

    pub fn pressure_buffer(&self) -> &wgpu::Buffer {
        self.buffers.buffer("pressure")
    }

    /// Records `steps` full steps into `encoder`.
    pub fn encode_steps(&self, encoder: &mut wgpu::CommandEncoder, steps: u32) {
        if self.particle_count == 0 || steps == 0 {
            return;
        }
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("sph steps"), timestamp_writes: None });
        for _ in 0..steps {
            self.compiled.encode(&mut pass, |_| true);
        }
    }

    /// Starts, moves or (with `None`) stops the stir the following steps feel. The stir pass is
    /// built on first use and is recorded only while a stir is active.
    pub fn set_stir(&mut self, stir: Option<&StirForce>) {
        if let Some(stir) = stir {
            self.queue.write_buffer(self.buffers.buffer(STIR), 0, bytemuck::bytes_of(&StirParams::from(stir)));
        }
        self.compiled
            .switch(&self.device, &self.queue, &self.buffers, STIR, stir.is_some())
            .unwrap_or_else(|e| panic!("the stir pass: {e}"));
    }

    pub fn is_stirring(&self) -> bool {
        self.compiled.is_on(STIR)
    }

    /// Submits `steps` steps without waiting for them.
    pub fn step(&mut self, steps: u32) {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.encode_steps(&mut encoder, steps);
        self.queue.submit([encoder.finish()]);
    }

    /// Steps end exactly at `time` and change nothing after it until the target moves on.
    pub fn set_target_time(&mut self, time: f64) {
        self.params.target_time = time.min(f32::MAX as f64) as f32;
        self.queue.write_buffer(self.buffers.buffer("params"), 0, bytemuck::bytes_of(&self.params));
    }

    /// Removes the target time: every step advances.
    pub fn clear_target_time(&mut self) {
        self.set_target_time(f64::INFINITY);
    }

    fn target_reached(&self, state: &StepState) -> bool {
        let target = self.params.target_time;
        target - state.time <= 1e-7 * target.abs().max(1.0)
    }

    /// Advances to simulated time `time`, submitting batches of steps sized from the last dt and
    /// reading back only the 80-byte step state between batches. Returns that state.
    pub fn advance_to(&mut self, time: f64) -> StepState {
        self.set_target_time(time);
        let mut state = self.read_state();
        while !self.target_reached(&state) && self.particle_count > 0 {
            let remaining = self.params.target_time as f64 - state.time();
            let dt_guess = if state.last_step_dt > 0.0 { state.last_step_dt as f64 } else { self.scene.time.dt_max };
            let batch = (remaining / dt_guess).ceil().clamp(1.0, MAX_STEPS_PER_SUBMIT as f64) as u32;
            self.step(batch);
            let previous_steps = state.steps;
            state = self.read_state();
            if state.steps == previous_steps {
                break;
            }
        }
        state
    }

    pub fn read_state(&self) -> StepState {
        read_pod(&self.device, &self.queue, self.buffers.buffer("state"), 1)[0]
    }

    fn record_statistics(&self, encoder: &mut wgpu::CommandEncoder) {
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            self.compiled.encode_readout(&mut pass, "statistics");
        }
        let loop_bytes = std::mem::size_of::<LoopState>() as u64;
        self.statistics_readback.record_copy(encoder, self.buffers.buffer("state"), STATE_BYTES, 0);
        self.statistics_readback.record_copy(encoder, self.buffers.buffer(POPULATION), POPULATION_BYTES, STATE_BYTES);
        let mut offset = STATE_BYTES + POPULATION_BYTES;
        for convergence in loop_conditions(&self.program) {
            let state = self.buffers.buffer(&convergence.state_buffer());
            self.statistics_readback.record_copy(encoder, state, loop_bytes, offset);
            // Each row reports the largest error since the previous one.
            encoder.clear_buffer(state, std::mem::offset_of!(LoopState, max_error) as u64, Some(4));
            offset += loop_bytes;
        }
        let partials = self.buffers.buffer("statistics_partials");
        self.statistics_readback.record_copy(encoder, partials, partials.size(), offset);
    }

    /// Starts reading the statistics of the current state without waiting; `poll_statistics`
    /// returns them once the GPU has them. Does nothing while a read is already in flight.
    pub fn request_statistics(&mut self) {
        if self.statistics_readback.is_in_flight() {
            return;
        }
        let mut encoder = self.device.create_command_encoder(&Default::default());
        self.record_statistics(&mut encoder);
        self.queue.submit([encoder.finish()]);
        self.statistics_readback.start();
    }

    pub fn poll_statistics(&mut self) -> Option<FrameStats> {
        let bytes = self.statistics_readback.try_take(&self.device)?;
        Some(self.decode_statistics(&bytes))
    }

    /// The statistics of the current state, waiting for the GPU.
    pub fn statistics(&mut self) -> FrameStats {
        self.request_statistics();
        let bytes = self.statistics_readback.wait(&self.device).expect("a statistics read was requested");
        self.decode_statistics(&bytes)
    }

    fn decode_statistics(&mut self, bytes: &[u8]) -> FrameStats {
        let (state_bytes, population_bytes) = (STATE_BYTES as usize, POPULATION_BYTES as usize);
        let state: StepState = bytemuck::pod_read_unaligned(&bytes[..state_bytes]);
        let population: Population = bytemuck::pod_read_unaligned(&bytes[state_bytes..state_bytes + population_bytes]);
        let loop_bytes = std::mem::size_of::<LoopState>();
        let mut offset = state_bytes + population_bytes;
        let mut loops = Vec::new();
        for convergence in loop_conditions(&self.program) {
            loops.push((convergence.name.clone(), bytemuck::pod_read_unaligned(&bytes[offset..offset + loop_bytes])));
            offset += loop_bytes;
        }
        // The workgroups the readout ran (over the live particles: with open flow, the others'
        // partials are older).
        let partials: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes[offset..]);
        let partials = &partials[..population.groups as usize * PARTIAL_STRIDE];
        let open = self.scene.flow.is_open().then_some(&population);
        let stats = FrameStats::from_gpu(&state, self.last_stats.as_ref(), partials, population.alive, &loops, open);
        self.last_stats = Some(stats.clone());
        stats
    }

    /// The first `count` values of the per-particle buffer `name`.
    fn read<T: bytemuck::Pod>(&self, name: &str, count: u32) -> Vec<T> {
        read_pod(&self.device, &self.queue, self.buffers.buffer(name), count as usize)
    }

    /// Every live particle's id, position, velocity, density and pressure, waiting for the GPU.
    pub fn read_particles(&self) -> ParticleSnapshot {
        let alive = self.population().alive;
        ParticleSnapshot {
            time: self.read_state().time(),
            id: self.read("particle_id", alive),
            position: self.read("position", alive),
            velocity: self.read("velocity", alive),
            density: self.read("density", alive),
            pressure: self.read("pressure", alive),
            origin: self.scene.origin,
        }
    }

    /// The loops' state buffers, whose iteration totals a checkpoint carries on.
    fn loop_states(&self) -> Vec<String> {
        loop_conditions(&self.program).map(Convergence::state_buffer).collect()
    }

    /// This World's fingerprint: what a checkpoint must match to be restored here.
    pub fn fingerprint(&self) -> u64 {
        checkpoint::fingerprint(&self.program.buffers, self.particle_count, &self.loop_states())
    }

    /// Everything the next steps read from the earlier ones (src/sim/checkpoint.rs), waiting for
    /// the GPU.
    pub fn checkpoint(&self) -> Checkpoint {
        let loop_states = self.loop_states();
        let buffers = self
            .program
            .buffers
            .iter()
            .filter(|spec| checkpoint::is_saved(spec, &loop_states))
            .map(|spec| SavedBuffer {
                name: spec.name.clone(),
                element_bytes: spec.element_bytes() as u32,
                bytes: read_buffer(&self.device, &self.queue, self.buffers.buffer(&spec.name), 0, spec.bytes()),
            })
            .collect();
        Checkpoint { fingerprint: self.fingerprint(), buffers }
    }

    /// Puts `checkpoint`'s state into this World's buffers, so that its next steps are bit for
    /// bit those that followed the checkpoint. Refused, changing nothing, if it was taken under
    /// another scene, particle count or program (the fingerprints differ) or lacks a buffer.
    pub fn restore(&mut self, checkpoint: &Checkpoint) -> Result<(), String> {
        if checkpoint.fingerprint != self.fingerprint() {
            let particles = checkpoint.buffers.iter().find(|b| b.name == "particle_id").map(|b| b.bytes.len() / 4);
            let counts = match particles {
                Some(n) if n != self.particle_count as usize => {
                    format!("it holds {n} particles, this run has {}", self.particle_count)
                }
                _ => format!("both have {} particles, so the scene's parameters differ", self.particle_count),
            };
            return Err(format!(
                "it was written for another scene or particle count ({counts}; fingerprint {:016x}, this run's \
                 {:016x}): resume with the scene file and --particles the exporting run used",
                checkpoint.fingerprint,
                self.fingerprint()
            ));
        }
        let loop_states = self.loop_states();
        let wanted: Vec<_> = self.program.buffers.iter().filter(|s| checkpoint::is_saved(s, &loop_states)).collect();
        for spec in &wanted {
            let Some(saved) = checkpoint.buffers.iter().find(|b| b.name == spec.name) else {
                return Err(format!("it lacks the buffer `{}`", spec.name));
            };
            if saved.bytes.len() as u64 != spec.bytes() || saved.element_bytes as u64 != spec.element_bytes() {
                return Err(format!(
                    "its buffer `{}` has {} bytes of {}-byte elements, this run's {} of {}",
                    spec.name,
                    saved.bytes.len(),
                    saved.element_bytes,
                    spec.bytes(),
                    spec.element_bytes()
                ));
            }
        }
        let saved = |name: &str| &checkpoint.buffers.iter().find(|b| b.name == name).expect("checked above").bytes;
        for spec in wanted {
            self.queue.write_buffer(self.buffers.buffer(&spec.name), 0, saved(&spec.name));
        }
        // The next statistics row counts its steps and iterations from the checkpoint's: the rows
        // before it belong to the run that wrote it.
        let state: StepState = bytemuck::pod_read_unaligned(saved("state"));
        let loops: Vec<(String, LoopState)> = loop_conditions(&self.program)
            .map(|c| (c.name.clone(), bytemuck::pod_read_unaligned(saved(&c.state_buffer()))))
            .collect();
        let population: Population = bytemuck::pod_read_unaligned(saved(POPULATION));
        let open = self.scene.flow.is_open().then_some(&population);
        self.last_stats = Some(FrameStats::from_gpu(&state, None, &[], population.alive, &loops, open));
        Ok(())
    }

    /// Runs `readout` and reads `buffer` back, waiting for the GPU.
    fn run_readout<T: bytemuck::Pod>(&self, readout: &str, buffer: &str) -> Vec<T> {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            self.compiled.encode_readout(&mut pass, readout);
        }
        self.queue.submit([encoder.finish()]);
        self.read_whole(buffer)
    }

    /// All of the buffer named `name`, as elements of `T`, waiting for the GPU.
    fn read_whole<T: bytemuck::Pod>(&self, name: &str) -> Vec<T> {
        let buffer = self.buffers.buffer(name);
        read_pod(&self.device, &self.queue, buffer, (buffer.size() / std::mem::size_of::<T>() as u64) as usize)
    }

    /// What each of the step's iteration loops did in the last step (DFSPH's divergence and
    /// density solves), in step order, waiting for the GPU; none for a solver that does not iterate.
    pub fn read_loops(&self) -> Vec<(String, LoopState)> {
        loop_conditions(&self.program)
            .map(|convergence| {
                let state = read_pod(&self.device, &self.queue, self.buffers.buffer(&convergence.state_buffer()), 1)[0];
                (convergence.name.clone(), state)
            })
            .collect()
    }

    /// Every probe's reading of the last step's state, in the scene's order (none without probes).
    pub fn read_probes(&self) -> Vec<ProbeReading> {
        if self.scene.probes.is_empty() {
            return Vec::new();
        }
        measure::decode_probes(&self.run_readout::<[f32; 2]>(measure::PROBES, "probe_values"))
    }

    /// The loads the fluid exerted on each solid in the last step, in the scene's order.
    pub fn read_solid_loads(&self) -> Vec<SolidLoad> {
        if self.scene.solids.is_empty() {
            return Vec::new();
        }
        // With bodies the step computed them (src/sim/bodies.rs); without, the readout does.
        let partials = if any_body(&self.scene.solids) {
            self.read_whole::<[f32; 4]>("solid_load_partials")
        } else {
            self.run_readout::<[f32; 4]>(measure::SOLID_LOADS, "solid_load_partials")
        };
        // The workgroups of the last pass over the (live) particles wrote them; with open flow
        // the others' are older.
        let blocks = self.population().groups as usize * measure::loads_per_workgroup();
        measure::decode_loads(&partials[..blocks], self.scene.solids.len())
    }

    /// Starts, moves or (with `None`) lets go of the grab on a body (a scene without bodies has
    /// nothing to grab: ignored).
    pub fn set_grab(&mut self, grab: Option<&crate::sim::bodies::GrabForce>) {
        if let Some(buffer) = self.buffers.get(crate::sim::bodies::BODY_GRAB) {
            let params = crate::sim::bodies::GrabParams::new(grab);
            self.queue.write_buffer(buffer, 0, bytemuck::bytes_of(&params));
        }
    }

    /// The scene's solids where they are at the state's time `time` (the step's f32 clock, as
    /// `read_state` gives it): a scripted solid where its script has it, a body where the step
    /// left it (reading its state from the GPU).
    pub fn solids_now(&self, time: f64) -> Vec<crate::boundary::Solid> {
        let bodies = self.read_bodies();
        let posed = |(k, solid): (usize, &crate::boundary::Solid)| match (&solid.body, bodies.get(k)) {
            (Some(_), Some(state)) => {
                crate::boundary::Solid { position: state.position, rotation: state.rotation, ..solid.clone() }
            }
            _ => solid.at(time),
        };
        self.scene.solids.iter().enumerate().map(posed).collect()
    }

    /// Every solid's body state, in the scene's order (a solid that is not a body at its scene
    /// pose); empty without bodies.
    pub fn read_bodies(&self) -> Vec<BodyState> {
        if !any_body(&self.scene.solids) {
            return Vec::new();
        }
        let states: Vec<BodyStateGpu> = self.read_whole(BODY_STATE);
        let impulses: Vec<i32> = self.read_whole(BODY_IMPULSES);
        let unit = self.scene.particle_mass() * BODY_IMPULSE_RESOLUTION;
        let sum = |counts: &[i32]| glam::DVec3::new(counts[0] as f64, counts[1] as f64, counts[2] as f64) * unit;
        states
            .iter()
            .zip(impulses.chunks(BODY_IMPULSE_COUNTS))
            .take(self.scene.solids.len())
            .map(|(s, counts)| BodyState { impulse: sum(&counts[..3]), impulse_moment: sum(&counts[3..]), ..s.state() })
            .collect()
    }

    /// The diagnostic of the fault `state` records, if any (`state` as `advance_to` or
    /// `read_state` returned it).
    pub fn fault_in(&self, state: &StepState) -> Option<FaultReport> {
        Fault::decode(state).map(|fault| self.fault_report(fault))
    }

    /// The diagnostic for `fault`: when and what, and the state of the particle it happened to
    /// with a summary of its neighbourhood (from the state the run stopped in).
    pub fn fault_report(&self, fault: Fault) -> FaultReport {
        let state = self.read_state();
        let alive = self.population().alive;
        let particle = fault.sorted_index.filter(|&i| i < alive).map(|index| {
            let snapshot = self.read_particles();
            let i = index as usize;
            let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
            let x_i = glam::Vec3::from_slice(&snapshot.position[i][..3]);
            let h = self.params.h;
            let (mut neighbours, mut nearest, mut range) = (0, f32::INFINITY, (f32::INFINITY, f32::NEG_INFINITY));
            for (j, p) in snapshot.position.iter().enumerate().filter(|(j, _)| *j != i) {
                let r = (glam::Vec3::from_slice(&p[..3]) - x_i).length();
                nearest = nearest.min(r);
                if r < h {
                    neighbours += 1;
                    range = (range.0.min(snapshot.density[j]), range.1.max(snapshot.density[j]));
                }
            }
            ParticleReport {
                id: snapshot.id[i],
                position: snapshot.file_position(i).to_array(),
                velocity: xyz(snapshot.velocity[i]),
                density: snapshot.density[i],
                pressure: snapshot.pressure[i],
                neighbours,
                nearest,
                neighbour_density: range,
            }
        });
        FaultReport {
            fault,
            sound_speed: self.scene.sound_speed(),
            fixed_step: matches!(self.scene.time.mode, crate::scene::StepMode::Fixed { .. }),
            time: state.time(),
            dt_min: self.params.dt_min as f64,
            dt_bound: state.last_dt_bound as f64,
            particle,
        }
    }

    /// Runs the neighbour search and the solver and adopts their sorted order as the current
    /// order, so that density and pressure line up with position and velocity.
    fn evaluate_in_place(&self) {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        if self.particle_count > 0 {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            self.compiled.encode(&mut pass, |part| matches!(part, Part::Search | Part::Solve));
        }
        for (sorted, current) in
            [("sorted_position", "position"), ("sorted_velocity", "velocity"), ("sorted_id", "particle_id")]
        {
            encoder.copy_buffer_to_buffer(self.buffers.buffer(sorted), 0, self.buffers.buffer(current), 0, None);
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Runs the neighbour search and the solver once on the current state (no time step, no
    /// integration) and returns their inputs and outputs: what tests compare with the CPU reference.
    pub fn evaluate(&self) -> GpuEvaluation {
        self.evaluate_in_place();
        let alive = self.population().alive;
        GpuEvaluation {
            id: self.read("sorted_id", alive),
            position: self.read("sorted_position", alive),
            velocity: self.read("sorted_velocity", alive),
            density: self.read("density", alive),
            pressure: self.read("pressure", alive),
            acceleration: self.read("acceleration", alive),
        }
    }
}

/// A World's submitted steps finish before it goes. wgpu would keep the buffers alive for them
/// anyway; the wait is for the process: a test binary that exits with lavapipe still executing a
/// dropped World's work crashed in the driver's exit handlers (SIGSEGV after all tests passed).
impl Drop for World {
    fn drop(&mut self) {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }
}
