//! f64 CPU reference of exactly the SPH equations the GPU passes implement. It is the truth the
//! WGSL passes are tested against, and the CPU baseline the GPU path is benchmarked against, so it
//! favours plain, auditable code that is still O(N · neighbours) per step.
//!
//! Notation: h is the kernel's support radius, m the particle mass, ρ0 the rest density,
//! x_ij = x_i − x_j, v_ij = v_i − v_j, r = |x_ij|, ∇W = W'(r) x_ij / r.
//!
//! - density   ρ_i = Σ_j m W(r_ij), the particle itself included (W(0));
//! - pressure  SESPH p = k (ρ − ρ0), WCSPH p = B((ρ/ρ0)^7 − 1) with B = ρ0 c0² / 7, optionally
//!   clamped at 0;
//! - pressure acceleration, SESPH (seed eq. 4 / ρ_i, the pair's pressures summed, not averaged,
//!   so that it is ∇p)  a_i −= g (m / ρ_i) Σ_j (p_i + p_j) / ρ_j ∇W;
//!   WCSPH (Becker & Teschner 2007)  a_i −= g m Σ_j (p_i/ρ_i² + p_j/ρ_j²) ∇W, g the scene's
//!   gradient calibration (`Scene::gradient_calibration`), which also scales the walls' push;
//! - Laplacian viscosity (seed eq. 6), μ = ν ρ0 c  a_i += (μ m / ρ_i) Σ_j (v_j − v_i) / ρ_j L(r), c the
//!   scene's lattice calibration (`Scene::viscosity_calibration`);
//! - Monaghan artificial viscosity for approaching pairs (v_ij · x_ij < 0):
//!   μ_ij = h v_ij·x_ij / (r² + 0.01 h²), Π_ij = −α c0 μ_ij / ρ̄_ij, a_i −= m Σ_j Π_ij ∇W;
//! - box walls (src/boundary, mirrored fluid beyond each wall): ρ_i = m Σ_j W / (1 − Σ_walls Φ(d)),
//!   a_i += ((p_i + p̄_i) / ρ_i) Σ_walls Γ(d) n̂ + hydrostatic(g) with p̄_i the Shepard pressure
//!   Σ_j V_j p_j W_ij / Σ_j V_j W_ij (V_j = m/ρ_j, i included), and with no-slip walls
//!   a_i −= (μ / ρ_i) Σ_walls Λ(d) v_i (the corners' overlaps as in `WallTable::box_terms`);
//! - solids (src/boundary/solids): each the box walls' mirrored fluid beyond the plane tangent to
//!   its nearest surface point, the same density, push, hydrostatic extrapolation and drag at the
//!   distance from it; solids and walls combine by the product rule (coverage
//!   1 − (1 − c_walls) Π_s (1 − Φ_s), each one's push and drag scaled by the others' 1 − c), and
//!   the loads on each solid are the reaction of its share, the push's normal part and the drag:
//!   F_s = −Σ_i m ((a_i^s · n̂) n̂ + drag_i^s);
//! - periodic axes: x_ij is the separation from j's nearest image, and no walls;
//! - the vorticity ω_i = g V Σ_j v_ij × ∇W_ij (V = m/ρ0), for the colour mode and PBF's
//!   confinement (vorticity.rs);
//! - gravity and force fields, then symplectic Euler, wrapping, wall reflection and the solids'
//!   correction (back to where the step entered a solid).
//!
//! Pairs closer than 1e-6 h are left out of every force term (x_ij / r is undefined for them) but
//! still count in the density.

/// `$body` with `$evaluator` the Evaluator of `params`' kernel: one dispatch to a concrete
/// kernel type, so that the per-pair kernel calls inline.
macro_rules! with_kernel {
    ($params:expr, |$evaluator:ident| $body:expr) => {{
        let params = $params;
        let h = params.h;
        match params.kernel {
            $crate::kernel::KernelKind::Muller => {
                let $evaluator = $crate::reference::Evaluator::new(params, $crate::kernel::Muller::new(h));
                $body
            }
            $crate::kernel::KernelKind::CubicSpline => {
                let $evaluator = $crate::reference::Evaluator::new(params, $crate::kernel::CubicSpline::new(h));
                $body
            }
            $crate::kernel::KernelKind::WendlandC2 => {
                let $evaluator = $crate::reference::Evaluator::new(params, $crate::kernel::WendlandC2::new(h));
                $body
            }
        }
    }};
}

