//! Bindings by name. A composed shader's bindings are read from its WGSL with naga (the parser and
//! validator wgpu itself uses): each global's name, number, address space and data layout, and
//! which of them an entry point uses. The host then binds every used binding to the buffer of the
//! same name, after checking that the buffer is what the WGSL declares: uniform or storage, the
//! array stride or the struct size. So no binding list is kept by hand, and two bindings of the
//! same type cannot be swapped silently: a buffer goes where its name is declared, and a name the
//! host has no buffer for, or a buffer of another layout, is an error that names both.
//!
//! Pipeline layouts are built from the same reflection (only the bindings the entry point uses),
//! so a module may declare bindings that some of the entry points composed from it never touch.

use std::fmt;
use wgpu::naga;

/// How a buffer is bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BufferKind {
    Uniform,
    Storage,
}

/// The shape of a buffer's data, as WGSL sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataLayout {
    /// A runtime-sized array of elements `stride` bytes apart.
    Array { stride: u32 },
    /// One value (a struct) of `size` bytes.
    Value { size: u32 },
}

impl fmt::Display for DataLayout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DataLayout::Array { stride } => write!(f, "an array of {stride}-byte elements"),
            DataLayout::Value { size } => write!(f, "one {size}-byte value"),
        }
    }
}

/// One buffer binding a shader declares.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderBinding {
    pub name: String,
    pub binding: u32,
    pub kind: BufferKind,
    /// Storage bound `read` (no stores or atomics).
    pub read_only: bool,
    pub layout: DataLayout,
    /// The stages of the entry points that use it.
    pub visibility: wgpu::ShaderStages,
}

/// What a host buffer is, to check against the binding that names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BufferShape {
    pub kind: BufferKind,
    pub layout: DataLayout,
}

/// A shader that does not parse or validate, or whose bindings the host cannot meet.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BindingError(pub String);

impl fmt::Display for BindingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BindingError {}

/// A parsed and validated shader module.
pub struct Reflection {
    module: naga::Module,
    info: naga::valid::ModuleInfo,
}

impl Reflection {
    /// Parses and validates `source` (`label` names it in errors), as wgpu would on any device.
    pub fn of(label: &str, source: &str) -> Result<Self, BindingError> {
        let module = naga::front::wgsl::parse_str(source)
            .map_err(|e| BindingError(format!("{label}: {}", e.emit_to_string(source))))?;
        let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .map_err(|e| BindingError(format!("{label}: {}", e.emit_to_string(source))))?;
        Ok(Self { module, info })
    }

    pub fn module(&self) -> &naga::Module {
        &self.module
    }

    pub fn info(&self) -> &naga::valid::ModuleInfo {
        &self.info
    }

    /// The buffer bindings the entry points `entries` use, by binding number; each binding's
    /// visibility covers the stages of the entry points that use it.
    pub fn bindings_used_by(&self, entries: &[&str]) -> Result<Vec<ShaderBinding>, BindingError> {
        let mut used: Vec<ShaderBinding> = Vec::new();
        for &entry in entries {
            let index = self.entry_point_index(entry)?;
            let stage = match self.module.entry_points[index].stage {
                naga::ShaderStage::Vertex => wgpu::ShaderStages::VERTEX,
                naga::ShaderStage::Fragment => wgpu::ShaderStages::FRAGMENT,
                _ => wgpu::ShaderStages::COMPUTE,
            };
            let function = self.info.get_entry_point(index);
            for (handle, global) in self.module.global_variables.iter() {
                if function[handle].is_empty() {
                    continue;
                }
                let Some(binding) = self.buffer_binding(global)? else { continue };
                match used.iter_mut().find(|b| b.binding == binding.binding) {
                    Some(existing) => existing.visibility |= stage,
                    None => used.push(ShaderBinding { visibility: stage, ..binding }),
                }
            }
        }
        used.sort_by_key(|b| b.binding);
        Ok(used)
    }

    /// Index of the entry point named `entry` in the module (and in its validation info).
    fn entry_point_index(&self, entry: &str) -> Result<usize, BindingError> {
        self.module
            .entry_points
            .iter()
            .position(|e| e.name == entry)
            .ok_or_else(|| BindingError(format!("no entry point `{entry}`")))
    }

    fn buffer_binding(&self, global: &naga::GlobalVariable) -> Result<Option<ShaderBinding>, BindingError> {
        let Some(resource) = &global.binding else { return Ok(None) };
        let name = global.name.clone().unwrap_or_default();
        if resource.group != 0 {
            return Err(BindingError(format!("binding `{name}` is in group {}; only group 0 is used", resource.group)));
        }
        let (kind, read_only) = match global.space {
            naga::AddressSpace::Uniform => (BufferKind::Uniform, true),
            naga::AddressSpace::Storage { access } => {
                (BufferKind::Storage, !access.contains(naga::StorageAccess::STORE))
            }
            _ => return Err(BindingError(format!("binding `{name}` is not a buffer"))),
        };
        let layout = match &self.module.types[global.ty].inner {
            naga::TypeInner::Array { size: naga::ArraySize::Dynamic, stride, .. } => {
                DataLayout::Array { stride: *stride }
            }
            inner => DataLayout::Value { size: inner.size(self.module.to_ctx()) },
        };
        let visibility = wgpu::ShaderStages::empty();
        Ok(Some(ShaderBinding { name, binding: resource.binding, kind, read_only, layout, visibility }))
    }

