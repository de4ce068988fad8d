//! f64 twin of the GPU's Position Based Fluids (src/sim/solver/pbf.rs, shaders/solver/pbf/): the
//! same step, pass for pass, so that the iteration counts match and every iterate can be
//! compared. With y the positions being projected (the state's, which the last step predicted),
//! V = m/ρ0, ∇W_ij = W'(r) y_ij / r, the boundary models' coverage Φ_i and push P_i at y_i, γ
//! the gradient calibration and S0 the rest particle's Σ_k |∇_k C|²:
//!
//! - the constraint C_i = ρ_i/ρ0 − 1 with ρ_i = m Σ_j W(y_ij) / (1 − Φ_i), one-sided: only a
//!   compressed particle is pushed;
//! - its multiplier λ_i = max(C_i, 0) / (S_i + ε S0), S_i = γ [|V Σ_j ∇W_ij − P_i|² +
//!   V² Σ_j |∇W_ij|²] / (1 − Φ_i) (DFSPH's Jacobi diagonal: C_i's response to λ_i alone);
//! - the displacement Δy_i = −γ [V Σ_j (λ_i + λ_j + s_ij) ∇W_ij − 2 λ_i P_i], the walls mirrored
//!   at λ_i, s_ij = (k/S0)(W(y_ij)/W(Δq))⁴ Macklin & Müller's tensile term; after each, the
//!   boundaries put a particle back on a wall or out of a solid (with a velocity that is
//!   discarded: the velocity follows y);
//! - then v_i += (y_i − x_i)/dt_last, x_i = y_i, and XSPH v_i += c V Σ_j W_ij (v_j − v_i);
//! - the vorticity confinement a_i = ε (N_i × ω_i) with ω_i = γ V Σ_j (v_i − v_j) × ∇W_ij,
//!   N_i = η_i/|η_i|, η_i = V Σ_j (|ω_j| − |ω_i|) ∇W_ij, where ε > 0.
//!
//! The pairs of the projection are those within h at the step's start still within h at y; the
//! XSPH and the forces use the pairs within h at the projected positions. A step after one that
//! did not move (dt_last = 0: the first) projects nothing. Then the non-pressure accelerations
//! (viscosity, drag, gravity, fields) at the projected state, dt from the CFL condition on the
//! flow speed, and integration, whose x + dt (v + dt a) is the next step's prediction.

use super::{Evaluator, NeighbourList, ReferenceParams, ReferenceState, StepReport, MIN_PAIR_DISTANCE};
use crate::kernel::SmoothingKernel;
use crate::scene::PositionBased;
use glam::DVec3;

/// How a step's projection ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PbfReport {
    pub iterations: u32,
    /// The mean compression max(C_i, 0) after the last iteration.
    pub error: f64,
    pub converged: bool,
}

/// The constraint at the current positions.
struct Constraint {
    /// ρ_i (kg/m³).
    density: Vec<f64>,
    lambda: Vec<f64>,
    push: Vec<DVec3>,
    /// The mean compression (0 in a step that projects nothing).
    error: f64,
}

/// The projection's fixed data: the pairs of the step's start and the constants.
struct Projection<'p, K> {
    evaluator: &'p Evaluator<'p, K>,
    neighbours: NeighbourList,
    volume: f64,
    softening: f64,
    tensile_scale: f64,
    inv_tensile_w: f64,
    /// Whether the last step moved (its positions are a prediction to project).
    active: bool,
}

