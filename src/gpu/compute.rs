//! Compute pipelines with layouts derived from their WGSL, bind groups by binding order, and
//! workgroup counts that respect the 65 535-per-dimension dispatch limit.

/// Workgroups per dimension a dispatch may use (the WebGPU minimum, which every adapter allows).
const MAX_WORKGROUPS_PER_DIMENSION: u32 = 65_535;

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
}

/// The pipeline constant that sets the particle passes' workgroup size (common.wgsl).
pub fn workgroup_size_constant(size: u32) -> [(&'static str, f64); 1] {
    [("WORKGROUP_SIZE", size as f64)]
}

/// A pipeline with its bind group and dispatch size: one dispatch of a step.
pub struct BoundPass {
    pub kernel: ComputeKernel,
    pub group: wgpu::BindGroup,
    pub size: Workgroups,
}

impl BoundPass {
    pub fn encode(&self, pass: &mut wgpu::ComputePass<'_>) {
        self.kernel.dispatch(pass, &self.group, self.size);
    }
}

/// One compute entry point and its pipeline.
pub struct ComputeKernel {
    pub label: String,
    pipeline: wgpu::ComputePipeline,
}

impl ComputeKernel {
    pub fn new(device: &wgpu::Device, label: &str, source: &str, entry_point: &str) -> Self {
        Self::with_constants(device, label, source, entry_point, &[])
    }

    /// Like `new`, with values for the WGSL `override` constants named in `constants`.
    pub fn with_constants(
        device: &wgpu::Device,
        label: &str,
        source: &str,
        entry_point: &str,
        constants: &[(&str, f64)],
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: None,
            module: &module,
            entry_point: Some(entry_point),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            cache: None,
        });
        Self { label: label.to_string(), pipeline }
    }

    /// A bind group for group 0 with `buffers[i]` at binding `i`.
    pub fn bind(&self, device: &wgpu::Device, buffers: &[&wgpu::Buffer]) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, buffer)| wgpu::BindGroupEntry { binding: i as u32, resource: buffer.as_entire_binding() })
            .collect();
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&self.label),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &entries,
        })
    }

    pub fn dispatch(&self, pass: &mut wgpu::ComputePass<'_>, bind_group: &wgpu::BindGroup, size: Workgroups) {
        if size.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(size.x, size.y, 1);
    }
}

/// A storage buffer of `size` bytes (at least 4, so empty scenes still bind).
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
