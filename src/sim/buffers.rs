//! The step's buffers, by name: one table from which every stage is bound (by the names its WGSL
//! declares, src/gpu/binding.rs) and the memory estimate is computed. A `BufferSpec` says what a
//! buffer is (uniform or storage, its data layout), how many elements it holds and what that
//! count grows with, and its initial bytes if it has any; `BufferTable` allocates the specs.

use crate::gpu::binding::{BufferKind, BufferShape, DataLayout, NamedBuffer};
use std::collections::BTreeMap;
use wgpu::util::DeviceExt;

/// What a buffer's size grows with (for the memory estimate's breakdown).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extent {
    /// One element per particle.
    Particles,
    /// One element per grid cell (or hash-table slot), or a fraction of that.
    Cells,
    /// One element per workgroup of a particle pass.
    Workgroups,
    /// A fixed size: parameter blocks, tables.
    Fixed,
}

/// One named buffer of a program.
#[derive(Clone, Debug, PartialEq)]
pub struct BufferSpec {
    pub name: String,
    pub kind: BufferKind,
    pub layout: DataLayout,
    /// Elements of an array (1 for a value).
    pub elements: u64,
    pub extent: Extent,
    /// Initial bytes (zeros without).
    pub contents: Option<Vec<u8>>,
    /// Also the source of indirect dispatch sizes (an iteration loop's).
    pub indirect: bool,
    /// Written within every step before anything reads it (a pass's working space): a
    /// checkpoint leaves it out (src/sim/checkpoint.rs).
    pub working: bool,
}

impl BufferSpec {
    /// A storage array of `elements` elements of `stride` bytes.
    pub fn array(name: impl Into<String>, stride: u32, elements: u64, extent: Extent) -> Self {
        Self {
            name: name.into(),
            kind: BufferKind::Storage,
            layout: DataLayout::Array { stride },
            elements,
            extent,
            contents: None,
            indirect: false,
            working: false,
        }
    }

    /// The same buffer, marked as working space (see `working`).
    pub fn working(self) -> Self {
        Self { working: true, ..self }
    }

    /// A storage array of one `stride`-byte element per particle.
    pub fn per_particle(name: impl Into<String>, stride: u32, particles: u32) -> Self {
        Self::array(name, stride, particles as u64, Extent::Particles)
    }

    /// A uniform block holding `value`.
    pub fn uniform<T: bytemuck::Pod>(name: impl Into<String>, value: &T) -> Self {
        Self::value(name, BufferKind::Uniform, bytemuck::bytes_of(value).to_vec())
    }

    /// A storage value (a struct) holding `value`.
    pub fn storage_value<T: bytemuck::Pod>(name: impl Into<String>, value: &T) -> Self {
        Self::value(name, BufferKind::Storage, bytemuck::bytes_of(value).to_vec())
    }

    fn value(name: impl Into<String>, kind: BufferKind, bytes: Vec<u8>) -> Self {
        Self {
            name: name.into(),
            kind,
            layout: DataLayout::Value { size: bytes.len() as u32 },
            elements: 1,
            extent: Extent::Fixed,
            contents: Some(bytes),
            indirect: false,
            working: false,
        }
    }

    /// A fixed table of `kind` and `layout` holding `bytes`.
    pub fn table(name: impl Into<String>, kind: BufferKind, layout: DataLayout, bytes: Vec<u8>) -> Self {
        let elements = match layout {
            DataLayout::Array { stride } => bytes.len() as u64 / stride.max(1) as u64,
            DataLayout::Value { .. } => 1,
        };
        Self {
            name: name.into(),
            kind,
            layout,
            elements,
            extent: Extent::Fixed,
            contents: Some(bytes),
            indirect: false,
            working: false,
        }
    }

    /// Bytes of one element.
    pub fn element_bytes(&self) -> u64 {
        match self.layout {
            DataLayout::Array { stride } => stride as u64,
            DataLayout::Value { size } => size as u64,
        }
    }

    /// The data's size in bytes.
    pub fn bytes(&self) -> u64 {
        self.element_bytes() * self.elements
    }

    pub fn shape(&self) -> BufferShape {
        BufferShape { kind: self.kind, layout: self.layout }
    }

    fn usage(&self) -> wgpu::BufferUsages {
        let copies = wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
        let binding = match self.kind {
            BufferKind::Uniform => wgpu::BufferUsages::UNIFORM,
            BufferKind::Storage => wgpu::BufferUsages::STORAGE,
        };
        let indirect = if self.indirect { wgpu::BufferUsages::INDIRECT } else { wgpu::BufferUsages::empty() };
        binding | copies | indirect
    }
}

/// The allocated buffers of a program, by name.
pub struct BufferTable {
    buffers: BTreeMap<String, (wgpu::Buffer, BufferShape)>,
}

impl BufferTable {
    /// Allocates every spec (names are unique: `StepProgram` checks them) and uploads its contents.
    pub fn allocate(device: &wgpu::Device, specs: &[BufferSpec]) -> Self {
        let buffers = specs
            .iter()
            .map(|spec| {
                // At least 16 bytes, so that an empty scene's arrays still bind.
                let size = spec.bytes().max(16).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
                let buffer = match &spec.contents {
                    Some(bytes) => {
                        let mut padded = bytes.clone();
                        padded.resize(size as usize, 0);
                        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                            label: Some(&spec.name),
                            contents: &padded,
                            usage: spec.usage(),
                        })
                    }
                    None => device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(&spec.name),
                        size,
                        usage: spec.usage(),
                        mapped_at_creation: false,
                    }),
                };
                (spec.name.clone(), (buffer, spec.shape()))
            })
            .collect();
        Self { buffers }
    }

    /// The buffer named `name`.
    pub fn get(&self, name: &str) -> Option<&wgpu::Buffer> {
        self.buffers.get(name).map(|(buffer, _)| buffer)
    }

    /// The buffer named `name`, which the program declares (a missing one is a bug).
    pub fn buffer(&self, name: &str) -> &wgpu::Buffer {
        self.get(name).unwrap_or_else(|| panic!("the program declares no buffer named `{name}`"))
    }

    /// The buffer named `name` with its shape, for binding by name.
    pub fn named(&self, name: &str) -> Option<NamedBuffer<'_>> {
        self.buffers.get(name).map(|(buffer, shape)| NamedBuffer { buffer, shape: *shape })
    }
}
