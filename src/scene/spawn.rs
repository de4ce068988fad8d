//! Derived quantities of a scene and its initial particles.
//!
//! Each fluid block fills its own lattice (a box: cell centres half a spacing in from its faces; a
//! sphere: integer offsets from its centre). Blocks form a union: a point inside an earlier
//! block's shape is skipped. Counting and spawning both walk the same x-rows and cut each row into
//! runs of kept indices, so `particle_count()` is exactly `spawn().positions.len()` and counting
//! costs O(rows) rather than O(particles). Points inside a solid are not spawned, nor those within
//! half a spacing of an obstacle or on a container's wall (`Scene::spawn_clearance`); only rows
//! that pass near a solid are tested point by point.

use super::file::{SceneError, MAX_DENSE_CELLS, MAX_PARTICLES};
use super::model::*;
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::ops::{ControlFlow, Range};

/// The particles a scene starts with, in spawn order (block by block, x fastest, then y, then z).
#[derive(Clone, Debug, PartialEq)]
pub struct InitialParticles {
    pub positions: Vec<DVec3>,
    pub velocities: Vec<DVec3>,
}

/// Slack in `floor(size / spacing)` so that a block of exactly n spacings gets n particles despite
/// rounding (0.3 / 0.02 = 14.999999999999998).
const LATTICE_SLACK: f64 = 1e-9;
/// Relative widening of a sphere's squared radius, for the same reason: radius 0.1 with spacing
/// 0.02 must include the offset (5, 0, 0).
const SPHERE_SLACK: f64 = 1e-9;
/// Largest lattice index per axis. Far beyond any valid scene (whose count is ≤ 2^28), it keeps
/// index arithmetic of an absurd spacing from overflowing while the count still exceeds the limit.
const MAX_INDEX: f64 = (1u64 << 40) as f64;
/// Integers up to here square exactly in f64.
const EXACT_SQUARES: f64 = (1u64 << 52) as f64;
/// Above this many lattice rows an over-limit count is estimated instead of counted exactly.
const EXACT_COUNT_MAX_ROWS: f64 = 1e7;

impl Scene {
    /// Support radius h = support × spacing (also the grid cell size).
    pub fn smoothing_length(&self) -> f64 {
        self.solver.support * self.fluid.spacing
    }

    /// The solver's numerical sound speed c0 (`SolverMethod::sound_speed`).
    pub fn sound_speed(&self) -> f64 {
        self.solver.method.sound_speed()
    }

    /// The speed the interactive tools (the stir, the demo's cap) are sized by: c0 for a
    /// weakly compressible solver; without one (DFSPH, PBF) the same rule of thumb that sets c0,
    /// ten times the fastest free fall across the domain, 10 √(2 |g| H) with H the domain's
    /// extent along g (1 m/s without gravity).
    pub fn speed_scale(&self) -> f64 {
        if self.solver.method.has_sound_speed() {
            return self.sound_speed();
        }
        let g = self.forces.gravity;
        let fall = g.normalize_or_zero().dot(self.domain.max - self.domain.min).abs();
        (10.0 * (2.0 * g.length() * fall).sqrt()).max(1.0)
    }

    /// The fastest any scripted solid's point within the domain can move, over all time (0
    /// without one): the time step's CFL condition takes no lower flow speed, so a solid never
    /// crosses much of a kernel in one step. A solid's points are within its bounding radius
    /// of its centre (a container's fluid too), a plane's within the domain's.
    pub fn solid_speed_bound(&self) -> f64 {
        let centre = 0.5 * (self.domain.min + self.domain.max);
        let half_diagonal = 0.5 * (self.domain.max - self.domain.min).length();
        let bound = |solid: &Solid| {
            let pivot = solid.position + solid.motion.pivot;
            let reach = match solid.shape {
                SolidShape::Plane => pivot.distance(centre) + half_diagonal,
                _ => solid.shape.bounding_radius() + solid.motion.pivot.length(),
            };
            solid.motion.speed_bound(reach)
        };
        self.solids.iter().map(bound).fold(0.0, f64::max)
    }

    /// The particle slots a World of this scene allocates when it starts with `initial`
    /// particles: `flow.capacity` with open flow (never fewer than `initial`), else `initial`.
    pub fn particle_slots(&self, initial: usize) -> usize {
        self.flow.capacity.map_or(initial, |capacity| capacity.max(initial))
    }

    /// Edge of a neighbour-grid cell. The dense grid's neighbour loop walks contiguous runs of
    /// cells, so smaller cells mean fewer candidates beyond h at little cost: h/2, unless that
    /// grid would have more than `MAX_DENSE_CELLS` cells, then h. The hash grid uses h, since
    /// every cell it visits is a separate lookup.
    pub fn cell_size(&self) -> f64 {
        let h = self.smoothing_length();
        let fits = |edge: f64| self.cells_of_edge(edge).iter().product::<f64>() <= MAX_DENSE_CELLS as f64;
        match self.domain.grid {
            GridKind::Dense if fits(0.5 * h) => 0.5 * h,
            GridKind::Dense | GridKind::Hash => h,
        }
    }

    /// Edge of a dense-grid cell per axis: `cell_size()`, except along a periodic axis, where the
    /// cells are stretched to tile the period exactly, so the wrapped neighbour loop sees every
    /// cell at its true distance.
    pub fn cell_edges(&self) -> DVec3 {
        let cells = DVec3::from_array(self.dense_grid_extent());
        let nominal = DVec3::splat(self.cell_size());
        DVec3::select(glam::BVec3::from(self.domain.periodic), self.domain.size() / cells, nominal)
    }

