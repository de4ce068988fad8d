//! WGSL assembly. WGSL has no includes or conditional compilation, so a pass's source is built
//! from the shared modules it names plus the pass file, with `#if FLAG` / `#if !FLAG` / `#else` /
//! `#endif` lines resolved against the scene's feature flags. What a scene does not use is not in
//! the source the driver compiles.

use std::collections::BTreeSet;

/// Every WGSL file under shaders/, embedded at build time.
pub fn module_source(name: &str) -> &'static str {
    match name {
        "common" => include_str!("../../shaders/common.wgsl"),
        "kernels" => include_str!("../../shaders/kernels.wgsl"),
        "grid" => include_str!("../../shaders/grid.wgsl"),
        "neighbours" => include_str!("../../shaders/neighbours.wgsl"),
        "walls" => include_str!("../../shaders/walls.wgsl"),
        "guards" => include_str!("../../shaders/guards.wgsl"),
        "cell_key" => include_str!("../../shaders/cell_key.wgsl"),
        "prefix_scan" => include_str!("../../shaders/prefix_scan.wgsl"),
        "sort_count" => include_str!("../../shaders/sort_count.wgsl"),
        "sort_place" => include_str!("../../shaders/sort_place.wgsl"),
        "reorder" => include_str!("../../shaders/reorder.wgsl"),
        "density" => include_str!("../../shaders/density.wgsl"),
        "forces" => include_str!("../../shaders/forces.wgsl"),
        "timestep" => include_str!("../../shaders/timestep.wgsl"),
        "integrate" => include_str!("../../shaders/integrate.wgsl"),
        "stir" => include_str!("../../shaders/stir.wgsl"),
        "statistics" => include_str!("../../shaders/statistics.wgsl"),
        "colour_maps" => include_str!("../../shaders/colour_maps.wgsl"),
        "render_frame" => include_str!("../../shaders/render_frame.wgsl"),
        "sprite" => include_str!("../../shaders/sprite.wgsl"),
        "box_lines" => include_str!("../../shaders/box_lines.wgsl"),
        other => panic!("no WGSL module named {other}"),
    }
}

/// The set of feature flags a pass is compiled with.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Flags(BTreeSet<&'static str>);

impl Flags {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn set(&mut self, flag: &'static str, on: bool) -> &mut Self {
        if on {
            self.0.insert(flag);
        } else {
            self.0.remove(flag);
        }
        self
    }

    pub fn contains(&self, flag: &str) -> bool {
        self.0.contains(flag)
    }
}

/// Concatenates `modules` in order and resolves their conditional lines against `flags`.
pub fn compose(modules: &[&str], flags: &Flags) -> String {
    let mut out = String::new();
    for name in modules {
        out.push_str(&format!("// ---- {name}.wgsl ----\n"));
        out.push_str(&preprocess(module_source(name), flags, name));
    }
    out
}

/// Resolves `#if`, `#else` and `#endif` lines; nesting is allowed. Malformed nesting is a bug in
/// the shaders (every composition is exercised by the tests), so it panics with the file name.
fn preprocess(source: &str, flags: &Flags, file: &str) -> String {
    // Each entry: (this branch is active, the enclosing region is active).
    let mut stack: Vec<(bool, bool)> = Vec::new();
    let mut out = String::with_capacity(source.len());
    let active = |stack: &[(bool, bool)]| stack.last().is_none_or(|&(on, outer)| on && outer);
    for line in source.lines() {
        let trimmed = line.trim();
        if let Some(condition) = trimmed.strip_prefix("#if ") {
            let condition = condition.trim();
            let value = match condition.strip_prefix('!') {
                Some(flag) => !flags.contains(flag.trim()),
                None => flags.contains(condition),
            };
            let outer = active(&stack);
            stack.push((value, outer));
        } else if trimmed == "#else" {
            let top = stack.last_mut().unwrap_or_else(|| panic!("{file}.wgsl: #else without #if"));
            top.0 = !top.0;
        } else if trimmed == "#endif" {
            stack.pop().unwrap_or_else(|| panic!("{file}.wgsl: #endif without #if"));
        } else if active(&stack) {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(stack.is_empty(), "{file}.wgsl: unterminated #if");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conditional_lines_follow_the_flags() {
        let source = "a\n#if X\nb\n#if !Y\nc\n#else\nd\n#endif\n#else\ne\n#endif\nf\n";
        let mut flags = Flags::new();
        assert_eq!(preprocess(source, &flags, "t"), "a\ne\nf\n");
        flags.set("X", true);
        assert_eq!(preprocess(source, &flags, "t"), "a\nb\nc\nf\n");
        flags.set("Y", true);
        assert_eq!(preprocess(source, &flags, "t"), "a\nb\nd\nf\n");
    }

    #[test]
    #[should_panic(expected = "unterminated")]
    fn unterminated_conditional_is_caught() {
        preprocess("#if X\n", &Flags::new(), "t");
    }
}
