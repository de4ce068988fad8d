//! The scene file: its raw TOML schema and the conversion into a validated [`Scene`].
//!
//! The raw structs mirror the file one to one (`deny_unknown_fields` everywhere, so a misspelt
//! key is an error rather than a silently ignored default). Keys whose presence depends on another
//! key (`solver.stiffness` vs `solver.sound_speed`, a block's `radius` vs `min`/`max`, ...) are all
//! optional here and checked by hand, so the error can say which choice wants which key.
//! Every number is range-checked with a message that names its key and the allowed range.

use super::model::*;
use crate::boundary::solids::{Body, Keyframe, Kinematics, MeshFrame, Motion, MAX_KEYFRAMES};
use crate::flow::{face_region, FACES, MAX_DRAINS, MAX_EMITTERS, MAX_LAYER_POINTS};
use crate::kernel::KernelKind;
use crate::show::{number, rounded};
use glam::DVec3;
use serde::Deserialize;
use std::fmt;
use std::path::Path;

/// Most particles a scene may spawn, whatever the adapter (its memory is checked elsewhere): a
/// fixed ceiling that also keeps counting and spawning a mistyped spacing from running away.
pub const MAX_PARTICLES: usize = 1 << 28;
/// Most cells of a dense grid: its cell-start table is allocated for the whole domain box.
pub const MAX_DENSE_CELLS: usize = 1 << 24;
/// Most `[[forces.fields]]` entries: the GPU uniform block has room for this many.
pub const MAX_FORCE_FIELDS: usize = 4;
pub use crate::boundary::solids::MAX_SOLIDS;
/// Most `[[probes]]`: each is a column of every `--probes` row.
pub const MAX_PROBES: usize = 256;
/// Longest name of a solid or probe (it heads CSV columns).
const MAX_NAME_LENGTH: usize = 32;

/// A scene file that could not be read, parsed or validated.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file (or origin name) the scene came from.
    pub file: String,
    /// Dotted path of the offending key, e.g. `solver.sound_speed` or `fluid.blocks[1].radius`.
    pub key: Option<String>,
    pub message: String,
}