    /// Cells of a dense grid of cell size `cell_size()` over the domain box, per axis (at least 1). Particles
    /// on the max walls fall on index `dims`, so cell lookups must clamp to `dims - 1`.
    pub fn dense_grid_dims(&self) -> [u32; 3] {
        // `as` saturates: a hash-grid scene may have a box far too large for a dense grid.
        self.dense_grid_extent().map(|n| n as u32)
    }

    /// `dense_grid_dims` in f64, for the cell-count check without overflow.
    pub(crate) fn dense_grid_extent(&self) -> [f64; 3] {
        self.cells_of_edge(self.cell_size())
    }

    /// A periodic axis rounds down (its cells must be at least `edge`, so that the ones
    /// overlapping x ± h are still all within reach), a wall axis up.
    fn cells_of_edge(&self, edge: f64) -> [f64; 3] {
        let cells = self.domain.size() / edge;
        // The slack keeps 0.6 / 0.04 = 15.000000000000002 at 15 cells.
        let mut out = cells.to_array().map(|n| (n - LATTICE_SLACK).ceil().max(1.0));
        for axis in (0..3).filter(|&axis| self.domain.periodic[axis]) {
            out[axis] = (cells[axis] + LATTICE_SLACK).floor().max(1.0);
        }
        out
    }

    /// Number of particles `spawn()` creates.
    pub fn particle_count(&self) -> usize {
        self.count_particles_up_to(usize::MAX)
    }

