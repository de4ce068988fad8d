//! Composing a stage's WGSL for a scene: its modules with the scene's flags, and, for a pass that
//! calls the boundary models, their modules and the generated hooks of that site
//! (src/boundary/mod.rs). Every stage of a program is composed with the same declared flags.

use crate::boundary::{BoundarySet, HookSite};
use crate::gpu::shader::{compose_texts, embedded, Flags, ModuleText, ShaderError};

/// The flags and boundary models a program's stages are composed with.
pub struct Composer<'a> {
    flags: Flags,
    boundaries: &'a BoundarySet,
}

impl<'a> Composer<'a> {
    pub fn new(flags: Flags, boundaries: &'a BoundarySet) -> Self {
        Self { flags, boundaries }
    }

    /// This composer with `flag` set to `on` (a readout that differs from the step's passes).
    pub fn with_flag(&self, flag: &'static str, on: bool) -> Composer<'a> {
        let mut flags = self.flags.clone();
        flags.set(flag, on);
        Composer { flags, boundaries: self.boundaries }
    }

    /// `modules` in order (files under shaders/), calling no boundary hook.
    pub fn compose(&self, modules: &[&str]) -> Result<String, ShaderError> {
        self.compose_at(modules, &[])
    }

    /// `shared` modules, then the boundary models' modules and generated hooks of `sites`, then
    /// the `pass` module that calls them.
    pub fn compose_pass(&self, shared: &[&str], sites: &[HookSite], pass: &str) -> Result<String, ShaderError> {
        let mut modules = shared.to_vec();
        for module in sites.iter().flat_map(|&site| self.boundaries.modules(site)) {
            if !modules.contains(&module) {
                modules.push(module);
            }
        }
        modules.push(pass);
        self.compose_at(&modules, sites)
    }

    fn compose_at(&self, modules: &[&str], sites: &[HookSite]) -> Result<String, ShaderError> {
        let mut texts = embedded(modules)?;
        let hooks: String = sites.iter().map(|&site| self.boundaries.hooks(site)).collect();
        if !sites.is_empty() {
            // Just before the pass module, the last one, which calls them.
            texts.insert(texts.len() - 1, ModuleText { name: "boundary/hooks (generated)", text: &hooks });
        }
        compose_texts(&texts, &self.flags)
    }
}
