//! f64 twin of the GPU's divergence-free SPH (src/sim/solver/dfsph.rs, shaders/solver/dfsph/):
//! the same step, pass for pass, so that the iteration counts match and every iterate can be
//! compared. In dimensionless densities ρ̂ = ρ/ρ0, with V = m/ρ0, ∇W_ij = W'(r) x_ij / r, the
//! boundary models' coverage Φ_i and push P_i = −Σ_virtual V ∇W (1/m, into the fluid) and γ the
//! gradient calibration:
//!
//! - density rate  D_i = [Σ_j V (v_i − v_j)·∇W_ij − ρ̂_i (v_i·P_i − F_i)] / (1 − Φ_i) (F_i = Σ_s P_s·u_s
//!   the flux of moving solids' walls, 0 at rest), the time derivative
//!   of ρ̂_i = Σ_j V W_ij / (1 − Φ_i) with the walls at rest;
//! - stiffness κ (m²/s², κ = p ρ0/ρ²) accelerates a_i = −γ [Σ_j V (κ_i + κ_j) ∇W_ij − (κ_i + κ̄_i) P_i],
//!   the walls being mirrored fluid at κ_i + κ̄_i (κ̄_i the Shepard mean of κ_j, as the
//!   state-equation walls mirror p̄_i); the walls' hydrostatic extrapolation is κ-free and joins
//!   the non-pressure accelerations;
//! - the Jacobi diagonal: κ_i alone changes r_i by −dt² κ_i S_i with
//!   S_i = γ [|Σ_j V ∇W_ij − P_i|² + Σ_j V² |∇W_ij|²] / (1 − Φ_i) (Bender & Koschier 2015's factor
//!   with the walls in the gradient sum), so each iteration sets Δκ_i = ω r_i / (dt² S_i), held to
//!   κ_i ≥ 0 overall (the fluid never pulls: a projected Jacobi iteration). The relaxation ω
//!   (`solver.relaxation`, 0.5 by default as in IISPH) is needed: at ω = 1 a jittered block's
//!   divergence solve grew its error by 13 % an iteration (the pair form's operator couples
//!   neighbours' neighbours, and its diagonal is too small a share of it for plain Jacobi);
//! - residuals: the divergence solve r_i = dt D_i, the density solve r_i = ρ̂_i − 1 + dt D_i (the
//!   compression the predicted velocities lead to); the error is the mean of max(r_i, 0). A
//!   particle below `DIVERGENCE_MIN_DENSITY` (rest density) has no divergence residual, and
//!   gives back what its warm start applied: two splash particles closing on each
//!   other got a stiffness from a near-empty kernel's tiny S_i and left at 20 m/s, which blew a
//!   dam break up at its run-up; a warm start kept where nothing asks for it held a tank's upper
//!   half up, under-dense. The
//!   divergence solve's κ is stored times dt (its velocity change is −γ[…] rather than −dt γ[…]),
//!   so its warm start does not depend on the step; a step the controller shortened to land on a
//!   target time (dt < the dt it chose, dt_c) removes only the share dt/dt_c of the compression
//!   ρ̂ − 1, so that it gives the velocities a whole step would, and passes its own warm start
//!   on rather than its κ, which answers a fraction of a step (removing all the compression over
//!   a step of 1e-8 s sent a dam break's particles off at 40 m/s; carrying that step's κ sent
//!   the next step's 10^5 times too large, and a warm start applied over a whole step in a
//!   shortened one made a tank bounce). The GPU's shortened steps; the reference never shortens.
//!
//! A step: density and factor → non-pressure accelerations a (viscosity, drag, gravity, fields,
//! the walls' hydrostatic term) → dt from the CFL condition on the flow speed → divergence solve on
//! v → v* = v + dt a → density solve on v* → integration with the acceleration (v* − v_start)/dt,
//! so the boundaries' corrections are the state-equation solvers'. Each solve iterates
//! `apply; predict` from half the last step's stiffness (the warm start: the first iteration
//! applies it, the next ones what the residuals ask for) until at least `min_iterations` have run and the
//! mean error is at most the tolerance, or `max_iterations` have run.

