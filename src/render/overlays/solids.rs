//! The scene's solids, drawn shaded (shaders/render/solids.wgsl): a full-screen pass that marches
//! each pixel's view ray against the solids' signed distances, the same WGSL functions the
//! simulation's boundary uses (shaders/boundary/solid_shapes.wgsl), and writes the hit's depth.
//! Only a scene with solids has this layer; where they move, it poses them in the WGSL at the
//! World's own clock (its `state` and `solid_motion` buffers).

use crate::boundary::solids::{any_body, any_moving, SolidGpu, MAX_SOLIDS};
use crate::gpu::binding::{BindingError, BufferKind, BufferShape, DataLayout, NamedBuffer};
use crate::gpu::shader::Flags;
use crate::render::frame::{uniform, FrameUniforms, LIGHT_FROM};
use crate::render::layer::{DrawTarget, Layer, ViewState};
use crate::render::pipeline::{render_pipeline, Output, PipelineSpec};
use crate::sim::World;

/// Host mirror of `SolidsView` in shaders/render/solids.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SolidsView {
    pub inverse_view_projection: [[f32; 4]; 4],
    pub view_projection: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub light: [f32; 4],
    pub count: u32,
    pub _pad: [u32; 3],
    pub solids: [SolidGpu; MAX_SOLIDS],
    pub bounds: [[f32; 4]; MAX_SOLIDS],
}

/// The layer's WGSL, in order.
const MODULES: &[&str] = &[
    "render/colour_maps",
    "render/frame",
    "boundary/solid_mesh",
    "boundary/solid_shapes",
    "boundary/solid_motion",
    "boundary/bodies_state",
    "render/solids",
];

/// The World's buffers a scene with moving solids binds: the scripts, the step's clock and the
/// bodies' constants and state.
const MOVING_BUFFERS: [&str; 4] = ["solid_motion", "state", "body_params", "body_state"];

pub struct Solids {
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    uniform: wgpu::Buffer,
    view: SolidsView,
    // Kept alive for the bind group: the meshes' distance grids (a placeholder without meshes).
    _mesh_grids: wgpu::Buffer,
}

impl Solids {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        world: &World,
    ) -> Result<Self, BindingError> {
        let scene = world.scene();
        let mut view: SolidsView = bytemuck::Zeroable::zeroed();
        view.count = scene.solids.len().min(MAX_SOLIDS) as u32;
        view.light = LIGHT_FROM.normalize().extend(0.0).to_array();
        let (solids, grids) = SolidGpu::all(&scene.solids);
        for (k, (gpu, solid)) in solids.into_iter().zip(&scene.solids).take(MAX_SOLIDS).enumerate() {
            view.solids[k] = gpu;
            view.bounds[k][0] = solid.shape.bounding_radius().min(f32::MAX as f64) as f32;
        }
        let own = crate::gpu::compute::uniform_buffer(device, "solids view", &view);
        let contents: &[f32] = if grids.is_empty() { &[0.0] } else { &grids };
        let mesh_grids = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("solid mesh grids"),
                contents: bytemuck::cast_slice(contents),
                usage: wgpu::BufferUsages::STORAGE,
            },
        );
        let mut flags = Flags::new();
        flags.set("SOLID_MESHES", !grids.is_empty());
        flags.set("MOVING_SOLIDS", any_moving(&scene.solids));
        flags.set("DYNAMIC_BODIES", any_body(&scene.solids)).set("BODIES_PASS", false);
        let spec = PipelineSpec {
            label: "solids",
            modules: MODULES,
            topology: wgpu::PrimitiveTopology::TriangleList,
            flags,
            output: Output::Shaded,
        };
        let (pipeline, group) = render_pipeline(device, format, spec, |name| match name {
            "frame" => Some(uniform::<FrameUniforms>(frame)),
            "solids_view" => Some(uniform::<SolidsView>(&own)),
            "solid_mesh_sdf" => Some(NamedBuffer {
                buffer: &mesh_grids,
                shape: BufferShape { kind: BufferKind::Storage, layout: DataLayout::Array { stride: 4 } },
            }),
            name if MOVING_BUFFERS.contains(&name) => world.named_buffer(name),
            _ => None,
        })?;
        Ok(Self { pipeline, group, uniform: own, view, _mesh_grids: mesh_grids })
    }
}

impl Layer for Solids {
    fn label(&self) -> &str {
        "solids"
    }

    fn update(&mut self, queue: &wgpu::Queue, view: &ViewState<'_>) {
        let (width, height) = (view.viewport.0.max(1) as f32, view.viewport.1.max(1) as f32);
        let view_projection = view.camera.view_projection(width / height);
        self.view.view_projection = view_projection.to_cols_array_2d();
        self.view.inverse_view_projection = view_projection.inverse().to_cols_array_2d();
        self.view.eye = view.camera.eye().extend(1.0).to_array();
        queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&self.view));
    }

    fn draw(&self, encoder: &mut wgpu::CommandEncoder, target: &DrawTarget<'_>) {
        let mut pass = target.begin(encoder, self.label());
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::binding::{assert_layout_with, host_layout};

    #[test]
    fn the_parameters_match_the_wgsl() {
        let layout =
            host_layout!(SolidsView { inverse_view_projection, view_projection, eye, light, count, solids, bounds });
        let mut flags = Flags::new();
        flags
            .set("SOLID_MESHES", false)
            .set("MOVING_SOLIDS", false)
            .set("DYNAMIC_BODIES", false)
            .set("BODIES_PASS", false);
        assert_layout_with(MODULES, &flags, "SolidsView", layout);
    }

    /// The clock reads the World's whole `state` buffer (binding checks its size) at dt and time.
    #[test]
    fn the_clock_is_the_step_state() {
        use crate::sim::params::StepState;
        let mut flags = Flags::new();
        flags
            .set("SOLID_MESHES", false)
            .set("MOVING_SOLIDS", true)
            .set("DYNAMIC_BODIES", false)
            .set("BODIES_PASS", false);
        let clock = (
            vec![
                ("dt", std::mem::offset_of!(StepState, dt) as u32),
                ("time", std::mem::offset_of!(StepState, time) as u32),
                ("rest", std::mem::offset_of!(StepState, time_compensation) as u32),
            ],
            std::mem::size_of::<StepState>() as u32,
        );
        assert_layout_with(MODULES, &flags, "StepClock", clock);
    }
}
