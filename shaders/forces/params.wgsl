// The non-pressure forces' constants (`ForceParams`, the `forces` uniform): both viscosities and
// the scene's force fields. Mirrors src/sim/params.rs `ForceParams`. Gravity is a core constant
// (params.gravity), since the statistics' potential energy needs it too.

const MAX_FORCE_FIELDS: u32 = 4u;
const FIELD_UNIFORM: u32 = 0u;
const FIELD_POINT: u32 = 1u;
const FIELD_DAMPING: u32 = 2u;

struct ForceField {
    // xyz: acceleration (uniform) or centre (point); w: strength (point) or rate (damping)
    vector: vec4<f32>,
    // xyz: region min (uniform, damping); w: radius (point)
    region_min: vec4<f32>,
    // xyz: region max (uniform, damping); w: 1 when the field has a region
    region_max: vec4<f32>,
    kind: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct ForceParams {
    // dynamic viscosity mu = nu rho0 of the Laplacian term, times the lattice calibration
    // (Scene::viscosity_calibration)
    dynamic_viscosity: f32,
    kinematic_viscosity: f32,
    artificial_alpha: f32,
    field_count: u32,
    fields: array<ForceField, 4>,
}

@group(0) @binding(auto) var<uniform> forces: ForceParams;