use super::{Evaluator, ReferenceParams, ReferenceState, StepReport, MIN_PAIR_DISTANCE};
use crate::kernel::SmoothingKernel;
use crate::scene::IterativeSolve;
use glam::DVec3;

/// The divergence solve leaves out particles below rest density (splashes, the free surface, a
/// region still closing up), as Bender & Koschier leave out those with fewer than 20
/// neighbours; their compression is the density solve's once they reach ρ0 (predict.wgsl's
/// `DIVERGENCE_MIN_DENSITY`). With 0.8 instead, an under-dense tank's upper half was held up,
/// 0.8 % light, by divergence stiffness while the density solve saw nothing to do.
pub const DIVERGENCE_MIN_DENSITY: f64 = 1.0;

/// The share of the last step's stiffness a solve starts from (velocities.wgsl's): with all of
/// it, a tank settling under gravity bounced without end (the warm start's push arrives a step
/// late, as delayed feedback); with half it settles to rest at its hydrostatic pressure.
pub const WARM_START: f64 = 0.5;

/// How one of a step's two solves ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveOutcome {
    pub iterations: u32,
    /// The mean error after the last iteration.
    pub error: f64,
    pub converged: bool,
}

/// The divergence and density solves of one DFSPH step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DfsphReport {
    pub divergence: SolveOutcome,
    pub density: SolveOutcome,
}

/// One neighbour of a particle, fixed for the step.
struct Pair {
    j: usize,
    /// ∇W_ij.
    grad: DVec3,
    /// W_ij / ρ_j, the Shepard weight.
    weight: f64,
}

/// Which residual a solve drives to zero.
#[derive(Clone, Copy, PartialEq)]
enum Residual {
    Divergence,
    Density,
}

/// The step's linear system: everything that stays fixed while the solves iterate.
struct System<'p> {
    params: &'p ReferenceParams,
    volume: f64,
    pairs: Vec<Vec<Pair>>,
    /// ρ̂_i.
    density: Vec<f64>,
    /// W(0) / ρ_i, i's own Shepard weight.
    self_weight: Vec<f64>,
    push: Vec<DVec3>,
    /// F_i = Σ_s P_s · u_s, the moving solids' walls' flux (0 at rest).
    flux: Vec<f64>,
    /// 1 − Φ_i.
    free: Vec<f64>,
    /// 1 / S_i (0 for a particle with nothing to push against).
    factor: Vec<f64>,
    /// ω in Δκ = ω r / (dt² S).
    relaxation: f64,
}

/// A solve's running state: the κ to apply next and each particle's total so far.
struct Iterate {
    kappa: Vec<f64>,
    total: Vec<f64>,
}

impl Residual {
    /// What multiplies the stiffness's acceleration in the velocity change: dt for the density
    /// solve, whose κ is a pressure; 1 for the divergence solve, whose κ is one times dt, so that
    /// its warm start does not depend on the step.
    fn apply_scale(self, dt: f64) -> f64 {
        match self {
            Residual::Divergence => 1.0,
            Residual::Density => dt,
        }
    }
}

