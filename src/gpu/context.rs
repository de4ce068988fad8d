//! Headless device creation: picks the best adapter (discrete > integrated > virtual > CPU) unless
//! the user names a backend or an adapter index, and requests the adapter's real limits so that
//! buffers for millions of particles can be created where the hardware allows it.

use std::fmt;

/// Backends a user can name on the command line (`--backend`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    Vulkan,
    Gl,
    Metal,
    Dx12,
}

impl BackendChoice {
    fn backends(self) -> wgpu::Backends {
        match self {
            BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            BackendChoice::Gl => wgpu::Backends::GL,
            BackendChoice::Metal => wgpu::Backends::METAL,
            BackendChoice::Dx12 => wgpu::Backends::DX12,
        }
    }
}

/// Which adapter to use: `None` fields mean "choose for me".
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AdapterChoice {
    pub backend: Option<BackendChoice>,
    /// Index into the list `tamshy adapters` prints (after backend filtering).
    pub index: Option<usize>,
    /// Invocations per workgroup of the particle passes, instead of `DEFAULT_WORKGROUP_SIZE`.
    pub workgroup_size: Option<u32>,
}

/// Workgroup sizes the particle passes can be built with (powers of two, for the statistics
/// pass's tree reduction; 512 × 28 B of reduction storage fits WebGPU's 16 KiB minimum).
pub const WORKGROUP_SIZES: [u32; 5] = [32, 64, 128, 256, 512];

/// The particle passes' workgroup size unless `--workgroup-size` says otherwise. On lavapipe an
/// interleaved sweep of 32-512 (BENCHMARKS.md) found no size faster than the machine's noise,
/// and 256 fastest at two of three counts; other adapters keep it until their own sweep
/// (`tamshy bench-step --workgroup-sweep`) shows a better one.
pub const DEFAULT_WORKGROUP_SIZE: u32 = 256;

