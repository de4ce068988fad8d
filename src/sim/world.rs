//! The world: particle buffers, the scene-built step, and the host's view of it.
//!
//! One step, all on the GPU: cell keys → stable counting sort → reorder into cell order (+ cell
//! starts) → density & pressure → forces (+ maxima for dt) → time step → integrate & walls.
//! Many steps are recorded into one compute pass; the host reads the small step state or the
//! statistics only when it asks.

use super::fault::{Fault, FaultReport, ParticleReport};
use super::memory::{MemoryEstimate, SimError};
use super::params::{key_count, SimParams, StepState};
use super::plan::{step_sources, STATISTICS_MODULES};
use super::profile::{time_stages, PassTimings, Stage};
use super::sort::CountingSort;
use super::stats::{FrameStats, PARTIAL_STRIDE};
use super::stir::{StirParams, StirPass};
use crate::boundary::WallTable;
use crate::gpu::compute::{storage_buffer, uniform_buffer, workgroup_size_constant, BoundPass};
use crate::gpu::readback::{read_pod, AsyncReadback};
use crate::gpu::shader::{compose, Flags};
use crate::gpu::{ComputeKernel, GpuContext, Workgroups};
use crate::interaction::Stir;
use crate::scene::{InitialParticles, Scene};
use wgpu::util::DeviceExt;

/// Most steps recorded into one submission by `advance_to`.
const MAX_STEPS_PER_SUBMIT: u32 = 256;

struct ParticleBuffers {
    params: wgpu::Buffer,
    state: wgpu::Buffer,
    position: wgpu::Buffer,
    velocity: wgpu::Buffer,
    particle_id: wgpu::Buffer,
    sorted_position: wgpu::Buffer,
    sorted_velocity: wgpu::Buffer,
    sorted_id: wgpu::Buffer,
    density: wgpu::Buffer,
    pressure: wgpu::Buffer,
    acceleration: wgpu::Buffer,
    wall_table: wgpu::Buffer,
    statistics_partials: wgpu::Buffer,
}

/// Particle data read back in the current (cell-sorted) order.
#[derive(Clone, Debug, Default)]
pub struct ParticleSnapshot {
    pub time: f64,
    pub id: Vec<u32>,
    pub position: Vec<[f32; 4]>,
    pub velocity: Vec<[f32; 4]>,
    /// Density of the last step (computed before its integration).
    pub density: Vec<f32>,
    /// Pressure of the last step, from that density.
    pub pressure: Vec<f32>,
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
    buffers: ParticleBuffers,
    sort: CountingSort,
    cell_key: BoundPass,
    reorder: BoundPass,
    density: BoundPass,
    forces: BoundPass,
    timestep: BoundPass,
    integrate: BoundPass,
    statistics: BoundPass,
    /// Built on the first active stir; recorded only while `stir_active`.
    stir: Option<StirPass>,
    stir_active: bool,
    sources: Vec<(&'static str, String)>,
    statistics_readback: AsyncReadback,
    last_stats: Option<FrameStats>,
}

fn vec4s(points: &[glam::DVec3], w: f32) -> Vec<[f32; 4]> {
    points.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32, w]).collect()
}

impl World {
    /// Builds the step for `scene`: spawns its particles, checks the memory they need against the
    /// adapter, allocates the buffers and compiles only the passes and terms the scene uses.
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self, SimError> {
        let memory = MemoryEstimate::new(scene, scene.particle_count() as u32);
        memory.check(&ctx.limits)?;
        Self::with_particles(ctx, scene, &scene.spawn())
    }