pub mod dfsph;
mod neighbours;
pub mod pbf;
#[cfg(test)]
mod tests;
mod vorticity;

pub use crate::boundary::PeriodicBox;
pub use neighbours::{NeighbourList, BRUTE_FORCE_BELOW};
pub use vorticity::vorticity;

use crate::boundary::solids::{SolidLoad, SolidTerms, SolidWalls};
use crate::boundary::{Solid, WallTerms};
use crate::kernel::{KernelKind, SmoothingKernel};
use crate::scene::{ForceField, Scene, SolverMethod, StepMode, TimeControl, Viscosity};
use glam::DVec3;
use std::borrow::Cow;

/// Pairs closer than this fraction of h are skipped in the force terms.
const MIN_PAIR_DISTANCE: f64 = 1e-6;
/// The ε h² in the artificial viscosity's denominator (Monaghan 1992), keeping μ_ij finite.
const ARTIFICIAL_EPSILON: f64 = 0.01;

/// Everything the equations need, as plain values (no GPU or scene-file types).
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceParams {
    pub kernel: KernelKind,
    /// Support radius (m).
    pub h: f64,
    /// Mass of every particle (kg).
    pub mass: f64,
    pub rest_density: f64,
    /// The pressure solver (SESPH or WCSPH: its equation of state and pair form).
    pub method: SolverMethod,
    pub clamp_negative_pressure: bool,
    pub viscosity: Viscosity,
    pub gravity: DVec3,
    pub fields: Vec<ForceField>,
    pub domain_min: DVec3,
    pub domain_max: DVec3,
    /// Fraction of the normal velocity kept (reversed) at a wall.
    pub restitution: f64,
    /// Fraction of the tangential velocity removed at a wall.
    pub friction: f64,
    pub time: TimeControl,
    /// The walls' kernel integrals, the same tables the GPU interpolates: the plane's (the box
    /// walls' and the solids' flat faces') and each sphere's own.
    pub walls: SolidWalls,
    /// Factor on μ = ν ρ0 making the viscous sum exact on the rest lattice (1: none).
    pub viscosity_calibration: f64,
    /// Factor on the pressure acceleration making the gradient exact on the rest lattice (1: none).
    pub gradient_calibration: f64,
    /// Axes whose faces are joined instead of walled.
    pub periodic: [bool; 3],
    /// Walls and solids hold the fluid at rest through the Laplacian viscosity.
    pub no_slip: bool,
    /// The solids where the step sees them (`at_time`; a solid at rest as the scene has it).
    pub solids: Vec<Solid>,
    /// The scene's solids with their scripts (relative to the domain's lower corner, as the scene
    /// stores them): the correction meets a moving one where it is along a step.
    pub scripts: Vec<Solid>,
    /// The fastest a scripted solid's point moves (`Scene::solid_speed_bound`): the CFL condition's
    /// floor on v_max.
    pub solid_speed: f64,
    /// S0, a rest particle's Σ_k |∇_k C|² (`Scene::rest_constraint_diagonal`), PBF's scale.
    pub rest_constraint_diagonal: f64,
}

