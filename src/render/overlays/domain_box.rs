//! The domain box as an overlay: its 12 edges as a line list generated in the vertex stage
//! (shaders/render/domain_box.wgsl), depth tested against the fluid so the walls read as a
//! container around it.

use crate::gpu::binding::BindingError;
use crate::gpu::shader::Flags;
use crate::render::frame::{uniform, FrameUniforms};
use crate::render::layer::{DrawTarget, Layer, ViewState};
use crate::render::pipeline::{render_pipeline, Output, PipelineSpec};
use crate::scene::Scene;

/// Vertices of the box's line list.
const BOX_VERTICES: u32 = 24;

/// Host mirror of `DomainBox` in shaders/render/domain_box.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct DomainBoxParams {
    pub domain_min: [f32; 4],
    pub domain_max: [f32; 4],
}

pub struct DomainBox {
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    // Kept alive for the bind group.
    _uniform: wgpu::Buffer,
}

impl DomainBox {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        scene: &Scene,
    ) -> Result<Self, BindingError> {
        let params = DomainBoxParams {
            domain_min: scene.domain.min.as_vec3().extend(1.0).to_array(),
            domain_max: scene.domain.max.as_vec3().extend(1.0).to_array(),
        };
        let own = crate::gpu::compute::uniform_buffer(device, "domain box", &params);
        let spec = PipelineSpec {
            label: "domain box",
            modules: &["render/colour_maps", "render/frame", "render/domain_box"],
            topology: wgpu::PrimitiveTopology::LineList,
            flags: Flags::new(),
            output: Output::Shaded,
        };
        let (pipeline, group) = render_pipeline(device, format, spec, |name| match name {
            "frame" => Some(uniform::<FrameUniforms>(frame)),
            "domain_box" => Some(uniform::<DomainBoxParams>(&own)),
            _ => None,
        })?;
        Ok(Self { pipeline, group, _uniform: own })
    }
}

impl Layer for DomainBox {
    fn label(&self) -> &str {
        "domain box"
    }

    fn update(&mut self, _queue: &wgpu::Queue, _view: &ViewState<'_>) {}

    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        let mut pass = target.begin(encoder, self.label());
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..BOX_VERTICES, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout, host_layout};

    #[test]
    fn the_parameters_match_the_wgsl() {
        let layout = host_layout!(DomainBoxParams { domain_min, domain_max });
        assert_layout(&["render/colour_maps", "render/frame", "render/domain_box"], "DomainBox", layout);
    }
}
