//! Fixed-radius neighbour search for the CPU reference: every pair (i, j), j ≠ i, closer than the
//! support radius h. Small clouds use brute force; larger ones a uniform grid of cell size h, so
//! a neighbour can only lie in the 27 cells around a particle's own.
//!
//! Both searches return each particle's neighbours in ascending index order, so the sums built on
//! them are evaluated in the same order — and give bit-identical results — whichever was used.

use crate::boundary::PeriodicBox;
use glam::DVec3;

/// Below this many particles the O(N²) search is cheaper than building a grid.
pub const BRUTE_FORCE_BELOW: usize = 2048;

/// Neighbour lists in compressed-row form: the neighbours of particle `i` are
/// `indices[offsets[i]..offsets[i + 1]]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NeighbourList {
    offsets: Vec<usize>,
    indices: Vec<u32>,
}

impl NeighbourList {
    /// Brute force below [`BRUTE_FORCE_BELOW`] particles, the grid search otherwise.
    pub fn build(positions: &[DVec3], h: f64) -> Self {
        if positions.len() < BRUTE_FORCE_BELOW {
            Self::brute_force(positions, h)
        } else {
            Self::grid(positions, h)
        }
    }

    /// As [`build`](Self::build), with particles also neighbours across the periodic faces of
    /// `periodic`: the search runs on the particles plus their images beyond those faces (those
    /// within h of a face), and each image found is reported as the particle it copies. A period
    /// longer than 2h keeps a pair from meeting twice.
    pub fn build_periodic(positions: &[DVec3], h: f64, periodic: &PeriodicBox) -> Self {
        if !periodic.axes.contains(&true) {
            return Self::build(positions, h);
        }
        let mut extended = positions.to_vec();
        let mut original: Vec<u32> = (0..positions.len() as u32).collect();
        for (i, &x) in positions.iter().enumerate() {
            for shift in periodic.image_shifts(x, h) {
                extended.push(x + shift);
                original.push(i as u32);
            }
        }
        let list = Self::build(&extended, h);
        Self::from_rows(positions.len(), |i, row| row.extend(list.of(i).iter().map(|&j| original[j as usize])))
    }

    /// Tests every pair: the obviously correct search the grid is checked against.
    pub fn brute_force(positions: &[DVec3], h: f64) -> Self {
        let h2 = h * h;
        Self::from_rows(positions.len(), |i, row| {
            let xi = positions[i];
            row.extend(
                (0..positions.len()).filter(|&j| j != i && xi.distance_squared(positions[j]) < h2).map(|j| j as u32),
            );
        })
    }

    /// Uniform grid of cell size h over the particles' bounding box.
    ///
    /// Particles are sorted by cell key with x the fastest-varying axis, so the three cells of one
    /// x-row around a particle are a single contiguous run of the sorted array: each particle does
    /// nine binary searches rather than 27 cell look-ups, and the memory is O(N) however sparse the
    /// cloud is (a dense cell array over an exploded cloud could be enormous).
    pub fn grid(positions: &[DVec3], h: f64) -> Self {
        match CellGrid::new(positions, h) {
            Some(grid) => grid.neighbours(positions, h),
            // The bounding box has more cells than a u64 key can number (a runaway or non-finite
            // particle): brute force is slow but still right.
            None => Self::brute_force(positions, h),
        }
    }

    /// Number of particles the list was built for.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours of particle `i`, in ascending order.
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i]..self.offsets[i + 1]]
    }

    /// Total number of (ordered) neighbour pairs.
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }

    /// Builds the list row by row; `fill_row(i, row)` appends the neighbours of `i` to an empty
    /// `row` in any order, and the row is sorted here.
    fn from_rows(n: usize, mut fill_row: impl FnMut(usize, &mut Vec<u32>)) -> Self {
        let mut offsets = Vec::with_capacity(n + 1);
        let mut indices = Vec::new();
        let mut row = Vec::new();
        offsets.push(0);
        for i in 0..n {
            row.clear();
            fill_row(i, &mut row);
            row.sort_unstable();
            indices.extend_from_slice(&row);
            offsets.push(indices.len());
        }
        Self { offsets, indices }
    }
}

/// The particles sorted by the linear key of their grid cell.
struct CellGrid {
    origin: DVec3,
    /// Cells per axis.
    dims: [u64; 3],
    /// Cell key of each sorted particle, ascending.
    keys: Vec<u64>,
    /// Original index of each sorted particle.
    order: Vec<u32>,
    /// Position of each sorted particle (kept alongside for cache-friendly distance tests).
    sorted: Vec<DVec3>,
    /// For a compact cloud, the index in the sorted arrays where each cell's particles start
    /// (one entry per cell, plus the end): a run is then two loads instead of two binary searches.
    cell_start: Option<Vec<u32>>,
}