impl<K: SmoothingKernel> Projection<'_, K> {
    /// The pairs of i within h at y, as (j, y_ij, r).
    fn pairs<'a>(&'a self, i: usize, y: &'a [DVec3]) -> impl Iterator<Item = (usize, DVec3, f64)> + 'a {
        let periodic = self.evaluator.params.periodic_box();
        let h = self.evaluator.params.h;
        self.neighbours.of(i).iter().filter_map(move |&j| {
            let j = j as usize;
            let y_ij = periodic.separation(y[i], y[j]);
            let r = y_ij.length();
            (r < h).then_some((j, y_ij, r))
        })
    }

    fn constraint(&self, y: &[DVec3]) -> Constraint {
        let p = self.evaluator.params;
        let kernel = &self.evaluator.kernel;
        let n = y.len();
        let mut c = Constraint {
            density: Vec::with_capacity(n),
            lambda: Vec::with_capacity(n),
            push: Vec::with_capacity(n),
            error: 0.0,
        };
        for i in 0..n {
            let (mut kernel_sum, mut gradient_sum, mut squares) = (kernel.w(0.0), DVec3::ZERO, 0.0);
            for (_, y_ij, r) in self.pairs(i, y) {
                kernel_sum += kernel.w(r);
                if r >= MIN_PAIR_DISTANCE * p.h {
                    let grad = y_ij * (kernel.dw(r) / r);
                    gradient_sum += grad;
                    squares += grad.length_squared();
                }
            }
            let (walls, solids, _) = self.evaluator.boundary_terms(y[i]);
            let (walls_left, solids_left) = (1.0 - walls.missing, 1.0 - solids.missing);
            let push = walls.push * solids_left + solids.push * walls_left;
            let free = walls_left * solids_left;
            let rho = p.mass * kernel_sum / free;
            let gradient = gradient_sum * self.volume - push;
            let diagonal =
                p.gradient_calibration * (gradient.length_squared() + self.volume * self.volume * squares) / free;
            let compression = (rho / p.rest_density - 1.0).max(0.0);
            let denominator = diagonal + self.softening;
            c.lambda.push(if self.active && denominator > 0.0 { compression / denominator } else { 0.0 });
            c.density.push(rho);
            c.push.push(push);
            if self.active {
                c.error += compression;
            }
        }
        c.error /= n.max(1) as f64;
        c
    }

    /// Each particle's displacement from the multipliers.
    fn displacements(&self, y: &[DVec3], c: &Constraint) -> Vec<DVec3> {
        let p = self.evaluator.params;
        let kernel = &self.evaluator.kernel;
        (0..y.len())
            .map(|i| {
                if !self.active {
                    return DVec3::ZERO;
                }
                let mut sum = DVec3::ZERO;
                for (j, y_ij, r) in self.pairs(i, y) {
                    if r < MIN_PAIR_DISTANCE * p.h {
                        continue;
                    }
                    let s = self.tensile_scale * (kernel.w(r) * self.inv_tensile_w).powi(4);
                    sum += y_ij * (kernel.dw(r) / r) * (c.lambda[i] + c.lambda[j] + s);
                }
                -p.gradient_calibration * (sum * self.volume - c.push[i] * (2.0 * c.lambda[i]))
            })
            .collect()
    }
}