    /// The particle count if it is at most `limit`; otherwise some count above `limit` (the walk
    /// stops early, so absurd spacings are refused quickly).
    pub(crate) fn count_particles_up_to(&self, limit: usize) -> usize {
        let mut count = 0usize;
        let _ = self.visit_runs(|run| {
            count = count.saturating_add(run.xs.end.abs_diff(run.xs.start) as usize);
            if count > limit {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        count
    }

    /// The count for an over-limit message: exact while that is cheap, else the lattice bound.
    pub(crate) fn describe_large_count(&self) -> String {
        let lattices = self.lattices();
        let rows: f64 = lattices.iter().map(Lattice::row_bound).sum();
        if rows <= EXACT_COUNT_MAX_ROWS {
            self.particle_count().to_string()
        } else {
            format!("up to about {:.3e}", lattices.iter().map(Lattice::point_bound).sum::<f64>())
        }
    }

    /// The initial particles: lattice points of every block (minus those inside earlier blocks),
    /// then the seeded jitter, kept in the domain (clamped to the walls, wrapped along periodic axes).
    pub fn spawn(&self) -> InitialParticles {
        let count = self.particle_count();
        let mut positions = Vec::with_capacity(count);
        let mut velocities = Vec::with_capacity(count);
        let _ = self.visit_runs(|run| {
            let velocity = self.fluid.blocks[run.block].velocity;
            for i in run.xs.clone() {
                positions.push(DVec3::new(run.lattice.coord(0, i), run.y, run.z));
                velocities.push(velocity);
            }
            ControlFlow::Continue(())
        });
        self.apply_jitter(&mut positions);
        InitialParticles { positions, velocities }
    }

    /// Adds U(−1, 1) × jitter × spacing to every component, from a Pcg64 seeded with `seed`, in
    /// spawn order (so a seed always gives the same particles), then brings them into the domain.
    fn apply_jitter(&self, positions: &mut [DVec3]) {
        if self.fluid.jitter == 0.0 {
            return;
        }
        let amplitude = self.fluid.jitter * self.fluid.spacing;
        let mut rng = Pcg64::seed_from_u64(self.fluid.seed);
        for p in positions {
            let offset =
                DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            *p = self.domain.bring_inside(*p + offset * amplitude);
        }
    }

    /// Particle mass m such that a particle inside a full cubic lattice of this spacing has
    /// density ρ0: m = ρ0 / Σ W(|(i, j, k)| spacing) over the lattice offsets within h (itself
    /// included). Calibrating to the lattice rather than using ρ0 spacing³ starts the fluid at rest
    /// density for whichever kernel is chosen, so it does not jump at t = 0.
    pub fn particle_mass(&self) -> f64 {
        let kernel = self.solver.kernel.with_support(self.smoothing_length());
        self.fluid.rest_density / self.lattice_sum(|offset| kernel.w(offset.length()))
    }

    /// Factor on the scene's viscosity that makes the viscous sum of seed eq. (6) exact on the
    /// rest lattice: with particle volumes m/ρ0, Σ_j (m/ρ0) (A_j − A_i) L(r_ij) should give
    /// ∇²A = 2 for A = x², and the factor is 2 over what the lattice sum gives. At support 2 the
    /// spline kernels' sums fall about 5% short, which would otherwise make the fluid that much
    /// less viscous than the scene says (a Poiseuille flow that much too fast).
    pub fn viscosity_calibration(&self) -> f64 {
        let kernel = self.solver.kernel.with_support(self.smoothing_length());
        let volume = self.particle_mass() / self.fluid.rest_density;
        let second_moment = self.lattice_sum(|offset| offset.x * offset.x * kernel.laplacian(offset.length()));
        2.0 / (volume * second_moment)
    }

    /// Factor on the pressure acceleration that makes the SPH gradient exact on the rest
    /// lattice: for a linear pressure, −Σ_j (m/ρ0) (p_j − p_i) ∇W_ij gives −C ∇p with C =
    /// (m/ρ0) Σ (−W'(r)/r) x² over the lattice, 1 in the continuum but 0.950 for Wendland C2 at
    /// support 2, so a tank at rest would hold 5% more pressure than ρ0 g depth. The factor is 1/C.
    pub fn gradient_calibration(&self) -> f64 {
        let kernel = self.solver.kernel.with_support(self.smoothing_length());
        let volume = self.particle_mass() / self.fluid.rest_density;
        let moment = self.lattice_sum(|offset| {
            let r = offset.length();
            if r > 0.0 {
                -kernel.dw(r) / r * offset.x * offset.x
            } else {
                0.0
            }
        });
        1.0 / (volume * moment)
    }

    /// S0 = γ V² Σ_j |∇W_ij|² of a particle inside the rest lattice (where Σ_j ∇W_ij = 0): the
    /// sum of squared density-constraint gradients (in ρ/ρ0, 1/m²) that PBF's softening and
    /// tensile term are scaled by (src/sim/solver/pbf.rs).
    pub fn rest_constraint_diagonal(&self) -> f64 {
        let kernel = self.solver.kernel.with_support(self.smoothing_length());
        let volume = self.particle_mass() / self.fluid.rest_density;
        let squares = self.lattice_sum(|offset| {
            let r = offset.length();
            if r > 0.0 {
                kernel.dw(r).powi(2)
            } else {
                0.0
            }
        });
        self.gradient_calibration() * volume * volume * squares
    }

    /// Σ f(offset) over the offsets of the cubic lattice of this spacing within h of the origin
    /// (the origin included).
    fn lattice_sum(&self, f: impl Fn(DVec3) -> f64) -> f64 {
        let (spacing, h) = (self.fluid.spacing, self.smoothing_length());
        let reach = self.solver.support.ceil() as i64;
        let offsets = -reach..=reach;
        let mut sum = 0.0;
        for k in offsets.clone() {
            for j in offsets.clone() {
                for i in offsets.clone() {
                    let offset = DVec3::new(i as f64, j as f64, k as f64) * spacing;
                    if offset.length() < h {
                        sum += f(offset);
                    }
                }
            }
        }
        sum
    }

    /// A copy whose spacing gives a particle count as close to `n` as the search finds (h scales
    /// with it, `support` being a multiple of the spacing). The result passes the same spawn
    /// checks as a loaded scene; errors name the scene by its `name`.
    pub fn with_particle_count(&self, n: usize) -> Result<Scene, SceneError> {
        let fail = |message: String| SceneError::new(&self.name, None, message);
        if n == 0 {
            return Err(fail("the requested particle count must be >= 1".into()));
        }
        if n > MAX_PARTICLES {
            return Err(fail(format!("cannot spawn {n} particles: at most 2^28 = {MAX_PARTICLES} are allowed")));
        }
        if self.fluid.blocks.is_empty() {
            return Err(fail(
                "the scene starts with no fluid (its emitters bring all of it), so there is no particle count \
                 to respace it to: set fluid.spacing instead"
                    .into(),
            ));
        }
        let spacing = self.spacing_for_count(n);
        let mut scene = self.with_spacing(spacing);
        if let Some(capacity) = scene.flow.capacity {
            // The lattice need not scale exactly as the volume: the capacity holds the blocks at least.
            scene.flow.capacity = Some(capacity.max(scene.count_particles_up_to(MAX_PARTICLES + 1)));
        }
        scene.check_spawn(&self.name).map_err(|error| self.respacing_error(n, &scene, error))?;
        scene.check_support_fits_domain(n)?;
        super::file::check_steps_and_frames(&scene, &self.name)?;
        Ok(scene)
    }

    /// `error`, which `respaced` (this scene at `asked` particles) fails with though this scene
    /// passes, said to come from the respacing, with about the count nearest `asked` at which the
    /// scene holds (a bisection on the count between the two, for the checks that depend on the
    /// spacing: a periodic axis's length against 2h, a solid's clearance from its faces).
    fn respacing_error(&self, asked: usize, respaced: &Scene, error: SceneError) -> SceneError {
        let own = self.particle_count();
        let holds = |n: usize| self.with_spacing(self.spacing_for_count(n)).check_spawn(&self.name).is_ok();
        let (mut failing, mut holding) = (asked as f64, own as f64);
        while (holding / failing - 1.0).abs() > 0.02 {
            let middle = (failing * holding).sqrt();
            if holds(middle.round() as usize) {
                holding = middle;
            } else {
                failing = middle;
            }
        }
        let direction = if own > asked { "or more" } else { "or fewer" };
        let message = format!(
            "{} (respaced to {} at spacing {} m, h = {} m; the file's spacing gives {own}: the scene holds at about \
             {} particles {direction})",
            error.message,
            crate::show::count(asked as u64, "particle"),
            crate::show::rounded(respaced.fluid.spacing, 4),
            crate::show::rounded(respaced.smoothing_length(), 4),
            holding.round() as usize
        );
        SceneError { message, ..error }
    }

    /// A respaced scene whose support radius h is as large as the domain's smallest side has no
    /// interior: every particle would see the walls and the whole fluid at once. The message
    /// names about the smallest count that gives h below that side.
    fn check_support_fits_domain(&self, asked: usize) -> Result<(), SceneError> {
        let (h, side) = (self.smoothing_length(), self.domain.size().min_element());
        if h < side {
            return Ok(());
        }
        // The count at which h just fits (a little under the side).
        let fitting = self.with_spacing(0.99 * side / self.solver.support).particle_count();
        Err(SceneError::new(
            &self.name,
            None,
            format!(
                "{} would make the spacing {} m and the support radius h = {} m, not below the domain's \
                 smallest side of {} m: ask for at least about {fitting} particles",
                crate::show::count(asked as u64, "particle"),
                crate::show::rounded(self.fluid.spacing, 4),
                crate::show::rounded(h, 4),
                crate::show::rounded(side, 4)
            ),
        ))
    }

    /// The spacing search: multiplicative steps by cbrt(count / n) from the volume estimate
    /// (the count is roughly volume / spacing³), then bisection between the closest spacings seen
    /// on either side, since lattice counts are step functions that the steps can hop across.
    fn spacing_for_count(&self, n: usize) -> f64 {
        // Counting stops past this, so a bad guess costs little; the step still points the right way.
        let cap = n.saturating_mul(64);
        let mut search = SpacingSearch::new(n);
        let mut spacing = (self.fluid_volume() / n as f64).cbrt();
        for _ in 0..8 {
            let count = self.with_spacing(spacing).count_particles_up_to(cap);
            if search.record(spacing, count) {
                return spacing;
            }
            spacing = if count == 0 { spacing / 2.0 } else { spacing * (count as f64 / n as f64).cbrt() };
        }
        for _ in 0..40 {
            let Some(mid) = search.midpoint() else { break };
            if search.record(mid, self.with_spacing(mid).count_particles_up_to(cap)) {
                return mid;
            }
        }
        search.best_spacing
    }

    /// A copy with the particle spacing `spacing` (h scales with it). A periodic axis that a block
    /// fills keeps its number of lattice layers: its length, and those blocks, scale with the
    /// spacing, so the lattice still wraps without a seam. Every other length stays as it is.
    pub(crate) fn with_spacing(&self, spacing: f64) -> Scene {
        let mut scene = self.clone();
        let domain = &self.domain;
        for axis in (0..3).filter(|&axis| domain.periodic[axis]) {
            if !self.fluid.blocks.iter().any(|block| domain.is_filled_by(&block.shape, axis)) {
                continue;
            }
            let layers = (domain.size()[axis] / self.fluid.spacing).round();
            let new_max = domain.min[axis] + layers * spacing;
            for (block, original) in scene.fluid.blocks.iter_mut().zip(&self.fluid.blocks) {
                if let (true, Shape::Box { max, .. }) = (domain.is_filled_by(&original.shape, axis), &mut block.shape) {
                    max[axis] = new_max;
                }
            }
            scene.domain.max[axis] = new_max;
        }
        scene.fluid.spacing = spacing;
        // The capacity holds the same volume of fluid at the new spacing.
        if let Some(capacity) = self.flow.capacity {
            let scale = (self.fluid.spacing / spacing).powi(3);
            scene.flow.capacity = Some(((capacity as f64 * scale).ceil() as usize).clamp(1, MAX_PARTICLES));
        }
        scene
    }

    /// Sum of the blocks' volumes (overlaps counted twice: only a starting guess).
    fn fluid_volume(&self) -> f64 {
        self.fluid.blocks.iter().map(|b| b.shape.volume()).sum()
    }

    fn lattices(&self) -> Vec<Lattice> {
        let slack = self.lattice_slack();
        self.fluid.blocks.iter().map(|b| Lattice::new(&b.shape, self.fluid.spacing, slack)).collect()
    }

    /// [`LATTICE_SLACK`], widened by what the file's f64 coordinates could resolve where it put
    /// the domain: 1e7 + 0.1 is stored as 1e7 + 0.0999999996, which must still hold 8 layers of
    /// 0.0125. A scene at the origin keeps the plain slack, so its lattice is unchanged.
    fn lattice_slack(&self) -> f64 {
        LATTICE_SLACK + 8.0 * f64::EPSILON * self.origin.abs().max_element() / self.fluid.spacing
    }

    /// Calls `visit` for every run of kept points on an x-row, in spawn order; `Break` stops.
    fn visit_runs(&self, mut visit: impl FnMut(&Run<'_>) -> ControlFlow<()>) -> ControlFlow<()> {
        let blocks = &self.fluid.blocks;
        let (mut covered, mut runs) = (Vec::new(), Vec::new());
        // The fluid starts clear of the solids where their scripts have them at t = 0.
        let solids: Vec<Solid> = self.solids.iter().map(|s| s.at(0.0)).collect();
        for (b, lattice) in self.lattices().iter().enumerate() {
            for (j, k) in lattice.rows() {
                let own = lattice.row(j, k);
                let (y, z) = (lattice.coord(1, j), lattice.coord(2, k));
                covered.clear();
                for earlier in &blocks[..b] {
                    if let Some((lo, hi)) = earlier.shape.x_span(y, z) {
                        covered.push(lattice.indices_within(own.clone(), lo, hi));
                    }
                }
                subtract(own, &mut covered, &mut runs);
                if !self.solids.is_empty() {
                    runs = runs.drain(..).flat_map(|xs| self.clear_of_solids(&solids, lattice, xs, y, z)).collect();
                }
                for xs in runs.drain(..) {
                    visit(&Run { block: b, lattice, y, z, xs })?;
                }
            }
        }
        ControlFlow::Continue(())
    }
}

impl Scene {
    /// The parts of the row run `xs` (at height `y`, depth `z`) whose points keep
    /// [`Scene::spawn_clearance`] from every one of `solids`.
    fn clear_of_solids(&self, solids: &[Solid], lattice: &Lattice, xs: Range<i64>, y: f64, z: f64) -> Vec<Range<i64>> {
        let point = |i: i64| DVec3::new(lattice.coord(0, i), y, z);
        let (first, last) = (point(xs.start), point(xs.end - 1));
        // Solids whose bounding sphere is far from the whole run (by more than the largest
        // clearance) need no test per point.
        let middle = 0.5 * (first + last);
        let reach = 0.5 * first.distance(last) + 0.5 * self.fluid.spacing;
        let near: Vec<&Solid> = solids.iter().filter(|s| !s.is_far_from(middle, reach)).collect();
        if near.is_empty() {
            return vec![xs];
        }
        let mut runs = Vec::new();
        let mut start = None;
        for i in xs.clone() {
            let clear = near.iter().all(|s| s.surface(point(i)).distance >= self.spawn_clearance(s));
            match (clear, start) {
                (true, None) => start = Some(i),
                (false, Some(from)) => {
                    runs.push(from..i);
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(from) = start {
            runs.push(from..xs.end);
        }
        runs
    }

    /// How far from `solid` a lattice point must be to be spawned.
    /// - A container: off its surface by [`CONTAINER_CLEARANCE`] (the midpoint rule: every point
    ///   in the fluid, each standing for its cell; a face through a layer of points drops it).
    ///   Keeping only points half a spacing off left a curved wall a shell of gap half a spacing
    ///   thick on average, the fluid short of that volume, in tension and held off the wall: a
    ///   pipe's Poiseuille flow ran 3.1 times too fast through it (1.07 times with this rule).
    /// - An obstacle: half a spacing. Beside a convex surface the tangent plane overstates the
    ///   solid's coverage, the more the closer a particle is, and particles spawned nearer than
    ///   that started compressed past the density bound (eight spheres in a tank faulted within
    ///   15 steps). On a flat face on the lattice's cell faces both rules keep the same points.
    fn spawn_clearance(&self, solid: &Solid) -> f64 {
        let spacing = self.fluid.spacing;
        if solid.contains_fluid {
            CONTAINER_CLEARANCE * spacing
        } else {
            0.5 * spacing * (1.0 - SOLID_CLEARANCE_SLACK)
        }
    }
}

/// Relative slack on the half spacing a spawned particle keeps from an obstacle: a box face on
/// the lattice's cell faces leaves its first layer at exactly half a spacing, which rounding must
/// not drop.
const SOLID_CLEARANCE_SLACK: f64 = 1e-6;

/// How far, in spacings, a spawned particle keeps from a container's wall: a wall through a
/// layer of lattice points drops that layer rather than setting particles on it.
const CONTAINER_CLEARANCE: f64 = 1e-6;

/// Consecutive kept points `xs` of one row of block `block`'s lattice, at height `y`, depth `z`.
struct Run<'a> {
    block: usize,
    lattice: &'a Lattice,
    y: f64,
    z: f64,
    xs: Range<i64>,
}

/// `own` minus the union of `covered` (each within `own`), as ascending runs appended to `out`.
fn subtract(own: Range<i64>, covered: &mut [Range<i64>], out: &mut Vec<Range<i64>>) {
    covered.sort_by_key(|r| r.start);
    let mut next = own.start;
    for c in covered.iter().filter(|c| !c.is_empty()) {
        if c.start > next {
            out.push(next..c.start);
        }
        next = next.max(c.end);
    }
    if next < own.end {
        out.push(next..own.end);
    }
}

/// The lattice one block fills: point (i, j, k) sits at origin + ((i, j, k) + offset) × spacing.
struct Lattice {
    origin: DVec3,
    offset: f64,
    spacing: f64,
    extent: Extent,
}

enum Extent {
    /// Indices 0..n per axis (n may be 0 for a block thinner than the spacing).
    Box([i64; 3]),
    /// Integer offsets with i² + j² + k² ≤ q2 = (radius / spacing)² (slightly widened), so every
    /// index lies in −m..=m.
    Sphere { q2: f64, m: i64 },
}

impl Lattice {
    fn new(shape: &Shape, spacing: f64, slack: f64) -> Self {
        match *shape {
            Shape::Box { min, max } => {
                let n = ((max - min) / spacing + slack).floor().to_array().map(|n| n.min(MAX_INDEX) as i64);
                Lattice { origin: min, offset: 0.5, spacing, extent: Extent::Box(n) }
            }
            Shape::Sphere { center, radius } => {
                let q2 = (radius / spacing).powi(2) * (1.0 + SPHERE_SLACK);
                Lattice {
                    origin: center,
                    offset: 0.0,
                    spacing,
                    extent: Extent::Sphere { q2, m: floor_sqrt(q2).unwrap_or(0) },
                }
            }
        }
    }

    fn coord(&self, axis: usize, i: i64) -> f64 {
        self.origin[axis] + (i as f64 + self.offset) * self.spacing
    }

    /// (j, k) of every non-empty row, z outermost (spawn order). Only non-empty rows are
    /// produced, so an early-stopping count of an absurdly fine lattice stops early.
    fn rows(&self) -> Box<dyn Iterator<Item = (i64, i64)>> {
        match self.extent {
            Extent::Box([0, ..]) => Box::new(std::iter::empty()),
            Extent::Box([_, ny, nz]) => Box::new((0..nz).flat_map(move |k| (0..ny).map(move |j| (j, k)))),
            Extent::Sphere { q2, m } => Box::new((-m..=m).flat_map(move |k| {
                let reach = floor_sqrt(q2 - square(k)).map_or(-1, |r| r.min(m));
                (-reach..=reach).map(move |j| (j, k))
            })),
        }
    }

    /// The x indices of this lattice's own points on row (j, k) (one of `rows()`).
    fn row(&self, j: i64, k: i64) -> Range<i64> {
        match self.extent {
            Extent::Box([nx, ..]) => 0..nx,
            Extent::Sphere { q2, m } => {
                let i = floor_sqrt(q2 - square(j) - square(k)).map_or(-1, |i| i.min(m));
                -i..i + 1
            }
        }
    }

    /// The indices i in `own` whose x lies in [lo, hi]. Estimated by division, then settled by
    /// comparing the actual coordinates, so the boundary test is exactly `lo <= x && x <= hi`.
    fn indices_within(&self, own: Range<i64>, lo: f64, hi: f64) -> Range<i64> {
        let x = |i: i64| self.coord(0, i);
        let index_of = |v: f64| (v - self.origin.x) / self.spacing - self.offset;
        let clamp = |t: f64| t.clamp(own.start as f64, own.end as f64) as i64;
        let mut first = clamp(index_of(lo).ceil());
        while first > own.start && x(first - 1) >= lo {
            first -= 1;
        }
        while first < own.end && x(first) < lo {
            first += 1;
        }
        let mut end = clamp(index_of(hi).floor() + 1.0);
        while end < own.end && x(end) <= hi {
            end += 1;
        }
        while end > first && x(end - 1) > hi {
            end -= 1;
        }
        first..end.max(first)
    }

    /// Upper bound on the number of rows (f64: it may be astronomically large).
    fn row_bound(&self) -> f64 {
        match self.extent {
            Extent::Box([_, ny, nz]) => ny as f64 * nz as f64,
            Extent::Sphere { m, .. } => (2.0 * m as f64 + 1.0).powi(2),
        }
    }

    /// Upper bound on the number of points.
    fn point_bound(&self) -> f64 {
        match self.extent {
            Extent::Box([nx, ny, nz]) => nx as f64 * ny as f64 * nz as f64,
            Extent::Sphere { m, .. } => (2.0 * m as f64 + 1.0).powi(3),
        }
    }
}

fn square(i: i64) -> f64 {
    i as f64 * i as f64
}

/// Largest integer i ≥ 0 with i² ≤ x (None for x < 0), at most [`MAX_INDEX`]. While the squares
/// are exact in f64 sqrt's rounding is fixed up, so sphere membership is the exact integer test.
fn floor_sqrt(x: f64) -> Option<i64> {
    if x < 0.0 {
        return None;
    }
    let mut i = x.sqrt().floor().min(MAX_INDEX) as i64;
    if x < EXACT_SQUARES {
        while square(i + 1) <= x {
            i += 1;
        }
        while square(i) > x {
            i -= 1;
        }
    }
    Some(i)
}

impl Shape {
    /// The closed x-interval where the line through (·, y, z) is inside this shape, if any.
    fn x_span(&self, y: f64, z: f64) -> Option<(f64, f64)> {
        match *self {
            Shape::Box { min, max } => (min.y <= y && y <= max.y && min.z <= z && z <= max.z).then_some((min.x, max.x)),
            Shape::Sphere { center, radius } => {
                let rest = radius * radius * (1.0 + SPHERE_SLACK) - (y - center.y).powi(2) - (z - center.z).powi(2);
                (rest >= 0.0).then(|| (center.x - rest.sqrt(), center.x + rest.sqrt()))
            }
        }
    }

    fn volume(&self) -> f64 {
        match *self {
            Shape::Box { min, max } => (max - min).element_product(),
            Shape::Sphere { radius, .. } => 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
        }
    }
}

/// The state of `spacing_for_count`: the closest count so far, and the spacings bracketing `n`.
struct SpacingSearch {
    target: usize,
    best_spacing: f64,
    best_error: usize,
    /// Largest spacing seen that gives more than `target` particles.
    too_many: Option<f64>,
    /// Smallest spacing seen that gives fewer than `target` particles.
    too_few: Option<f64>,
}

impl SpacingSearch {
    fn new(target: usize) -> Self {
        Self { target, best_spacing: f64::NAN, best_error: usize::MAX, too_many: None, too_few: None }
    }

    /// Notes one trial; true when it hit the target exactly.
    fn record(&mut self, spacing: f64, count: usize) -> bool {
        let error = count.abs_diff(self.target);
        if error < self.best_error {
            (self.best_spacing, self.best_error) = (spacing, error);
        }
        if count > self.target {
            self.too_many = Some(self.too_many.map_or(spacing, |s| s.max(spacing)));
        } else if count < self.target {
            self.too_few = Some(self.too_few.map_or(spacing, |s| s.min(spacing)));
        }
        error == 0
    }

    /// Middle of the bracket, while it is still wider than rounding.
    fn midpoint(&self) -> Option<f64> {
        let (small, large) = (self.too_many?, self.too_few?);
        (large - small > 1e-12 * large).then_some(0.5 * (small + large))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(blocks: &str, extra: &str) -> Scene {
        let text = format!(
            "end_time = 1\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n[fluid]\nspacing = 0.02\n{extra}\n\
             {blocks}\n[solver]\nmethod = \"wcsph\"\nsound_speed = 20\n"
        );
        Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
    }

    const BOX: &str = "[[fluid.blocks]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]";

    /// The spawn keeps exactly the lattice points half a spacing from every obstacle (a
    /// brute-force filter of the plain lattice), so a box face on the lattice's cell faces keeps
    /// its first layer; the count is still the spawn's.
    #[test]
    fn particles_keep_out_of_solids() {
        let solids = "[[solids]]\nshape = \"box\"\nposition = [0.06, 0.06, 0.06]\nsize = [0.04, 0.04, 0.04]\n\
                      [[solids]]\nshape = \"capsule\"\nposition = [0.02, 0.03, 0.08]\nradius = 0.015\nheight = 0.03\n\
                      rotation = [0, 0, 70]\n";
        let s = scene(BOX, solids);
        let spawned = s.spawn().positions;
        assert_eq!(spawned.len(), s.particle_count());
        let clear = |x: &DVec3| s.solids.iter().all(|solid| solid.surface(*x).distance >= 0.5 * 0.02 * (1.0 - 1e-6));
        let expected: Vec<DVec3> = scene(BOX, "").spawn().positions.into_iter().filter(clear).collect();
        assert_eq!(spawned, expected);
        assert!(scene(BOX, "").particle_count() > spawned.len() + 8, "the capsule removes some too");
        // The layer against the box's x-min face, half a spacing off it, is kept.
        assert!(spawned
            .iter()
            .any(|x| (x.x - 0.03).abs() < 1e-12 && (x.y - 0.05).abs() < 1e-12 && (x.z - 0.05).abs() < 1e-12));
    }

    /// A container keeps every lattice point inside it: a pipe of radius 8 spacings holds its
    /// volume's worth of particles (within the lattice's fit to the circle), where keeping only
    /// points half a spacing off its wall left it 14 % short.
    #[test]
    fn a_container_keeps_the_fluid_s_volume() {
        let text = "end_time = 1.0\n[domain]\nmin = [-0.025, -0.025, 0]\nmax = [0.025, 0.025, 0.02]\n\
                    [fluid]\nspacing = 0.0025\n[[fluid.blocks]]\nshape = \"box\"\nmin = [-0.025, -0.025, 0]\n\
                    max = [0.025, 0.025, 0.02]\n[solver]\nmethod = \"wcsph\"\nsound_speed = 20\n\
                    [[solids]]\nshape = \"cylinder\"\nposition = [0, 0, 0.01]\nradius = 0.02\nheight = 1\n\
                    rotation = [90, 0, 0]\nfluid = \"inside\"\n";
        let s = Scene::from_toml_str(text, "pipe.toml").unwrap_or_else(|e| panic!("{e}"));
        let volume = std::f64::consts::PI * 0.02f64.powi(2) * 0.02 / 0.0025f64.powi(3);
        let count = s.particle_count() as f64;
        assert!((count / volume - 1.0).abs() < 0.05, "{count} particles for a volume of {volume:.0}");
    }

    #[test]
    fn box_lattice_starts_half_a_spacing_in_and_runs_x_fastest() {
        let s = scene(BOX, "");
        let p = s.spawn().positions;
        assert_eq!(p.len(), 125);
        assert!((p[0] - DVec3::splat(0.01)).length() < 1e-12);
        assert!((p[1] - DVec3::new(0.03, 0.01, 0.01)).length() < 1e-12);
        assert!((p[5] - DVec3::new(0.01, 0.03, 0.01)).length() < 1e-12);
        assert!((p[25] - DVec3::new(0.01, 0.01, 0.03)).length() < 1e-12);
    }

    #[test]
    fn sphere_row_widths_match_brute_force() {
        let s = scene("[[fluid.blocks]]\nshape = \"sphere\"\ncenter = [0.5, 0.5, 0.5]\nradius = 0.1", "");
        // Radius 5 spacings: count integer points with i² + j² + k² ≤ 25.
        let brute = (-5i64..=5)
            .flat_map(|i| (-5i64..=5).flat_map(move |j| (-5i64..=5).map(move |k| i * i + j * j + k * k)))
            .filter(|&d| d <= 25)
            .count();
        assert_eq!(s.particle_count(), brute);
        assert_eq!(s.spawn().positions.len(), brute);
    }

    #[test]
    fn subtract_handles_overlapping_and_nested_cover() {
        let mut out = Vec::new();
        subtract(0..10, &mut [5..7, 2..3, 6..8, 9..10], &mut out);
        assert_eq!(out, vec![0..2, 3..5, 8..9]);
        out.clear();
        subtract(0..4, &mut [1..2, 0..4], &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn indices_within_matches_the_coordinate_test() {
        let lattice = Lattice::new(&Shape::Box { min: DVec3::ZERO, max: DVec3::ONE }, 0.1, LATTICE_SLACK);
        for (lo, hi) in [(0.05, 0.45), (0.0, 1.0), (0.3, 0.31), (-5.0, 0.05), (0.95, 9.0), (0.5, 0.4)] {
            let expected: Vec<i64> =
                (0..10).filter(|&i| lo <= lattice.coord(0, i) && lattice.coord(0, i) <= hi).collect();
            let got: Vec<i64> = lattice.indices_within(0..10, lo, hi).collect();
            assert_eq!(got, expected, "[{lo}, {hi}]");
        }
    }

    #[test]
    fn sound_speed_and_smoothing_length() {
        let s = scene(BOX, "");
        assert_eq!(s.sound_speed(), 20.0);
        assert!((s.smoothing_length() - 0.04).abs() < 1e-15);
        // Dense cells have edge h/2: 1 m / 0.02 m.
        assert_eq!(s.cell_size(), 0.02);
        assert_eq!(s.dense_grid_dims(), [50, 50, 50]);
        let mut sesph = s.clone();
        sesph.solver.method = SolverMethod::Sesph { stiffness: 400.0 };
        assert_eq!(sesph.sound_speed(), 20.0);
    }

    #[test]
    fn dense_cells_are_half_h_unless_too_many() {
        let s = scene(BOX, "");
        assert_eq!(s.cell_size(), 0.5 * s.smoothing_length());
        // 1 m box, h = 0.004 m: 500^3 cells of h/2 are over 2^24, 250^3 cells of h are not.
        let mut fine = s.clone();
        fine.fluid.spacing = 0.002;
        assert_eq!(fine.cell_size(), fine.smoothing_length());
        assert!(fine.dense_grid_dims().iter().map(|&n| n as u64).product::<u64>() <= MAX_DENSE_CELLS as u64);
    }

    #[test]
    fn calibrated_viscosity_gives_the_exact_laplacian_of_a_parabola() {
        // v = (y², 0, 0) on the rest lattice: ν ∇²v = (2ν, 0, 0) at an interior particle.
        use crate::reference::{evaluate, ReferenceParams};
        for kernel in ["muller", "cubic_spline", "wendland_c2"] {
            for support in [2.0, 3.0] {
                let text = format!(
                    "end_time = 1\n[domain]\nmin = [0, 0, 0]\nmax = [0.3, 0.3, 0.3]\n[fluid]\nspacing = 0.02\n\
                     [[fluid.blocks]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.3, 0.3, 0.3]\n[solver]\n\
                     method = \"wcsph\"\nsound_speed = 20\nkernel = \"{kernel}\"\nsupport = {support}\n\
                     [viscosity]\nkinematic = 0.01\n"
                );
                let s = Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
                let factor = s.viscosity_calibration();
                assert!((0.8..1.25).contains(&factor), "{kernel} {support}: calibration {factor}");
                let particles = s.spawn();
                let velocities: Vec<DVec3> =
                    particles.positions.iter().map(|p| DVec3::new(p.y * p.y, 0.0, 0.0)).collect();
                let mut params = ReferenceParams::from_scene(&s, s.smoothing_length(), s.particle_mass());
                params.gravity = DVec3::ZERO;
                params.viscosity.artificial = 0.0;
                let centre =
                    particles.positions.iter().position(|p| (*p - DVec3::splat(0.15)).length() < 0.01).unwrap();
                let a = evaluate(&params, &particles.positions, &velocities).acceleration[centre];
                assert!((a.x / 0.02 - 1.0).abs() < 1e-9, "{kernel} {support}: ν∇²v = {} for 0.02", a.x);
            }
        }
    }

    #[test]
    fn the_gradient_calibration_is_the_lattice_moment() {
        for kernel in ["muller", "cubic_spline", "wendland_c2"] {
            let text = format!(
                "end_time = 1\n[domain]\nmin = [0, 0, 0]\nmax = [0.3, 0.3, 0.3]\n[fluid]\nspacing = 0.02\n\
                 [[fluid.blocks]]\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.3, 0.3, 0.3]\n[solver]\n\
                 method = \"wcsph\"\nsound_speed = 20\nkernel = \"{kernel}\"\nsupport = 2\n"
            );
            let s = Scene::from_toml_str(&text, "test.toml").unwrap_or_else(|e| panic!("{e}"));
            let factor = s.gradient_calibration();
            assert!((0.9..1.2).contains(&factor), "{kernel}: calibration {factor}");
            if kernel == "wendland_c2" {
                // C = 0.9501 (computed independently over the 5³ lattice).
                assert!((factor * 0.950149 - 1.0).abs() < 1e-5, "{factor}");
            }
        }
    }

    #[test]
    fn seed_does_not_matter_without_jitter() {
        assert_eq!(scene(BOX, "seed = 5").spawn(), scene(BOX, "seed = 6").spawn());
    }

    #[test]
    fn absurd_spacings_are_counted_past_the_limit_quickly() {
        let sphere = scene("[[fluid.blocks]]\nshape = \"sphere\"\ncenter = [0.5, 0.5, 0.5]\nradius = 0.1", "");
        let boxed = scene(BOX, "");
        for base in [sphere, boxed] {
            for spacing in [1e-6, 1e-12, 1e-300] {
                let fine = base.with_spacing(spacing);
                assert!(fine.count_particles_up_to(MAX_PARTICLES) > MAX_PARTICLES, "{spacing}");
                assert!(fine.check_spawn("t").unwrap_err().message.contains("up to about"), "{spacing}");
            }
        }
    }

    #[test]
    fn with_particle_count_rejects_zero_and_over_limit() {
        let s = scene(BOX, "");
        assert!(s.with_particle_count(0).is_err());
        assert!(s.with_particle_count(MAX_PARTICLES + 1).is_err());
        assert_eq!(s.with_particle_count(125).unwrap().particle_count(), 125);
    }
}