/// Cell-start tables are kept for up to this many cells per particle.
const DENSE_CELLS_PER_PARTICLE: u64 = 8;

impl CellGrid {
    /// `None` when the cell count of the bounding box does not fit a u64 key.
    fn new(positions: &[DVec3], h: f64) -> Option<Self> {
        let (min, max) =
            positions.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        if positions.is_empty() {
            return Some(Self {
                origin: DVec3::ZERO,
                dims: [1; 3],
                keys: vec![],
                order: vec![],
                sorted: vec![],
                cell_start: None,
            });
        }
        let extent = ((max - min) / h).floor();
        if !extent.is_finite() {
            return None;
        }
        let dims = [extent.x as u64 + 1, extent.y as u64 + 1, extent.z as u64 + 1];
        dims[0].checked_mul(dims[1])?.checked_mul(dims[2])?;

        let mut grid = Self { origin: min, dims, keys: vec![], order: vec![], sorted: vec![], cell_start: None };
        let mut keyed: Vec<(u64, u32)> =
            positions.iter().enumerate().map(|(i, &p)| (grid.key(grid.cell_of(p, h)), i as u32)).collect();
        keyed.sort_unstable();
        grid.keys = keyed.iter().map(|&(key, _)| key).collect();
        grid.order = keyed.iter().map(|&(_, i)| i).collect();
        grid.sorted = grid.order.iter().map(|&i| positions[i as usize]).collect();
        grid.cell_start = grid.cell_starts(positions.len() as u64);
        Some(grid)
    }

    /// Integer cell coordinates, clamped into the grid (only rounding can push a particle on the
    /// bounding box's far face one cell out).
    fn cell_of(&self, p: DVec3, h: f64) -> [u64; 3] {
        let c = ((p - self.origin) / h).floor();
        let clamp = |v: f64, n: u64| (v.max(0.0) as u64).min(n - 1);
        [clamp(c.x, self.dims[0]), clamp(c.y, self.dims[1]), clamp(c.z, self.dims[2])]
    }

    fn key(&self, [x, y, z]: [u64; 3]) -> u64 {
        (z * self.dims[1] + y) * self.dims[0] + x
    }

    /// The start of every cell's run in the sorted arrays, when the grid has few enough cells.
    fn cell_starts(&self, n: u64) -> Option<Vec<u32>> {
        let cells = self.dims.iter().product::<u64>();
        if cells > DENSE_CELLS_PER_PARTICLE * n.max(1024) {
            return None;
        }
        let mut starts = Vec::with_capacity(cells as usize + 1);
        let mut s = 0;
        for cell in 0..=cells {
            // Sorted keys: advance past every particle in the cells before this one.
            while s < self.keys.len() && self.keys[s] < cell {
                s += 1;
            }
            starts.push(s as u32);
        }
        Some(starts)
    }

    /// Index range in the sorted arrays of the particles whose keys lie in `lo..=hi`.
    fn run(&self, lo: u64, hi: u64) -> std::ops::Range<usize> {
        if let Some(starts) = &self.cell_start {
            return starts[lo as usize] as usize..starts[hi as usize + 1] as usize;
        }
        let start = self.keys.partition_point(|&k| k < lo);
        let end = start + self.keys[start..].partition_point(|&k| k <= hi);
        start..end
    }

