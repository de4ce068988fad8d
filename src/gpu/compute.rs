//! Compute pipelines with layouts read from their WGSL (src/gpu/binding.rs), bind groups by
//! binding name, and workgroup counts that respect the 65 535-per-dimension dispatch limit.

use super::binding::{bind_by_name, pipeline_layout, BindingError, NamedBuffer, Reflection, ShaderBinding};

/// Workgroups per dimension a dispatch may use (the WebGPU minimum, which every adapter allows).
const MAX_WORKGROUPS_PER_DIMENSION: u32 = 65_535;

/// The pipeline constant that sets the particle passes' workgroup size (core/common.wgsl).
pub const WORKGROUP_SIZE_CONSTANT: &str = "WORKGROUP_SIZE";

/// A dispatch size: `x * y` workgroups cover at least the requested count. Shaders recover the
/// linear workgroup index as `wid.x + wid.y * num_workgroups.x` and ignore the surplus.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Workgroups {
    pub x: u32,
    pub y: u32,
}

impl Workgroups {
    /// Workgroups of `workgroup_size` threads covering `items` items, one per thread.
    pub fn for_items(items: u32, workgroup_size: u32) -> Self {
        Self::linear(items.div_ceil(workgroup_size))
    }

    pub fn linear(count: u32) -> Self {
        if count <= MAX_WORKGROUPS_PER_DIMENSION {
            return Self { x: count, y: 1 };
        }
        let y = count.div_ceil(MAX_WORKGROUPS_PER_DIMENSION);
        Self { x: count.div_ceil(y), y }
    }

    pub fn is_empty(&self) -> bool {
        self.x == 0 || self.y == 0
    }

    /// Every workgroup dispatched, the surplus of a two-dimensional dispatch included.
    pub fn total(&self) -> u64 {
        self.x as u64 * self.y as u64
    }
}

/// A pipeline with its bind group and dispatch size: one dispatch of a step.
pub struct BoundPass {
    pub kernel: ComputeKernel,
    pub group: wgpu::BindGroup,
    pub size: Workgroups,
    /// Where set, the workgroup counts are read on the GPU from this buffer at this offset
    /// instead (a pass over a count only the GPU knows, such as the live particles).
    pub indirect: Option<(wgpu::Buffer, u64)>,
}

impl BoundPass {
    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        match &self.indirect {
            Some((arguments, offset)) => self.kernel.dispatch_indirect(pass, &self.group, arguments, *offset),
            None => self.kernel.dispatch(pass, &self.group, self.size),
        }
    }
}

/// One compute entry point, its pipeline and the bindings it uses.
pub struct ComputeKernel {
    pub label: String,
    pipeline: wgpu::ComputePipeline,
    group_layout: wgpu::BindGroupLayout,
    bindings: Vec<ShaderBinding>,
    workgroup_size: u32,
}

impl ComputeKernel {
    /// Builds `entry_point` of `source`. Where the source declares the WORKGROUP_SIZE pipeline
    /// constant it is set to `workgroup_size`; the layout holds exactly the bindings the entry
    /// point uses.
    pub fn new(
        device: &wgpu::Device,
        label: &str,
        source: &str,
        entry_point: &str,
        workgroup_size: u32,
    ) -> Result<Self, BindingError> {
        let reflection = Reflection::of(label, source)?;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        Self::from_module(device, label, &reflection, &module, entry_point, workgroup_size)
    }

    /// As `new`, for a module already reflected and created (several entry points of one source).
    pub fn from_module(
        device: &wgpu::Device,
        label: &str,
        reflection: &Reflection,
        module: &wgpu::ShaderModule,
        entry_point: &str,
        workgroup_size: u32,
    ) -> Result<Self, BindingError> {
        let bindings = reflection.bindings_used_by(&[entry_point])?;
        let size = reflection.workgroup_size(entry_point, (WORKGROUP_SIZE_CONSTANT, workgroup_size))?;
        let (group_layout, layout) = pipeline_layout(device, label, &bindings);
        let constants = [(WORKGROUP_SIZE_CONSTANT, workgroup_size as f64)];
        let constants: &[(&str, f64)] =
            if reflection.declares_override(WORKGROUP_SIZE_CONSTANT) { &constants } else { &[] };
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(&layout),
            module,
            entry_point: Some(entry_point),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            cache: None,
        });
        Ok(Self { label: label.to_string(), pipeline, group_layout, bindings, workgroup_size: size })
    }

    /// The bindings the entry point uses, by binding number.
    pub fn bindings(&self) -> &[ShaderBinding] {
        &self.bindings
    }

    /// Invocations per workgroup.
    pub fn workgroup_size(&self) -> u32 {
        self.workgroup_size
    }

    /// A bind group with every binding bound to the buffer `lookup` gives for its name.
    pub fn bind<'a>(
        &self,
        device: &wgpu::Device,
        lookup: impl Fn(&str) -> Option<NamedBuffer<'a>>,
    ) -> Result<wgpu::BindGroup, BindingError> {
        bind_by_name(device, &self.label, &self.group_layout, &self.bindings, lookup)
    }

    pub fn dispatch(&self, pass: &mut wgpu::ComputePass<'_>, bind_group: &wgpu::BindGroup, size: Workgroups) {
        if size.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(size.x, size.y, 1);
    }

    /// A dispatch whose workgroup counts are read on the GPU from `arguments` at `offset`.
    pub fn dispatch_indirect(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        bind_group: &wgpu::BindGroup,
        arguments: &wgpu::Buffer,
        offset: u64,
    ) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups_indirect(arguments, offset);
    }
}

/// A storage buffer of `size` bytes (at least 16, so empty arrays still bind).
pub fn storage_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16).next_multiple_of(4),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// A uniform buffer holding `value`.
pub fn uniform_buffer<T: bytemuck::Pod>(device: &wgpu::Device, label: &str, value: &T) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::bytes_of(value),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_dispatches_are_split_over_two_dimensions() {
        assert_eq!(Workgroups::for_items(0, 256), Workgroups { x: 0, y: 1 });
        assert_eq!(Workgroups::for_items(257, 256), Workgroups { x: 2, y: 1 });
        let big = Workgroups::linear(200_000);
        assert!(big.x <= MAX_WORKGROUPS_PER_DIMENSION && big.x * big.y >= 200_000);
    }
}