    /// Whether the module declares the pipeline constant (`override`) `name`.
    pub fn declares_override(&self, name: &str) -> bool {
        self.module.overrides.iter().any(|(_, o)| o.name.as_deref() == Some(name))
    }

    /// Invocations per workgroup of compute entry point `entry`, along x: its literal size, or the
    /// value of the pipeline constant it is declared with, `constant` (e.g. WORKGROUP_SIZE = 256).
    /// Only one-dimensional workgroups are used.
    pub fn workgroup_size(&self, entry: &str, constant: (&str, u32)) -> Result<u32, BindingError> {
        let point = &self.module.entry_points[self.entry_point_index(entry)?];
        let overridden = point.workgroup_size_overrides.as_ref().and_then(|sizes| sizes[0]);
        let Some(expression) = overridden else {
            if point.workgroup_size[1..] != [1, 1] {
                return Err(BindingError(format!("`{entry}`: only one-dimensional workgroups are dispatched")));
            }
            return Ok(point.workgroup_size[0]);
        };
        let name = match self.module.global_expressions[expression] {
            naga::Expression::Override(handle) => self.module.overrides[handle].name.clone(),
            _ => None,
        };
        match name {
            Some(name) if name == constant.0 => Ok(constant.1),
            other => Err(BindingError(format!(
                "`{entry}`: its workgroup size is the pipeline constant {other:?}; only {} is set by the host",
                constant.0
            ))),
        }
    }

    /// The members of struct `name` with their byte offsets, and its size.
    pub fn struct_layout(&self, name: &str) -> Option<(Vec<(String, u32)>, u32)> {
        self.module.types.iter().find_map(|(_, ty)| match &ty.inner {
            naga::TypeInner::Struct { members, span } if ty.name.as_deref() == Some(name) => {
                Some((members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect(), *span))
            }
            _ => None,
        })
    }
}

/// Checks that a buffer of `shape` can stand for `binding` (in `stage`, for the message).
pub fn check_binding(stage: &str, binding: &ShaderBinding, shape: &BufferShape) -> Result<(), BindingError> {
    let name = &binding.name;
    if binding.kind != shape.kind {
        return Err(BindingError(format!(
            "{stage}: `{name}` is declared as a {:?} binding but the buffer of that name is {:?}",
            binding.kind, shape.kind
        )));
    }
    if binding.layout != shape.layout {
        return Err(BindingError(format!(
            "{stage}: `{name}` is declared as {} but the buffer of that name holds {}",
            binding.layout, shape.layout
        )));
    }
    Ok(())
}

/// Bind group layout entries for `bindings`.
pub fn layout_entries(bindings: &[ShaderBinding]) -> Vec<wgpu::BindGroupLayoutEntry> {
    bindings
        .iter()
        .map(|b| wgpu::BindGroupLayoutEntry {
            binding: b.binding,
            visibility: b.visibility,
            ty: wgpu::BindingType::Buffer {
                ty: match b.kind {
                    BufferKind::Uniform => wgpu::BufferBindingType::Uniform,
                    BufferKind::Storage => wgpu::BufferBindingType::Storage { read_only: b.read_only },
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect()
}

/// A bind group layout and pipeline layout for `bindings` (group 0).
pub fn pipeline_layout(
    device: &wgpu::Device,
    label: &str,
    bindings: &[ShaderBinding],
) -> (wgpu::BindGroupLayout, wgpu::PipelineLayout) {
    let group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &layout_entries(bindings),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(&group_layout)],
        immediate_size: 0,
    });
    (group_layout, layout)
}

/// A buffer a binding can be given, with its shape for the check.
#[derive(Clone, Copy)]
pub struct NamedBuffer<'a> {
    pub buffer: &'a wgpu::Buffer,
    pub shape: BufferShape,
}

/// The bind group for `bindings`, each bound to the buffer `lookup` returns for its name.
pub fn bind_by_name<'a>(
    device: &wgpu::Device,
    stage: &str,
    layout: &wgpu::BindGroupLayout,
    bindings: &[ShaderBinding],
    lookup: impl Fn(&str) -> Option<NamedBuffer<'a>>,
) -> Result<wgpu::BindGroup, BindingError> {
    let mut entries = Vec::with_capacity(bindings.len());
    for binding in bindings {
        let named = lookup(&binding.name)
            .ok_or_else(|| BindingError(format!("{stage}: no buffer is named `{}`", binding.name)))?;
        check_binding(stage, binding, &named.shape)?;
        entries.push(wgpu::BindGroupEntry { binding: binding.binding, resource: named.buffer.as_entire_binding() });
    }
    Ok(device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(stage), layout, entries: &entries }))
}