    /// The neighbour list of every particle, from the 3×3 rows of cells around its own.
    ///
    /// A pair closer than h lies in adjacent cells, except when r is within rounding of h, where
    /// the two cell indices can differ by two; such a pair would carry W(r) ≈ 0 anyway.
    fn neighbours(&self, positions: &[DVec3], h: f64) -> NeighbourList {
        let h2 = h * h;
        let [nx, ny, nz] = self.dims;
        // Neighbouring coordinates along one axis, kept inside the grid.
        let span = |c: u64, n: u64| c.saturating_sub(1)..=(c + 1).min(n - 1);
        NeighbourList::from_rows(positions.len(), |i, row| {
            let xi = positions[i];
            let [cx, cy, cz] = self.cell_of(xi, h);
            let (x_lo, x_hi) = (cx.saturating_sub(1), (cx + 1).min(nx - 1));
            for z in span(cz, nz) {
                for y in span(cy, ny) {
                    for s in self.run(self.key([x_lo, y, z]), self.key([x_hi, y, z])) {
                        let j = self.order[s];
                        if j as usize != i && xi.distance_squared(self.sorted[s]) < h2 {
                            row.push(j);
                        }
                    }
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn random_cloud(n: usize, min: f64, max: f64, seed: u64) -> Vec<DVec3> {
        let mut rng = Pcg64::seed_from_u64(seed);
        (0..n)
            .map(|_| DVec3::new(rng.random_range(min..max), rng.random_range(min..max), rng.random_range(min..max)))
            .collect()
    }

    fn assert_same(positions: &[DVec3], h: f64) -> NeighbourList {
        let brute = NeighbourList::brute_force(positions, h);
        let grid = NeighbourList::grid(positions, h);
        for i in 0..positions.len() {
            assert_eq!(brute.of(i), grid.of(i), "neighbours of particle {i}");
        }
        assert_eq!(brute, grid);
        // The same grid without its cell-start table looks runs up by binary search instead.
        let mut searched = CellGrid::new(positions, h).expect("finite cloud");
        searched.cell_start = None;
        assert_eq!(searched.neighbours(positions, h), brute, "binary-search runs");
        brute
    }

    #[test]
    fn grid_and_brute_force_agree_on_a_random_cloud() {
        // ~30 neighbours each, in a box off the origin so negative coordinates are exercised.
        let mut positions = random_cloud(3000, -1.0, 2.0, 7);
        let h = 0.4;
        // Points exactly on cell faces, exactly h apart (not neighbours), and coincident.
        positions.extend((0..5).map(|k| DVec3::splat(-1.0 + k as f64 * h)));
        positions.push(positions[10]);
        let list = assert_same(&positions, h);
        let mean = list.pair_count() as f64 / positions.len() as f64;
        assert!((20.0..40.0).contains(&mean), "mean neighbour count {mean}");
        // The coincident pair are neighbours of each other.
        let last = positions.len() - 1;
        assert!(list.of(10).contains(&(last as u32)) && list.of(last).contains(&10));
    }

    #[test]
    fn neighbour_lists_are_symmetric_and_exclude_self() {
        let positions = random_cloud(500, 0.0, 1.0, 3);
        let list = NeighbourList::build(&positions, 0.15);
        for i in 0..positions.len() {
            for &j in list.of(i) {
                assert_ne!(j as usize, i);
                assert!(list.of(j as usize).contains(&(i as u32)), "{i} sees {j} but not back");
                assert!(positions[i].distance(positions[j as usize]) < 0.15);
            }
        }
    }

    #[test]
    fn periodic_neighbours_are_the_nearest_images_within_h() {
        let periodic = PeriodicBox { min: DVec3::ZERO, size: DVec3::ONE, axes: [true, false, true] };
        let positions = random_cloud(2500, 0.0, 1.0, 13);
        let h = 0.12;
        let list = NeighbourList::build_periodic(&positions, h, &periodic);
        for i in 0..positions.len() {
            let expected: Vec<u32> = (0..positions.len())
                .filter(|&j| j != i && periodic.separation(positions[i], positions[j]).length() < h)
                .map(|j| j as u32)
                .collect();
            assert_eq!(list.of(i), expected, "neighbours of particle {i}");
        }
        // Corners see across both periodic axes at once.
        let corner = [DVec3::new(0.01, 0.5, 0.01), DVec3::new(0.99, 0.5, 0.99), DVec3::new(0.99, 0.5, 0.5)];
        let list = NeighbourList::build_periodic(&corner, h, &periodic);
        assert_eq!(list.of(0), &[1]);
        assert!(list.of(2).is_empty());
        assert!((periodic.wrap(DVec3::new(1.25, 1.25, -0.25)) - DVec3::new(0.25, 1.25, 0.75)).length() < 1e-12);
    }

    #[test]
    fn grid_copes_with_sparse_and_degenerate_clouds() {
        // A far outlier makes the bounding box huge; a plane has one cell across.
        let mut sparse = random_cloud(2100, 0.0, 1.0, 11);
        sparse.push(DVec3::new(1e5, -1e5, 3e4));
        assert_same(&sparse, 0.1);
        let plane: Vec<DVec3> = random_cloud(300, 0.0, 1.0, 5).into_iter().map(|p| p.with_z(0.5)).collect();
        assert_same(&plane, 0.1);
        assert_same(&[DVec3::ONE], 0.1);
        assert!(NeighbourList::grid(&[], 0.1).is_empty());
    }
}
