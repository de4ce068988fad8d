//! Boundary models: what the fluid meets at the edge of its domain, behind one seam. A model owns
//! its host tables (uploaded once, bound by name), its WGSL, and its f64 CPU half (which the
//! reference in src/reference uses). The step calls the models at three sites, through hook
//! functions that this module generates from the models a scene has (`BoundarySet::hooks`):
//!
//! | hook | WGSL the model defines | called by |
//! |---|---|---|
//! | `Density` | `fn {name}_coverage(x: vec3<f32>) -> f32`: the fraction of x's kernel (its rest-lattice sum) its solids cover | the density pass: ρ = m Σ W / (1 − `boundary_coverage(x)`) |
//! | `PressureAcceleration` | `fn {name}_pressure_acceleration(x: vec3<f32>, p: f32, p_wall: f32, rho: f32) -> vec3<f32>`, p_wall the fluid's pressure interpolated at x | the forces pass under `BOUNDARY_PRESSURE`: `boundary_pressure_acceleration` |
//! | `Push` | `fn {name}_push(x: vec3<f32>) -> vec3<f32>`: the kernel gradient its mirrored fluid stands for, Γ n̂ = −Σ_virtual V ∇W (1/m, into the fluid), the factor of (p + p_wall)/ρ in its pressure acceleration | a solved pressure's passes (DFSPH) under `BOUNDARY_PRESSURE`: `boundary_push` |
//! | `Drag` | `fn {name}_drag(x: vec3<f32>, v: vec3<f32>, rho: f32) -> vec3<f32>`, subtracted | the forces pass under `BOUNDARY_DRAG`: `boundary_drag` |
//! | `Flux` | `fn {name}_flux(x: vec3<f32>) -> f32`: Σ P_s · u_s, its push times its walls' velocity (moving solids only) | a solved pressure's density rate (DFSPH) under `MOVING_SOLIDS`: `boundary_flux` |
//! | `Correct` | `fn {name}_correct(moved: vec3<f32>, span: f32, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool`, moved the displacement, made over `span` seconds up to `state.time` (the step's dt; 0 within a projection): true when it had to move the particle | integration: `boundary_correct` |
//!
//! Several models combine by the product rule, as independent solids: the coverage is
//! 1 − Π (1 − c_model), and each model's acceleration and drag is scaled by the other models'
//! (1 − c), so a corner between the floor and an obstacle is not covered twice. Their corrections
//! run in registration order. Today's models:
//! - `periodic.rs`: periodic axes, whose two faces are joined (minimum-image distances for the
//!   neighbour search, wrapping at integration);
//! - `box_walls.rs`: the domain box's other faces, as mirrored fluid continuing the particle
//!   lattice beyond each wall plane, at the particle's density and with the fluid's pressure
//!   extrapolated hydrostatically into the wall (so the fluid at a wall holds the hydrostatic
//!   pressure), with optional no-slip drag;
//! - `solids/`: the scene's obstacles and containers (box, sphere, cylinder, capsule, plane), each
//!   seen as the box walls' mirrored fluid beyond the plane tangent to its nearest surface point,
//!   with a correction that puts a particle back where it entered a solid.
//!
//! The plane-wall models share one table of the mirrored lattice (`wall_table`, uploaded once).
//!
//! Adding a model: its file here implementing `BoundaryModel`, its WGSL under shaders/boundary/,
//! one line in `models`, and its scene keys.

mod box_walls;
mod periodic;
pub mod solids;

pub use box_walls::{BoxWallParams, BoxWalls, WallTable, WallTerms, WALL_TABLE_SIZE};
pub use periodic::{Periodic, PeriodicBox};
pub use solids::{Solid, SolidShape, Solids, Surface};

use crate::gpu::binding::{BufferKind, DataLayout};
use crate::gpu::shader::Flags;
use crate::kernel::KernelKind;
use std::fmt::Write;

/// Where in the step a boundary is called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HookSite {
    Density,
    Forces,
    Integrate,
}

