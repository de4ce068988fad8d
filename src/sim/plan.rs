//! Which WGSL each pass is compiled from, decided by the scene: a term the scene does not use
//! (a viscosity model, force fields, pressure clamping, the hashed grid) is left out of the source,
//! so it is neither compiled nor executed.

use crate::gpu::shader::{compose, Flags};
use crate::kernel::KernelKind;
use crate::scene::{GridKind, PressureLaw, Scene};

/// The feature flags of a scene's step.
pub fn step_flags(scene: &Scene) -> Flags {
    let mut flags = Flags::new();
    flags
        .set("KERNEL_MULLER", scene.solver.kernel == KernelKind::Muller)
        .set("KERNEL_CUBIC_SPLINE", scene.solver.kernel == KernelKind::CubicSpline)
        .set("KERNEL_WENDLAND_C2", scene.solver.kernel == KernelKind::WendlandC2)
        .set("EOS_TAIT", matches!(scene.solver.pressure, PressureLaw::Wcsph { .. }))
        .set("CLAMP_NEGATIVE_PRESSURE", scene.solver.clamp_negative_pressure)
        .set("VISCOSITY_LAPLACIAN", scene.viscosity.kinematic > 0.0)
        .set("VISCOSITY_ARTIFICIAL", scene.viscosity.artificial > 0.0)
        .set("FORCE_FIELDS", !scene.forces.fields.is_empty())
        .set("GRID_HASH", scene.domain.grid == GridKind::Hash)
        .set("PERIODIC", scene.domain.has_periodic_axis())
        .set("WALL_NO_SLIP", scene.domain.no_slip && scene.viscosity.kinematic > 0.0);
    flags
}

/// The particle passes of one step, in order, with the WGSL modules each is built from. The
/// counting sort's passes run between `cell_key` and `reorder`.
pub const STEP_PASSES: [(&str, &[&str]); 6] = [
    ("cell_key", &["common", "grid", "cell_key"]),
    ("reorder", &["common", "reorder"]),
    ("density", &["common", "guards", "kernels", "grid", "neighbours", "walls", "density"]),
    ("forces", &["common", "guards", "kernels", "grid", "neighbours", "walls", "forces"]),
    ("timestep", &["common", "guards", "timestep"]),
    ("integrate", &["common", "guards", "integrate"]),
];

pub const STATISTICS_MODULES: &[&str] = &["common", "statistics"];

/// The WGSL source of every step pass for this scene, in `STEP_PASSES` order.
pub fn step_sources(scene: &Scene) -> Vec<(&'static str, String)> {
    let flags = step_flags(scene);
    STEP_PASSES.iter().map(|(name, modules)| (*name, compose(modules, &flags))).collect()
}
