//! WGSL assembly. WGSL has no includes or conditional compilation, so a shader's source is built
//! from the modules it names (files under shaders/, by path without the extension, e.g.
//! `core/common`), with `#if FLAG` / `#if !FLAG` / `#else` / `#endif` lines resolved against the
//! flags the caller declared. What a scene does not use is not in the source the driver compiles.
//!
//! Composition cannot go wrong silently:
//! - a flag must be declared (on or off) before a module can test it: `#if` on an undeclared
//!   flag is an error naming the module, the line and the flags that were declared;
//! - bindings are declared as `@group(0) @binding(auto) var<...> name: T;` and numbered here, in
//!   order of first declaration; the host binds them by name (src/gpu/binding.rs), never by
//!   position. Two modules may declare the same binding only with the same declaration;
//! - malformed nesting and unknown modules are errors.

use std::collections::BTreeMap;
use std::fmt;

/// Every WGSL file under shaders/, embedded at build time, by path without `.wgsl`.
const MODULES: &[(&str, &str)] = &[
    ("core/common", include_str!("../../shaders/core/common.wgsl")),
    ("core/guards", include_str!("../../shaders/core/guards.wgsl")),
    ("core/kernels", include_str!("../../shaders/core/kernels.wgsl")),
    ("core/timestep", include_str!("../../shaders/core/timestep.wgsl")),
    ("core/integrate", include_str!("../../shaders/core/integrate.wgsl")),
    ("core/statistics", include_str!("../../shaders/core/statistics.wgsl")),
    ("core/iteration", include_str!("../../shaders/core/iteration.wgsl")),
    ("core/iteration_error", include_str!("../../shaders/core/iteration_error.wgsl")),
    ("core/separation", include_str!("../../shaders/core/separation.wgsl")),
    ("neighbours/grid", include_str!("../../shaders/neighbours/grid.wgsl")),
    ("neighbours/cell_key", include_str!("../../shaders/neighbours/cell_key.wgsl")),
    ("neighbours/sort_config", include_str!("../../shaders/neighbours/sort_config.wgsl")),
    ("neighbours/sort_count", include_str!("../../shaders/neighbours/sort_count.wgsl")),
    ("neighbours/sort_place", include_str!("../../shaders/neighbours/sort_place.wgsl")),
    ("neighbours/prefix_scan", include_str!("../../shaders/neighbours/prefix_scan.wgsl")),
    ("neighbours/reorder", include_str!("../../shaders/neighbours/reorder.wgsl")),
    ("neighbours/visit", include_str!("../../shaders/neighbours/visit.wgsl")),
    ("neighbours/walk", include_str!("../../shaders/neighbours/walk.wgsl")),
    ("neighbours/record", include_str!("../../shaders/neighbours/record.wgsl")),
    ("neighbours/listed", include_str!("../../shaders/neighbours/listed.wgsl")),
    ("forces/params", include_str!("../../shaders/forces/params.wgsl")),
    ("forces/viscosity", include_str!("../../shaders/forces/viscosity.wgsl")),
    ("forces/fields", include_str!("../../shaders/forces/fields.wgsl")),
    ("forces/accelerations", include_str!("../../shaders/forces/accelerations.wgsl")),
    ("solver/summed_density", include_str!("../../shaders/solver/summed_density.wgsl")),
    ("solver/state_equation/params", include_str!("../../shaders/solver/state_equation/params.wgsl")),
    ("solver/state_equation/density", include_str!("../../shaders/solver/state_equation/density.wgsl")),
    ("solver/dfsph/params", include_str!("../../shaders/solver/dfsph/params.wgsl")),
    ("solver/dfsph/density", include_str!("../../shaders/solver/dfsph/density.wgsl")),
    ("solver/dfsph/apply", include_str!("../../shaders/solver/dfsph/apply.wgsl")),
    ("solver/dfsph/predict", include_str!("../../shaders/solver/dfsph/predict.wgsl")),
    ("solver/dfsph/velocities", include_str!("../../shaders/solver/dfsph/velocities.wgsl")),
    ("solver/pbf/params", include_str!("../../shaders/solver/pbf/params.wgsl")),
    ("solver/pbf/constraint", include_str!("../../shaders/solver/pbf/constraint.wgsl")),
    ("solver/pbf/project", include_str!("../../shaders/solver/pbf/project.wgsl")),
    ("solver/pbf/positions", include_str!("../../shaders/solver/pbf/positions.wgsl")),
    ("solver/pbf/xsph", include_str!("../../shaders/solver/pbf/xsph.wgsl")),
    ("solver/pbf/confinement", include_str!("../../shaders/solver/pbf/confinement.wgsl")),
    ("boundary/bodies", include_str!("../../shaders/boundary/bodies.wgsl")),
    ("boundary/bodies_state", include_str!("../../shaders/boundary/bodies_state.wgsl")),
    ("boundary/box_walls", include_str!("../../shaders/boundary/box_walls.wgsl")),
    ("boundary/box_walls_drag", include_str!("../../shaders/boundary/box_walls_drag.wgsl")),
    ("boundary/shepard_pressure", include_str!("../../shaders/boundary/shepard_pressure.wgsl")),
    ("boundary/solid_mesh", include_str!("../../shaders/boundary/solid_mesh.wgsl")),
    ("boundary/solid_motion", include_str!("../../shaders/boundary/solid_motion.wgsl")),
    ("boundary/solid_shapes", include_str!("../../shaders/boundary/solid_shapes.wgsl")),
    ("boundary/solids", include_str!("../../shaders/boundary/solids.wgsl")),
    ("boundary/solids_params", include_str!("../../shaders/boundary/solids_params.wgsl")),
    ("boundary/solids_correct", include_str!("../../shaders/boundary/solids_correct.wgsl")),
    ("boundary/body_impulses", include_str!("../../shaders/boundary/body_impulses.wgsl")),
    ("boundary/solids_drag", include_str!("../../shaders/boundary/solids_drag.wgsl")),
    ("boundary/wall_table", include_str!("../../shaders/boundary/wall_table.wgsl")),
    ("boundary/solid_curved_table", include_str!("../../shaders/boundary/solid_curved_table.wgsl")),
    ("boundary/box_walls_correct", include_str!("../../shaders/boundary/box_walls_correct.wgsl")),
    ("boundary/periodic", include_str!("../../shaders/boundary/periodic.wgsl")),
    ("flow/params", include_str!("../../shaders/flow/params.wgsl")),
    ("flow/emit", include_str!("../../shaders/flow/emit.wgsl")),
    ("flow/drain", include_str!("../../shaders/flow/drain.wgsl")),
    ("interaction/stir", include_str!("../../shaders/interaction/stir.wgsl")),
    ("measure/probes", include_str!("../../shaders/measure/probes.wgsl")),
    ("measure/solid_loads", include_str!("../../shaders/measure/solid_loads.wgsl")),
    ("measure/vorticity", include_str!("../../shaders/measure/vorticity.wgsl")),
    ("render/colour_maps", include_str!("../../shaders/render/colour_maps.wgsl")),
    ("render/frame", include_str!("../../shaders/render/frame.wgsl")),
    ("render/impostor", include_str!("../../shaders/render/impostor.wgsl")),
    ("render/sprites", include_str!("../../shaders/render/sprites.wgsl")),
    ("render/sprite_spheres", include_str!("../../shaders/render/sprite_spheres.wgsl")),
    ("render/sprite_points", include_str!("../../shaders/render/sprite_points.wgsl")),
    ("render/domain_box", include_str!("../../shaders/render/domain_box.wgsl")),
    ("render/solids", include_str!("../../shaders/render/solids.wgsl")),
    ("render/picture", include_str!("../../shaders/render/picture.wgsl")),
    ("render/surface/params", include_str!("../../shaders/render/surface/params.wgsl")),
    ("render/surface/spray", include_str!("../../shaders/render/surface/spray.wgsl")),
    ("render/surface/splat", include_str!("../../shaders/render/surface/splat.wgsl")),
    ("render/surface/smooth", include_str!("../../shaders/render/surface/smooth.wgsl")),
    ("render/surface/composite", include_str!("../../shaders/render/surface/composite.wgsl")),
];