impl ReferenceParams {
    /// The parameters of `scene`, given its support radius `h` and particle mass (which the
    /// simulation derives, so they are taken as values rather than recomputed here).
    pub fn from_scene(scene: &Scene, h: f64, mass: f64) -> Self {
        Self {
            kernel: scene.solver.kernel,
            h,
            mass,
            rest_density: scene.fluid.rest_density,
            method: scene.solver.method,
            clamp_negative_pressure: scene.solver.clamp_negative_pressure,
            viscosity: scene.viscosity,
            gravity: scene.forces.gravity,
            fields: scene.forces.fields.clone(),
            domain_min: scene.domain.min,
            domain_max: scene.domain.max,
            restitution: scene.domain.restitution,
            friction: scene.domain.friction,
            time: scene.time,
            walls: SolidWalls::new(scene.solver.kernel, h, scene.fluid.spacing, &scene.solids),
            viscosity_calibration: scene.viscosity_calibration(),
            gradient_calibration: scene.gradient_calibration(),
            periodic: scene.domain.periodic,
            no_slip: scene.domain.no_slip,
            solids: scene.solids.iter().map(|s| s.at(0.0)).collect(),
            scripts: scene.solids.clone(),
            solid_speed: scene.solid_speed_bound(),
            rest_constraint_diagonal: scene.rest_constraint_diagonal(),
        }
    }

    /// These parameters with the solids where their scripts have them at time `t` (these
    /// themselves when no solid moves).
    pub fn at_time(&self, t: f64) -> Cow<'_, ReferenceParams> {
        if self.scripts.iter().all(|s| s.motion.is_static()) {
            return Cow::Borrowed(self);
        }
        Cow::Owned(ReferenceParams { solids: self.scripts.iter().map(|s| s.at(t)).collect(), ..self.clone() })
    }

    /// The domain box and its periodic axes.
    pub fn periodic_box(&self) -> PeriodicBox {
        PeriodicBox { min: self.domain_min, size: self.domain_max - self.domain_min, axes: self.periodic }
    }

    /// Numerical sound speed c0 (`SolverMethod::sound_speed`).
    pub fn sound_speed(&self) -> f64 {
        self.method.sound_speed()
    }

    /// The equation of state, clamped at zero when asked (clamping removes the tensile
    /// attraction that makes free surfaces clump).
    pub fn pressure_at(&self, density: f64) -> f64 {
        let rho0 = self.rest_density;
        let coefficient = self.method.pressure_coefficient(rho0);
        let p = match self.method {
            SolverMethod::Sesph { .. } => coefficient * (density - rho0),
            SolverMethod::Wcsph { .. } => coefficient * ((density / rho0).powi(7) - 1.0),
            // Solved for, not a law of the density (dfsph.rs, pbf.rs).
            SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => 0.0,
        };
        if self.clamp_negative_pressure {
            p.max(0.0)
        } else {
            p
        }
    }

    /// The pair's pressure weight on m ∇W_ij in a_i: SESPH (seed eq. 4 / ρ_i with the pair's
    /// pressures summed) (p_i + p_j) / (ρ_i ρ_j); WCSPH the variational p_i/ρ_i² + p_j/ρ_j² (Becker &
    /// Teschner 2007), which conserves energy. The seed's mean (p_i + p_j) / 2 gives ∇p / 2, since
    /// Σ_j (m/ρ_j) ∇W_ij ≈ 0: its fluid settles at twice the hydrostatic pressure.
    pub fn pair_pressure(&self, p_i: f64, rho_i: f64, p_j: f64, rho_j: f64) -> f64 {
        match self.method {
            SolverMethod::Sesph { .. } => (p_i + p_j) / (rho_i * rho_j),
            SolverMethod::Wcsph { .. } | SolverMethod::Dfsph(_) | SolverMethod::Pbf(_) => {
                p_i / (rho_i * rho_i) + p_j / (rho_j * rho_j)
            }
        }
    }

    /// Gravity plus every force field acting at `x`.
    pub fn external_acceleration(&self, x: DVec3, v: DVec3) -> DVec3 {
        self.fields.iter().fold(self.gravity, |a, field| a + field_acceleration(field, x, v))
    }
}