#[derive(Debug)]
pub enum GpuError {
    NoAdapter { backends: String },
    BadIndex { index: usize, available: usize },
    WorkgroupSize { size: u32, adapter_max: u32 },
    Device(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter { backends } => write!(
                f,
                "no GPU adapter found (backends tried: {backends}). Tamshy needs a Vulkan, Metal, \
                 DX12 or OpenGL driver. On Linux without a GPU, install Mesa's software Vulkan \
                 driver: `apt-get install mesa-vulkan-drivers libvulkan1`"
            ),
            GpuError::BadIndex { index, available } => {
                write!(f, "--adapter {index} does not exist: {available} adapter(s) found (see `tamshy adapters`)")
            }
            GpuError::WorkgroupSize { size, adapter_max } => write!(
                f,
                "--workgroup-size {size} is not allowed: use one of {WORKGROUP_SIZES:?}, at most \
                 {adapter_max} on this adapter"
            ),
            GpuError::Device(message) => write!(f, "could not create a GPU device: {message}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// An open device with the adapter it came from.
pub struct GpuContext {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
    pub features: wgpu::Features,
    /// Invocations per workgroup of the particle passes (`DEFAULT_WORKGROUP_SIZE` unless chosen).
    pub workgroup_size: u32,
}

/// The backends a choice covers, named for messages.
pub fn backend_names(choice: &AdapterChoice) -> String {
    match choice.backend {
        Some(backend) => format!("{backend:?}").to_lowercase(),
        None => "all available".to_string(),
    }
}

fn backends_for(choice: &AdapterChoice) -> wgpu::Backends {
    choice.backend.map_or(wgpu::Backends::all(), BackendChoice::backends)
}

fn device_type_rank(device_type: wgpu::DeviceType) -> u8 {
    match device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

fn new_instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = backends;
    wgpu::Instance::new(descriptor)
}

/// An instance that can present to windows of `display` (the GL backend needs the display up
/// front; Vulkan, Metal and DX12 ignore it).
pub fn windowed_instance(choice: &AdapterChoice, display: Box<dyn wgpu::wgt::WgpuHasDisplayHandle>) -> wgpu::Instance {
    let mut descriptor = wgpu::InstanceDescriptor::new_with_display_handle(display);
    descriptor.backends = backends_for(choice);
    wgpu::Instance::new(descriptor)
}

fn sort_by_preference(adapters: &mut [wgpu::Adapter]) {
    adapters.sort_by_key(|a| {
        let info = a.get_info();
        (device_type_rank(info.device_type), info.backend == wgpu::Backend::Gl)
    });
}

/// Adapters in preference order (best first). The GL backend is listed only when asked for or
/// when nothing else exists, since it lacks features the Vulkan path has.
pub fn list_adapters(choice: &AdapterChoice) -> (wgpu::Instance, Vec<wgpu::Adapter>) {
    let instance = new_instance(backends_for(choice));
    let mut adapters = pollster::block_on(instance.enumerate_adapters(backends_for(choice)));
    sort_by_preference(&mut adapters);
    (instance, adapters)
}

/// Optional features Tamshy uses when present (GPU timestamps for per-pass timing).
fn wanted_features(adapter: &wgpu::Adapter) -> wgpu::Features {
    let optional = wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS;
    adapter.features() & optional
}

impl GpuContext {
    /// A device with no window, for headless runs, tests and benchmarks.
    pub fn headless(choice: &AdapterChoice) -> Result<Self, GpuError> {
        let (instance, adapters) = list_adapters(choice);
        Self::pick(instance, adapters, choice)
    }

    /// A device that can present to `surface`: the preferred adapter among those that support it.
    pub fn for_surface(
        instance: wgpu::Instance,
        surface: &wgpu::Surface<'_>,
        choice: &AdapterChoice,
    ) -> Result<Self, GpuError> {
        let mut adapters = pollster::block_on(instance.enumerate_adapters(backends_for(choice)));
        adapters.retain(|a| a.is_surface_supported(surface));
        sort_by_preference(&mut adapters);
        Self::pick(instance, adapters, choice)
    }

    fn pick(instance: wgpu::Instance, adapters: Vec<wgpu::Adapter>, choice: &AdapterChoice) -> Result<Self, GpuError> {
        let available = adapters.len();
        let adapter = match choice.index {
            Some(index) => adapters.into_iter().nth(index).ok_or(GpuError::BadIndex { index, available })?,
            None => {
                adapters.into_iter().next().ok_or_else(|| GpuError::NoAdapter { backends: backend_names(choice) })?
            }
        };
        let mut ctx = Self::from_adapter(instance, adapter)?;
        if let Some(size) = choice.workgroup_size {
            ctx.set_workgroup_size(size)?;
        }
        Ok(ctx)
    }

    /// Builds later Worlds' particle passes with `size` invocations per workgroup.
    pub fn set_workgroup_size(&mut self, size: u32) -> Result<(), GpuError> {
        let adapter_max =
            self.limits.max_compute_invocations_per_workgroup.min(self.limits.max_compute_workgroup_size_x);
        if !WORKGROUP_SIZES.contains(&size) || size > adapter_max {
            return Err(GpuError::WorkgroupSize { size, adapter_max });
        }
        self.workgroup_size = size;
        Ok(())
    }

    pub fn from_adapter(instance: wgpu::Instance, adapter: wgpu::Adapter) -> Result<Self, GpuError> {
        let info = adapter.get_info();
        let features = wanted_features(&adapter);
        // The adapter's own limits, not the conservative WebGPU defaults (128 MiB bindings, 8
        // storage buffers per stage): the forces and integration passes already bind 8 storage
        // buffers, solvers to come bind more, and large N needs large bindings.
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("tamshy device"),
            required_features: features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Self { instance, adapter, device, queue, info, limits, features, workgroup_size: DEFAULT_WORKGROUP_SIZE })
    }

    /// One line naming the adapter, for logs and reports.
    pub fn describe(&self) -> String {
        describe_adapter(&self.info)
    }

    pub fn has_timestamps(&self) -> bool {
        self.features.contains(wgpu::Features::TIMESTAMP_QUERY)
    }
}

pub fn describe_adapter(info: &wgpu::AdapterInfo) -> String {
    let driver = if info.driver_info.is_empty() { String::new() } else { format!(", {}", info.driver_info) };
    format!("{} ({:?}, {:?}{driver})", info.name, info.backend, info.device_type)
}
