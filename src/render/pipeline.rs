//! Render pipelines of the layers, built like the step's compute pipelines: the WGSL composed
//! from shaders/render/, its layout read from the bindings its vertex and fragment stages use,
//! and its bind group bound by name (src/gpu/binding.rs).

use super::target::DEPTH_FORMAT;
use crate::gpu::binding::{bind_by_name, pipeline_layout, BindingError, NamedBuffer, Reflection, ShaderBinding};
use crate::gpu::shader::{compose, Flags};

/// What a layer's pipeline draws.
pub struct PipelineSpec<'a> {
    pub label: &'a str,
    /// Modules under shaders/, composed in order; the last defines `vs_main` and `fs_main`.
    pub modules: &'a [&'a str],
    pub topology: wgpu::PrimitiveTopology,
    /// The flags the modules test (none for most layers).
    pub flags: Flags,
    pub output: Output,
}

/// What the fragment stage writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// A colour, depth tested (less) and written: the pass has the frame's depth attachment.
    Shaded,
    /// Nothing but its storage buffers: no colour writes, no depth (the pass has only the
    /// colour attachment, untouched).
    Storage,
    /// A colour blended over the frame by its alpha, no depth (the pass has only the colour
    /// attachment): overlays in front of everything.
    Overlay,
}

/// A layer's pipeline and what binding it needs; bind groups are made from it by name, as often
/// as the buffers they bind are replaced.
pub struct LayerPipeline {
    pub pipeline: wgpu::RenderPipeline,
    label: String,
    group_layout: wgpu::BindGroupLayout,
    bindings: Vec<ShaderBinding>,
}

impl LayerPipeline {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        spec: PipelineSpec<'_>,
    ) -> Result<Self, BindingError> {
        let source = compose(spec.modules, &spec.flags).map_err(|e| BindingError(e.to_string()))?;
        let reflection = Reflection::of(spec.label, &source)?;
        let bindings = reflection.bindings_used_by(&["vs_main", "fs_main"])?;
        let (group_layout, layout) = pipeline_layout(device, spec.label, &bindings);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(spec.label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let blend = (spec.output == Output::Overlay).then_some(wgpu::BlendState::ALPHA_BLENDING);
        let (depth_stencil, write_mask) = match spec.output {
            Output::Shaded => (
                Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                wgpu::ColorWrites::ALL,
            ),
            Output::Storage => (None, wgpu::ColorWrites::empty()),
            Output::Overlay => (None, wgpu::ColorWrites::ALL),
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(spec.label),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState { topology: spec.topology, cull_mode: None, ..Default::default() },
            depth_stencil,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format, blend, write_mask })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self { pipeline, label: spec.label.to_string(), group_layout, bindings })
    }

    /// A bind group with every binding bound to the buffer `lookup` names.
    pub fn bind<'a>(
        &self,
        device: &wgpu::Device,
        lookup: impl Fn(&str) -> Option<NamedBuffer<'a>>,
    ) -> Result<wgpu::BindGroup, BindingError> {
        bind_by_name(device, &self.label, &self.group_layout, &self.bindings, lookup)
    }
}

/// The pipeline and its bind group, every binding given the buffer `lookup` names.
pub fn render_pipeline<'a>(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    spec: PipelineSpec<'_>,
    lookup: impl Fn(&str) -> Option<NamedBuffer<'a>>,
) -> Result<(wgpu::RenderPipeline, wgpu::BindGroup), BindingError> {
    let pipeline = LayerPipeline::new(device, format, spec)?;
    let group = pipeline.bind(device, lookup)?;
    Ok((pipeline.pipeline, group))
}