/// The acceleration one force field gives a particle at `x` moving at `v`.
pub fn field_acceleration(field: &ForceField, x: DVec3, v: DVec3) -> DVec3 {
    // Regions are inclusive on both faces.
    let inside =
        |region: Option<(DVec3, DVec3)>| region.is_none_or(|(min, max)| x.cmpge(min).all() && x.cmple(max).all());
    match *field {
        ForceField::Uniform { acceleration, region } => {
            if inside(region) {
                acceleration
            } else {
                DVec3::ZERO
            }
        }
        ForceField::Damping { rate, region } => {
            if inside(region) {
                -rate * v
            } else {
                DVec3::ZERO
            }
        }
        ForceField::Point { center, strength, radius } => {
            let d = center - x;
            let dist = d.length();
            // At the centre the direction is undefined (and the pull would be strength anyway).
            if dist < radius && dist > MIN_PAIR_DISTANCE * radius {
                d * (strength * (1.0 - dist / radius) / dist)
            } else {
                DVec3::ZERO
            }
        }
    }
}

/// Per-particle results of one evaluation of the equations.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    pub density: Vec<f64>,
    pub pressure: Vec<f64>,
    /// Total acceleration: pressure, both viscosities, gravity and fields.
    pub acceleration: Vec<DVec3>,
    /// m × (pressure + viscosity accelerations): pairwise antisymmetric, so it sums to zero.
    pub internal_force: Vec<DVec3>,
    /// The force and torque on each solid, in the scene's order.
    pub solid_loads: Vec<SolidLoad>,
}

/// Densities, pressures and accelerations of the particles, with the neighbours searched here.
pub fn evaluate(params: &ReferenceParams, positions: &[DVec3], velocities: &[DVec3]) -> Evaluation {
    let neighbours = NeighbourList::build_periodic(positions, params.h, &params.periodic_box());
    evaluate_with(params, &neighbours, positions, velocities)
}

/// As [`evaluate`], with neighbours already found (they must be those within `params.h`).
pub fn evaluate_with(
    params: &ReferenceParams,
    neighbours: &NeighbourList,
    positions: &[DVec3],
    velocities: &[DVec3],
) -> Evaluation {
    assert_eq!(positions.len(), velocities.len(), "one velocity per position");
    assert_eq!(neighbours.len(), positions.len(), "neighbour list built for these positions");
    with_kernel!(params, |evaluator| evaluator.run(neighbours, positions, velocities))
}

/// The equations specialised to one kernel.
struct Evaluator<'a, K> {
    params: &'a ReferenceParams,
    kernel: K,
    /// Dynamic viscosity μ = ν ρ0 of the Laplacian term.
    mu: f64,
    /// α c0 of the artificial viscosity.
    alpha_c0: f64,
}

impl<'a, K: SmoothingKernel> Evaluator<'a, K> {
    fn new(params: &'a ReferenceParams, kernel: K) -> Self {
        Self {
            params,
            kernel,
            mu: params.viscosity.kinematic * params.rest_density * params.viscosity_calibration,
            alpha_c0: params.viscosity.artificial * params.sound_speed(),
        }
    }

