//! The validated scene: what the simulation is built from. Parsing and validation live in
//! `file.rs`; every value here has already been checked against its allowed range.

use crate::boundary::PeriodicBox;
pub use crate::boundary::{Solid, SolidShape};
pub use crate::flow::{Drain, EmissionRate, Emitter, Flow};
use crate::kernel::KernelKind;
use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Display name (`name`, defaults to the file stem).
    pub name: String,
    /// Simulated seconds a plain `tamshy run` covers (`end_time`).
    pub end_time: f64,
    pub domain: Domain,
    pub fluid: Fluid,
    pub solver: Solver,
    pub viscosity: Viscosity,
    pub forces: Forces,
    pub time: TimeControl,
    pub limits: Limits,
    /// Obstacles and containers (`[[solids]]`), at most `MAX_SOLIDS`.
    pub solids: Vec<Solid>,
    /// Points where the fluid's pressure is sampled (`[[probes]]`).
    pub probes: Vec<Probe>,
    /// Emitters, drains and the capacity they need (`[flow]`); empty in a closed scene.
    pub flow: Flow,
    /// Where the domain's lower corner lies in the scene file's coordinates. Every position of
    /// the scene (domain, blocks, force fields) is stored relative to it, so the simulation's f32
    /// positions resolve the spacing wherever the file places the domain; what a user reads
    /// (exports, diagnostics) adds it back.
    pub origin: DVec3,
}

impl Scene {
    /// The scene with every position relative to the domain's lower corner, that corner in
    /// `origin`. A scene already there (the lower corner at 0) is returned unchanged, bit for bit.
    pub(crate) fn relative_to_domain(mut self) -> Scene {
        let shift = self.domain.min;
        if shift == DVec3::ZERO {
            return self;
        }
        self.origin += shift;
        self.domain.min -= shift;
        self.domain.max -= shift;
        for block in &mut self.fluid.blocks {
            match &mut block.shape {
                Shape::Box { min, max } => {
                    *min -= shift;
                    *max -= shift;
                }
                Shape::Sphere { center, .. } => *center -= shift,
            }
        }
        let shift_region = |region: &mut Option<(DVec3, DVec3)>| {
            if let Some((min, max)) = region {
                *min -= shift;
                *max -= shift;
            }
        };
        for field in &mut self.forces.fields {
            match field {
                ForceField::Uniform { region, .. } | ForceField::Damping { region, .. } => shift_region(region),
                ForceField::Point { center, .. } => *center -= shift,
            }
        }
        for solid in &mut self.solids {
            solid.position -= shift;
        }
        for probe in &mut self.probes {
            probe.position -= shift;
        }
        for emitter in &mut self.flow.emitters {
            emitter.position -= shift;
        }
        for drain in &mut self.flow.drains {
            drain.min -= shift;
            drain.max -= shift;
        }
        self
    }
}

/// A pressure probe: the fluid's pressure interpolated at a point every frame (`[[probes]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Its column in `tamshy run --probes` and its row in the report.
    pub name: String,
    pub position: DVec3,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridKind {
    /// One cell per h³ of the domain box: no collisions, memory grows with the box volume.
    Dense,
    /// Cells hashed into a table of a power-of-two size ≥ 2N: for sparse or unbounded scenes.
    Hash,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub min: DVec3,
    pub max: DVec3,
    pub grid: GridKind,
    /// Fraction of the normal velocity kept when a particle is pushed back from a wall, [0, 1].
    pub restitution: f64,
    /// Fraction of the tangential velocity removed at a wall contact, [0, 1].
    pub friction: f64,
    /// Per axis: the two faces are joined (what leaves through one enters through the other, and
    /// particles interact across them) instead of being walls.
    pub periodic: [bool; 3],
    /// The walls hold the fluid at rest: the Laplacian viscosity sees them as fluid whose velocity
    /// is the particle's mirrored through the wall (Morris et al. 1997). Off: free slip.
    pub no_slip: bool,
}