    /// Like `new`, with the initial particles given instead of spawned from the scene's blocks
    /// (for adversarial packings: coincident particles, all in one cell). The particle mass is
    /// still the scene's.
    pub fn with_particles(ctx: &GpuContext, scene: &Scene, initial: &InitialParticles) -> Result<Self, SimError> {
        let particle_count = u32::try_from(initial.positions.len()).unwrap_or(u32::MAX);
        let memory = MemoryEstimate::new(scene, particle_count);
        memory.check(&ctx.limits)?;
        let device = ctx.device.clone();
        let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let params = SimParams::new(scene, particle_count);
        let buffers = Self::create_buffers(&device, &params, scene, particle_count, ctx.workgroup_size);
        let upload = |buffer: &wgpu::Buffer, bytes: &[u8]| ctx.queue.write_buffer(buffer, 0, bytes);
        upload(&buffers.position, bytemuck::cast_slice(&vec4s(&initial.positions, 1.0)));
        upload(&buffers.velocity, bytemuck::cast_slice(&vec4s(&initial.velocities, 0.0)));
        let ids: Vec<u32> = (0..particle_count).collect();
        upload(&buffers.particle_id, bytemuck::cast_slice(&ids));
        let sort = CountingSort::new(&device, particle_count, key_count(scene, particle_count));
        let statistics_readback =
            AsyncReadback::new(&device, std::mem::size_of::<StepState>() as u64 + buffers.statistics_partials.size());
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(SimError::OutOfMemory { estimate: memory, message: error.to_string() });
        }
        let sources = step_sources(scene);
        let source = |name: &str| &sources.iter().find(|(n, _)| *n == name).expect("pass in plan").1;
        let workgroup_size = ctx.workgroup_size;
        let constants = workgroup_size_constant(workgroup_size);
        let per_particle = Workgroups::for_items(particle_count, workgroup_size);
        let b = &buffers;
        let pass = |name: &str, bindings: &[&wgpu::Buffer], size: Workgroups| {
            let kernel = ComputeKernel::with_constants(&device, name, source(name), "main", &constants);
            let group = kernel.bind(&device, bindings);
            BoundPass { kernel, group, size }
        };
        let cell_key = pass("cell_key", &[&b.params, &b.position, sort.input_keys()], per_particle);
        let reorder = pass(
            "reorder",
            &[
                &b.params,
                sort.sorted_order(),
                &b.position,
                &b.velocity,
                &b.particle_id,
                &b.sorted_position,
                &b.sorted_velocity,
                &b.sorted_id,
            ],
            per_particle,
        );
        let density = pass(
            "density",
            &[&b.params, &b.sorted_position, sort.cell_start(), &b.density, &b.pressure, &b.wall_table, &b.state],
            per_particle,
        );
        let forces = pass(
            "forces",
            &[
                &b.params,
                &b.sorted_position,
                &b.sorted_velocity,
                sort.cell_start(),
                &b.density,
                &b.pressure,
                &b.acceleration,
                &b.state,
                &b.wall_table,
            ],
            per_particle,
        );
        let timestep = pass("timestep", &[&b.params, &b.state], Workgroups::linear(1));
        let integrate = pass(
            "integrate",
            &[
                &b.params,
                &b.state,
                &b.sorted_position,
                &b.sorted_velocity,
                &b.sorted_id,
                &b.acceleration,
                &b.position,
                &b.velocity,
                &b.particle_id,
            ],
            per_particle,
        );
        let statistics_kernel = ComputeKernel::with_constants(
            &device,
            "statistics",
            &compose(STATISTICS_MODULES, &Flags::new()),
            "main",
            &constants,
        );
        let statistics_group =
            statistics_kernel.bind(&device, &[&b.params, &b.position, &b.velocity, &b.density, &b.statistics_partials]);
        let statistics = BoundPass { kernel: statistics_kernel, group: statistics_group, size: per_particle };
        let world = Self {
            device,
            queue: ctx.queue.clone(),
            scene: scene.clone(),
            params,
            particle_count,
            workgroup_size,
            memory,
            buffers,
            sort,
            cell_key,
            reorder,
            density,
            forces,
            timestep,
            integrate,
            statistics,
            stir: None,
            stir_active: false,
            sources,
            statistics_readback,
            last_stats: None,
        };
        // Density and pressure of the initial state, so that statistics and renderers see real
        // values before the first step (the step recomputes them anyway).
        world.evaluate_in_place();
        Ok(world)
    }

    fn create_buffers(
        device: &wgpu::Device,
        params: &SimParams,
        scene: &Scene,
        n: u32,
        workgroup_size: u32,
    ) -> ParticleBuffers {
        let n = n as u64;
        let per_particle = |label: &str, bytes: u64| storage_buffer(device, label, n * bytes);
        // Surplus workgroups of a two-dimensional dispatch write partials too: size for all of them.
        let size = Workgroups::for_items(n as u32, workgroup_size);
        let partial_bytes = (size.x as u64 * size.y as u64) * PARTIAL_STRIDE as u64 * 4;
        ParticleBuffers {
            params: uniform_buffer(device, "sim params", params),
            state: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("step state"),
                contents: bytemuck::bytes_of(&StepState::initial()),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            }),
            position: per_particle("position", 16),
            velocity: per_particle("velocity", 16),
            particle_id: per_particle("particle id", 4),
            sorted_position: per_particle("sorted position", 16),
            sorted_velocity: per_particle("sorted velocity", 16),
            sorted_id: per_particle("sorted id", 4),
            density: per_particle("density", 4),
            pressure: per_particle("pressure", 4),
            acceleration: per_particle("acceleration", 16),
            wall_table: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("wall table"),
                contents: bytemuck::cast_slice(
                    &WallTable::new(scene.solver.kernel, scene.smoothing_length(), scene.fluid.spacing).samples,
                ),
                usage: wgpu::BufferUsages::STORAGE,
            }),
            statistics_partials: storage_buffer(device, "statistics partials", partial_bytes),
        }
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn particle_count(&self) -> u32 {
        self.particle_count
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

    /// The WGSL each step pass was compiled from (after the scene's flags were applied).
    pub fn shader_source(&self, pass: &str) -> Option<&str> {
        self.sources.iter().find(|(name, _)| *name == pass).map(|(_, source)| source.as_str())
    }

    /// Labels of the dispatches one step records, in order.
    pub fn step_dispatches(&self) -> Vec<String> {
        let mut labels = vec![self.cell_key.kernel.label.clone()];
        labels.extend((0..self.sort.dispatch_count()).map(|_| "counting sort".to_string()));
        for pass in [&self.reorder, &self.density, &self.forces] {
            labels.push(pass.kernel.label.clone());
        }
        if let Some(stir) = self.active_stir() {
            labels.push(stir.kernel.label.clone());
        }
        for pass in [&self.timestep, &self.integrate] {
            labels.push(pass.kernel.label.clone());
        }
        labels
    }

    /// The stages of one step in recording order, each with the dispatches it records: the same
    /// sequence as `encode_steps`, grouped the way `profile_step` times it.
    fn step_stages(&self) -> Vec<Stage<'_>> {
        fn bound(pass: &BoundPass) -> Stage<'_> {
            Stage { name: &pass.kernel.label, encode: Box::new(move |p| pass.encode(p)) }
        }
        let sort = Stage { name: "counting sort", encode: Box::new(|p| self.sort.encode(p)) };
        let mut stages = vec![bound(&self.cell_key), sort];
        stages.extend([&self.reorder, &self.density, &self.forces].map(bound));
        if let Some(stir) = self.active_stir() {
            stages.push(bound(stir));
        }
        stages.extend([&self.timestep, &self.integrate].map(bound));
        stages
    }

    /// Runs one step with each stage in its own compute pass between GPU timestamps and returns
    /// the GPU time of each (waiting for them); `None` when the adapter has no timestamp queries.
    /// The step is a real one: the state advances as with `step(1)`.
    pub fn profile_step(&self) -> Option<PassTimings> {
        if self.particle_count == 0 {
            return Some(PassTimings { stages: vec![] });
        }
        time_stages(&self.device, &self.queue, &self.step_stages())
    }

    /// Buffers the renderer reads directly (no copy through the CPU).
    pub fn position_buffer(&self) -> &wgpu::Buffer {
        &self.buffers.position
    }

    pub fn velocity_buffer(&self) -> &wgpu::Buffer {
        &self.buffers.velocity
    }

    pub fn density_buffer(&self) -> &wgpu::Buffer {
        &self.buffers.density
    }

    pub fn pressure_buffer(&self) -> &wgpu::Buffer {
        &self.buffers.pressure
    }

    fn encode_neighbour_passes(&self, pass: &mut wgpu::ComputePass<'_>) {
        self.cell_key.encode(pass);
        self.sort.encode(pass);
        self.reorder.encode(pass);
        self.density.encode(pass);
        self.forces.encode(pass);
    }

    /// Records `steps` full steps into `encoder`.
    pub fn encode_steps(&self, encoder: &mut wgpu::CommandEncoder, steps: u32) {
        if self.particle_count == 0 || steps == 0 {
            return;
        }
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("sph steps"), timestamp_writes: None });
        let stir = self.active_stir();
        for _ in 0..steps {
            self.encode_neighbour_passes(&mut pass);
            if let Some(stir) = stir {
                stir.encode(&mut pass);
            }
            self.timestep.encode(&mut pass);
            self.integrate.encode(&mut pass);
        }
    }

    fn active_stir(&self) -> Option<&BoundPass> {
        self.stir.as_ref().filter(|_| self.stir_active).map(|stir| &stir.pass)
    }

    /// Starts, moves or (with `None`) stops the stir the following steps feel. The stir pass is
    /// built on first use and is recorded only while a stir is active.
    pub fn set_stir(&mut self, stir: Option<&Stir>) {
        self.stir_active = stir.is_some();
        let Some(stir) = stir else { return };
        if self.stir.is_none() {
            let b = &self.buffers;
            let bindings = [&b.params, &b.sorted_position, &b.sorted_velocity, &b.acceleration, &b.state];
            self.stir = Some(StirPass::new(&self.device, bindings, self.particle_count, self.workgroup_size));
        }
        let uniform = &self.stir.as_ref().expect("built above").uniform;
        self.queue.write_buffer(uniform, 0, bytemuck::bytes_of(&StirParams::from(stir)));
    }

    pub fn is_stirring(&self) -> bool {
        self.stir_active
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
        self.queue.write_buffer(&self.buffers.params, 0, bytemuck::bytes_of(&self.params));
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
        read_pod(&self.device, &self.queue, &self.buffers.state, 1)[0]
    }

    fn record_statistics(&self, encoder: &mut wgpu::CommandEncoder) {
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            self.statistics.encode(&mut pass);
        }
        let state_bytes = std::mem::size_of::<StepState>() as u64;
        self.statistics_readback.record_copy(encoder, &self.buffers.state, state_bytes, 0);
        self.statistics_readback.record_copy(
            encoder,
            &self.buffers.statistics_partials,
            self.buffers.statistics_partials.size(),
            state_bytes,
        );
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
        let state_bytes = std::mem::size_of::<StepState>();
        let state: StepState = bytemuck::pod_read_unaligned(&bytes[..state_bytes]);
        let workgroups = self.particle_count.div_ceil(self.workgroup_size) as usize;
        let partials: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes[state_bytes..]);
        let partials = &partials[..workgroups * PARTIAL_STRIDE];
        let stats = FrameStats::from_gpu(&state, self.last_stats.as_ref(), partials, self.particle_count);
        self.last_stats = Some(stats.clone());
        stats
    }

    /// Every particle's id, position, velocity, density and pressure, waiting for the GPU.
    pub fn read_particles(&self) -> ParticleSnapshot {
        let n = self.particle_count as usize;
        let b = &self.buffers;
        ParticleSnapshot {
            time: self.read_state().time(),
            id: read_pod(&self.device, &self.queue, &b.particle_id, n),
            position: read_pod(&self.device, &self.queue, &b.position, n),
            velocity: read_pod(&self.device, &self.queue, &b.velocity, n),
            density: read_pod(&self.device, &self.queue, &b.density, n),
            pressure: read_pod(&self.device, &self.queue, &b.pressure, n),
        }
    }

    /// The diagnostic for `fault`: when and what, and the state of the particle it happened to
    /// with a summary of its neighbourhood (from the state the run stopped in).
    pub fn fault_report(&self, fault: Fault) -> FaultReport {
        let state = self.read_state();
        let particle = fault.sorted_index.filter(|&i| i < self.particle_count).map(|index| {
            let snapshot = self.read_particles();
            let pressure: Vec<f32> = read_pod(&self.device, &self.queue, &self.buffers.pressure, snapshot.id.len());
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
                position: xyz(snapshot.position[i]),
                velocity: xyz(snapshot.velocity[i]),
                density: snapshot.density[i],
                pressure: pressure[i],
                neighbours,
                nearest,
                neighbour_density: range,
            }
        });
        FaultReport {
            fault,
            time: state.time(),
            dt_min: self.params.dt_min as f64,
            dt_bound: state.last_dt_bound as f64,
            particle,
        }
    }

    /// Runs the neighbour passes and adopts their sorted order as the current order, so that
    /// density and pressure line up with position and velocity.
    fn evaluate_in_place(&self) {
        let mut encoder = self.device.create_command_encoder(&Default::default());
        if self.particle_count > 0 {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            self.encode_neighbour_passes(&mut pass);
        }
        let b = &self.buffers;
        for (sorted, current) in
            [(&b.sorted_position, &b.position), (&b.sorted_velocity, &b.velocity), (&b.sorted_id, &b.particle_id)]
        {
            encoder.copy_buffer_to_buffer(sorted, 0, current, 0, None);
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Runs the neighbour passes once on the current state (no time step, no integration) and
    /// returns their inputs and outputs: what tests compare with the CPU reference.
    pub fn evaluate(&self) -> GpuEvaluation {
        self.evaluate_in_place();
        let n = self.particle_count as usize;
        let b = &self.buffers;
        GpuEvaluation {
            id: read_pod(&self.device, &self.queue, &b.sorted_id, n),
            position: read_pod(&self.device, &self.queue, &b.sorted_position, n),
            velocity: read_pod(&self.device, &self.queue, &b.sorted_velocity, n),
            density: read_pod(&self.device, &self.queue, &b.density, n),
            pressure: read_pod(&self.device, &self.queue, &b.pressure, n),
            acceleration: read_pod(&self.device, &self.queue, &b.acceleration, n),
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