    fn run(&self, neighbours: &NeighbourList, positions: &[DVec3], velocities: &[DVec3]) -> Evaluation {
        let density = self.densities(neighbours, positions);
        let pressure: Vec<f64> = density.iter().map(|&rho| self.params.pressure_at(rho)).collect();
        let m = self.params.mass;
        let internal: Vec<Internal> = (0..positions.len())
            .map(|i| self.internal_acceleration(i, neighbours.of(i), positions, velocities, &density, &pressure))
            .collect();
        let calibration = self.params.gradient_calibration;
        let g = self.params.gravity;
        let mut solid_loads = vec![SolidLoad::default(); self.params.solids.len()];
        let acceleration = (0..positions.len())
            .map(|i| {
                let (x, v, rho) = (positions[i], velocities[i], density[i]);
                let (walls, solids, shares) = self.boundary_terms(x);
                let Internal { pressure: fluid_pressure, viscous, shepard_pressure } = internal[i];
                let wall_push = walls.push * ((pressure[i] + shepard_pressure) / rho) + walls.hydrostatic(g);
                let solids_left = 1.0 - solids.missing;
                let walls_left = 1.0 - walls.missing;
                for ((load, share), solid) in solid_loads.iter_mut().zip(&shares).zip(&self.params.solids) {
                    let share = share.scaled(walls_left);
                    let surface = solid.surface(x);
                    let n = surface.normal;
                    let force =
                        -m * calibration * share.push_acceleration(pressure[i], shepard_pressure, rho).dot(n) * n;
                    let viscous = -m * self.drag(v, rho, share.drag, share.dragged);
                    let contact = x - surface.normal * surface.distance;
                    load.pressure_force += force;
                    load.viscous_force += viscous;
                    load.torque += (contact - solid.position).cross(force + viscous);
                }
                let push =
                    wall_push * solids_left + solids.push_acceleration(pressure[i], shepard_pressure, rho) * walls_left;
                calibration * (fluid_pressure + push)
                    + viscous
                    + self.boundary_drag(v, rho, &walls, &solids)
                    + self.params.external_acceleration(x, v)
            })
            .collect();
        let internal: Vec<DVec3> = internal.iter().map(|a| calibration * a.pressure + a.viscous).collect();
        let internal_force = internal.iter().map(|&a| m * a).collect();
        Evaluation { density, pressure, acceleration, internal_force, solid_loads }
    }

    fn densities(&self, neighbours: &NeighbourList, positions: &[DVec3]) -> Vec<f64> {
        let m = self.params.mass;
        let self_weight = self.kernel.w(0.0);
        let periodic = self.params.periodic_box();
        (0..positions.len())
            .map(|i| {
                let xi = positions[i];
                let sum: f64 = neighbours
                    .of(i)
                    .iter()
                    .map(|&j| self.kernel.w(periodic.separation(xi, positions[j as usize]).length()))
                    .sum();
                let (walls, solids, _) = self.boundary_terms(xi);
                m * (self_weight + sum) / ((1.0 - walls.missing) * (1.0 - solids.missing))
            })
            .collect()
    }

    /// The no-slip drag −μ (w v − Σ w_s u_s) / ρ on a particle of velocity v and density ρ whose
    /// kernel meets walls and solids of drag weight w, `dragged` their weights times their walls'
    /// velocities (zero at rest); none without no-slip or viscosity.
    fn drag(&self, v: DVec3, rho: f64, weight: f64, dragged: DVec3) -> DVec3 {
        if self.params.no_slip && self.mu > 0.0 {
            v * (-self.mu * weight / rho) + dragged * (self.mu / rho)
        } else {
            DVec3::ZERO
        }
    }

    /// The drag of the box walls and the solids together, each scaled by the kernel the other
    /// leaves.
    fn boundary_drag(&self, v: DVec3, rho: f64, walls: &WallTerms, solids: &SolidTerms) -> DVec3 {
        let weight = walls.drag * (1.0 - solids.missing) + solids.drag * (1.0 - walls.missing);
        self.drag(v, rho, weight, solids.dragged * (1.0 - walls.missing))
    }

    /// The box walls' terms at x, the solids' together, and each solid's share.
    fn boundary_terms(&self, x: DVec3) -> (WallTerms, SolidTerms, Vec<SolidTerms>) {
        let p = self.params;
        let walls = p.walls.plane.box_terms(x, p.domain_min, p.domain_max, p.h, p.periodic);
        let (solids, shares) = p.walls.solids_terms(&p.solids, x, p.h, p.gravity);
        (walls, solids, shares)
    }