impl System<'_> {
    fn rate(&self, i: usize, v: &[DVec3]) -> f64 {
        let v_i = v[i];
        let fluid: f64 = self.pairs[i].iter().map(|p| (v_i - v[p.j]).dot(p.grad)).sum();
        (self.volume * fluid - self.density[i] * (v_i.dot(self.push[i]) - self.flux[i])) / self.free[i]
    }

    /// v −= s γ [Σ_j V (κ_i + κ_j) ∇W_ij − (κ_i + κ̄_i) P_i] for every particle (s the
    /// residual's `apply_scale`); total += κ.
    fn apply(&self, iterate: &mut Iterate, v: &mut [DVec3], scale: f64) {
        let kappa = &iterate.kappa;
        let calibration = self.params.gradient_calibration;
        for (i, pairs) in self.pairs.iter().enumerate() {
            let (mut sum, mut shepard, mut weight) = (DVec3::ZERO, self.self_weight[i] * kappa[i], self.self_weight[i]);
            for p in pairs {
                sum += p.grad * (kappa[i] + kappa[p.j]);
                shepard += p.weight * kappa[p.j];
                weight += p.weight;
            }
            let a = -calibration * (sum * self.volume - self.push[i] * (kappa[i] + shepard / weight));
            v[i] += scale * a;
            iterate.total[i] += kappa[i];
        }
    }

    /// Each particle's next Δκ = ω r / (dt s S) from its residual (s the `apply_scale`); returns
    /// the mean error. (The GPU's density residual counts the compression by the share dt/dt_c
    /// a step shortened to land on a target time is of the step chosen; the reference's steps are
    /// never shortened, so the share is 1.)
    fn predict(&self, residual: Residual, iterate: &mut Iterate, v: &[DVec3], dt: f64) -> f64 {
        let mut error = 0.0;
        let scale = residual.apply_scale(dt);
        for i in 0..self.pairs.len() {
            let r = match residual {
                Residual::Divergence if self.density[i] < DIVERGENCE_MIN_DENSITY => {
                    // Left out: what the warm start gave it is taken back.
                    iterate.kappa[i] = -iterate.total[i];
                    continue;
                }
                Residual::Divergence => dt * self.rate(i, v),
                Residual::Density => self.density[i] - 1.0 + dt * self.rate(i, v),
            };
            iterate.kappa[i] = (self.relaxation * r * self.factor[i] / (dt * scale)).max(-iterate.total[i]);
            error += r.max(0.0);
        }
        error / self.pairs.len().max(1) as f64
    }

    /// One solve, warm-started from `warm`: its outcome, with `warm` replaced by the new totals.
    fn solve(
        &self,
        residual: Residual,
        warm: &mut [f64],
        v: &mut [DVec3],
        dt: f64,
        solve: &IterativeSolve,
    ) -> SolveOutcome {
        let scale = residual.apply_scale(dt);
        let tolerance = match residual {
            Residual::Divergence => solve.divergence_tolerance,
            Residual::Density => solve.tolerance,
        };
        let n = self.pairs.len();
        let mut iterate = Iterate { kappa: warm.iter().map(|k| WARM_START * k).collect(), total: vec![0.0; n] };
        let mut outcome = SolveOutcome::default();
        while outcome.iterations < solve.max_iterations {
            self.apply(&mut iterate, v, scale);
            outcome.error = self.predict(residual, &mut iterate, v, dt);
            outcome.iterations += 1;
            // The GPU compares in f32 (shaders/core/iteration.wgsl).
            if outcome.iterations >= solve.min_iterations && (outcome.error as f32) <= tolerance as f32 {
                outcome.converged = true;
                break;
            }
        }
        warm.copy_from_slice(&iterate.total);
        outcome
    }
}

