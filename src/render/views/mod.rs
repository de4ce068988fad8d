//! Views of the fluid, each a `Layer` (src/render/layer.rs) with its own WGSL under
//! shaders/render/: the particles as shaded spheres or flat points (sprites.rs) and the
//! screen-space liquid surface (surface/). `FluidView` names them for the window's key and `tamshy render --view`; only the
//! chosen one is built.

pub mod live_draw;
pub mod sprites;
pub mod surface;

use crate::gpu::binding::{BindingError, NamedBuffer};
use crate::sim::World;
use sprites::Shape;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum FluidView {
    /// Shaded spheres, coloured by the colour mode.
    #[default]
    Sprites,
    /// One flat point per particle, coloured by the colour mode: for large counts.
    Points,
    /// A smoothed liquid surface: reflection, absorption and refraction (the colour mode does not apply).
    Surface,
}

impl FluidView {
    pub const ALL: [FluidView; 3] = [FluidView::Sprites, FluidView::Points, FluidView::Surface];

    pub fn name(self) -> &'static str {
        match self {
            FluidView::Sprites => "sprites",
            FluidView::Points => "points",
            FluidView::Surface => "surface",
        }
    }

    /// The next view, for the window's key.
    pub fn next(self) -> Self {
        let index = Self::ALL.iter().position(|&v| v == self).unwrap_or(0);
        Self::ALL[(index + 1) % Self::ALL.len()]
    }

    /// Whether the colour mode changes what this view shows.
    pub fn is_coloured(self) -> bool {
        self != FluidView::Surface
    }

    /// This view's layer of `world`'s fluid, for targets of `format`, with `vorticity` (its
    /// vorticity, src/sim/vorticity.rs) for the vorticity colour mode where the caller computes it.
    pub fn layer(
        self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        world: &World,
        vorticity: Option<NamedBuffer<'_>>,
    ) -> Result<Box<dyn crate::render::Layer>, BindingError> {
        let sprites = |shape| sprites::Sprites::new(device, format, frame, world, vorticity, shape);
        Ok(match self {
            FluidView::Sprites => Box::new(sprites(Shape::Spheres)?),
            FluidView::Points => Box::new(sprites(Shape::Points)?),
            FluidView::Surface => Box::new(surface::Surface::new(device, format, frame, world)?),
        })
    }
}