    /// The fluid's pressure and viscosity accelerations of particle `i`, and its Shepard pressure.
    fn internal_acceleration(
        &self,
        i: usize,
        neighbours: &[u32],
        positions: &[DVec3],
        velocities: &[DVec3],
        density: &[f64],
        pressure: &[f64],
    ) -> Internal {
        let h = self.params.h;
        let (xi, vi, rho_i, p_i) = (positions[i], velocities[i], density[i], pressure[i]);
        let viscous = self.mu > 0.0;
        let artificial = self.alpha_c0 > 0.0;
        // Σ_j (pair pressure weight) ∇W, Σ_j v_ij / ρ_j L(r), Σ_j Π_ij ∇W.
        let (mut pressure_sum, mut viscous_sum, mut artificial_sum) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
        // Σ_j p_j W / ρ_j and Σ_j W / ρ_j, i included.
        let self_weight = self.kernel.w(0.0) / rho_i;
        let (mut shepard_pressure, mut shepard_weight) = (self_weight * p_i, self_weight);
        let periodic = self.params.periodic_box();
        for &j in neighbours {
            let j = j as usize;
            let x_ij = periodic.separation(xi, positions[j]);
            let r = x_ij.length();
            if r < MIN_PAIR_DISTANCE * h {
                continue;
            }
            let rho_j = density[j];
            let weight = self.kernel.w(r) / rho_j;
            shepard_pressure += weight * pressure[j];
            shepard_weight += weight;
            let grad = x_ij * (self.kernel.dw(r) / r);
            let v_ij = vi - velocities[j];
            pressure_sum += grad * self.params.pair_pressure(p_i, rho_i, pressure[j], rho_j);
            if viscous {
                viscous_sum += v_ij * (self.kernel.laplacian(r) / rho_j);
            }
            if artificial {
                artificial_sum += grad * self.monaghan_pi(v_ij, x_ij, r, rho_i, rho_j);
            }
        }
        let m = self.params.mass;
        // v_j − v_i = −v_ij, hence the sign of the viscous term.
        Internal {
            pressure: -pressure_sum * m,
            viscous: -viscous_sum * (self.mu * m / rho_i) - artificial_sum * m,
            shepard_pressure: shepard_pressure / shepard_weight,
        }
    }

    /// Monaghan's Π_ij: non-zero only for approaching pairs, where it acts as a bulk viscosity
    /// that damps the pressure oscillations of a weakly compressible fluid.
    fn monaghan_pi(&self, v_ij: DVec3, x_ij: DVec3, r: f64, rho_i: f64, rho_j: f64) -> f64 {
        let approach = v_ij.dot(x_ij);
        if approach >= 0.0 {
            return 0.0;
        }
        let h = self.params.h;
        let mu_ij = h * approach / (r * r + ARTIFICIAL_EPSILON * h * h);
        -self.alpha_c0 * mu_ij / (0.5 * (rho_i + rho_j))
    }
}

/// One particle's share of the fluid's own forces (before the gradient calibration).
#[derive(Clone, Copy)]
struct Internal {
    pressure: DVec3,
    viscous: DVec3,
    /// Σ_j V_j p_j W_ij / Σ_j V_j W_ij: the pressure the walls mirror.
    shepard_pressure: f64,
}

/// The time step for the state with these velocities and accelerations.
///
/// Adaptive: the smallest of the CFL condition λ h / (c0 + v_max), the viscous condition
/// 0.125 (h/2)² / ν (h/2 the smoothing length) and the force condition 0.25 √(h / a_max), clamped to [dt_min, dt_max] (dt_max
/// wins should the two cross). Fixed: the given dt, untouched.
pub fn stable_dt(params: &ReferenceParams, velocities: &[DVec3], accelerations: &[DVec3]) -> f64 {
    let time = &params.time;
    if let StepMode::Fixed { dt } = time.mode {
        return dt;
    }
    let h = params.h;
    let max_length = |vs: &[DVec3]| vs.iter().map(|v| v.length()).fold(0.0, f64::max);
    let (v_max, a_max) = (max_length(velocities), max_length(accelerations));
    let mut dt = time.cfl * h / (params.sound_speed() + v_max.max(params.solid_speed));
    let nu = params.viscosity.kinematic;
    if nu > 0.0 {
        dt = dt.min(0.125 * (0.5 * h).powi(2) / nu);
    }
    if a_max > 0.0 {
        dt = dt.min(0.25 * (h / a_max).sqrt());
    }
    dt.max(time.dt_min).min(time.dt_max)
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The time step used (s).
    pub dt: f64,
    /// Particles pushed back inside the domain (each counted once, however many walls it crossed).
    pub corrected: usize,
}