impl Domain {
    /// Length of the box along each axis.
    pub fn size(&self) -> DVec3 {
        self.max - self.min
    }

    /// The box with its periodic axes.
    pub fn periodic_box(&self) -> PeriodicBox {
        PeriodicBox { min: self.min, size: self.size(), axes: self.periodic }
    }

    /// `x` moved into the box: wrapped along periodic axes, clamped onto the walls otherwise.
    pub fn bring_inside(&self, x: DVec3) -> DVec3 {
        let wrapped = self.periodic_box().wrap(x);
        let clamped = wrapped.clamp(self.min, self.max);
        DVec3::select(glam::BVec3::from(self.periodic), wrapped, clamped)
    }

    /// Whether `shape` spans the box along `axis` (to rounding of hand-written corners).
    pub fn is_filled_by(&self, shape: &Shape, axis: usize) -> bool {
        let (min, max) = shape.bounding_box();
        let tolerance = 1e-9 * self.size()[axis];
        min[axis] <= self.min[axis] + tolerance && max[axis] >= self.max[axis] - tolerance
    }

    /// Whether any axis is periodic.
    pub fn has_periodic_axis(&self) -> bool {
        self.periodic.contains(&true)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box { min: DVec3, max: DVec3 },
    Sphere { center: DVec3, radius: f64 },
}

impl Shape {
    /// Whether the two shapes share a region deeper than `tolerance` (touching faces do not).
    pub fn overlaps(&self, other: &Shape, tolerance: f64) -> bool {
        match (self, other) {
            (Shape::Box { min: a0, max: a1 }, Shape::Box { min: b0, max: b1 }) => {
                (a1.min(*b1) - a0.max(*b0)).min_element() > tolerance
            }
            (Shape::Sphere { center: c, radius: r }, Shape::Sphere { center: d, radius: s }) => {
                c.distance(*d) < r + s - tolerance
            }
            (Shape::Box { min, max }, Shape::Sphere { center, radius })
            | (Shape::Sphere { center, radius }, Shape::Box { min, max }) => {
                center.clamp(*min, *max).distance(*center) < radius - tolerance
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct FluidBlock {
    pub shape: Shape,
    pub velocity: DVec3,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Fluid {
    /// Lattice spacing of the initial particles (m).
    pub spacing: f64,
    pub rest_density: f64,
    /// Random displacement of each initial particle, as a fraction of `spacing`, [0, 0.5).
    pub jitter: f64,
    pub seed: u64,
    pub blocks: Vec<FluidBlock>,
}

/// The pressure solver a scene asks for (`solver.method` with its keys). What every layer needs
/// to know of it (the sound speed, the state equation's factor) is derived here and nowhere
/// else; the GPU implementation of each method is in src/sim/solver/, its f64 twin in
/// src/reference/.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverMethod {
    /// The seed's state equation p = k (ρ − ρ0), `stiffness` k in m²/s² (so c0 = √k).
    Sesph { stiffness: f64 },
    /// Tait's equation p = B((ρ/ρ0)^7 − 1), B = ρ0 c0² / 7.
    Wcsph { sound_speed: f64 },
    /// Divergence-free SPH (Bender & Koschier 2015/2017): no equation of state; the pressure is
    /// solved each step so that the density stays at ρ0 and its rate at zero (src/sim/solver/dfsph.rs).
    Dfsph(IterativeSolve),
    /// Position Based Fluids (Macklin & Müller 2013): no equation of state; each step the
    /// positions the last step predicted are projected onto the density constraint ρ = ρ0 by a
    /// GPU-decided iteration, and the velocities follow the projection (src/sim/solver/pbf.rs).
    Pbf(PositionBased),
}

/// The iteration limits of a solver that iterates to a tolerance (`solver.tolerance`, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterativeSolve {
    /// The density solve stops once the mean compression ρ/ρ0 − 1 it predicts is at most this.
    pub tolerance: f64,
    /// The divergence solve stops once the mean dρ/dt dt / ρ0 is at most this.
    pub divergence_tolerance: f64,
    /// Iterations each solve runs at least and at most.
    pub min_iterations: u32,
    pub max_iterations: u32,
    /// The Jacobi relaxation ω, (0, 1].
    pub relaxation: f64,
}

impl Default for IterativeSolve {
    fn default() -> Self {
        Self { tolerance: 1e-3, divergence_tolerance: 1e-3, min_iterations: 2, max_iterations: 30, relaxation: 0.5 }
    }
}

/// PBF's keys (`solver.method = "pbf"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionBased {
    /// The projection stops once the mean compression max(ρ/ρ0 − 1, 0) is at most this.
    pub tolerance: f64,
    /// Iterations it runs at least and at most (equal: a fixed count).
    pub min_iterations: u32,
    pub max_iterations: u32,
    /// ε, the constraint's softening, as a share of a rest particle's Σ_k |∇_k C|² (so that it
    /// does not depend on the spacing or the kernel): λ = C / (Σ_k |∇_k C|² + ε S0).
    pub relaxation: f64,
    /// k of the tensile-instability term s_corr = k (W(r)/W(Δq))^4 (in units of the constraint's
    /// response to a full compression, 1/S0); 0 leaves it out.
    pub tensile_strength: f64,
    /// Δq / h of s_corr.
    pub tensile_distance: f64,
    /// c of the XSPH velocity smoothing v_i += c Σ_j V W_ij (v_j − v_i); 0 leaves the pass out.
    pub xsph: f64,
    /// ε of the vorticity confinement a = ε (N × ω) (m/s); 0 leaves it out.
    pub vorticity_confinement: f64,
}

impl Default for PositionBased {
    fn default() -> Self {
        Self {
            tolerance: 1e-3,
            min_iterations: 2,
            max_iterations: 6,
            relaxation: 1.0,
            tensile_strength: 0.0,
            tensile_distance: 0.2,
            xsph: 0.01,
            vorticity_confinement: 0.0,
        }
    }
}

impl SolverMethod {
    /// Every method's `solver.method` name, in the report's order.
    pub const NAMES: [&'static str; 4] = ["sesph", "wcsph", "dfsph", "pbf"];

    /// The `solver.method` name.
    pub fn name(&self) -> &'static str {
        match self {
            SolverMethod::Sesph { .. } => "sesph",
            SolverMethod::Wcsph { .. } => "wcsph",
            SolverMethod::Dfsph(_) => "dfsph",
            SolverMethod::Pbf(_) => "pbf",
        }
    }

    /// Whether pressure comes from an equation of state (SESPH, WCSPH) rather than a solve.
    pub fn has_sound_speed(&self) -> bool {
        matches!(self, SolverMethod::Sesph { .. } | SolverMethod::Wcsph { .. })
    }

    /// The method called `name` at the sound speed `c0`: the same stiffness for every method
    /// (SESPH: k = c0², since p = k(ρ − ρ0) = c²(ρ − ρ0)), so that the report compares like with
    /// like; DFSPH and PBF, which have no sound speed, with their defaults.
    pub fn named(name: &str, c0: f64) -> Option<Self> {
        match name {
            "sesph" => Some(SolverMethod::Sesph { stiffness: c0 * c0 }),
            "wcsph" => Some(SolverMethod::Wcsph { sound_speed: c0 }),
            "dfsph" => Some(SolverMethod::Dfsph(IterativeSolve::default())),
            "pbf" => Some(SolverMethod::Pbf(PositionBased::default())),
            _ => None,
        }
    }

    /// Numerical sound speed c0: given for WCSPH, √k for SESPH, 0 for DFSPH and PBF
    /// (incompressible: their time step follows the flow speed alone).
    pub fn sound_speed(&self) -> f64 {
        match *self {
            SolverMethod::Sesph { stiffness } => stiffness.sqrt(),
            SolverMethod::Wcsph { sound_speed } => sound_speed,
            SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => 0.0,
        }
    }

    /// The state equation's factor: k (SESPH) or B = ρ0 c0² / 7 (Tait); DFSPH and PBF have none (0).
    pub fn pressure_coefficient(&self, rest_density: f64) -> f64 {
        match *self {
            SolverMethod::Sesph { stiffness } => stiffness,
            SolverMethod::Wcsph { sound_speed } => rest_density * sound_speed * sound_speed / 7.0,
            SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => 0.0,
        }
    }

    /// One line for logs, e.g. "WCSPH c0 = 35 m/s".
    pub fn describe(&self) -> String {
        match *self {
            SolverMethod::Sesph { stiffness } => format!("SESPH k = {}", crate::show::number(stiffness)),
            SolverMethod::Wcsph { sound_speed } => format!("WCSPH c0 = {} m/s", crate::show::number(sound_speed)),
            SolverMethod::Dfsph(solve) => format!(
                "DFSPH tolerance {} %, divergence {} %",
                crate::show::number(solve.tolerance * 100.0),
                crate::show::number(solve.divergence_tolerance * 100.0)
            ),
            SolverMethod::Pbf(solve) => format!(
                "PBF tolerance {} %, {}-{} iterations",
                crate::show::number(solve.tolerance * 100.0),
                solve.min_iterations,
                solve.max_iterations
            ),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solver {
    pub method: SolverMethod,
    pub clamp_negative_pressure: bool,
    pub kernel: KernelKind,
    /// Support radius h as a multiple of the particle spacing.
    pub support: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity {
    /// Kinematic viscosity ν (m²/s) of the Laplacian term (seed eq. 6); 0 leaves the term out.
    pub kinematic: f64,
    /// Monaghan's artificial viscosity α; 0 leaves the term out.
    pub artificial: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ForceField {
    /// Constant acceleration inside an axis-aligned region (everywhere when no region is given).
    Uniform { acceleration: DVec3, region: Option<(DVec3, DVec3)> },
    /// Radial acceleration toward `center` (negative strength pushes away) within `radius`,
    /// falling linearly to zero at the radius.
    Point { center: DVec3, strength: f64, radius: f64 },
    /// Linear drag a = −rate v inside an axis-aligned region (everywhere when none is given): takes
    /// the energy out of a start-up transient, so a scene can settle to its static state fast.
    Damping { rate: f64, region: Option<(DVec3, DVec3)> },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Forces {
    pub gravity: DVec3,
    pub fields: Vec<ForceField>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepMode {
    /// dt from the CFL, viscous and force conditions, clamped to [dt_min, dt_max].
    Adaptive,
    /// Every step uses `dt` (still clamped by nothing: the user asked for it).
    Fixed { dt: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeControl {
    pub mode: StepMode,
    /// CFL number λ in dt ≤ λ h / (c0 + v_max), (0, 1].
    pub cfl: f64,
    pub dt_min: f64,
    pub dt_max: f64,
    /// Interval between statistics rows / frames (s).
    pub frame_interval: f64,
}

/// What the step treats as going wrong, and the optional speed cap (`[limits]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest ρ/ρ0 − 1 a step may reach; above it, while still growing, dt is halved for the
    /// next steps.
    pub max_density_error: f64,
    /// Largest speed as a multiple of the sound speed; above it dt is halved for the next steps.
    pub max_mach: f64,
    /// Speeds are clamped to this (m/s); `None` leaves them alone (the default for physics runs;
    /// `tamshy view` sets 0.5 c0 where a scene has none).
    pub velocity_cap: Option<f64>,
}

impl Default for Limits {
    fn default() -> Self {
        Self { max_density_error: 0.2, max_mach: 1.0, velocity_cap: None }
    }
}