/// The byte offset of every named field of a host struct, and its size, for `assert_layout`.
#[cfg(test)]
macro_rules! host_layout {
    ($t:ty { $($field:ident),* $(,)? }) => {
        (
            vec![$((stringify!($field), std::mem::offset_of!($t, $field) as u32)),*],
            std::mem::size_of::<$t>() as u32,
        )
    };
}
#[cfg(test)]
pub(crate) use host_layout;

/// Asserts that the WGSL struct `name` of the composed `modules` has the host struct's fields
/// (padding aside) at the same offsets, and the same size; composed as for a closed scene (the
/// flow's flags off: shaders/core/common.wgsl tests OPEN_FLOW).
#[cfg(test)]
pub(crate) fn assert_layout(modules: &[&str], name: &str, host: (Vec<(&str, u32)>, u32)) {
    assert_layout_with(modules, crate::sim::flow::closed(&mut crate::gpu::shader::Flags::new()), name, host);
}

/// `assert_layout` for modules that test `flags`.
#[cfg(test)]
pub(crate) fn assert_layout_with(
    modules: &[&str],
    flags: &crate::gpu::shader::Flags,
    name: &str,
    host: (Vec<(&str, u32)>, u32),
) {
    let source = crate::gpu::shader::compose(modules, flags).unwrap();
    let reflection = Reflection::of(name, &source).unwrap();
    let (members, size) = reflection.struct_layout(name).unwrap_or_else(|| panic!("no struct {name} in {modules:?}"));
    let wgsl: Vec<(&str, u32)> =
        members.iter().filter(|(member, _)| !member.starts_with("_pad")).map(|(m, o)| (m.as_str(), *o)).collect();
    let (fields, host_size) = host;
    let fields: Vec<(&str, u32)> = fields.into_iter().filter(|(field, _)| !field.starts_with("_pad")).collect();
    assert_eq!(fields, wgsl, "{name}: host fields and offsets vs the WGSL struct's");
    assert_eq!(host_size, size, "{name}: host size vs WGSL size");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::shader::{compose_texts, Flags, ModuleText};

    const SOURCE: &str = "
struct P { a: f32, b: vec3<f32> }
@group(0) @binding(auto) var<uniform> params: P;
@group(0) @binding(auto) var<storage, read> density: array<f32>;
@group(0) @binding(auto) var<storage, read_write> pressure: array<f32>;
@group(0) @binding(auto) var<storage, read> position: array<vec4<f32>>;

@compute @workgroup_size(1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    pressure[id.x] = density[id.x] * params.a;
}
";

    fn reflection() -> Reflection {
        let composed = compose_texts(&[ModuleText { name: "t", text: SOURCE }], &Flags::new()).unwrap();
        Reflection::of("t", &composed).unwrap()
    }

    #[test]
    fn an_entry_point_uses_only_what_it_touches() {
        let used = reflection().bindings_used_by(&["main"]).unwrap();
        let names: Vec<(&str, u32, bool)> = used.iter().map(|b| (b.name.as_str(), b.binding, b.read_only)).collect();
        assert_eq!(names, [("params", 0, true), ("density", 1, true), ("pressure", 2, false)]);
        assert_eq!(used[0].layout, DataLayout::Value { size: 32 });
        assert_eq!(used[1].layout, DataLayout::Array { stride: 4 });
        assert!(used.iter().all(|b| b.visibility == wgpu::ShaderStages::COMPUTE));
    }

    #[test]
    fn a_buffer_of_another_kind_or_layout_is_refused_by_name() {
        let used = reflection().bindings_used_by(&["main"]).unwrap();
        let density = &used[1];
        let vec4s = BufferShape { kind: BufferKind::Storage, layout: DataLayout::Array { stride: 16 } };
        let error = check_binding("pass", density, &vec4s).unwrap_err().to_string();
        assert!(error.contains("`density`") && error.contains("4-byte") && error.contains("16-byte"), "{error}");
        let uniform = BufferShape { kind: BufferKind::Uniform, layout: DataLayout::Array { stride: 4 } };
        assert!(check_binding("pass", density, &uniform).is_err());
        let right = BufferShape { kind: BufferKind::Storage, layout: DataLayout::Array { stride: 4 } };
        assert!(check_binding("pass", density, &right).is_ok());
    }

    #[test]
    fn struct_layouts_are_read_from_the_wgsl() {
        let (members, size) = reflection().struct_layout("P").unwrap();
        assert_eq!(members, [("a".to_owned(), 0), ("b".to_owned(), 16)]);
        assert_eq!(size, 32);
    }

    #[test]
    fn invalid_wgsl_is_reported_with_its_label() {
        let error = Reflection::of("broken pass", "fn main( {").err().unwrap().to_string();
        assert!(error.starts_with("broken pass:"), "{error}");
    }
}
