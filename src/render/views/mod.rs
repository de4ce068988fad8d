//! Views of the fluid, each a `Layer` (src/render/layer.rs) with its own WGSL under
//! shaders/render/: the sphere sprites (sprites.rs) and the screen-space liquid surface
//! (surface/). `FluidView` names them for the window's key and `tamshy render --view`; only the
//! chosen one is built.

pub mod sprites;
pub mod surface;

use crate::gpu::binding::BindingError;
use crate::sim::World;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum FluidView {
    /// Shaded spheres, coloured by the colour mode.
    #[default]
    Sprites,
    /// A smoothed liquid surface: reflection, absorption and refraction (the colour mode does not apply).
    Surface,
}

impl FluidView {
    pub const ALL: [FluidView; 2] = [FluidView::Sprites, FluidView::Surface];

    pub fn name(self) -> &'static str {
        match self {
            FluidView::Sprites => "sprites",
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
        self == FluidView::Sprites
    }

    /// This view's layer of `world`'s fluid, for targets of `format`.
    pub fn layer(
        self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        frame: &wgpu::Buffer,
        world: &World,
    ) -> Result<Box<dyn crate::render::Layer>, BindingError> {
        Ok(match self {
            FluidView::Sprites => Box::new(sprites::Sprites::new(device, format, frame, world)?),
            FluidView::Surface => Box::new(surface::Surface::new(device, format, frame, world)?),
        })
    }
}