/// A function a boundary model provides to the step (see the table above).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hook {
    Density,
    PressureAcceleration,
    Push,
    Drag,
    Flux,
    Correct,
}

impl Hook {
    pub const ALL: [Hook; 6] =
        [Hook::Density, Hook::PressureAcceleration, Hook::Push, Hook::Drag, Hook::Flux, Hook::Correct];

    pub fn site(self) -> HookSite {
        match self {
            Hook::Density => HookSite::Density,
            Hook::PressureAcceleration | Hook::Push | Hook::Drag | Hook::Flux => HookSite::Forces,
            Hook::Correct => HookSite::Integrate,
        }
    }

    /// The suffix of the model's function and the name of the generated one.
    fn suffix(self) -> &'static str {
        match self {
            Hook::Density => "coverage",
            Hook::PressureAcceleration => "pressure_acceleration",
            Hook::Push => "push",
            Hook::Drag => "drag",
            Hook::Flux => "flux",
            Hook::Correct => "correct",
        }
    }

    /// The generated function's parameters and result type.
    fn signature(self) -> (&'static str, &'static str) {
        match self {
            Hook::Density => ("x: vec3<f32>", "f32"),
            Hook::PressureAcceleration => ("x: vec3<f32>, p: f32, p_wall: f32, rho: f32", "vec3<f32>"),
            Hook::Push => ("x: vec3<f32>", "vec3<f32>"),
            Hook::Drag => ("x: vec3<f32>, v: vec3<f32>, rho: f32", "vec3<f32>"),
            Hook::Flux => ("x: vec3<f32>", "f32"),
            Hook::Correct => {
                ("moved: vec3<f32>, span: f32, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>", "bool")
            }
        }
    }

    fn arguments(self) -> &'static str {
        match self {
            Hook::Density => "x",
            Hook::PressureAcceleration => "x, p, p_wall, rho",
            Hook::Push | Hook::Flux => "x",
            Hook::Drag => "x, v, rho",
            Hook::Correct => "moved, span, x, v",
        }
    }

    /// The result when no model provides the hook.
    fn identity(self) -> &'static str {
        match self {
            Hook::Density => "0.0",
            Hook::PressureAcceleration | Hook::Push | Hook::Drag | Hook::Flux => {
                unreachable!("the forces hooks are generated only when provided")
            }
            Hook::Correct => "false",
        }
    }
}

/// The hooks of a model that is mirrored fluid (the box walls, the solids): coverage, pressure
/// acceleration and its push, correction, and the drag where the walls hold the fluid (no-slip).
fn mirrored_fluid_hooks(no_slip: bool) -> Vec<Hook> {
    let mut hooks = vec![Hook::Density, Hook::PressureAcceleration, Hook::Push, Hook::Correct];
    if no_slip {
        hooks.push(Hook::Drag);
    }
    hooks
}

/// A host table a model uploads once: its binding name, how it is bound, and its bytes.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryTable {
    pub name: &'static str,
    pub kind: BufferKind,
    pub layout: DataLayout,
    pub contents: Vec<u8>,
}

/// One boundary model.
pub trait BoundaryModel {
    /// The prefix of its WGSL hook functions (`{name}_density`, …).
    fn name(&self) -> &'static str;
    /// The hooks it provides.
    fn hooks(&self) -> Vec<Hook>;
    /// The WGSL modules (under shaders/) a shader composed for `site` needs from it: its hooks
    /// there, and what shared modules call under its flags.
    fn modules(&self, site: HookSite) -> Vec<&'static str>;
    /// The flags its WGSL tests, each declared on or off.
    fn flags(&self, flags: &mut Flags);
    /// Its host tables and parameter blocks.
    fn tables(&self) -> Vec<BoundaryTable>;
}