/// The names of every embedded module.
pub fn module_names() -> impl Iterator<Item = &'static str> {
    MODULES.iter().map(|(name, _)| *name)
}

/// The embedded source of module `name`.
pub fn module_source(name: &str) -> Option<&'static str> {
    MODULES.iter().find(|(module, _)| *module == name).map(|(_, source)| *source)
}

/// A composition that cannot be built: what, in which module, at which line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderError {
    pub module: String,
    /// 1-based line in the module, where the error has one.
    pub line: Option<usize>,
    pub message: String,
}

impl ShaderError {
    fn new(module: &str, line: Option<usize>, message: impl Into<String>) -> Self {
        Self { module: module.to_owned(), line, message: message.into() }
    }
}

impl fmt::Display for ShaderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}.wgsl:{line}: {}", self.module, self.message),
            None => write!(f, "{}.wgsl: {}", self.module, self.message),
        }
    }
}

impl std::error::Error for ShaderError {}

/// The feature flags a shader is composed with: every flag its modules test, declared on or off.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Flags(BTreeMap<&'static str, bool>);

impl Flags {
    pub fn new() -> Self {
        Self::default()
    }

    /// Declares `flag`, on or off (a later call overrides an earlier one).
    pub fn set(&mut self, flag: &'static str, on: bool) -> &mut Self {
        self.0.insert(flag, on);
        self
    }