/// Particle positions and velocities at a time: the state the reference integrates.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceState {
    pub positions: Vec<DVec3>,
    pub velocities: Vec<DVec3>,
    pub time: f64,
    /// DFSPH's per-particle stiffness of the last step (density solve, divergence solve), which
    /// warm-starts the next; empty for the state-equation solvers.
    pub stiffness: Vec<[f64; 2]>,
    /// The dt of the last step (0 before the first), over which PBF's projection turns into
    /// velocity.
    pub last_dt: f64,
}

impl ReferenceState {
    /// The state at time 0.
    pub fn new(positions: Vec<DVec3>, velocities: Vec<DVec3>) -> Self {
        assert_eq!(positions.len(), velocities.len(), "one velocity per position");
        Self { positions, velocities, time: 0.0, stiffness: Vec::new(), last_dt: 0.0 }
    }

    /// One full step: evaluate, choose dt from the current state, integrate, resolve walls (for
    /// DFSPH its solves between, `dfsph::step`; PBF its projection first, `pbf::step`).
    pub fn step(&mut self, params: &ReferenceParams) -> StepReport {
        match params.method {
            SolverMethod::Dfsph(solve) => return dfsph::step(params, &solve, self).0,
            SolverMethod::Pbf(solve) => return pbf::step(params, &solve, self).0,
            SolverMethod::Sesph { .. } | SolverMethod::Wcsph { .. } => {}
        }
        let posed = params.at_time(self.time);
        let params = posed.as_ref();
        let evaluation = evaluate(params, &self.positions, &self.velocities);
        let dt = stable_dt(params, &self.velocities, &evaluation.acceleration);
        self.advance(params, &evaluation.acceleration, dt)
    }

    /// Symplectic Euler with the given accelerations (v += dt a, then x += dt v with the new v),
    /// then periodic wrapping and wall resolution; time advances by dt.
    pub fn advance(&mut self, params: &ReferenceParams, accelerations: &[DVec3], dt: f64) -> StepReport {
        assert_eq!(accelerations.len(), self.positions.len(), "one acceleration per particle");
        let mut corrected = 0;
        let periodic = params.periodic_box();
        let end = self.time + dt;
        for ((x, v), &a) in self.positions.iter_mut().zip(&mut self.velocities).zip(accelerations) {
            *v += dt * a;
            let moved = dt * *v;
            *x = periodic.wrap(*x + moved);
            let walls = resolve_walls(params, x, v);
            if resolve_solids(params, moved, (end, dt), x, v) || walls {
                corrected += 1;
            }
        }
        self.time += dt;
        self.last_dt = dt;
        StepReport { dt, corrected }
    }
}

/// Halvings of a step that find where it entered a solid (solids_correct.wgsl's).
const SOLID_ENTRY_BISECTIONS: usize = 12;
/// A particle moved out of a solid along its normal ends this fraction of h outside.
const SOLID_CLEARANCE: f64 = 1e-4;