impl<K: SmoothingKernel> Evaluator<'_, K> {
    fn pbf_step(&self, solve: &PositionBased, state: &mut ReferenceState) -> (StepReport, PbfReport) {
        let p = self.params;
        let periodic = p.periodic_box();
        let rest = p.rest_constraint_diagonal;
        let projection = Projection {
            evaluator: self,
            neighbours: NeighbourList::build_periodic(&state.positions, p.h, &periodic),
            volume: p.mass / p.rest_density,
            softening: solve.relaxation * rest,
            tensile_scale: solve.tensile_strength / rest,
            inv_tensile_w: 1.0 / self.kernel.w(solve.tensile_distance * p.h),
            active: state.last_dt > 0.0,
        };
        let mut y = state.positions.clone();
        let mut constraint = projection.constraint(&y);
        let mut report = PbfReport::default();
        while report.iterations < solve.max_iterations {
            let delta = projection.displacements(&y, &constraint);
            for (y, delta) in y.iter_mut().zip(delta) {
                let mut unused = DVec3::ZERO;
                *y = periodic.wrap(*y + delta);
                super::resolve_walls(p, y, &mut unused);
                super::resolve_solids(p, delta, (state.time, 0.0), y, &mut unused);
            }
            constraint = projection.constraint(&y);
            report.error = constraint.error;
            report.iterations += 1;
            // The GPU compares in f32 (shaders/core/iteration.wgsl).
            if report.iterations >= solve.min_iterations && (report.error as f32) <= solve.tolerance as f32 {
                report.converged = true;
                break;
            }
        }
        if projection.active {
            for ((v, x), y) in state.velocities.iter_mut().zip(&state.positions).zip(&y) {
                *v += periodic.separation(*y, *x) / state.last_dt;
            }
            state.positions = y;
        }
        let neighbours = NeighbourList::build_periodic(&state.positions, p.h, &periodic);
        if projection.active && solve.xsph > 0.0 {
            state.velocities = self.xsph(&neighbours, &state.positions, &state.velocities, solve.xsph);
        }
        let mut accelerations = self.position_based_accelerations(&neighbours, state, &constraint.density);
        if solve.vorticity_confinement > 0.0 {
            let confinement = self.confinement(&neighbours, state, solve.vorticity_confinement);
            accelerations.iter_mut().zip(confinement).for_each(|(a, c)| *a += c);
        }
        let dt = super::stable_dt(p, &state.velocities, &accelerations);
        (state.advance(p, &accelerations, dt), report)
    }

    /// v_i + c V Σ_j W_ij (v_j − v_i).
    fn xsph(&self, neighbours: &NeighbourList, x: &[DVec3], v: &[DVec3], c: f64) -> Vec<DVec3> {
        let p = self.params;
        let periodic = p.periodic_box();
        let volume = p.mass / p.rest_density;
        (0..x.len())
            .map(|i| {
                let sum: DVec3 = neighbours
                    .of(i)
                    .iter()
                    .map(|&j| {
                        let j = j as usize;
                        (v[j] - v[i]) * self.kernel.w(periodic.separation(x[i], x[j]).length())
                    })
                    .sum();
                v[i] + sum * (c * volume)
            })
            .collect()
    }

    /// ε (N × ω) at the projected state.
    fn confinement(&self, neighbours: &NeighbourList, state: &ReferenceState, epsilon: f64) -> Vec<DVec3> {
        let p = self.params;
        let (x, v) = (&state.positions, &state.velocities);
        let volume = p.mass / p.rest_density;
        let vorticity = self.vorticity(neighbours, x, v);
        (0..x.len())
            .map(|i| {
                let size = vorticity[i].length();
                let gradient: DVec3 = self
                    .gradients(neighbours, x, i)
                    .map(|(j, grad)| grad * (vorticity[j].length() - size))
                    .sum::<DVec3>()
                    * volume;
                let eta = gradient.length();
                if eta > 0.0 {
                    (gradient / eta).cross(vorticity[i]) * epsilon
                } else {
                    DVec3::ZERO
                }
            })
            .collect()
    }

    /// The non-pressure accelerations at the projected state: viscosity, drag, gravity, fields.
    fn position_based_accelerations(
        &self,
        neighbours: &NeighbourList,
        state: &ReferenceState,
        density: &[f64],
    ) -> Vec<DVec3> {
        let p = self.params;
        let (x, v) = (&state.positions, &state.velocities);
        let zero_pressure = vec![0.0; x.len()];
        (0..x.len())
            .map(|i| {
                let viscous = self.internal_acceleration(i, neighbours.of(i), x, v, density, &zero_pressure).viscous;
                let (walls, solids, _) = self.boundary_terms(x[i]);
                let drag = self.boundary_drag(v[i], density[i], &walls, &solids);
                viscous + drag + p.external_acceleration(x[i], v[i])
            })
            .collect()
    }
}

/// One PBF step of `state`: its projection, time step and corrections, and how the projection
/// ended. `state.last_dt` is the dt the projection turns into velocity.
pub fn step(params: &ReferenceParams, solve: &PositionBased, state: &mut ReferenceState) -> (StepReport, PbfReport) {
    let posed = params.at_time(state.time);
    with_kernel!(posed.as_ref(), |evaluator| evaluator.pbf_step(solve, state))
}