    /// Whether `flag` is declared and on.
    pub fn contains(&self, flag: &str) -> bool {
        self.0.get(flag).copied().unwrap_or(false)
    }

    /// The flags that are on.
    pub fn enabled(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.0.iter().filter(|(_, &on)| on).map(|(&flag, _)| flag)
    }

    /// Every declared flag, on or off.
    pub fn declared(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.0.keys().copied()
    }

    fn value(&self, flag: &str) -> Option<bool> {
        self.0.get(flag).copied()
    }
}

/// One module of a composition: its name (for errors and the separator comment) and its text.
#[derive(Clone, Copy, Debug)]
pub struct ModuleText<'a> {
    pub name: &'a str,
    pub text: &'a str,
}

/// Concatenates the embedded `modules` in order, resolving their conditional lines against
/// `flags` and numbering their bindings.
pub fn compose(modules: &[&str], flags: &Flags) -> Result<String, ShaderError> {
    compose_texts(&embedded(modules)?, flags)
}

/// The embedded `modules`, as texts to compose (with generated ones between them, say).
pub fn embedded<'a>(modules: &[&'a str]) -> Result<Vec<ModuleText<'a>>, ShaderError> {
    modules
        .iter()
        .map(|&name| {
            module_source(name)
                .map(|text| ModuleText { name, text })
                .ok_or_else(|| ShaderError::new(name, None, "no such WGSL module under shaders/"))
        })
        .collect()
}