/// Puts a particle that ended its displacement `moved` inside a solid back where it entered the
/// solid, or out along the normal if it started inside; its velocity into the solid is reversed
/// and scaled by the restitution, its tangential velocity loses the friction fraction. The
/// displacement spans `(end, span)`: the `span` seconds up to the time `end` (the step's dt, or
/// 0 within a projection); a moving solid is met at each point's time, a particle put back is
/// carried with it to `end`, and the velocity is reflected relative to the wall's
/// (solids_correct.wgsl).
pub fn resolve_solids(
    params: &ReferenceParams,
    moved: DVec3,
    (end, span): (f64, f64),
    x: &mut DVec3,
    v: &mut DVec3,
) -> bool {
    let mut corrected = false;
    for script in &params.scripts {
        let during = |f: f64| -> Cow<'_, Solid> {
            if script.motion.is_static() {
                Cow::Borrowed(script)
            } else {
                Cow::Owned(script.at(end - (1.0 - f) * span))
            }
        };
        let solid = during(1.0);
        let surface = solid.surface(*x);
        if surface.distance >= 0.0 {
            continue;
        }
        corrected = true;
        let start = *x - moved;
        let normal = if during(0.0).surface(start).distance >= 0.0 {
            let (mut outside, mut inside) = (0.0, 1.0);
            for _ in 0..SOLID_ENTRY_BISECTIONS {
                let middle = 0.5 * (outside + inside);
                if during(middle).surface(start + moved * middle).distance >= 0.0 {
                    outside = middle;
                } else {
                    inside = middle;
                }
            }
            *x = start + moved * outside;
            if span > 0.0 {
                let entered = during(outside);
                let local = entered.rotation.inverse() * (*x - entered.position);
                *x = solid.position + solid.rotation * local;
            }
            solid.surface(*x).normal
        } else {
            *x += surface.normal * (SOLID_CLEARANCE * params.h - surface.distance);
            surface.normal
        };
        let wall = solid.velocity_at(*x);
        let relative = *v - wall;
        let normal_speed = relative.dot(normal);
        let tangential = (relative - normal * normal_speed) * (1.0 - params.friction);
        let kept = if normal_speed < 0.0 { -params.restitution * normal_speed } else { normal_speed };
        *v = wall + tangential + normal * kept;
    }
    corrected
}

/// The fluid's pressure at `x` as a probe reads it: the Shepard interpolation of the particles'
/// pressures extrapolated hydrostatically to x, Σ_j V_j W (p_j + ρ_j g · (x − x_j)) / Σ_j V_j W
/// with V_j = m/ρ_j, and Σ_j V_j W itself (the fluid's share of the kernel: about 1 inside, ½ on a
/// wall). A probe with less than `PROBE_MIN_FLUID` of a kernel of fluid reads 0 (dry).
pub fn probe_pressure(
    params: &ReferenceParams,
    x: DVec3,
    positions: &[DVec3],
    density: &[f64],
    pressure: &[f64],
) -> (f64, f64) {
    let kernel = params.kernel.with_support(params.h);
    let periodic = params.periodic_box();
    let (mut weighted, mut weight) = (0.0, 0.0);
    for ((&x_j, &rho_j), &p_j) in positions.iter().zip(density).zip(pressure) {
        let x_pj = periodic.separation(x, x_j);
        let r = x_pj.length();
        if r < params.h {
            let w = kernel.w(r) / rho_j;
            weighted += w * (p_j + rho_j * params.gravity.dot(x_pj));
            weight += w;
        }
    }
    let fluid = params.mass * weight;
    (if fluid < PROBE_MIN_FLUID { 0.0 } else { weighted / weight }, fluid)
}

/// Below this share of a kernel of fluid a probe reads 0 (probes.wgsl's).
pub const PROBE_MIN_FLUID: f64 = 0.1;

/// Puts a particle that left the domain back on the wall it crossed: the outward normal velocity
/// is reversed and scaled by the restitution, and the two tangential components lose the friction
/// fraction. Returns whether any axis was corrected.
pub fn resolve_walls(params: &ReferenceParams, x: &mut DVec3, v: &mut DVec3) -> bool {
    let mut corrected = false;
    for k in (0..3).filter(|&k| !params.periodic[k]) {
        let (lo, hi) = (params.domain_min[k], params.domain_max[k]);
        // Only a velocity still pointing out of the domain is reflected; one already heading back
        // in is left as it is.
        let outward = if x[k] < lo {
            x[k] = lo;
            v[k] < 0.0
        } else if x[k] > hi {
            x[k] = hi;
            v[k] > 0.0
        } else {
            continue;
        };
        if outward {
            v[k] *= -params.restitution;
        }
        let keep = 1.0 - params.friction;
        v[(k + 1) % 3] *= keep;
        v[(k + 2) % 3] *= keep;
        corrected = true;
    }
    corrected
}