impl SceneError {
    pub(crate) fn new(file: &str, key: Option<&str>, message: impl Into<String>) -> Self {
        Self { file: file.to_owned(), key: key.map(str::to_owned), message: message.into() }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.key {
            Some(key) => write!(f, "{}: {}: {}", self.file, key, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for SceneError {}

impl Scene {
    /// Reads and validates the scene file at `path`; errors name the path as given.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = read_text_file(path, "scene")?;
        Scene::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates a scene from TOML text; `origin` is the file name used in errors and
    /// (its stem) the default `name`.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        let raw: RawScene = toml::from_str(text).map_err(|e| toml_error(origin, text, &e))?;
        let scene = Checker { file: origin }.scene(raw, origin)?;
        scene.check_spawn(origin)?;
        Ok(scene)
    }
}

/// Largest scene or script file read (bytes): a scene is a few kilobytes, so anything near this
/// is not one, and the limit keeps `/dev/zero` or a mistyped path to a video from being slurped.
pub const MAX_TEXT_FILE_BYTES: u64 = 1 << 20;

/// The text of a small TOML file (`what` is "scene" or "stir script" in messages): a regular file
/// of at most [`MAX_TEXT_FILE_BYTES`], valid UTF-8. Devices, pipes and directories are refused
/// before reading, and the read itself stops at the limit, whatever the file system reported.
pub(crate) fn read_text_file(path: &Path, what: &str) -> Result<String, SceneError> {
    use std::io::Read;
    let file = path.display().to_string();
    let fail = |message: String| SceneError::new(&file, None, message);
    let metadata = std::fs::metadata(path).map_err(|e| fail(format!("cannot read it: {e}")))?;
    if !metadata.is_file() {
        let kind = if metadata.is_dir() { "a directory" } else { "not a regular file (a device, pipe or socket)" };
        return Err(fail(format!("cannot read it as a {what} file: it is {kind}")));
    }
    let too_large = |size: u64| {
        fail(format!(
            "it is {size} bytes; a {what} file is at most {MAX_TEXT_FILE_BYTES} bytes (1 MiB): is this the right file?"
        ))
    };
    if metadata.len() > MAX_TEXT_FILE_BYTES {
        return Err(too_large(metadata.len()));
    }
    let mut bytes = Vec::new();
    let opened = std::fs::File::open(path).map_err(|e| fail(format!("cannot read it: {e}")))?;
    opened.take(MAX_TEXT_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(|e| fail(format!("cannot read it: {e}")))?;
    if bytes.len() as u64 > MAX_TEXT_FILE_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes)
        .map_err(|e| fail(format!("it is not a text file: invalid UTF-8 at byte {}", e.utf8_error().valid_up_to())))
}

// ---------------------------------------------------------------------------------------------
// Raw schema
// ---------------------------------------------------------------------------------------------

type Vec3 = [f64; 3];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: Option<String>,
    end_time: f64,
    domain: RawDomain,
    fluid: RawFluid,
    solver: RawSolver,
    viscosity: Option<RawViscosity>,
    forces: Option<RawForces>,
    time: Option<RawTime>,
    limits: Option<RawLimits>,
    #[serde(default)]
    solids: Vec<RawSolid>,
    #[serde(default)]
    probes: Vec<RawProbe>,
    flow: Option<RawFlow>,
}

/// `[flow]`: emitters, drains and the particles they may keep alive at once.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawFlow {
    capacity: Option<f64>,
    #[serde(default)]
    emitters: Vec<RawEmitter>,
    #[serde(default)]
    drains: Vec<RawDrain>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEmitter {
    position: Vec3,
    direction: Vec3,
    radius: f64,
    speed: Option<f64>,
    volume_rate: Option<f64>,
    start: Option<f64>,
    stop: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDrain {
    min: Option<Vec3>,
    max: Option<Vec3>,
    face: Option<String>,
    depth: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolid {
    shape: RawSolidShape,
    name: Option<String>,
    position: Vec3,
    size: Option<Vec3>,
    radius: Option<f64>,
    height: Option<f64>,
    rotation: Option<Vec3>,
    normal: Option<Vec3>,
    fluid: Option<RawFluidSide>,
    file: Option<String>,
    scale: Option<f64>,
    resolution: Option<u32>,
    motion: Option<RawMotion>,
    body: Option<RawBody>,
}

/// `[solids.body]`: a dynamic rigid body, moved by the fluid and gravity.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    density: Option<f64>,
    mass: Option<f64>,
    velocity: Option<Vec3>,
    angular_velocity: Option<Vec3>,
    friction: Option<f64>,
}

/// `[solids.motion]`: angles in degrees, as a solid's `rotation`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotion {
    velocity: Option<Vec3>,
    angular_velocity: Option<Vec3>,
    amplitude: Option<Vec3>,
    angle_amplitude: Option<f64>,
    period: Option<f64>,
    phase: Option<f64>,
    axis: Option<Vec3>,
    pivot: Option<Vec3>,
    #[serde(default)]
    keyframes: Vec<RawKeyframe>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawKeyframe {
    time: f64,
    offset: Option<Vec3>,
    angle: Option<f64>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum RawSolidShape {
    Box,
    Sphere,
    Cylinder,
    Capsule,
    Plane,
    Mesh,
}

impl RawSolidShape {
    fn name(self) -> &'static str {
        match self {
            RawSolidShape::Box => "box",
            RawSolidShape::Sphere => "sphere",
            RawSolidShape::Cylinder => "cylinder",
            RawSolidShape::Capsule => "capsule",
            RawSolidShape::Plane => "plane",
            RawSolidShape::Mesh => "mesh",
        }
    }
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum RawFluidSide {
    Outside,
    Inside,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProbe {
    name: Option<String>,
    position: Vec3,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDomain {
    min: Vec3,
    max: Vec3,
    grid: Option<RawGrid>,
    restitution: Option<f64>,
    friction: Option<f64>,
    #[serde(default)]
    periodic: Vec<RawAxis>,
    no_slip: Option<bool>,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum RawAxis {
    X,
    Y,
    Z,
}

impl RawAxis {
    fn name(self) -> &'static str {
        match self {
            RawAxis::X => "x",
            RawAxis::Y => "y",
            RawAxis::Z => "z",
        }
    }
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawGrid {
    Dense,
    Hash,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFluid {
    spacing: f64,
    rest_density: Option<f64>,
    jitter: Option<f64>,
    seed: Option<u64>,
    overlap: Option<RawOverlap>,
    // Optional in serde so that a scene without blocks gets our own "at least one" message.
    #[serde(default)]
    blocks: Vec<RawBlock>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBlock {
    shape: RawShape,
    min: Option<Vec3>,
    max: Option<Vec3>,
    center: Option<Vec3>,
    radius: Option<f64>,
    velocity: Option<Vec3>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawShape {
    Box,
    Sphere,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    method: RawMethod,
    stiffness: Option<f64>,
    sound_speed: Option<f64>,
    tolerance: Option<f64>,
    divergence_tolerance: Option<f64>,
    min_iterations: Option<u32>,
    max_iterations: Option<u32>,
    relaxation: Option<f64>,
    tensile_strength: Option<f64>,
    tensile_distance: Option<f64>,
    xsph: Option<f64>,
    vorticity_confinement: Option<f64>,
    clamp_negative_pressure: Option<bool>,
    kernel: Option<KernelKind>,
    support: Option<f64>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawMethod {
    Sesph,
    Wcsph,
    Dfsph,
    Pbf,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawViscosity {
    kinematic: Option<f64>,
    artificial: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawForces {
    gravity: Option<Vec3>,
    #[serde(default)]
    fields: Vec<RawField>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawField {
    kind: RawFieldKind,
    acceleration: Option<Vec3>,
    region_min: Option<Vec3>,
    region_max: Option<Vec3>,
    center: Option<Vec3>,
    strength: Option<f64>,
    radius: Option<f64>,
    rate: Option<f64>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawFieldKind {
    Uniform,
    Point,
    Damping,
}

#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum RawOverlap {
    Error,
    Merge,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    max_density_error: Option<f64>,
    max_mach: Option<f64>,
    velocity_cap: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawTime {
    mode: Option<RawMode>,
    dt: Option<f64>,
    cfl: Option<f64>,
    dt_min: Option<f64>,
    dt_max: Option<f64>,
    frame_interval: Option<f64>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RawMode {
    Adaptive,
    Fixed,
}

// ---------------------------------------------------------------------------------------------
// TOML errors
// ---------------------------------------------------------------------------------------------

/// Keeps the toml crate's own text (it shows the line and what was expected) and adds the dotted
/// key path, found by locating the error's byte offset in a spanned parse of the same text.
pub(crate) fn toml_error(file: &str, text: &str, error: &toml::de::Error) -> SceneError {
    let message = error.to_string().trim_end().to_owned();
    let key = match missing_field(error.message()) {
        // A missing field is reported on the span of its enclosing table.
        Some(field) => Some(match error.span().and_then(|span| table_with_span(text, span)) {
            Some(table) if !table.is_empty() => format!("{table}.{field}"),
            _ => field.to_owned(),
        }),
        None => error.span().and_then(|span| key_at(text, span.start)),
    };
    SceneError { file: file.to_owned(), key, message }
}

fn missing_field(message: &str) -> Option<&str> {
    message.strip_prefix("missing field `")?.split('`').next()
}

/// Dotted path of the innermost key whose name or value covers byte offset `pos`.
fn key_at(text: &str, pos: usize) -> Option<String> {
    let nodes = document_nodes(text)?;
    let covers = |span: &Span| span.contains(&pos);
    let hit = nodes.into_iter().find(|n| n.key.as_ref().is_some_and(covers) || covers(&n.value))?;
    (!hit.path.is_empty()).then_some(hit.path)
}

/// Dotted path of the table (or array-of-tables item) spanning exactly `span`; "" for the root.
fn table_with_span(text: &str, span: Span) -> Option<String> {
    let nodes = document_nodes(text)?;
    nodes.into_iter().find(|n| n.is_table && n.value == span).map(|n| n.path)
}

type Span = std::ops::Range<usize>;

/// A key (or an item of an array of tables) of the parsed document, with its byte spans.
struct Node {
    path: String,
    key: Option<Span>,
    value: Span,
    is_table: bool,
}

/// Every node of `text`, children before their parent, so the first match is the innermost one.
/// A table opened by a `[header]` spans only the header, not its body, hence the full walk
/// rather than a descent by span. The root comes last, with path "".
fn document_nodes(text: &str) -> Option<Vec<Node>> {
    let root = toml::de::DeTable::parse(text).ok()?;
    let mut nodes = Vec::new();
    collect_nodes(root.get_ref(), "", &mut nodes);
    nodes.push(Node { path: String::new(), key: None, value: root.span(), is_table: true });
    Some(nodes)
}

fn collect_nodes(table: &toml::de::DeTable<'_>, prefix: &str, out: &mut Vec<Node>) {
    use toml::de::DeValue;
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() { key.get_ref().to_string() } else { format!("{prefix}.{}", key.get_ref()) };
        match value.get_ref() {
            DeValue::Table(inner) => collect_nodes(inner, &path, out),
            DeValue::Array(items) => {
                // Only arrays of tables get indexed paths: `domain.min` is clearer than `domain.min[2]`.
                for (i, item) in items.iter().enumerate() {
                    if let DeValue::Table(inner) = item.get_ref() {
                        let indexed = format!("{path}[{i}]");
                        collect_nodes(inner, &indexed, out);
                        out.push(Node { path: indexed, key: None, value: item.span(), is_table: true });
                    }
                }
            }
            _ => {}
        }
        let is_table = matches!(value.get_ref(), DeValue::Table(_));
        out.push(Node { path, key: Some(key.span()), value: value.span(), is_table });
    }
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

/// An allowed range of a number, able to test a value and to describe itself in a message.
#[derive(Clone, Copy)]
enum Range {
    /// Any finite value.
    Finite,
    /// (0, ∞)
    Positive,
    /// [lo, hi]
    Closed(f64, f64),
    /// [lo, hi)
    UpToBelow(f64, f64),
    /// (lo, hi]
    AboveUpTo(f64, f64),
    /// |value| ≤ limit
    Magnitude(f64),
}

impl Range {
    fn contains(self, v: f64) -> bool {
        match self {
            Range::Finite => v.is_finite(),
            Range::Positive => v > 0.0 && v.is_finite(),
            Range::Closed(lo, hi) => lo <= v && v <= hi,
            Range::UpToBelow(lo, hi) => lo <= v && v < hi,
            Range::AboveUpTo(lo, hi) => lo < v && v <= hi,
            Range::Magnitude(limit) => v.abs() <= limit,
        }
    }

    fn describe(self) -> String {
        match self {
            Range::Finite => "must be a finite number".into(),
            Range::Positive => "must be > 0".into(),
            Range::Closed(lo, hi) => format!("must be in [{}, {}]", number(lo), number(hi)),
            Range::UpToBelow(lo, hi) => format!("must be in [{}, {})", number(lo), number(hi)),
            Range::AboveUpTo(lo, hi) => format!("must be in ({}, {}]", number(lo), number(hi)),
            Range::Magnitude(limit) => format!("must be between -{} and {}", number(limit), number(limit)),
        }
    }
}

/// Bound on every acceleration component (m/s²): keeps dt from collapsing and f32 sane.
const MAX_ACCELERATION: f64 = 1e4;
/// Bound on every initial velocity component (m/s): ten kilometres a second is no liquid flow.
const MAX_SPEED: f64 = 1e4;
/// Rest densities from a light gas to beyond the densest metal (kg/m³). Far outside, ρ² in the
/// pressure force leaves f32's range (a rest density of 1e30 overflowed it on the first step).
/// Most iterations a solve may run per step: every one is recorded into the step (skipped on the
/// GPU once converged), so the bound keeps a step's command stream finite.
pub const MAX_SOLVER_ITERATIONS: u32 = 1000;
const REST_DENSITY_RANGE: Range = Range::Closed(0.1, 1e5);
/// Shortest frame (statistics row, rendered frame): the step's f32 clock lands on a frame's time
/// within 1e-7 s, which is then at most 1 % of the frame.
pub const MIN_FRAME_INTERVAL: f64 = 1e-5;
/// How far from the domain a force field may reach, in domain diagonals: beyond it a field is no
/// part of the scene, and its f32 distances would overflow.
const MAX_FIELD_REACH: f64 = 1e4;
/// Most spacings the domain may span on an axis: its f32 positions (relative to the domain's
/// lower corner) then resolve a thousandth of the spacing, 2^24 / 1000 of them.
pub const MAX_SPACINGS_PER_AXIS: f64 = 16_777.0;
/// Fastest drag of a damping field (1/s): explicit steps stay stable while dt < 2 / rate.
const MAX_DAMPING_RATE: f64 = 1e3;

/// A point as `(x, y, z)`.
fn point(p: DVec3) -> String {
    format!("({}, {}, {})", number(p.x), number(p.y), number(p.z))
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}

/// Builds the validated scene section by section; `file` goes into every error.
struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn error(&self, key: &str, message: impl Into<String>) -> SceneError {
        SceneError::new(self.file, Some(key), message)
    }

    /// `value` if it is finite and inside `range`; the message names the key, value and range.
    fn number(&self, key: &str, value: f64, range: Range, unit: &str) -> Result<f64, SceneError> {
        let rule = format!("{}{}", range.describe(), unit_suffix(unit));
        if !value.is_finite() {
            let rule = match range {
                Range::Finite => unit_suffix(unit),
                _ => format!(": {rule}"),
            };
            Err(self.error(key, format!("{key} = {} is not a finite number{rule}", number(value))))
        } else if !range.contains(value) {
            Err(self.error(key, format!("{key} = {} is out of range: {rule}", number(value))))
        } else {
            Ok(value)
        }
    }

    fn optional(
        &self,
        key: &str,
        value: Option<f64>,
        default: f64,
        range: Range,
        unit: &str,
    ) -> Result<f64, SceneError> {
        value.map_or(Ok(default), |v| self.number(key, v, range, unit))
    }

    /// A 3-vector whose every component is finite and inside `range` (the TOML key is reported;
    /// the message says which component).
    /// The unit vector along `value`, which must be finite and non-zero; `what` says what the
    /// direction is for (`": the jet leaves along it"`), or is empty.
    fn direction(&self, key: &str, value: Vec3, what: &str) -> Result<DVec3, SceneError> {
        let vector = self.vec3(key, value, Range::Finite, "")?;
        if vector.length() < 1e-9 || !vector.length().is_finite() {
            return Err(self.error(key, format!("{key} must be a non-zero vector{what}")));
        }
        Ok(vector.normalize())
    }

    fn vec3(&self, key: &str, value: Vec3, range: Range, unit: &str) -> Result<DVec3, SceneError> {
        for (axis, &component) in ["x", "y", "z"].iter().zip(&value) {
            let label = format!("{key}.{axis}");
            self.number(&label, component, range, unit).map_err(|e| SceneError { key: Some(key.to_owned()), ..e })?;
        }
        Ok(DVec3::from_array(value))
    }

    /// The value of a key that `reason` (e.g. `shape = "box"`) requires.
    fn require<T>(&self, key: &str, value: Option<T>, reason: &str) -> Result<T, SceneError> {
        value.ok_or_else(|| self.error(key, format!("{key} is required for {reason}")))
    }

    /// Refuses a key that does not apply under `reason`, saying where it does apply.
    fn forbid<T>(&self, key: &str, value: &Option<T>, reason: &str, applies_to: &str) -> Result<(), SceneError> {
        match value {
            Some(_) => {
                Err(self.error(key, format!("{key} is not allowed for {reason}; it only applies to {applies_to}")))
            }
            None => Ok(()),
        }
    }

    /// An axis-aligned box: finite corners with `max > min` on every axis.
    fn ordered_box(
        &self,
        min_key: &str,
        max_key: &str,
        min: Vec3,
        max: Vec3,
        unit: &str,
    ) -> Result<(DVec3, DVec3), SceneError> {
        let lo = self.vec3(min_key, min, Range::Finite, unit)?;
        let hi = self.vec3(max_key, max, Range::Finite, unit)?;
        for (axis, (l, h)) in ["x", "y", "z"].iter().zip(min.iter().zip(&max)) {
            if h <= l {
                return Err(self.error(
                    max_key,
                    format!(
                        "{max_key}.{axis} = {} is out of range: must be > {min_key}.{axis} = {}",
                        number(*h),
                        number(*l)
                    ),
                ));
            }
        }
        Ok((lo, hi))
    }

    fn scene(&self, raw: RawScene, origin: &str) -> Result<Scene, SceneError> {
        let raw_flow = raw.flow.unwrap_or_default();
        let fluid = self.fluid(&raw.fluid, !raw_flow.emitters.is_empty())?;
        let max_mach_given = raw.limits.as_ref().is_some_and(|l| l.max_mach.is_some());
        let scene = Scene {
            name: raw.name.unwrap_or_else(|| default_name(origin)),
            end_time: self.number("end_time", raw.end_time, Range::AboveUpTo(0.0, 1e6), "s")?,
            domain: self.domain(&raw.domain)?,
            solver: self.solver(&raw.solver, fluid.spacing)?,
            fluid,
            viscosity: self.viscosity(&raw.viscosity.unwrap_or_default())?,
            forces: self.forces(&raw.forces.unwrap_or_default())?,
            time: self.time(&raw.time.unwrap_or_default())?,
            limits: self.limits(&raw.limits.unwrap_or_default())?,
            // A mesh's distance grid reaches twice the file's kernel support past it (respacing
            // by up to 2x keeps every particle a mesh acts on inside its grid).
            solids: self.solids(&raw.solids, 2.0 * raw.solver.support.unwrap_or(2.0) * raw.fluid.spacing)?,
            probes: self.probes(&raw.probes)?,
            flow: Flow::default(),
            origin: DVec3::ZERO,
        };
        let scene = Scene { flow: self.flow(&raw_flow, &scene)?, ..scene };
        self.sound_speed_keys(&scene, max_mach_given)?;
        self.blocks_inside_domain(&scene)?;
        self.solids_reach_the_domain(&scene)?;
        self.probes_inside_domain(&scene)?;
        self.coordinates_resolvable_in_f64(&scene)?;
        self.fields_reach_the_domain(&scene)?;
        self.steps_and_frames(&scene)?;
        Ok(scene.relative_to_domain())
    }

    /// The keys that scale with a sound speed, refused for a solver without one (DFSPH, PBF).
    fn sound_speed_keys(&self, scene: &Scene, max_mach_given: bool) -> Result<(), SceneError> {
        if scene.solver.method.has_sound_speed() {
            return Ok(());
        }
        let reason = format!("method = \"{}\", which has no sound speed", scene.solver.method.name());
        if scene.viscosity.artificial > 0.0 {
            return Err(self.error(
                "viscosity.artificial",
                format!(
                    "viscosity.artificial = {} is not allowed for solver.{reason} (Monaghan's term scales \
                     with c0): use viscosity.kinematic, or 0",
                    number(scene.viscosity.artificial)
                ),
            ));
        }
        if max_mach_given {
            return Err(self.error(
                "limits.max_mach",
                format!(
                    "limits.max_mach is not allowed for solver.{reason}; it only applies to \"sesph\" and \"wcsph\""
                ),
            ));
        }
        Ok(())
    }

    /// The checks that depend on the spacing, run again on a respaced scene: positions that f32
    /// resolves, a first step no shorter than dt_min (or a fixed dt within the CFL bound), frames
    /// that hold a step, and no-slip walls with a viscosity to act through.
    fn steps_and_frames(&self, scene: &Scene) -> Result<(), SceneError> {
        self.resolvable_in_f32(scene)?;
        self.no_slip_has_viscosity(scene)?;
        self.fixed_dt_within_cfl(scene)?;
        self.adaptive_dt_above_dt_min(scene)?;
        self.frames_hold_a_step(scene)
    }

    /// The file's own f64 coordinates must resolve a thousandth of the spacing where it puts the
    /// domain, or the lattice of a block would already be wrong when read (1e15 + 0.03 is not
    /// 0.03 away from 1e15).
    fn coordinates_resolvable_in_f64(&self, scene: &Scene) -> Result<(), SceneError> {
        let spacing = scene.fluid.spacing;
        let bound = spacing * 1e-3 / f64::EPSILON;
        let farthest = scene.domain.min.abs().max(scene.domain.max.abs()).max_element();
        if farthest > bound {
            return Err(self.error(
                "domain.min",
                format!(
                    "the domain lies {} m from the file's zero, where f64 coordinates no longer resolve \
                     1/1000 of fluid.spacing = {} m: keep its coordinates within {} m (fluid.spacing x \
                     2^52 / 1000), e.g. by moving the scene's zero to the domain",
                    rounded(farthest, 4),
                    number(spacing),
                    rounded(bound, 3)
                ),
            ));
        }
        Ok(())
    }

    /// A force field that acts on no part of the domain would be accepted and ignored; one far
    /// beyond it ([`MAX_FIELD_REACH`] diagonals) would overflow f32 distances. Both are refused.
    fn fields_reach_the_domain(&self, scene: &Scene) -> Result<(), SceneError> {
        let (dmin, dmax) = (scene.domain.min, scene.domain.max);
        let reach = MAX_FIELD_REACH * (dmax - dmin).length();
        for (i, field) in scene.forces.fields.iter().enumerate() {
            let key = |name: &str| format!("forces.fields[{i}].{name}");
            let outside = |min: DVec3, max: DVec3| (min.max(dmin) - max.min(dmax)).max_element() > 0.0;
            match *field {
                ForceField::Uniform { region: Some((min, max)), .. }
                | ForceField::Damping { region: Some((min, max)), .. }
                    if outside(min, max) =>
                {
                    return Err(self.error(
                        &key("region_min"),
                        "the region lies entirely outside the domain, so the field would act on no particle: \
                         move it into the domain or remove the field",
                    ));
                }
                ForceField::Point { center, radius, .. } => {
                    let gap = center.clamp(dmin, dmax).distance(center);
                    if gap > reach || radius > reach {
                        return Err(self.error(
                            &key(if gap > reach { "center" } else { "radius" }),
                            format!(
                                "a point field must lie within {MAX_FIELD_REACH} domain diagonals ({} m) of the \
                                 domain, in its centre and its radius",
                                rounded(reach, 4)
                            ),
                        ));
                    }
                    if gap >= radius {
                        return Err(self.error(
                            &key("radius"),
                            format!(
                                "the field's radius {} m does not reach the domain ({} m from its centre), so \
                                 it would act on no particle",
                                number(radius),
                                rounded(gap, 4)
                            ),
                        ));
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    fn domain(&self, raw: &RawDomain) -> Result<Domain, SceneError> {
        let (min, max) = self.ordered_box("domain.min", "domain.max", raw.min, raw.max, "m")?;
        for (i, axis) in raw.periodic.iter().enumerate() {
            if raw.periodic[..i].contains(axis) {
                return Err(self.error(
                    "domain.periodic",
                    format!("domain.periodic names the {} axis twice: list each axis at most once", axis.name()),
                ));
            }
        }
        Ok(Domain {
            min,
            max,
            grid: match raw.grid.unwrap_or(RawGrid::Dense) {
                RawGrid::Dense => GridKind::Dense,
                RawGrid::Hash => GridKind::Hash,
            },
            restitution: self.optional("domain.restitution", raw.restitution, 0.0, Range::Closed(0.0, 1.0), "")?,
            friction: self.optional("domain.friction", raw.friction, 0.0, Range::Closed(0.0, 1.0), "")?,
            periodic: [RawAxis::X, RawAxis::Y, RawAxis::Z].map(|axis| raw.periodic.contains(&axis)),
            no_slip: raw.no_slip.unwrap_or(false),
        })
    }

    fn fluid(&self, raw: &RawFluid, emitted: bool) -> Result<Fluid, SceneError> {
        let spacing = self.number("fluid.spacing", raw.spacing, Range::Positive, "metres")?;
        let rest_density =
            self.optional("fluid.rest_density", raw.rest_density, 1000.0, REST_DENSITY_RANGE, "kg/m^3")?;
        let jitter =
            self.optional("fluid.jitter", raw.jitter, 0.0, Range::UpToBelow(0.0, 0.5), "fraction of fluid.spacing")?;
        if raw.blocks.is_empty() && !emitted {
            return Err(self.error(
                "fluid.blocks",
                "at least one [[fluid.blocks]] table is required (a scene may start empty only with \
                 [[flow.emitters]] to fill it)",
            ));
        }
        let blocks: Vec<FluidBlock> =
            raw.blocks.iter().enumerate().map(|(i, b)| self.block(i, b)).collect::<Result<_, _>>()?;
        if raw.overlap.unwrap_or(RawOverlap::Error) == RawOverlap::Error {
            self.blocks_disjoint(&blocks, spacing)?;
        }
        Ok(Fluid { spacing, rest_density, jitter, seed: raw.seed.unwrap_or(1), blocks })
    }

    /// Fluid spawned inside fluid would start at twice the rest density and explode on the first
    /// step: overlapping blocks are an error unless `fluid.overlap = "merge"` asks for the fix
    /// (a later block keeps only its points outside the earlier ones).
    fn blocks_disjoint(&self, blocks: &[FluidBlock], spacing: f64) -> Result<(), SceneError> {
        for (b, block) in blocks.iter().enumerate() {
            if let Some(a) = blocks[..b].iter().position(|earlier| earlier.shape.overlaps(&block.shape, 0.25 * spacing))
            {
                return Err(self.error(
                    &format!("fluid.blocks[{b}]"),
                    format!(
                        "overlaps fluid.blocks[{a}] (by more than a quarter of fluid.spacing): blocks must be \
                         disjoint, or set fluid.overlap = \"merge\" to keep only the part of each block \
                         outside the earlier ones"
                    ),
                ));
            }
        }
        Ok(())
    }

    fn block(&self, index: usize, raw: &RawBlock) -> Result<FluidBlock, SceneError> {
        let key = |name: &str| format!("fluid.blocks[{index}].{name}");
        let shape = match raw.shape {
            RawShape::Box => {
                let reason = "shape = \"box\"";
                self.forbid(&key("center"), &raw.center, reason, "shape = \"sphere\"")?;
                self.forbid(&key("radius"), &raw.radius, reason, "shape = \"sphere\"")?;
                let min = self.require(&key("min"), raw.min, reason)?;
                let max = self.require(&key("max"), raw.max, reason)?;
                let (min, max) = self.ordered_box(&key("min"), &key("max"), min, max, "m")?;
                Shape::Box { min, max }
            }
            RawShape::Sphere => {
                let reason = "shape = \"sphere\"";
                self.forbid(&key("min"), &raw.min, reason, "shape = \"box\"")?;
                self.forbid(&key("max"), &raw.max, reason, "shape = \"box\"")?;
                let center = self.require(&key("center"), raw.center, reason)?;
                let radius = self.require(&key("radius"), raw.radius, reason)?;
                Shape::Sphere {
                    center: self.vec3(&key("center"), center, Range::Finite, "m")?,
                    radius: self.number(&key("radius"), radius, Range::Positive, "m")?,
                }
            }
        };
        let velocity = match raw.velocity {
            Some(v) => self.vec3(&key("velocity"), v, Range::Magnitude(MAX_SPEED), "m/s")?,
            None => DVec3::ZERO,
        };
        Ok(FluidBlock { shape, velocity })
    }

    fn solver(&self, raw: &RawSolver, spacing: f64) -> Result<Solver, SceneError> {
        self.method_keys(raw)?;
        let method = match raw.method {
            RawMethod::Sesph => {
                let reason = "method = \"sesph\" (p = k (rho - rho0); k > 0 in m^2/s^2)";
                self.forbid("solver.sound_speed", &raw.sound_speed, "method = \"sesph\"", "method = \"wcsph\"")?;
                let k = self.require("solver.stiffness", raw.stiffness, reason)?;
                SolverMethod::Sesph { stiffness: self.number("solver.stiffness", k, Range::Positive, "m^2/s^2")? }
            }
            RawMethod::Wcsph => {
                let reason = "method = \"wcsph\" (Tait equation; sound speed c0 > 0 in m/s)";
                self.forbid("solver.stiffness", &raw.stiffness, "method = \"wcsph\"", "method = \"sesph\"")?;
                let c0 = self.require("solver.sound_speed", raw.sound_speed, reason)?;
                SolverMethod::Wcsph { sound_speed: self.number("solver.sound_speed", c0, Range::Positive, "m/s")? }
            }
            RawMethod::Dfsph => SolverMethod::Dfsph(self.iterative_solve(raw)?),
            RawMethod::Pbf => SolverMethod::Pbf(self.position_based(raw)?),
        };
        Ok(Solver {
            method,
            clamp_negative_pressure: raw.clamp_negative_pressure.unwrap_or(true),
            kernel: raw.kernel.unwrap_or(KernelKind::Muller),
            support: self.support(raw.support.unwrap_or(2.0), spacing)?,
        })
    }

    /// The keys of one method refused under the others, naming the method they belong to.
    fn method_keys(&self, raw: &RawSolver) -> Result<(), SceneError> {
        let method = match raw.method {
            RawMethod::Sesph => "method = \"sesph\"",
            RawMethod::Wcsph => "method = \"wcsph\"",
            RawMethod::Dfsph => "method = \"dfsph\"",
            RawMethod::Pbf => "method = \"pbf\"",
        };
        let iterative = matches!(raw.method, RawMethod::Dfsph | RawMethod::Pbf);
        if !iterative {
            let owners = "method = \"dfsph\" or \"pbf\"";
            self.forbid("solver.tolerance", &raw.tolerance, method, owners)?;
            self.forbid("solver.min_iterations", &raw.min_iterations, method, owners)?;
            self.forbid("solver.max_iterations", &raw.max_iterations, method, owners)?;
            self.forbid("solver.relaxation", &raw.relaxation, method, owners)?;
        }
        if !matches!(raw.method, RawMethod::Dfsph) {
            self.forbid("solver.divergence_tolerance", &raw.divergence_tolerance, method, "method = \"dfsph\"")?;
        }
        if !matches!(raw.method, RawMethod::Pbf) {
            self.forbid("solver.tensile_strength", &raw.tensile_strength, method, "method = \"pbf\"")?;
            self.forbid("solver.tensile_distance", &raw.tensile_distance, method, "method = \"pbf\"")?;
            self.forbid("solver.xsph", &raw.xsph, method, "method = \"pbf\"")?;
            self.forbid("solver.vorticity_confinement", &raw.vorticity_confinement, method, "method = \"pbf\"")?;
        }
        if iterative {
            let reason = format!("{method} (incompressible: no equation of state)");
            self.forbid("solver.stiffness", &raw.stiffness, &reason, "method = \"sesph\"")?;
            self.forbid("solver.sound_speed", &raw.sound_speed, &reason, "method = \"wcsph\"")?;
        }
        Ok(())
    }

    /// PBF's keys: its tolerance and iteration limits (equal limits: a fixed count), the
    /// constraint's softening, the tensile-instability term, the XSPH smoothing and the vorticity
    /// confinement.
    fn position_based(&self, raw: &RawSolver) -> Result<PositionBased, SceneError> {
        let defaults = PositionBased::default();
        let (min_iterations, max_iterations) =
            self.iteration_limits(raw, defaults.min_iterations, defaults.max_iterations)?;
        Ok(PositionBased {
            tolerance: self.tolerance(
                "solver.tolerance",
                raw.tolerance,
                defaults.tolerance,
                "mean max(rho/rho0 - 1, 0)",
            )?,
            min_iterations,
            max_iterations,
            relaxation: self.optional(
                "solver.relaxation",
                raw.relaxation,
                defaults.relaxation,
                Range::Closed(0.0, 10.0),
                "epsilon, a share of a rest particle's sum of squared constraint gradients",
            )?,
            tensile_strength: self.optional(
                "solver.tensile_strength",
                raw.tensile_strength,
                defaults.tensile_strength,
                Range::Closed(0.0, 1.0),
                "k of s_corr",
            )?,
            tensile_distance: self.optional(
                "solver.tensile_distance",
                raw.tensile_distance,
                defaults.tensile_distance,
                Range::AboveUpTo(0.0, 0.9),
                "delta q / h of s_corr",
            )?,
            xsph: self.optional("solver.xsph", raw.xsph, defaults.xsph, Range::Closed(0.0, 1.0), "XSPH c")?,
            vorticity_confinement: self.optional(
                "solver.vorticity_confinement",
                raw.vorticity_confinement,
                defaults.vorticity_confinement,
                Range::Closed(0.0, 10.0),
                "m/s, epsilon in a = epsilon (N x omega)",
            )?,
        })
    }

    /// DFSPH's keys: its tolerances, iteration limits and relaxation.
    fn iterative_solve(&self, raw: &RawSolver) -> Result<IterativeSolve, SceneError> {
        let defaults = IterativeSolve::default();
        let (min_iterations, max_iterations) =
            self.iteration_limits(raw, defaults.min_iterations, defaults.max_iterations)?;
        Ok(IterativeSolve {
            tolerance: self.tolerance("solver.tolerance", raw.tolerance, defaults.tolerance, "mean rho/rho0 - 1")?,
            divergence_tolerance: self.tolerance(
                "solver.divergence_tolerance",
                raw.divergence_tolerance,
                defaults.divergence_tolerance,
                "mean drho/dt dt / rho0",
            )?,
            min_iterations,
            max_iterations,
            relaxation: self.optional(
                "solver.relaxation",
                raw.relaxation,
                defaults.relaxation,
                Range::AboveUpTo(0.0, 1.0),
                "Jacobi omega",
            )?,
        })
    }

    /// A solve's tolerance in `measure`, [1e-5, 0.05].
    fn tolerance(&self, key: &str, value: Option<f64>, default: f64, measure: &str) -> Result<f64, SceneError> {
        self.optional(key, value, default, Range::Closed(1e-5, 0.05), measure)
    }

    /// `solver.min_iterations` and `solver.max_iterations` (the maximum's default raised to the
    /// minimum given).
    fn iteration_limits(&self, raw: &RawSolver, min_default: u32, max_default: u32) -> Result<(u32, u32), SceneError> {
        let min = self.iterations("solver.min_iterations", raw.min_iterations, min_default, 1)?;
        let max = self.iterations("solver.max_iterations", raw.max_iterations, max_default.max(min), min)?;
        Ok((min, max))
    }

    /// An iteration count in [least, MAX_SOLVER_ITERATIONS].
    fn iterations(&self, key: &str, value: Option<u32>, default: u32, least: u32) -> Result<u32, SceneError> {
        let count = value.unwrap_or(default);
        if !(least..=MAX_SOLVER_ITERATIONS).contains(&count) {
            let floor = if least > 1 { " (at least solver.min_iterations)" } else { "" };
            return Err(self.error(
                key,
                format!("{key} = {count} is out of range: must be in [{least}, {MAX_SOLVER_ITERATIONS}]{floor}"),
            ));
        }
        Ok(count)
    }

    /// `support` = h / spacing. At or below 1 a particle's lattice neighbours fall outside its
    /// kernel (every density would be the self term), so the message explains it through h.
    fn support(&self, support: f64, spacing: f64) -> Result<f64, SceneError> {
        const KEY: &str = "solver.support";
        let range = Range::AboveUpTo(1.0, 4.0);
        if support.is_finite() && support <= 1.0 {
            let h = support * spacing;
            return Err(self.error(
                KEY,
                format!(
                    "{KEY} = {support} is out of range: {} (h / spacing): the support radius \
                     h = support * spacing = {} m must be > fluid.spacing = {} m",
                    range.describe(),
                    number(h),
                    number(spacing)
                ),
            ));
        }
        self.number(KEY, support, range, "h / spacing")
    }

    fn viscosity(&self, raw: &RawViscosity) -> Result<Viscosity, SceneError> {
        Ok(Viscosity {
            kinematic: self.optional("viscosity.kinematic", raw.kinematic, 0.0, Range::Closed(0.0, 1.0), "m^2/s")?,
            artificial: self.optional("viscosity.artificial", raw.artificial, 0.0, Range::Closed(0.0, 10.0), "")?,
        })
    }

    fn forces(&self, raw: &RawForces) -> Result<Forces, SceneError> {
        let gravity = match raw.gravity {
            Some(g) => self.vec3("forces.gravity", g, Range::Magnitude(MAX_ACCELERATION), "m/s^2")?,
            None => DVec3::new(0.0, -9.81, 0.0),
        };
        if raw.fields.len() > MAX_FORCE_FIELDS {
            return Err(self.error(
                "forces.fields",
                format!("{} [[forces.fields]] given: at most {MAX_FORCE_FIELDS} are allowed", raw.fields.len()),
            ));
        }
        let fields = raw.fields.iter().enumerate().map(|(i, f)| self.field(i, f)).collect::<Result<_, _>>()?;
        Ok(Forces { gravity, fields })
    }

    fn field(&self, index: usize, raw: &RawField) -> Result<ForceField, SceneError> {
        let key = |name: &str| format!("forces.fields[{index}].{name}");
        let region = || match (raw.region_min, raw.region_max) {
            (None, None) => Ok(None),
            (Some(min), Some(max)) => {
                Ok(Some(self.ordered_box(&key("region_min"), &key("region_max"), min, max, "m")?))
            }
            (Some(_), None) => Err(self.error(&key("region_max"), both_or_neither(&key("region_max")))),
            (None, Some(_)) => Err(self.error(&key("region_min"), both_or_neither(&key("region_min")))),
        };
        match raw.kind {
            RawFieldKind::Uniform => {
                let reason = "kind = \"uniform\"";
                self.forbid(&key("center"), &raw.center, reason, "kind = \"point\"")?;
                self.forbid(&key("strength"), &raw.strength, reason, "kind = \"point\"")?;
                self.forbid(&key("radius"), &raw.radius, reason, "kind = \"point\"")?;
                self.forbid(&key("rate"), &raw.rate, reason, "kind = \"damping\"")?;
                let acceleration = self.require(&key("acceleration"), raw.acceleration, reason)?;
                let acceleration =
                    self.vec3(&key("acceleration"), acceleration, Range::Magnitude(MAX_ACCELERATION), "m/s^2")?;
                Ok(ForceField::Uniform { acceleration, region: region()? })
            }
            RawFieldKind::Damping => {
                let reason = "kind = \"damping\"";
                self.forbid(&key("acceleration"), &raw.acceleration, reason, "kind = \"uniform\"")?;
                self.forbid(&key("center"), &raw.center, reason, "kind = \"point\"")?;
                self.forbid(&key("strength"), &raw.strength, reason, "kind = \"point\"")?;
                self.forbid(&key("radius"), &raw.radius, reason, "kind = \"point\"")?;
                let rate = self.require(&key("rate"), raw.rate, reason)?;
                let rate = self.number(&key("rate"), rate, Range::AboveUpTo(0.0, MAX_DAMPING_RATE), "1/s")?;
                Ok(ForceField::Damping { rate, region: region()? })
            }
            RawFieldKind::Point => {
                let reason = "kind = \"point\"";
                self.forbid(&key("rate"), &raw.rate, reason, "kind = \"damping\"")?;
                self.forbid(&key("acceleration"), &raw.acceleration, reason, "kind = \"uniform\"")?;
                let regions = "kind = \"uniform\" or \"damping\"";
                self.forbid(&key("region_min"), &raw.region_min, reason, regions)?;
                self.forbid(&key("region_max"), &raw.region_max, reason, regions)?;
                let center = self.require(&key("center"), raw.center, reason)?;
                let strength = self.require(&key("strength"), raw.strength, reason)?;
                let radius = self.require(&key("radius"), raw.radius, reason)?;
                Ok(ForceField::Point {
                    center: self.vec3(&key("center"), center, Range::Finite, "m")?,
                    strength: self.number(&key("strength"), strength, Range::Magnitude(MAX_ACCELERATION), "m/s^2")?,
                    radius: self.number(&key("radius"), radius, Range::Positive, "m")?,
                })
            }
        }
    }

    /// A name for CSV columns: letters, digits, `_` and `-`, unique among `taken`.
    fn name(&self, key: &str, name: &str, taken: &[String]) -> Result<String, SceneError> {
        let allowed = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
        if name.is_empty() || name.len() > MAX_NAME_LENGTH || !name.chars().all(allowed) {
            return Err(self.error(
                key,
                format!(
                    "{key} = {name:?} is not a usable name: 1 to {MAX_NAME_LENGTH} letters, digits, `_` or `-`                      (it heads the --probes columns)"
                ),
            ));
        }
        if taken.iter().any(|t| t == name) {
            return Err(self.error(key, format!("{key} = {name:?} is already the name of another entry")));
        }
        Ok(name.to_owned())
    }

    fn solids(&self, raw: &[RawSolid], reach: f64) -> Result<Vec<Solid>, SceneError> {
        if raw.len() > MAX_SOLIDS {
            return Err(
                self.error("solids", format!("{} [[solids]] given: at most {MAX_SOLIDS} are allowed", raw.len()))
            );
        }
        let mut solids: Vec<Solid> = Vec::new();
        for (i, r) in raw.iter().enumerate() {
            let names: Vec<String> = solids.iter().map(|s| s.name.clone()).collect();
            let solid = self.solid(i, r, &names, reach)?;
            solids.push(solid);
        }
        let keyframes: usize = solids.iter().map(|s| s.motion.keyframes.len()).sum();
        if keyframes > MAX_KEYFRAMES {
            return Err(self.error(
                "solids",
                format!("the solids' scripts have {keyframes} keyframes together: at most {MAX_KEYFRAMES} are allowed"),
            ));
        }
        Ok(solids)
    }

    fn solid(&self, index: usize, raw: &RawSolid, taken: &[String], reach: f64) -> Result<Solid, SceneError> {
        let key = |name: &str| format!("solids[{index}].{name}");
        let shape_name = raw.shape.name();
        let reason = format!("shape = \"{shape_name}\"");
        let name = match &raw.name {
            Some(name) => self.name(&key("name"), name, taken)?,
            None => self.name(&key("name"), &format!("{shape_name}{index}"), taken)?,
        };
        let position = self.vec3(&key("position"), raw.position, Range::Finite, "m")?;
        if raw.shape != RawSolidShape::Mesh {
            self.forbid(&key("file"), &raw.file, &reason, "shape = \"mesh\"")?;
            self.forbid(&key("scale"), &raw.scale, &reason, "shape = \"mesh\"")?;
            self.forbid(&key("resolution"), &raw.resolution, &reason, "shape = \"mesh\"")?;
        }
        let positive = |field: &str, value: Option<f64>| -> Result<f64, SceneError> {
            let value = self.require(&key(field), value, &reason)?;
            self.number(&key(field), value, Range::AboveUpTo(0.0, 1e6), "m")
        };
        // A shape without dimensions of its own (a plane, a mesh) refuses them all; `why` ends the message.
        let no_dimensions = |why: &str| -> Result<(), SceneError> {
            let given =
                [("size", raw.size.is_some()), ("radius", raw.radius.is_some()), ("height", raw.height.is_some())];
            match given.into_iter().find(|(_, given)| *given) {
                Some((field, _)) => {
                    Err(self.error(&key(field), format!("{} is not allowed for {reason}{why}", key(field))))
                }
                None => Ok(()),
            }
        };
        let round = "shape = \"sphere\", \"cylinder\" or \"capsule\"";
        let tall = "shape = \"cylinder\" or \"capsule\"";
        let shape = match raw.shape {
            RawSolidShape::Box => {
                self.forbid(&key("radius"), &raw.radius, &reason, round)?;
                self.forbid(&key("height"), &raw.height, &reason, tall)?;
                let size = self.require(&key("size"), raw.size, &reason)?;
                let size = self.vec3(&key("size"), size, Range::AboveUpTo(0.0, 1e6), "m")?;
                SolidShape::Box { half_size: size * 0.5 }
            }
            RawSolidShape::Sphere => {
                self.forbid(&key("size"), &raw.size, &reason, "shape = \"box\"")?;
                self.forbid(&key("height"), &raw.height, &reason, tall)?;
                SolidShape::Sphere { radius: positive("radius", raw.radius)? }
            }
            RawSolidShape::Cylinder | RawSolidShape::Capsule => {
                self.forbid(&key("size"), &raw.size, &reason, "shape = \"box\"")?;
                let radius = positive("radius", raw.radius)?;
                let height = self.require(&key("height"), raw.height, &reason)?;
                if raw.shape == RawSolidShape::Cylinder {
                    let height = self.number(&key("height"), height, Range::AboveUpTo(0.0, 1e6), "m")?;
                    SolidShape::Cylinder { radius, half_height: 0.5 * height }
                } else {
                    let height = self.number(&key("height"), height, Range::Closed(0.0, 1e6), "m")?;
                    SolidShape::Capsule { radius, half_height: 0.5 * height }
                }
            }
            RawSolidShape::Mesh => {
                no_dimensions(": a mesh takes its shape from its file (scale it with `scale`)")?;
                // A body's grid is in its principal frame, the frame the bodies pass integrates in.
                let frame = if raw.body.is_some() { MeshFrame::Principal } else { MeshFrame::File };
                self.mesh(&key, raw, reach, frame)?
            }
            RawSolidShape::Plane => {
                no_dimensions("")?;
                SolidShape::Plane
            }
        };
        let rotation = match (raw.shape, raw.rotation, raw.normal) {
            (RawSolidShape::Plane, rotation, normal) => {
                self.forbid(
                    &key("rotation"),
                    &rotation,
                    &reason,
                    "every shape but a plane (a plane turns by its normal)",
                )?;
                self.forbid(
                    &key("fluid"),
                    &raw.fluid,
                    &reason,
                    "every shape but a plane (its normal points into the fluid)",
                )?;
                let normal = self.require(&key("normal"), normal, &reason)?;
                let normal = self.direction(&key("normal"), normal, ": it points into the fluid")?;
                glam::DQuat::from_rotation_arc(DVec3::Y, normal)
            }
            (_, rotation, normal) => {
                self.forbid(&key("normal"), &normal, &reason, "shape = \"plane\"")?;
                let degrees = match rotation {
                    Some(r) => self.vec3(&key("rotation"), r, Range::Magnitude(360.0), "degrees")?,
                    None => DVec3::ZERO,
                };
                let radians = degrees * (std::f64::consts::PI / 180.0);
                glam::DQuat::from_rotation_z(radians.z)
                    * glam::DQuat::from_rotation_y(radians.y)
                    * glam::DQuat::from_rotation_x(radians.x)
            }
        };
        // A mesh in its principal frame stands where the file's frame would have put it: a body's
        // `position` and `rotation` place its file's coordinates, like a solid mesh's.
        let (position, rotation) = match &shape {
            SolidShape::Mesh(mesh) => (position + rotation * mesh.placement.0, rotation * mesh.placement.1),
            _ => (position, rotation),
        };
        let motion = match &raw.motion {
            Some(motion) => self.motion(&key, motion)?,
            None => Motion::default(),
        };
        let body = match &raw.body {
            Some(body) => {
                let why = if raw.motion.is_some() {
                    Some("a solid moves by its script or as a body, not both: remove [solids.motion]")
                } else if raw.fluid == Some(RawFluidSide::Inside) {
                    Some("a container cannot be a body (the fluid it holds would be outside it)")
                } else if raw.shape == RawSolidShape::Plane {
                    Some("a plane cannot be a body (it has no volume)")
                } else {
                    None
                };
                if let Some(why) = why {
                    return Err(self.error(&key("body"), format!("{}: {why}", key("body"))));
                }
                Some(self.body(&key, body, &shape)?)
            }
            None => None,
        };
        Ok(Solid {
            name,
            shape,
            position,
            rotation,
            contains_fluid: raw.fluid == Some(RawFluidSide::Inside),
            motion,
            kinematics: Kinematics::default(),
            body,
        })
    }

    /// A body's mass (from `density` or `mass`, exactly one), its shape's inertia, and its
    /// initial velocities (the angular one in degrees per second).
    fn body(&self, key: &dyn Fn(&str) -> String, raw: &RawBody, shape: &SolidShape) -> Result<Body, SceneError> {
        let key = |field: &str| key(&format!("body.{field}"));
        let volume = shape.volume().expect("the shapes a body may have have a volume");
        let mass = match (raw.density, raw.mass) {
            (Some(density), None) => {
                volume * self.number(&key("density"), density, Range::AboveUpTo(0.0, 1e6), "kg/m^3")?
            }
            (None, Some(mass)) => self.number(&key("mass"), mass, Range::AboveUpTo(0.0, 1e9), "kg")?,
            _ => {
                return Err(
                    self.error(&key("density"), format!("give exactly one of {} and {}", key("density"), key("mass")))
                )
            }
        };
        let vector = |field: &str, v: Option<Vec3>, unit: &str| -> Result<DVec3, SceneError> {
            v.map_or(Ok(DVec3::ZERO), |v| self.vec3(&key(field), v, Range::Magnitude(1e4), unit))
        };
        Ok(Body {
            mass,
            inertia: shape.inertia(mass).expect("as its volume"),
            velocity: vector("velocity", raw.velocity, "m/s")?,
            angular_velocity: vector("angular_velocity", raw.angular_velocity, "degrees/s")?
                * (std::f64::consts::PI / 180.0),
            friction: self.optional(&key("friction"), raw.friction, 0.5, Range::Closed(0.0, 10.0), "")?,
        })
    }

    /// A solid's script (src/boundary/solids/motion.rs), its angles given in degrees.
    fn motion(&self, key: &dyn Fn(&str) -> String, raw: &RawMotion) -> Result<Motion, SceneError> {
        let key = |field: &str| key(&format!("motion.{field}"));
        let radians = std::f64::consts::PI / 180.0;
        let speed = |field: &str, v: Option<Vec3>, unit: &str| -> Result<DVec3, SceneError> {
            v.map_or(Ok(DVec3::ZERO), |v| self.vec3(&key(field), v, Range::Magnitude(1e4), unit))
        };
        let velocity = speed("velocity", raw.velocity, "m/s")?;
        let angular_velocity = speed("angular_velocity", raw.angular_velocity, "degrees/s")? * radians;
        let amplitude = speed("amplitude", raw.amplitude, "m")?;
        let angle_amplitude =
            self.optional(&key("angle_amplitude"), raw.angle_amplitude, 0.0, Range::Magnitude(360.0), "degrees")?
                * radians;
        let sinusoid = raw.amplitude.is_some() || raw.angle_amplitude.is_some();
        let frequency = match raw.period {
            Some(period) if sinusoid => {
                2.0 * std::f64::consts::PI / self.number(&key("period"), period, Range::AboveUpTo(0.0, 1e6), "s")?
            }
            Some(_) => {
                return Err(self.error(
                    &key("period"),
                    format!(
                        "{} needs a sinusoid to time: give {} or {}",
                        key("period"),
                        key("amplitude"),
                        key("angle_amplitude")
                    ),
                ))
            }
            None if sinusoid => {
                return Err(self.error(
                    &key("period"),
                    format!(
                        "{} is required for a sinusoid ({} or {})",
                        key("period"),
                        key("amplitude"),
                        key("angle_amplitude")
                    ),
                ))
            }
            None => 0.0,
        };
        if raw.phase.is_some() && !sinusoid {
            return Err(self.error(
                &key("phase"),
                format!("{} needs a sinusoid: give {} or {}", key("phase"), key("amplitude"), key("angle_amplitude")),
            ));
        }
        let phase = self.optional(&key("phase"), raw.phase, 0.0, Range::Magnitude(360.0), "degrees")? * radians;
        let keyframes = self.keyframes(&key, &raw.keyframes)?;
        let turns_by_angle = raw.angle_amplitude.is_some() || raw.keyframes.iter().any(|k| k.angle.is_some());
        let axis = match (raw.angular_velocity, raw.axis) {
            (Some(_), Some(_)) => {
                return Err(self.error(
                    &key("axis"),
                    format!(
                        "{} is not allowed with {}: the angular velocity's direction is the axis",
                        key("axis"),
                        key("angular_velocity")
                    ),
                ))
            }
            (Some(_), None) if angular_velocity == DVec3::ZERO && turns_by_angle => {
                return Err(self.error(
                    &key("angular_velocity"),
                    format!("{} is zero, so it gives no axis to turn the angles about", key("angular_velocity")),
                ))
            }
            (Some(_), None) => angular_velocity.normalize_or_zero(),
            (None, Some(axis)) => {
                let axis = self.direction(&key("axis"), axis, "")?;
                if !turns_by_angle {
                    return Err(self.error(
                        &key("axis"),
                        format!("{} turns nothing: give {} or keyframes' `angle`", key("axis"), key("angle_amplitude")),
                    ));
                }
                axis
            }
            (None, None) if turns_by_angle => {
                return Err(self.error(
                    &key("axis"),
                    format!("{} is required to turn by an angle (the axis it turns about)", key("axis")),
                ))
            }
            (None, None) => DVec3::ZERO,
        };
        if raw.pivot.is_some() && axis == DVec3::ZERO {
            return Err(self.error(&key("pivot"), format!("{} needs a rotation to turn about", key("pivot"))));
        }
        let pivot = speed("pivot", raw.pivot, "m")?;
        let motion = Motion {
            velocity,
            axis,
            angular_speed: angular_velocity.length(),
            amplitude,
            angle_amplitude,
            frequency,
            phase,
            keyframes,
            pivot,
        };
        if motion.is_static() {
            return Err(self.error(
                &key("velocity"),
                format!(
                    "{} moves nothing: give a velocity, an angular_velocity, a sinusoid (amplitude or \
                     angle_amplitude with a period) or keyframes",
                    key("").trim_end_matches('.')
                ),
            ));
        }
        Ok(motion)
    }

    /// A script's keyframes: none, or two or more in increasing time.
    fn keyframes(&self, key: &dyn Fn(&str) -> String, raw: &[RawKeyframe]) -> Result<Vec<Keyframe>, SceneError> {
        if raw.len() == 1 {
            return Err(self.error(
                &key("keyframes"),
                format!("{} has one keyframe: give two or more (or none)", key("keyframes")),
            ));
        }
        if raw.len() > MAX_KEYFRAMES {
            return Err(self.error(
                &key("keyframes"),
                format!("{} has {} keyframes: at most {MAX_KEYFRAMES} are allowed", key("keyframes"), raw.len()),
            ));
        }
        let mut keyframes: Vec<Keyframe> = Vec::new();
        for (k, frame) in raw.iter().enumerate() {
            let field = |name: &str| key(&format!("keyframes[{k}].{name}"));
            let time = self.number(&field("time"), frame.time, Range::Closed(0.0, 1e6), "s")?;
            if let Some(last) = keyframes.last() {
                if time <= last.time {
                    return Err(self.error(
                        &field("time"),
                        format!(
                            "{} = {time} must be later than the keyframe before it ({} s)",
                            field("time"),
                            last.time
                        ),
                    ));
                }
            }
            let offset =
                frame.offset.map_or(Ok(DVec3::ZERO), |o| self.vec3(&field("offset"), o, Range::Magnitude(1e6), "m"))?;
            let angle = self.optional(&field("angle"), frame.angle, 0.0, Range::Magnitude(1e6), "degrees")?;
            keyframes.push(Keyframe { time, offset, angle: angle * std::f64::consts::PI / 180.0 });
        }
        Ok(keyframes)
    }

    /// A mesh solid's grid from its OBJ file, resolved against the scene file's directory.
    fn mesh(
        &self,
        key: &dyn Fn(&str) -> String,
        raw: &RawSolid,
        reach: f64,
        frame: MeshFrame,
    ) -> Result<SolidShape, SceneError> {
        let reason = "shape = \"mesh\"";
        let file = self.require(&key("file"), raw.file.as_ref(), reason)?;
        let scale = self.optional(&key("scale"), raw.scale, 1.0, Range::AboveUpTo(0.0, 1e6), "")?;
        let resolution = raw.resolution.unwrap_or(crate::boundary::solids::mesh::DEFAULT_RESOLUTION);
        if !(8..=256).contains(&resolution) {
            return Err(self.error(
                &key("resolution"),
                format!("{} = {resolution} is out of range: must be in [8, 256]", key("resolution")),
            ));
        }
        let path = Path::new(self.file).parent().unwrap_or(Path::new("")).join(file);
        let mesh =
            crate::boundary::solids::MeshSdf::load(&path, scale, resolution, reach, frame).map_err(|reason| {
                self.error(&key("file"), format!("{} = {file:?} ({}): {reason}", key("file"), path.display()))
            })?;
        Ok(SolidShape::Mesh(std::sync::Arc::new(mesh)))
    }

    fn probes(&self, raw: &[RawProbe]) -> Result<Vec<Probe>, SceneError> {
        if raw.len() > MAX_PROBES {
            return Err(
                self.error("probes", format!("{} [[probes]] given: at most {MAX_PROBES} are allowed", raw.len()))
            );
        }
        let mut probes: Vec<Probe> = Vec::new();
        for (i, r) in raw.iter().enumerate() {
            let key = format!("probes[{i}].name");
            let names: Vec<String> = probes.iter().map(|p| p.name.clone()).collect();
            let name = self.name(&key, r.name.as_deref().unwrap_or(&format!("probe{i}")), &names)?;
            let position = self.vec3(&format!("probes[{i}].position"), r.position, Range::Finite, "m")?;
            probes.push(Probe { name, position });
        }
        Ok(probes)
    }

    /// A solid that touches no part of the domain would be accepted and ignored; a container
    /// must hold the domain's fluid (the solid is everything outside it).
    fn solids_reach_the_domain(&self, scene: &Scene) -> Result<(), SceneError> {
        let (dmin, dmax) = (scene.domain.min, scene.domain.max);
        for (i, scripted) in scene.solids.iter().enumerate() {
            let poses = scripted.poses_until(scene.end_time);
            let gap_of = |s: &Solid| s.position.clamp(dmin, dmax).distance(s.position);
            // A moving obstacle need meet the fluid at one time only; a container holds it always.
            let solid = poses.iter().min_by(|a, b| gap_of(a).total_cmp(&gap_of(b))).expect("one pose at least");
            let solid = if scripted.contains_fluid {
                poses.iter().max_by(|a, b| gap_of(a).total_cmp(&gap_of(b))).expect("one pose at least")
            } else {
                solid
            };
            let gap = gap_of(solid);
            if !solid.contains_fluid && gap >= solid.shape.bounding_radius() {
                return Err(self.error(
                    &format!("solids[{i}].position"),
                    format!(
                        "the {} `{}` lies entirely outside the domain ({} m from it{}), so no fluid would meet it",
                        solid.shape.name(),
                        solid.name,
                        rounded(gap, 4),
                        if scripted.motion.is_static() {
                            ""
                        } else {
                            " at its nearest, over its motion up to end_time"
                        }
                    ),
                ));
            }
            if solid.contains_fluid && gap > 0.0 {
                return Err(self.error(
                    &format!("solids[{i}].position"),
                    format!(
                        "the container `{}` must have its centre inside the domain{}",
                        solid.name,
                        if scripted.motion.is_static() { "" } else { " at every time up to end_time" }
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `[flow]`, given the rest of the scene (its domain, spacing and support).
    fn flow(&self, raw: &RawFlow, scene: &Scene) -> Result<Flow, SceneError> {
        if raw.emitters.len() > MAX_EMITTERS {
            let message = format!("{} [[flow.emitters]] given: at most {MAX_EMITTERS} are allowed", raw.emitters.len());
            return Err(self.error("flow.emitters", message));
        }
        if raw.drains.len() > MAX_DRAINS {
            let message = format!("{} [[flow.drains]] given: at most {MAX_DRAINS} are allowed", raw.drains.len());
            return Err(self.error("flow.drains", message));
        }
        let drains: Vec<Drain> =
            raw.drains.iter().enumerate().map(|(i, d)| self.drain(i, d, scene)).collect::<Result<_, _>>()?;
        let emitters: Vec<Emitter> = raw
            .emitters
            .iter()
            .enumerate()
            .map(|(i, e)| self.emitter(i, e, scene, &drains))
            .collect::<Result<_, _>>()?;
        let capacity = match raw.capacity {
            Some(value) => {
                if emitters.is_empty() && drains.is_empty() {
                    return Err(self.error(
                        "flow.capacity",
                        "flow.capacity is only allowed with [[flow.emitters]] or [[flow.drains]]: a closed \
                         scene's buffers hold its initial particles",
                    ));
                }
                let value =
                    self.number("flow.capacity", value, Range::Closed(1.0, MAX_PARTICLES as f64), "particles")?;
                if value.fract() != 0.0 {
                    return Err(self.error(
                        "flow.capacity",
                        format!("flow.capacity = {} must be a whole number of particles", number(value)),
                    ));
                }
                Some(value as usize)
            }
            None if !emitters.is_empty() => {
                return Err(self.error(
                    "flow.capacity",
                    format!(
                        "flow.capacity is required with [[flow.emitters]]: the particle buffers are allocated \
                         once, for the most particles alive at once (a whole number in [the particles the \
                         blocks spawn, {MAX_PARTICLES}])"
                    ),
                ))
            }
            None => None,
        };
        Ok(Flow { capacity, emitters, drains })
    }

    fn emitter(&self, index: usize, raw: &RawEmitter, scene: &Scene, drains: &[Drain]) -> Result<Emitter, SceneError> {
        let key = |name: &str| format!("flow.emitters[{index}].{name}");
        let position = self.vec3(&key("position"), raw.position, Range::Finite, "m")?;
        let direction = self.direction(&key("direction"), raw.direction, ": the jet leaves along it")?;
        let spacing = scene.fluid.spacing;
        let diagonal = scene.domain.size().length();
        let radius = self.number(&key("radius"), raw.radius, Range::AboveUpTo(0.0, diagonal), "m")?;
        let rate = match (raw.speed, raw.volume_rate) {
            (Some(speed), None) => {
                EmissionRate::Speed(self.number(&key("speed"), speed, Range::AboveUpTo(0.0, MAX_SPEED), "m/s")?)
            }
            (None, Some(rate)) => {
                EmissionRate::Volume(self.number(&key("volume_rate"), rate, Range::AboveUpTo(0.0, 1e6), "m^3/s")?)
            }
            (Some(_), Some(_)) => {
                return Err(self.error(
                    &key("volume_rate"),
                    format!("give {} or {}, not both: either fixes the other", key("speed"), key("volume_rate")),
                ))
            }
            (None, None) => {
                return Err(self.error(
                    &key("speed"),
                    format!("{} (m/s) or {} (m^3/s) is required", key("speed"), key("volume_rate")),
                ))
            }
        };
        let start = self.optional(&key("start"), raw.start, 0.0, Range::Closed(0.0, 1e6), "s")?;
        let stop = match raw.stop {
            Some(stop) => self.number(&key("stop"), stop, Range::AboveUpTo(start, 1e6), "s")?,
            None => f64::INFINITY,
        };
        let emitter = Emitter { position, direction, radius, rate, start, stop };
        let points = emitter.layer_points(spacing);
        if points.len() > MAX_LAYER_POINTS {
            return Err(self.error(
                &key("radius"),
                format!(
                    "{} = {} m holds {} points per layer at fluid.spacing = {} m; at most {MAX_LAYER_POINTS} \
                     are allowed (about {} spacings across)",
                    key("radius"),
                    number(radius),
                    points.len(),
                    number(spacing),
                    (2.0f64 * (MAX_LAYER_POINTS as f64 / std::f64::consts::PI).sqrt()).floor()
                ),
            ));
        }
        let (dmin, dmax) = (scene.domain.min, scene.domain.max);
        if let Some(outside) = points.iter().find(|p| p.clamp(dmin, dmax) != **p) {
            return Err(self.error(
                &key("position"),
                format!(
                    "the nozzle's layer reaches {} outside the domain [{}, {}]: every emitted particle must \
                     start inside it (move the nozzle or shrink {})",
                    point(*outside),
                    point(dmin),
                    point(dmax),
                    key("radius")
                ),
            ));
        }
        // Where the solids are when the nozzle opens (a body at its starting pose).
        for solid in scene.solids.iter().map(|s| s.at(start)) {
            if let Some(inside) = points.iter().find(|p| solid.surface(**p).distance < 0.0) {
                return Err(self.error(
                    &key("position"),
                    format!(
                        "the nozzle's layer reaches {} inside the {} `{}`: every emitted particle must start \
                         in the fluid's space",
                        point(*inside),
                        solid.shape.name(),
                        solid.name
                    ),
                ));
            }
        }
        if let Some(d) = drains.iter().position(|d| d.contains(position)) {
            return Err(self.error(
                &key("position"),
                format!(
                    "the nozzle at {} is inside flow.drains[{d}], which would remove what it emits",
                    point(position)
                ),
            ));
        }
        Ok(emitter)
    }

    fn drain(&self, index: usize, raw: &RawDrain, scene: &Scene) -> Result<Drain, SceneError> {
        let key = |name: &str| format!("flow.drains[{index}].{name}");
        let (dmin, dmax) = (scene.domain.min, scene.domain.max);
        match (&raw.face, raw.min, raw.max) {
            (Some(face), None, None) => {
                let names: Vec<String> = FACES.iter().map(|f| format!("\"{}\"", f.0)).collect();
                let Some(&(name, axis, side)) = FACES.iter().find(|f| f.0 == face) else {
                    return Err(self.error(
                        &key("face"),
                        format!("{} = {face:?} is not a face: use one of {}", key("face"), names.join(", ")),
                    ));
                };
                if scene.domain.periodic[axis] {
                    return Err(self.error(
                        &key("face"),
                        format!(
                            "{} = \"{name}\" is on a periodic axis, whose faces are joined: there is no outflow \
                             through it",
                            key("face")
                        ),
                    ));
                }
                let size = scene.domain.size()[axis];
                let depth = self.optional(
                    &key("depth"),
                    raw.depth,
                    scene.smoothing_length().min(size),
                    Range::AboveUpTo(0.0, size),
                    "m",
                )?;
                let (min, max) = face_region(dmin, dmax, axis, side, depth);
                Ok(Drain { min, max, face: Some(name.to_owned()) })
            }
            (None, Some(min), Some(max)) => {
                self.forbid(&key("depth"), &raw.depth, "a drain given by min and max", "a drain given by its face")?;
                let (min, max) = self.ordered_box(&key("min"), &key("max"), min, max, "m")?;
                if (max.min(dmax) - min.max(dmin)).min_element() <= 0.0 {
                    return Err(self.error(
                        &key("min"),
                        format!(
                            "the drain [{}, {}] does not reach into the domain [{}, {}], so it would never drain",
                            point(min),
                            point(max),
                            point(dmin),
                            point(dmax)
                        ),
                    ));
                }
                Ok(Drain { min, max, face: None })
            }
            (Some(_), _, _) => Err(self
                .error(&key("face"), format!("give {} or {} and {}, not both", key("face"), key("min"), key("max")))),
            (None, None, None) => Err(self.error(
                &key("face"),
                format!(
                    "{} (a domain face, e.g. \"+x\") or {} and {} is required",
                    key("face"),
                    key("min"),
                    key("max")
                ),
            )),
            (None, _, _) => Err(self.error(
                &key("max"),
                format!("{} and {} go together: give both corners of the drain's box", key("min"), key("max")),
            )),
        }
    }

    /// A probe outside the domain box could never see fluid.
    fn probes_inside_domain(&self, scene: &Scene) -> Result<(), SceneError> {
        let (dmin, dmax) = (scene.domain.min, scene.domain.max);
        for (i, probe) in scene.probes.iter().enumerate() {
            if probe.position.clamp(dmin, dmax) != probe.position {
                return Err(self.error(
                    &format!("probes[{i}].position"),
                    format!(
                        "probe `{}` at {} is outside the domain [{}, {}]",
                        probe.name,
                        point(probe.position),
                        point(dmin),
                        point(dmax)
                    ),
                ));
            }
        }
        Ok(())
    }

    fn limits(&self, raw: &RawLimits) -> Result<Limits, SceneError> {
        let defaults = Limits::default();
        let cap = self.optional("limits.velocity_cap", raw.velocity_cap, 0.0, Range::Closed(0.0, 1e6), "m/s")?;
        Ok(Limits {
            max_density_error: self.optional(
                "limits.max_density_error",
                raw.max_density_error,
                defaults.max_density_error,
                Range::AboveUpTo(0.0, 10.0),
                "",
            )?,
            max_mach: self.optional(
                "limits.max_mach",
                raw.max_mach,
                defaults.max_mach,
                Range::AboveUpTo(0.0, 100.0),
                "",
            )?,
            velocity_cap: (cap > 0.0).then_some(cap),
        })
    }

    fn time(&self, raw: &RawTime) -> Result<TimeControl, SceneError> {
        let mode = match raw.mode.unwrap_or(RawMode::Adaptive) {
            RawMode::Adaptive => {
                self.forbid(
                    "time.dt",
                    &raw.dt,
                    "mode = \"adaptive\"",
                    "mode = \"fixed\" (adaptive steps use time.dt_min and time.dt_max)",
                )?;
                StepMode::Adaptive
            }
            RawMode::Fixed => {
                self.forbid(
                    "time.dt_max",
                    &raw.dt_max,
                    "mode = \"fixed\"",
                    "mode = \"adaptive\" (a fixed step is time.dt)",
                )?;
                let dt = self.require("time.dt", raw.dt, "mode = \"fixed\" (0 < dt <= 1 s)")?;
                StepMode::Fixed { dt: self.number("time.dt", dt, Range::AboveUpTo(0.0, 1.0), "s")? }
            }
        };
        let dt_min = self.optional("time.dt_min", raw.dt_min, 1e-7, Range::Positive, "s")?;
        // A fixed step is also the largest one, which is what the host plans frames with.
        let dt_max = match mode {
            StepMode::Fixed { dt } => dt,
            StepMode::Adaptive => self.optional("time.dt_max", raw.dt_max, 2e-3, Range::Positive, "s")?,
        };
        if dt_max < dt_min {
            // In fixed mode dt_max is the fixed step itself.
            let key = if matches!(mode, StepMode::Fixed { .. }) { "time.dt" } else { "time.dt_max" };
            return Err(self.error(
                key,
                format!("{key} = {} is out of range: must be >= time.dt_min = {} (s)", number(dt_max), number(dt_min)),
            ));
        }
        Ok(TimeControl {
            mode,
            cfl: self.optional("time.cfl", raw.cfl, 0.3, Range::AboveUpTo(0.0, 1.0), "")?,
            dt_min,
            dt_max,
            frame_interval: self.optional(
                "time.frame_interval",
                raw.frame_interval,
                1.0 / 60.0,
                Range::Positive,
                "s",
            )?,
        })
    }

    /// A fixed dt above the CFL bound of fluid at rest, λ h / c0, cannot be stable: refuse it
    /// rather than let the run explode.
    fn fixed_dt_within_cfl(&self, scene: &Scene) -> Result<(), SceneError> {
        let StepMode::Fixed { dt } = scene.time.mode else { return Ok(()) };
        let (speed, bound) = (initial_speed(scene), initial_cfl_step(scene));
        let moving = if speed > 0.0 { format!(" + {} m/s initial speed", number(speed)) } else { String::new() };
        if dt > bound {
            return Err(self.error(
                "time.dt",
                format!(
                    "time.dt = {} s is above the CFL bound time.cfl h / (c0 + v0) = {} x {:.4} / ({:.4}{moving}) = \
                     {bound:.3e} s of this scene at its start: it must be <= {bound:.3e} s (or use mode = \"adaptive\")",
                    number(dt),
                    scene.time.cfl,
                    scene.smoothing_length(),
                    scene.sound_speed()
                ),
            ));
        }
        Ok(())
    }

    /// An adaptive run whose very first stable step is already below time.dt_min would stop at
    /// step 1 blaming the CFL or viscous condition; refuse it here naming the key that made the
    /// step so short: the sound speed, the initial speed or the viscosity.
    fn adaptive_dt_above_dt_min(&self, scene: &Scene) -> Result<(), SceneError> {
        if scene.time.mode != StepMode::Adaptive {
            return Ok(());
        }
        let dt_min = scene.time.dt_min;
        let (c0, speed, cfl_step) = (scene.sound_speed(), initial_speed(scene), initial_cfl_step(scene));
        if cfl_step < dt_min {
            let (key, cause) = if speed > c0 {
                let block = scene.fluid.blocks.iter().position(|b| b.velocity.length() == speed).unwrap_or(0);
                (format!("fluid.blocks[{block}].velocity"), format!("the initial speed {} m/s", rounded(speed, 4)))
            } else {
                let key = match scene.solver.method {
                    SolverMethod::Sesph { .. } => "solver.stiffness",
                    SolverMethod::Wcsph { .. } => "solver.sound_speed",
                    // Without a sound speed the step is short only for a fast block (above).
                    SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => "solver.method",
                };
                (key.to_owned(), format!("the sound speed c0 = {} m/s", number(c0)))
            };
            return Err(self.error(
                &key,
                format!(
                    "{cause} makes the first stable step time.cfl h / (c0 + v0) = {cfl_step:.3e} s, below \
                     time.dt_min = {} s: the run could not take a single step. Lower it, or lower time.dt_min",
                    number(dt_min)
                ),
            ));
        }
        let nu = scene.viscosity.kinematic;
        let half_h = 0.5 * scene.smoothing_length();
        let viscous_step = if nu > 0.0 { 0.125 * half_h * half_h / nu } else { f64::INFINITY };
        if viscous_step < dt_min {
            return Err(self.error(
                "viscosity.kinematic",
                format!(
                    "viscosity.kinematic = {} m^2/s makes the viscous step 0.125 (h/2)^2 / nu = {viscous_step:.3e} s, \
                     below time.dt_min = {} s: the run could not take a single step. Lower the viscosity, \
                     or lower time.dt_min",
                    number(nu),
                    number(dt_min)
                ),
            ));
        }
        Ok(())
    }

    /// A frame (a statistics row, a rendered frame) shorter than the smallest step would cut
    /// every step to the frame and silently change the time stepping: refuse it.
    fn frames_hold_a_step(&self, scene: &Scene) -> Result<(), SceneError> {
        let interval = scene.time.frame_interval;
        if interval < MIN_FRAME_INTERVAL {
            return Err(self.error(
                "time.frame_interval",
                format!(
                    "time.frame_interval = {} s is out of range: must be >= {} s, as frames land on their \
                     times within 1e-7 s (the tolerance of the step's f32 clock)",
                    number(interval),
                    number(MIN_FRAME_INTERVAL)
                ),
            ));
        }
        let (smallest, key) = match scene.time.mode {
            StepMode::Fixed { dt } => (dt, "time.dt"),
            StepMode::Adaptive => (scene.time.dt_min, "time.dt_min"),
        };
        if interval < smallest {
            return Err(self.error(
                "time.frame_interval",
                format!(
                    "time.frame_interval = {} s is out of range: a frame must hold at least one step, so it \
                     must be >= {key} = {} s",
                    number(interval),
                    number(smallest)
                ),
            ));
        }
        Ok(())
    }

    /// Positions are f32 relative to the domain's lower corner: along an axis of more than
    /// [`MAX_SPACINGS_PER_AXIS`] spacings they would no longer resolve a thousandth of one.
    fn resolvable_in_f32(&self, scene: &Scene) -> Result<(), SceneError> {
        let spacing = scene.fluid.spacing;
        let size = scene.domain.size();
        for axis in 0..3 {
            let spacings = size[axis] / spacing;
            if spacings > MAX_SPACINGS_PER_AXIS {
                let name = ["x", "y", "z"][axis];
                return Err(self.error(
                    "domain.max",
                    format!(
                        "the domain is {} m long in {name}, {spacings:.0} times fluid.spacing = {} m: at most \
                         {MAX_SPACINGS_PER_AXIS} spacings are allowed on an axis, where f32 positions still \
                         resolve 1/1000 of the spacing. Shrink the domain or raise the spacing",
                        number(size[axis]),
                        number(spacing)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// No-slip walls act through the Laplacian viscosity; without one they would do nothing.
    fn no_slip_has_viscosity(&self, scene: &Scene) -> Result<(), SceneError> {
        if scene.domain.no_slip && scene.viscosity.kinematic <= 0.0 {
            return Err(self.error(
                "domain.no_slip",
                "no-slip walls act through the viscous stress: set viscosity.kinematic > 0, or no_slip = false",
            ));
        }
        Ok(())
    }

    /// Every block's bounding box must lie in the domain box: particles outside it would be
    /// pushed through a wall on the first step.
    fn blocks_inside_domain(&self, scene: &Scene) -> Result<(), SceneError> {
        let (dmin, dmax) = (scene.domain.min, scene.domain.max);
        // Forgive rounding in hand-written corners such as 0.1 + 0.2.
        let tolerance = 1e-9 * (dmax - dmin).length();
        for (i, block) in scene.fluid.blocks.iter().enumerate() {
            let (bmin, bmax) = block.shape.bounding_box();
            for axis in 0..3 {
                let name = ["x", "y", "z"][axis];
                let range = format!("the domain's {name} range is [{}, {}]", number(dmin[axis]), number(dmax[axis]));
                let face = if bmin[axis] < dmin[axis] - tolerance {
                    Some(("min", bmin[axis]))
                } else if bmax[axis] > dmax[axis] + tolerance {
                    Some(("max", bmax[axis]))
                } else {
                    None
                };
                if let Some((side, value)) = face {
                    return Err(self.error(
                        &format!("fluid.blocks[{i}]"),
                        format!(
                            "the {} leaves the domain through its {name}-{side} face: it reaches \
                             {name} = {} but {range}",
                            block.shape.describe(),
                            rounded(value, 6)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The spacing-dependent checks of [`Checker::steps_and_frames`] for a scene built in code (a
/// respaced one); `file` names it in errors.
pub(crate) fn check_steps_and_frames(scene: &Scene, file: &str) -> Result<(), SceneError> {
    Checker { file }.steps_and_frames(scene)
}

/// The fastest initial block speed (m/s).
fn initial_speed(scene: &Scene) -> f64 {
    scene.fluid.blocks.iter().map(|b| b.velocity.length()).fold(0.0, f64::max)
}

/// The CFL step of the first step, time.cfl h / (c0 + v0), with v0 the fastest initial speed.
fn initial_cfl_step(scene: &Scene) -> f64 {
    scene.time.cfl * scene.smoothing_length() / (scene.sound_speed() + initial_speed(scene))
}

fn both_or_neither(key: &str) -> String {
    format!("{key} is missing: give both region_min and region_max, or neither (the whole space)")
}

/// `name` default: the file stem of the origin, or the origin itself.
fn default_name(origin: &str) -> String {
    Path::new(origin).file_stem().map_or_else(|| origin.to_owned(), |s| s.to_string_lossy().into_owned())
}

impl Shape {
    /// Axis-aligned bounding box (min, max).
    pub(crate) fn bounding_box(&self) -> (DVec3, DVec3) {
        match *self {
            Shape::Box { min, max } => (min, max),
            Shape::Sphere { center, radius } => (center - DVec3::splat(radius), center + DVec3::splat(radius)),
        }
    }

    fn describe(&self) -> String {
        match self {
            Shape::Box { min, max } => format!("box from {min} to {max}"),
            Shape::Sphere { center, radius } => format!("sphere of radius {radius} around {center}"),
        }
    }
}

impl Scene {
    /// The checks that depend on the spawn as a whole: at least one particle, at most
    /// [`MAX_PARTICLES`], a dense grid of at most [`MAX_DENSE_CELLS`] cells, and periodic axes
    /// the grid can wrap (more than 2h, no seam). Shared by
    /// loading and [`Scene::with_particle_count`]; `file` names the scene in errors.
    pub(crate) fn check_spawn(&self, file: &str) -> Result<(), SceneError> {
        let spacing = self.fluid.spacing;
        let count = self.count_particles_up_to(MAX_PARTICLES + 1);
        // Only a scene without blocks may spawn nothing, where emitters bring all its fluid.
        let emitted_only = self.fluid.blocks.is_empty() && !self.flow.emitters.is_empty();
        if count == 0 && !emitted_only {
            return Err(SceneError::new(
                file,
                Some("fluid.spacing"),
                format!(
                    "fluid.spacing = {0} spawns zero particles: spacing {0} is larger than every fluid block",
                    number(spacing)
                ),
            ));
        }
        if count > MAX_PARTICLES {
            return Err(SceneError::new(
                file,
                Some("fluid.spacing"),
                format!(
                    "fluid.spacing = {} spawns {} particles, more than the limit of 2^28 = \
                     {MAX_PARTICLES}: use a larger spacing",
                    number(spacing),
                    self.describe_large_count()
                ),
            ));
        }
        if let Some(capacity) = self.flow.capacity.filter(|&capacity| capacity < count) {
            return Err(SceneError::new(
                file,
                Some("flow.capacity"),
                format!(
                    "flow.capacity = {capacity} is below the {count} particles the fluid blocks spawn at \
                     fluid.spacing = {}: the buffers must hold them",
                    number(spacing)
                ),
            ));
        }
        self.check_dense_grid(file)?;
        self.check_periodic_axes(file)
    }

    /// A periodic axis needs the dense grid (whose cells it wraps) and a period longer than 2h, so
    /// that a particle meets at most one image of each neighbour; a block filling the period must
    /// hold a whole number of lattice layers, or the lattice would have a seam where it wraps.
    fn check_periodic_axes(&self, file: &str) -> Result<(), SceneError> {
        let domain = &self.domain;
        let error = |message: String| SceneError::new(file, Some("domain.periodic"), message);
        if !domain.has_periodic_axis() {
            return Ok(());
        }
        if domain.grid != GridKind::Dense {
            return Err(error("periodic axes need grid = \"dense\" (the hashed grid cannot wrap its cells)".into()));
        }
        let (h, spacing) = (self.smoothing_length(), self.fluid.spacing);
        let size = domain.size();
        for axis in (0..3).filter(|&axis| domain.periodic[axis]) {
            let name = ["x", "y", "z"][axis];
            if size[axis] <= 2.0 * h {
                return Err(error(format!(
                    "the periodic {name} axis is {} m long, which must be more than 2h = {} m \
                     (h = solver.support * fluid.spacing): widen the domain or make the axis a wall",
                    size[axis],
                    2.0 * h
                )));
            }
            let layers = size[axis] / spacing;
            let fills = self.fluid.blocks.iter().any(|block| domain.is_filled_by(&block.shape, axis));
            if fills && (layers - layers.round()).abs() > 1e-6 * layers {
                return Err(error(format!(
                    "the periodic {name} axis is {} m long, {layers:.4} times fluid.spacing = {spacing} m: a \
                     block fills it, so its length must be a whole number of spacings",
                    size[axis]
                )));
            }
            self.check_solids_across_period(file, axis, h)?;
        }
        Ok(())
    }

    /// A particle sees a solid at its own position, never at an image's, so within h of a
    /// periodic face the solid must be nearest (or as near) at the particle itself: for each
    /// point of the domain's slabs along the two faces, the distance to the solid one period on
    /// (across the face) is no shorter. A solid clear of the faces, or spanning the period
    /// unchanged along it (a bar, a cylinder along the axis), passes; one cut by a face (a sphere
    /// on it, a plane across the axis) is refused rather than felt on one side only.
    fn check_solids_across_period(&self, file: &str, axis: usize, h: f64) -> Result<(), SceneError> {
        const SAMPLES: usize = 24;
        let (min, max, size) = (self.domain.min, self.domain.max, self.domain.size());
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let fraction = |k: usize, of: usize| k as f64 / of as f64;
        let poses = self
            .solids
            .iter()
            .enumerate()
            .flat_map(|(i, s)| s.poses_until(self.end_time).into_iter().map(move |p| (i, p)));
        for (i, solid) in poses {
            let seen = |x: DVec3| solid.surface(x).distance.clamp(-h, h);
            // (a, b) across the face, c into the domain from the face; each face with its image.
            let slab = (0..=SAMPLES).flat_map(|a| (0..=SAMPLES).flat_map(move |b| (0..=4).map(move |c| (a, b, c))));
            for ((a, b, c), low_face) in slab.flat_map(|p| [(p, true), (p, false)]) {
                let mut x = if low_face { min } else { max };
                let inward = fraction(c, 4) * h;
                x[axis] += if low_face { inward } else { -inward };
                x[u] = min[u] + fraction(a, SAMPLES) * size[u];
                x[v] = min[v] + fraction(b, SAMPLES) * size[v];
                let mut image = x;
                image[axis] += if low_face { size[axis] } else { -size[axis] };
                if seen(image) < seen(x) - 1e-3 * self.fluid.spacing {
                    return Err(SceneError::new(
                        file,
                        Some(&format!("solids[{i}]")),
                        format!(
                            "the {} `{}` differs across the periodic {} faces (at [{}]): the fluid \
                             near one face would meet it and the fluid beyond the other would not. \
                             Keep it at least h = {} m from those faces, or let it span the period \
                             unchanged",
                            solid.shape.name(),
                            solid.name,
                            ["x", "y", "z"][axis],
                            x.to_array().map(|c| rounded(c, 4)).join(", "),
                            rounded(h, 4)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn check_dense_grid(&self, file: &str) -> Result<(), SceneError> {
        if self.domain.grid != GridKind::Dense {
            return Ok(());
        }
        let dims = self.dense_grid_extent();
        let cells = dims.iter().product::<f64>();
        if cells <= MAX_DENSE_CELLS as f64 {
            return Ok(());
        }
        Err(SceneError::new(
            file,
            Some("domain.grid"),
            format!(
                "a dense grid of {} x {} x {} = {cells} cells (cell size h = solver.support * \
                 fluid.spacing = {} m) is more than the limit of 2^24 = {MAX_DENSE_CELLS} cells: \
                 use grid = \"hash\" or a larger fluid.spacing",
                dims[0],
                dims[1],
                dims[2],
                self.cell_size()
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
        end_time = 1.0
        [domain]
        min = [0, 0, 0]
        max = [1, 1, 1]
        [fluid]
        spacing = 0.1
        [[fluid.blocks]]
        shape = "box"
        min = [0, 0, 0]
        max = [0.5, 0.5, 0.5]
        [solver]
        method = "wcsph"
        sound_speed = 20
    "#;

    #[test]
    fn every_scene_file_in_assets_and_benches_parses() {
        for (folder, at_least) in [("assets/scenes", 3), ("assets/scenes/validation", 3), ("benches/scenes", 2)] {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(folder);
            let mut found = 0;
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.extension().is_some_and(|e| e == "toml") {
                    let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
                    // A scene may start empty only to be filled by its emitters.
                    assert!(scene.particle_count() > 0 || !scene.flow.emitters.is_empty(), "{}", path.display());
                    found += 1;
                }
            }
            assert!(found >= at_least, "expected the bundled scenes in {}", dir.display());
        }
    }

    #[test]
    fn defaults_are_applied() {
        let scene = Scene::from_toml_str(MINIMAL, "scenes/minimal.toml").unwrap();
        assert_eq!(scene.name, "minimal");
        assert_eq!(scene.domain.grid, GridKind::Dense);
        assert_eq!((scene.domain.restitution, scene.domain.friction), (0.0, 0.0));
        assert_eq!((scene.fluid.rest_density, scene.fluid.jitter, scene.fluid.seed), (1000.0, 0.0, 1));
        assert_eq!(scene.solver.kernel, KernelKind::Muller);
        assert_eq!(scene.solver.support, 2.0);
        assert!(scene.solver.clamp_negative_pressure);
        assert_eq!(scene.viscosity, Viscosity { kinematic: 0.0, artificial: 0.0 });
        assert_eq!(scene.forces, Forces { gravity: DVec3::new(0.0, -9.81, 0.0), fields: vec![] });
        assert_eq!(
            scene.time,
            TimeControl { mode: StepMode::Adaptive, cfl: 0.3, dt_min: 1e-7, dt_max: 2e-3, frame_interval: 1.0 / 60.0 }
        );
        assert_eq!(scene.fluid.blocks[0].velocity, DVec3::ZERO);
    }

    #[test]
    fn full_schema_round_trips_into_the_model() {
        let text = r#"
            name = "Everything"
            end_time = 3
            [domain]
            min = [-1, 0, 0]
            max = [1, 2, 1]
            grid = "hash"
            restitution = 0.5
            friction = 0.25
            [fluid]
            spacing = 0.05
            rest_density = 998
            jitter = 0.1
            seed = 7
            [[fluid.blocks]]
            shape = "sphere"
            center = [0, 1, 0.5]
            radius = 0.3
            velocity = [1, 0, 0]
            [solver]
            method = "sesph"
            stiffness = 500
            clamp_negative_pressure = false
            kernel = "wendland_c2"
            support = 2.5
            [viscosity]
            kinematic = 1e-3
            artificial = 0.2
            [forces]
            gravity = [0, -1, 0]
            [[forces.fields]]
            kind = "uniform"
            acceleration = [1, 0, 0]
            region_min = [0, 0, 0]
            region_max = [1, 1, 1]
            [[forces.fields]]
            kind = "point"
            center = [0, 1, 0]
            strength = -5
            radius = 0.5
            [time]
            mode = "fixed"
            dt = 1e-4
            cfl = 0.5
            dt_min = 1e-6
            frame_interval = 0.02
        "#;
        let s = Scene::from_toml_str(text, "all.toml").unwrap();
        assert_eq!(s.name, "Everything");
        assert_eq!(s.domain.grid, GridKind::Hash);
        assert_eq!(s.fluid.seed, 7);
        // Stored relative to the domain's lower corner, which the file puts at x = -1.
        assert_eq!(
            (s.origin, s.domain.min, s.domain.max),
            (DVec3::new(-1.0, 0.0, 0.0), DVec3::ZERO, DVec3::new(2.0, 2.0, 1.0))
        );
        assert_eq!(s.fluid.blocks[0].shape, Shape::Sphere { center: DVec3::new(1.0, 1.0, 0.5), radius: 0.3 });
        assert_eq!(s.solver.method, SolverMethod::Sesph { stiffness: 500.0 });
        assert_eq!(s.solver.kernel, KernelKind::WendlandC2);
        assert!(!s.solver.clamp_negative_pressure);
        assert_eq!(
            s.forces.fields,
            vec![
                ForceField::Uniform { acceleration: DVec3::X, region: Some((DVec3::X, DVec3::new(2.0, 1.0, 1.0))) },
                ForceField::Point { center: DVec3::new(1.0, 1.0, 0.0), strength: -5.0, radius: 0.5 },
            ]
        );
        assert_eq!(s.time.mode, StepMode::Fixed { dt: 1e-4 });
        assert_eq!((s.time.cfl, s.time.dt_min, s.time.dt_max, s.time.frame_interval), (0.5, 1e-6, 1e-4, 0.02));
    }

    #[test]
    fn key_paths_are_found_for_nested_and_array_keys() {
        let text = "a = 1\n[b]\nc = 2\n[[d.e]]\nf = 3\n[[d.e]]\ng = 4\n";
        assert_eq!(key_at(text, text.find("c =").unwrap()).as_deref(), Some("b.c"));
        assert_eq!(key_at(text, text.find("g =").unwrap()).as_deref(), Some("d.e[1].g"));
        assert_eq!(key_at(text, text.find("4").unwrap()).as_deref(), Some("d.e[1].g"));
        assert_eq!(key_at(text, 0).as_deref(), Some("a"));
    }

    #[test]
    fn missing_required_key_is_named() {
        let text = MINIMAL.replace("method = \"wcsph\"", "");
        let e = Scene::from_toml_str(&text, "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("solver.method"), "{e}");
        // Root-level fields: the error spans the whole document, which must not be read as the
        // first key's value.
        let text = MINIMAL.replace("end_time = 1.0", "");
        let e = Scene::from_toml_str(&text, "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("end_time"), "{e}");
        let e = Scene::from_toml_str("end_time = 1\n[time]\n", "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("domain"), "{e}");
        let text = MINIMAL.replace("shape = \"box\"", "");
        let e = Scene::from_toml_str(&text, "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("fluid.blocks[0].shape"), "{e}");
        let text = MINIMAL.replace("max = [1, 1, 1]", "");
        let e = Scene::from_toml_str(&text, "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("domain.max"), "{e}");
    }

    #[test]
    fn syntax_errors_keep_the_line() {
        let e = Scene::from_toml_str("end_time = = 1", "m.toml").unwrap_err();
        assert_eq!(e.key, None);
        assert!(e.message.contains("line 1"), "{e}");
    }

    #[test]
    fn conflicting_shape_keys_are_refused() {
        let text = MINIMAL.replace("shape = \"box\"", "shape = \"box\"\nradius = 0.1");
        let e = Scene::from_toml_str(&text, "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("fluid.blocks[0].radius"), "{e}");
        assert!(e.message.contains("sphere"), "{e}");
    }

    /// `[[solids]]` and `[[probes]]`: each bad key is named with what it needs.
    #[test]
    fn solids_and_probes_are_checked_key_by_key() {
        let with = |extra: &str| Scene::from_toml_str(&format!("{MINIMAL}\n{extra}"), "m.toml");
        let refused = |extra: &str, key: &str, says: &str| {
            let e = with(extra).unwrap_err();
            assert_eq!(e.key.as_deref(), Some(key), "{e}");
            assert!(e.to_string().contains(says), "{e}");
            assert!(e.to_string().contains("m.toml"), "{e}");
        };
        let ball = "[[solids]]\nshape = \"sphere\"\nposition = [0.7, 0.7, 0.7]\n";
        refused(ball, "solids[0].radius", "required for shape = \"sphere\"");
        refused(&format!("{ball}radius = -1"), "solids[0].radius", "out of range");
        refused(&format!("{ball}radius = 0.1\nsize = [1, 1, 1]"), "solids[0].size", "only applies to shape = \"box\"");
        refused(&format!("{ball}radius = 0.1\nnormal = [0, 1, 0]"), "solids[0].normal", "plane");
        refused(&format!("{ball}radius = 0.1\nrotation = [0, 400, 0]"), "solids[0].rotation", "out of range");
        refused(&format!("{ball}radius = 0.1\nname = \"a b\""), "solids[0].name", "usable name");
        refused(&format!("{ball}radius = 0.1\nfluid = \"nowhere\""), "solids[0].fluid", "unknown variant");
        refused(
            "[[solids]]\nshape = \"sphere\"\nposition = [5, 5, 5]\nradius = 0.1",
            "solids[0].position",
            "outside the domain",
        );
        let plane = "[[solids]]\nshape = \"plane\"\nposition = [0, 0.2, 0]\n";
        refused(plane, "solids[0].normal", "required for shape = \"plane\"");
        refused(&format!("{plane}normal = [0, 0, 0]"), "solids[0].normal", "non-zero");
        refused(&format!("{plane}normal = [0, 1, 0]\nrotation = [1, 0, 0]"), "solids[0].rotation", "normal");
        let two = format!("{ball}radius = 0.1\nname = \"b\"\n{ball}radius = 0.1\nname = \"b\"");
        refused(&two, "solids[1].name", "already the name");
        let many = format!("{ball}radius = 0.05\n").repeat(MAX_SOLIDS + 1);
        refused(&many, "solids", "at most 8");
        refused("[[probes]]\nposition = [2, 0, 0]", "probes[0].position", "outside the domain");
        let mesh = "[[solids]]\nshape = \"mesh\"\nposition = [0.5, 0.5, 0.5]\n";
        refused(mesh, "solids[0].file", "required for shape = \"mesh\"");
        refused(&format!("{mesh}file = \"no/such.obj\""), "solids[0].file", "cannot read it as OBJ");
        let bowl = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/meshes/bowl.obj");
        refused(
            &format!("{mesh}file = {bowl:?}\nresolution = 16\nradius = 1"),
            "solids[0].radius",
            "takes its shape from its file",
        );
        refused(&format!("{mesh}file = {bowl:?}\nresolution = 4"), "solids[0].resolution", "[8, 256]");
        refused(&format!("{ball}radius = 0.1\nscale = 2"), "solids[0].scale", "only applies to shape = \"mesh\"");
        let open = std::env::temp_dir().join(format!("tamshy-open-{}.obj", std::process::id()));
        std::fs::write(&open, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        refused(&format!("{mesh}file = {:?}", open.display().to_string()), "solids[0].file", "not closed");
        let scene = with(&format!("{mesh}file = {bowl:?}\nscale = 0.5\nresolution = 16")).unwrap();
        assert_eq!(scene.solids[0].shape.name(), "mesh");
        let scene = with(&format!("{ball}radius = 0.1\nrotation = [0, 90, 0]\n[[probes]]\nposition = [0.2, 0.2, 0.2]"))
            .unwrap();
        assert_eq!(scene.solids[0].name, "sphere0");
        assert_eq!(scene.probes[0].name, "probe0");
        assert!((scene.solids[0].rotation * DVec3::X - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
    }

    /// Along a periodic axis a solid must look the same from both faces: one cut by a face is
    /// refused with the faces named; one clear of them, or spanning the period unchanged, is not.
    #[test]
    fn a_solid_cut_by_a_periodic_face_is_refused() {
        let periodic = MINIMAL.replace("max = [1, 1, 1]", "max = [1, 1, 1]\nperiodic = [\"x\"]");
        let with = |solid: &str| Scene::from_toml_str(&format!("{periodic}\n[[solids]]\n{solid}"), "m.toml");
        let e = with("shape = \"sphere\"\nposition = [0.05, 0.3, 0.3]\nradius = 0.1").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("solids[0]"), "{e}");
        assert!(e.to_string().contains("periodic x faces") && e.to_string().contains("m.toml"), "{e}");
        // The sphere's surface is 0.25 m from the x faces, more than h = 0.2 m.
        assert!(with("shape = \"sphere\"\nposition = [0.5, 0.3, 0.3]\nradius = 0.25").is_ok());
        let e = with("shape = \"plane\"\nposition = [0.5, 0, 0]\nnormal = [-1, 0, 0]").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("solids[0]"), "{e}");
        assert!(with("shape = \"plane\"\nposition = [0, 0.05, 0]\nnormal = [0, 1, 0]").is_ok());
        // A bar through the whole period along x is the same at both faces.
        assert!(with("shape = \"box\"\nposition = [0.5, 0.3, 0.3]\nsize = [3, 0.1, 0.1]").is_ok());
    }

    #[test]
    fn too_many_force_fields_are_refused() {
        let field = "\n[[forces.fields]]\nkind = \"uniform\"\nacceleration = [0, 1, 0]\n";
        let text = format!("{MINIMAL}{}", field.repeat(MAX_FORCE_FIELDS + 1));
        let e = Scene::from_toml_str(&text, "m.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("forces.fields"), "{e}");
        let text = format!("{MINIMAL}{}", field.repeat(MAX_FORCE_FIELDS));
        assert_eq!(Scene::from_toml_str(&text, "m.toml").unwrap().forces.fields.len(), MAX_FORCE_FIELDS);
    }

    #[test]
    fn dt_only_with_fixed_mode() {
        let adaptive = format!("{MINIMAL}\n[time]\ndt = 1e-4\n");
        assert_eq!(Scene::from_toml_str(&adaptive, "m").unwrap_err().key.as_deref(), Some("time.dt"));
        let fixed = format!("{MINIMAL}\n[time]\nmode = \"fixed\"\n");
        let e = Scene::from_toml_str(&fixed, "m").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("time.dt"));
        assert!(e.message.contains("required"), "{e}");
    }
}