/// As [`compose`], with the modules' texts given (generated modules, or a test's own WGSL).
pub fn compose_texts(modules: &[ModuleText<'_>], flags: &Flags) -> Result<String, ShaderError> {
    let mut out = String::new();
    let mut bindings = Bindings::default();
    for module in modules {
        out.push_str(&format!("// ---- {}.wgsl ----\n", module.name));
        for (line_number, line) in preprocess(module, flags)? {
            match bindings.declare(module.name, line_number, &line)? {
                Declaration::Numbered(numbered) => out.push_str(&numbered),
                Declaration::Repeated => continue,
                Declaration::NotABinding => out.push_str(&line),
            }
            out.push('\n');
        }
    }
    Ok(out)
}

/// Resolves `#if`, `#else` and `#endif` lines (nesting allowed) and returns the active lines with
/// their 1-based line numbers.
fn preprocess(module: &ModuleText<'_>, flags: &Flags) -> Result<Vec<(usize, String)>, ShaderError> {
    // Each entry: (this branch is active, the enclosing region is active, the #if's line).
    let mut stack: Vec<(bool, bool, usize)> = Vec::new();
    let mut out = Vec::new();
    let active = |stack: &[(bool, bool, usize)]| stack.last().is_none_or(|&(on, outer, _)| on && outer);
    let error = |line: usize, message: String| ShaderError::new(module.name, Some(line), message);
    for (index, line) in module.text.lines().enumerate() {
        let number = index + 1;
        let trimmed = line.trim();
        if let Some(condition) = trimmed.strip_prefix("#if ") {
            let condition = condition.trim();
            let (negated, flag) = match condition.strip_prefix('!') {
                Some(flag) => (true, flag.trim()),
                None => (false, condition),
            };
            let Some(value) = flags.value(flag) else {
                let declared: Vec<&str> = flags.declared().collect();
                return Err(error(
                    number,
                    format!("#if tests `{flag}`, which this composition does not declare (declared: {declared:?})"),
                ));
            };
            let outer = active(&stack);
            stack.push((value != negated, outer, number));
        } else if trimmed == "#else" {
            let top = stack.last_mut().ok_or_else(|| error(number, "#else without #if".into()))?;
            top.0 = !top.0;
        } else if trimmed == "#endif" {
            stack.pop().ok_or_else(|| error(number, "#endif without #if".into()))?;
        } else if trimmed.starts_with('#') {
            return Err(error(number, format!("unknown directive `{trimmed}` (known: #if, #if !, #else, #endif)")));
        } else if active(&stack) {
            out.push((number, line.to_owned()));
        }
    }
    if let Some(&(_, _, line)) = stack.last() {
        return Err(error(line, "unterminated #if".into()));
    }
    Ok(out)
}

/// The marker of a binding the composer numbers.
const AUTO_BINDING: &str = "@group(0) @binding(auto)";

enum Declaration {
    Numbered(String),
    /// The same binding, declared the same way by an earlier module: dropped.
    Repeated,
    NotABinding,
}

/// The bindings declared so far: name → (normalised declaration, declaring module).
#[derive(Default)]
struct Bindings {
    declared: BTreeMap<String, (String, String)>,
}

impl Bindings {
    fn declare(&mut self, module: &str, line_number: usize, line: &str) -> Result<Declaration, ShaderError> {
        let trimmed = line.trim();
        let error = |message: String| ShaderError::new(module, Some(line_number), message);
        if !trimmed.starts_with("@group(") && !trimmed.starts_with("@binding(") {
            return Ok(Declaration::NotABinding);
        }
        let Some(rest) = trimmed.strip_prefix(AUTO_BINDING) else {
            return Err(error(format!(
                "bindings are numbered by the composer: declare `{AUTO_BINDING} var<...> name: T;`, not `{trimmed}`"
            )));
        };
        let declaration = rest.split_whitespace().collect::<Vec<_>>().join(" ");
        let name = binding_name(&declaration)
            .ok_or_else(|| error(format!("cannot read the binding's name in `{trimmed}`")))?;
        if let Some((earlier, earlier_module)) = self.declared.get(&name) {
            if *earlier == declaration {
                return Ok(Declaration::Repeated);
            }
            return Err(error(format!(
                "binding `{name}` is declared as `{declaration}` here and as `{earlier}` in {earlier_module}.wgsl"
            )));
        }
        let number = self.declared.len() as u32;
        self.declared.insert(name, (declaration.clone(), module.to_owned()));
        let indent = &line[..line.len() - line.trim_start().len()];
        Ok(Declaration::Numbered(format!("{indent}@group(0) @binding({number}) {declaration}")))
    }
}

/// `name` of `var<space, access> name: T;`.
fn binding_name(declaration: &str) -> Option<String> {
    let after_var = declaration.strip_prefix("var")?;
    let after_space = match after_var.trim_start().strip_prefix('<') {
        Some(rest) => rest.split_once('>')?.1,
        None => after_var,
    };
    let name = after_space.split(':').next()?.trim();
    (!name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_')).then(|| name.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(source: &str) -> [ModuleText<'_>; 1] {
        [ModuleText { name: "t", text: source }]
    }

    fn flags(declared: &[(&'static str, bool)]) -> Flags {
        let mut flags = Flags::new();
        for &(flag, on) in declared {
            flags.set(flag, on);
        }
        flags
    }

    fn lines(composed: &str) -> Vec<&str> {
        composed.lines().skip(1).collect()
    }

    #[test]
    fn conditional_lines_follow_the_flags() {
        let source = "a\n#if X\nb\n#if !Y\nc\n#else\nd\n#endif\n#else\ne\n#endif\nf\n";
        let off = compose_texts(&text(source), &flags(&[("X", false), ("Y", false)])).unwrap();
        assert_eq!(lines(&off), ["a", "e", "f"]);
        let x = compose_texts(&text(source), &flags(&[("X", true), ("Y", false)])).unwrap();
        assert_eq!(lines(&x), ["a", "b", "c", "f"]);
        let both = compose_texts(&text(source), &flags(&[("X", true), ("Y", true)])).unwrap();
        assert_eq!(lines(&both), ["a", "b", "d", "f"]);
    }

    #[test]
    fn an_undeclared_flag_is_an_error_not_false() {
        let error = compose_texts(&text("a\n#if TYPO\nb\n#endif\n"), &flags(&[("X", true)])).unwrap_err();
        assert_eq!((error.module.as_str(), error.line), ("t", Some(2)));
        assert!(error.message.contains("`TYPO`") && error.message.contains("[\"X\"]"), "{error}");
        let error = compose_texts(&text("#if !TYPO\n#endif\n"), &Flags::new()).unwrap_err();
        assert!(error.message.contains("`TYPO`"), "{error}");
    }

    #[test]
    fn malformed_conditionals_and_unknown_directives_are_errors() {
        let none = Flags::new();
        assert!(compose_texts(&text("#if X\n"), &flags(&[("X", true)])).unwrap_err().message.contains("unterminated"));
        assert!(compose_texts(&text("#endif\n"), &none).unwrap_err().message.contains("without #if"));
        assert!(compose_texts(&text("#else\n"), &none).unwrap_err().message.contains("without #if"));
        assert!(compose_texts(&text("#ifdef X\n"), &none).unwrap_err().message.contains("unknown directive"));
        assert!(compose(&["core/nothing"], &none).unwrap_err().message.contains("no such WGSL module"));
    }

    #[test]
    fn bindings_are_numbered_in_order_and_repeats_merged() {
        let a = "@group(0) @binding(auto) var<uniform> params: P;\n@group(0) @binding(auto) var<storage, read> x: array<f32>;\n";
        let b = "@group(0) @binding(auto)  var<uniform>   params: P;\n  @group(0) @binding(auto) var<storage, read_write> y: array<u32>;\n";
        let modules = [ModuleText { name: "a", text: a }, ModuleText { name: "b", text: b }];
        let composed = compose_texts(&modules, &Flags::new()).unwrap();
        let declarations: Vec<&str> = composed.lines().filter(|l| l.contains("@binding")).collect();
        assert_eq!(
            declarations,
            [
                "@group(0) @binding(0) var<uniform> params: P;",
                "@group(0) @binding(1) var<storage, read> x: array<f32>;",
                "  @group(0) @binding(2) var<storage, read_write> y: array<u32>;",
            ]
        );
    }

    #[test]
    fn conflicting_or_numbered_bindings_are_errors() {
        let a = "@group(0) @binding(auto) var<storage, read> x: array<f32>;\n";
        let b = "\n@group(0) @binding(auto) var<storage, read_write> x: array<f32>;\n";
        let error =
            compose_texts(&[ModuleText { name: "a", text: a }, ModuleText { name: "b", text: b }], &Flags::new())
                .unwrap_err();
        assert_eq!((error.module.as_str(), error.line), ("b", Some(2)));
        assert!(error.message.contains("`x`") && error.message.contains("a.wgsl"), "{error}");
        let numbered = compose_texts(&text("@group(0) @binding(3) var<uniform> p: P;\n"), &Flags::new()).unwrap_err();
        assert!(numbered.message.contains("numbered by the composer"), "{numbered}");
    }

    #[test]
    fn every_file_under_shaders_is_embedded() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
        let mut on_disk = Vec::new();
        let mut pending = vec![root.clone()];
        while let Some(dir) = pending.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    pending.push(path);
                } else if path.extension().is_some_and(|e| e == "wgsl") {
                    let relative = path.strip_prefix(&root).unwrap().with_extension("");
                    on_disk.push(relative.to_string_lossy().replace('\\', "/"));
                }
            }
        }
        on_disk.sort();
        let mut embedded: Vec<String> = module_names().map(str::to_owned).collect();
        embedded.sort();
        assert_eq!(embedded, on_disk);
    }
}