/// What the boundary models are built from: the scene values they use (the box itself is a core
/// constant of the step, `SimParams::domain_min` / `domain_max`).
#[derive(Clone, Debug, PartialEq)]
pub struct DomainBoundary {
    pub periodic: [bool; 3],
    pub kernel: KernelKind,
    /// Support radius h (m).
    pub h: f64,
    /// Particle spacing (m): the lattice the walls continue.
    pub spacing: f64,
    pub restitution: f64,
    pub friction: f64,
    /// The walls and solids hold the fluid at rest through the Laplacian viscosity.
    pub no_slip: bool,
    /// The scene's solids, relative to the domain's lower corner.
    pub solids: Vec<Solid>,
    /// The forces pass's factor on the pressure acceleration (`Scene::gradient_calibration`).
    pub gradient_calibration: f64,
    /// ρ0 (kg/m³): the fluid a body moves (its coupling's added mass).
    pub rest_density: f64,
    /// A particle's mass (kg): the scale of the impulses its collisions give a body.
    pub particle_mass: f64,
}

/// Every flag a model can declare (`BoundaryModel::flags`): declared off in a scene without it.
const MODEL_FLAGS: [&str; 5] = ["PERIODIC", "SOLID_MESHES", "MOVING_SOLIDS", "DYNAMIC_BODIES", "CURVED_SOLIDS"];

/// The registry: the models a domain has, in the order their corrections run.
pub fn models(domain: &DomainBoundary) -> Vec<Box<dyn BoundaryModel>> {
    let mut models: Vec<Box<dyn BoundaryModel>> = Vec::new();
    if domain.periodic.contains(&true) {
        models.push(Box::new(Periodic));
    }
    if domain.periodic.contains(&false) {
        models.push(Box::new(BoxWalls::new(domain)));
    }
    if !domain.solids.is_empty() {
        models.push(Box::new(Solids::new(domain)));
    }
    models
}

/// A scene's boundary models, and the WGSL that calls them.
pub struct BoundarySet {
    models: Vec<Box<dyn BoundaryModel>>,
}

impl BoundarySet {
    pub fn new(domain: &DomainBoundary) -> Self {
        Self { models: models(domain) }
    }

    /// No models: for programs that call no boundary (the sort alone, tests).
    pub fn empty() -> Self {
        Self { models: Vec::new() }
    }