impl<K: SmoothingKernel> Evaluator<'_, K> {
    /// The step's system at these positions, and each particle's non-pressure acceleration.
    fn dfsph_system(&self, positions: &[DVec3], velocities: &[DVec3], relaxation: f64) -> (System<'_>, Vec<DVec3>) {
        let p = self.params;
        let neighbours = super::NeighbourList::build_periodic(positions, p.h, &p.periodic_box());
        let density = self.densities(&neighbours, positions);
        let periodic = p.periodic_box();
        let volume = p.mass / p.rest_density;
        let zero_pressure = vec![0.0; positions.len()];
        let n = positions.len();
        let mut system = System {
            params: p,
            volume,
            pairs: Vec::with_capacity(n),
            density: density.iter().map(|rho| rho / p.rest_density).collect(),
            self_weight: density.iter().map(|rho| self.kernel.w(0.0) / rho).collect(),
            push: Vec::with_capacity(n),
            flux: Vec::with_capacity(n),
            free: Vec::with_capacity(n),
            factor: Vec::with_capacity(n),
            relaxation,
        };
        let mut accelerations = Vec::with_capacity(n);
        for i in 0..n {
            let (x, v) = (positions[i], velocities[i]);
            let pairs: Vec<Pair> = neighbours
                .of(i)
                .iter()
                .filter_map(|&j| {
                    let j = j as usize;
                    let x_ij = periodic.separation(x, positions[j]);
                    let r = x_ij.length();
                    (r >= MIN_PAIR_DISTANCE * p.h).then(|| Pair {
                        j,
                        grad: x_ij * (self.kernel.dw(r) / r),
                        weight: self.kernel.w(r) / density[j],
                    })
                })
                .collect();
            let (walls, solids, _) = self.boundary_terms(x);
            let (walls_left, solids_left) = (1.0 - walls.missing, 1.0 - solids.missing);
            let push = walls.push * solids_left + solids.push * walls_left;
            let free = walls_left * solids_left;
            let gradient: DVec3 = pairs.iter().map(|pair| pair.grad).sum::<DVec3>() * volume - push;
            let squares: f64 = pairs.iter().map(|pair| pair.grad.length_squared()).sum::<f64>() * volume * volume;
            let diagonal = p.gradient_calibration * (gradient.length_squared() + squares) / free;
            system.factor.push(if diagonal > 0.0 { 1.0 / diagonal } else { 0.0 });
            let hydrostatic = walls.hydrostatic(p.gravity) * solids_left + solids.hydrostatic * walls_left;
            let viscous = self
                .internal_acceleration(i, neighbours.of(i), positions, velocities, &density, &zero_pressure)
                .viscous;
            let drag = self.boundary_drag(v, density[i], &walls, &solids);
            accelerations.push(p.gradient_calibration * hydrostatic + viscous + drag + p.external_acceleration(x, v));
            system.pairs.push(pairs);
            system.push.push(push);
            system.flux.push(solids.flux * walls_left);
            system.free.push(free);
        }
        (system, accelerations)
    }

    fn dfsph_step(&self, solve: &IterativeSolve, state: &mut ReferenceState) -> (StepReport, DfsphReport) {
        let n = state.positions.len();
        if state.stiffness.len() != n {
            state.stiffness = vec![[0.0; 2]; n];
        }
        let (system, accelerations) = self.dfsph_system(&state.positions, &state.velocities, solve.relaxation);
        let dt = super::stable_dt(self.params, &state.velocities, &accelerations);
        let mut v = state.velocities.clone();
        let mut warm_divergence: Vec<f64> = state.stiffness.iter().map(|k| k[1]).collect();
        let mut warm_density: Vec<f64> = state.stiffness.iter().map(|k| k[0]).collect();
        let divergence = system.solve(Residual::Divergence, &mut warm_divergence, &mut v, dt, solve);
        for (v, a) in v.iter_mut().zip(&accelerations) {
            *v += dt * *a;
        }
        let density = system.solve(Residual::Density, &mut warm_density, &mut v, dt, solve);
        for (k, (d, v)) in state.stiffness.iter_mut().zip(warm_density.iter().zip(&warm_divergence)) {
            *k = [*d, *v];
        }
        let total: Vec<DVec3> = v.iter().zip(&state.velocities).map(|(v, v0)| (*v - *v0) / dt).collect();
        (state.advance(self.params, &total, dt), DfsphReport { divergence, density })
    }
}

/// One DFSPH step of `state`: its time step and corrections, and how the two solves ended.
/// `state.stiffness` carries each particle's stiffness to the next step.
pub fn step(params: &ReferenceParams, solve: &IterativeSolve, state: &mut ReferenceState) -> (StepReport, DfsphReport) {
    let posed = params.at_time(state.time);
    with_kernel!(posed.as_ref(), |evaluator| evaluator.dfsph_step(solve, state))
}