    pub fn names(&self) -> Vec<&'static str> {
        self.models.iter().map(|m| m.name()).collect()
    }

    fn provides(&self, hook: Hook) -> bool {
        self.models.iter().any(|m| m.hooks().contains(&hook))
    }

    /// The models that cover part of the kernel (provide `Density`): every model that pushes or
    /// drags does, and its forces-site modules define its coverage.
    fn covering(&self) -> Vec<&'static str> {
        self.models.iter().filter(|m| m.hooks().contains(&Hook::Density)).map(|m| m.name()).collect()
    }

    /// Every model's flags (each declared off unless its model is here), BOUNDARY_PRESSURE when
    /// any model pushes (the forces pass then interpolates the pressure it needs) and
    /// BOUNDARY_DRAG when any model drags.
    pub fn flags(&self, flags: &mut Flags) {
        for flag in MODEL_FLAGS {
            flags.set(flag, false);
        }
        for model in &self.models {
            model.flags(flags);
        }
        // On only in the passes that need them: the solids' loads after the time step (the time
        // the solids are seen at), the bodies pass (which writes the bodies' state).
        flags.set("AFTER_TIME_STEP", false).set("BODIES_PASS", false);
        flags.set("BOUNDARY_PRESSURE", self.provides(Hook::PressureAcceleration));
        flags.set("BOUNDARY_DRAG", self.provides(Hook::Drag));
    }

    /// The models' modules a shader composed for `site` needs.
    pub fn modules(&self, site: HookSite) -> Vec<&'static str> {
        self.models.iter().flat_map(|m| m.modules(site)).collect()
    }

    /// Every model's host tables, a table two models share (the wall table) once.
    pub fn tables(&self) -> Vec<BoundaryTable> {
        let mut tables: Vec<BoundaryTable> = Vec::new();
        for table in self.models.iter().flat_map(|m| m.tables()) {
            match tables.iter().find(|t| t.name == table.name) {
                Some(shared) => debug_assert_eq!(shared, &table, "two models share `{}`", table.name),
                None => tables.push(table),
            }
        }
        tables
    }

    /// Whether any model pushes with the fluid's pressure (the box walls, the solids).
    pub fn pushes(&self) -> bool {
        self.provides(Hook::PressureAcceleration)
    }

    /// Whether a model's walls move (scripted solids): they provide the flux.
    pub fn moves(&self) -> bool {
        self.provides(Hook::Flux)
    }

    /// Whether the solids model is here.
    pub fn has_solids(&self) -> bool {
        self.names().contains(&"solids")
    }

    /// The generated WGSL of `site`'s hooks: for each, `boundary_{hook}` combining the models'
    /// own functions by the product rule (or, for corrections, running them in order). A hook no
    /// model provides gives its identity (no coverage, no correction); the forces hooks are
    /// generated only when some model provides them, since the forces pass calls them only under
    /// their flags. One model's function is returned as it is.
    pub fn hooks(&self, site: HookSite) -> String {
        let mut out =
            format!("// The boundary hooks of the {site:?} site, generated for the models {:?}.\n", self.names());
        for hook in Hook::ALL.into_iter().filter(|h| h.site() == site) {
            if hook.site() == HookSite::Forces && !self.provides(hook) {
                continue;
            }
            let providers: Vec<&str> =
                self.models.iter().filter(|m| m.hooks().contains(&hook)).map(|m| m.name()).collect();
            let (parameters, result) = hook.signature();
            let _ = writeln!(out, "\nfn boundary_{}({parameters}) -> {result} {{", hook.suffix());
            let call = |model: &str| format!("{model}_{}({})", hook.suffix(), hook.arguments());
            match (hook, providers.as_slice()) {
                (_, []) => {
                    let _ = writeln!(out, "    return {};", hook.identity());
                }
                (Hook::Correct, _) => {
                    out.push_str("    var corrected = false;\n");
                    for model in &providers {
                        let _ = writeln!(out, "    if ({}) {{\n        corrected = true;\n    }}", call(model));
                    }
                    out.push_str("    return corrected;\n");
                }
                (_, [model]) => {
                    let _ = writeln!(out, "    return {};", call(model));
                }
                (Hook::Density, _) => {
                    let left: Vec<String> = providers.iter().map(|model| format!("(1.0 - {})", call(model))).collect();
                    let _ = writeln!(out, "    return 1.0 - {};", left.join(" * "));
                }
                (_, _) => {
                    // Each model's term scaled by what the other models leave of the kernel.
                    let covering: Vec<&str> = self.covering();
                    for model in &covering {
                        let _ = writeln!(out, "    let left_{model} = 1.0 - {model}_coverage(x);");
                    }
                    let terms: Vec<String> = providers
                        .iter()
                        .map(|model| {
                            let others: Vec<String> =
                                covering.iter().filter(|c| *c != model).map(|c| format!(" * left_{c}")).collect();
                            format!("{}{}", call(model), others.concat())
                        })
                        .collect();
                    let _ = writeln!(out, "    return {};", terms.join(" + "));
                }
            }
            out.push_str("}\n");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain(periodic: [bool; 3], no_slip: bool) -> DomainBoundary {
        DomainBoundary {
            periodic,
            kernel: KernelKind::WendlandC2,
            h: 0.1,
            spacing: 0.05,
            restitution: 0.0,
            friction: 0.0,
            no_slip,
            solids: Vec::new(),
            gradient_calibration: 1.0,
            rest_density: 1000.0,
            particle_mass: 0.125,
        }
    }

    #[test]
    fn the_registry_picks_models_from_the_domain() {
        assert_eq!(BoundarySet::new(&domain([false; 3], false)).names(), ["box_walls"]);
        assert_eq!(BoundarySet::new(&domain([true, false, false], false)).names(), ["periodic", "box_walls"]);
        assert_eq!(BoundarySet::new(&domain([true; 3], false)).names(), ["periodic"]);
    }

    #[test]
    fn hooks_call_each_model_once_in_order() {
        let set = BoundarySet::new(&domain([true, false, false], true));
        let density = set.hooks(HookSite::Density);
        assert!(density.contains("fn boundary_coverage(x: vec3<f32>) -> f32 {\n    return box_walls_coverage(x);\n}"));
        let forces = set.hooks(HookSite::Forces);
        assert!(forces.contains("return box_walls_pressure_acceleration(x, p, p_wall, rho);"), "{forces}");
        assert!(forces.contains("return box_walls_drag(x, v, rho);"), "{forces}");
        let integrate = set.hooks(HookSite::Integrate);
        let periodic = integrate.find("periodic_correct(moved, span, x, v)").unwrap();
        let walls = integrate.find("box_walls_correct(moved, span, x, v)").unwrap();
        assert!(periodic < walls, "{integrate}");
        let mut flags = Flags::new();
        set.flags(&mut flags);
        assert!(flags.contains("PERIODIC") && flags.contains("BOUNDARY_PRESSURE") && flags.contains("BOUNDARY_DRAG"));
    }

    #[test]
    fn several_models_combine_by_the_product_rule() {
        let mut with_solids = domain([false; 3], true);
        with_solids.solids.push(Solid {
            name: "ball".into(),
            shape: SolidShape::Sphere { radius: 0.1 },
            position: glam::DVec3::splat(0.5),
            rotation: glam::DQuat::IDENTITY,
            contains_fluid: false,
            motion: Default::default(),
            kinematics: Default::default(),
            body: None,
        });
        let set = BoundarySet::new(&with_solids);
        assert_eq!(set.names(), ["box_walls", "solids"]);
        let density = set.hooks(HookSite::Density);
        assert!(
            density.contains("return 1.0 - (1.0 - box_walls_coverage(x)) * (1.0 - solids_coverage(x));"),
            "{density}"
        );
        let forces = set.hooks(HookSite::Forces);
        assert!(
            forces.contains(
                "return box_walls_pressure_acceleration(x, p, p_wall, rho) * left_solids + \
                 solids_pressure_acceleration(x, p, p_wall, rho) * left_box_walls;"
            ),
            "{forces}"
        );
        assert!(forces
            .contains("return box_walls_drag(x, v, rho) * left_solids + solids_drag(x, v, rho) * left_box_walls;"));
        let tables: Vec<&str> = set.tables().iter().map(|t| t.name).collect::<Vec<_>>().into_iter().collect();
        assert_eq!(tables, ["wall_table", "box_walls", "solids", "solid_curved_table"], "the wall table once");
    }

    #[test]
    fn without_a_model_a_hook_is_its_identity() {
        let set = BoundarySet::new(&domain([true; 3], false));
        assert!(set.hooks(HookSite::Density).contains("return 0.0;"));
        assert!(!set.hooks(HookSite::Forces).contains("fn boundary_"), "no model pushes or drags");
        let mut flags = Flags::new();
        set.flags(&mut flags);
        assert!(!flags.contains("BOUNDARY_PRESSURE") && !flags.contains("BOUNDARY_DRAG"));
        let mut walled = Flags::new();
        BoundarySet::new(&domain([false; 3], false)).flags(&mut walled);
        assert_eq!(
            walled.declared().collect::<Vec<_>>(),
            [
                "AFTER_TIME_STEP",
                "BODIES_PASS",
                "BOUNDARY_DRAG",
                "BOUNDARY_PRESSURE",
                "CURVED_SOLIDS",
                "DYNAMIC_BODIES",
                "MOVING_SOLIDS",
                "PERIODIC",
                "SOLID_MESHES"
            ],
            "declared off, not left out"
        );
    }
}
