//! The error measures of the report, as plain functions of numbers so each can be checked on
//! inputs worked out by hand.

/// √(Σ (value − exact)² / Σ exact²): the relative L2 error of a field. NaN for no data.
pub fn relative_l2(values: &[f64], exact: &[f64]) -> f64 {
    assert_eq!(values.len(), exact.len(), "one exact value per value");
    let error: f64 = values.iter().zip(exact).map(|(v, e)| (v - e).powi(2)).sum();
    let norm: f64 = exact.iter().map(|e| e * e).sum();
    if values.is_empty() || norm == 0.0 {
        return f64::NAN;
    }
    (error / norm).sqrt()
}

/// The mean value in each of `bins` bins of `width` along a coordinate from 0, for (coordinate,
/// value) samples: (bin centre, mean) for every bin with a sample. A coordinate below 0 counts in
/// the first bin, one past the last bin in the last: a profile across a channel or a pipe.
pub fn bin_means(samples: impl Iterator<Item = (f64, f64)>, width: f64, bins: usize) -> Vec<(f64, f64)> {
    let mut sums = vec![(0.0, 0usize); bins];
    for (coordinate, value) in samples {
        let bin = ((coordinate / width).floor().max(0.0) as usize).min(bins - 1);
        sums[bin].0 += value;
        sums[bin].1 += 1;
    }
    let centre = |k: usize| (k as f64 + 0.5) * width;
    sums.iter().enumerate().filter(|(_, s)| s.1 > 0).map(|(k, s)| (centre(k), s.0 / s.1 as f64)).collect()
}

/// max |value − exact| / |exact|, over points whose exact value is non-zero. NaN for none.
pub fn max_relative(values: &[f64], exact: &[f64]) -> f64 {
    assert_eq!(values.len(), exact.len(), "one exact value per value");
    values.iter().zip(exact).filter(|(_, e)| **e != 0.0).map(|(v, e)| ((v - e) / e).abs()).fold(f64::NAN, f64::max)
}

/// √(mean (value − reference)²).
pub fn rms_difference(values: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(values.len(), reference.len(), "one reference value per value");
    if values.is_empty() {
        return f64::NAN;
    }
    let sum: f64 = values.iter().zip(reference).map(|(v, r)| (v - r).powi(2)).sum();
    (sum / values.len() as f64).sqrt()
}

/// √(mean ((value − reference) / reference)²): the RMS relative error.
pub fn relative_rms(values: &[f64], reference: &[f64]) -> f64 {
    let ratios: Vec<f64> = values.iter().zip(reference).map(|(v, r)| v / r).collect();
    rms_difference(&ratios, &vec![1.0; ratios.len()])
}

/// The farthest of `coordinates` reachable from `origin` in steps shorter than `max_gap`: how far
/// a body of fluid attached to a wall at `origin` reaches along one axis, with drops that a gap
/// of `max_gap` or more detaches left out. `origin` when no coordinate is within `max_gap` of it.
pub fn connected_reach(coordinates: impl IntoIterator<Item = f64>, origin: f64, max_gap: f64) -> f64 {
    let mut sorted: Vec<f64> = coordinates.into_iter().filter(|x| x.is_finite() && *x >= origin).collect();
    sorted.sort_by(f64::total_cmp);
    let mut reach = origin;
    for x in sorted {
        if x - reach >= max_gap {
            break;
        }
        reach = x;
    }
    reach
}

/// How much less room a body of water takes than its rest lattice (m³): Σ s³ (1 − ρ0/ρ) over the
/// particles at (height, density) more than `h` below `surface`, s³ = `cell` a lattice point's
/// volume at rest. Those particles' SPH densities are whole sums (the walls' and bodies' tables
/// complete them near a solid), and each one's room scales as 1/ρ; the top layers' sums are
/// short of the neighbours above them, so they count at rest: within h of a free surface a state
/// equation compresses water by at most ρ0 g h / K (4e-4 at c0 = 25 m/s, h = 2.5 cm, against
/// 2e-3 on average over the bodies case's 0.25 m of water).
/// The water's surface at its rest lattice's volume N s³ reads high by this over the tank's
/// area: a state-equation solver compresses its water by ρ0 g depth / (2 K) on average, an
/// iterative one by what its tolerance leaves.
pub fn water_compression(
    particles: impl IntoIterator<Item = (f64, f64)>,
    rest_density: f64,
    cell: f64,
    surface: f64,
    h: f64,
) -> f64 {
    particles.into_iter().filter(|(y, _)| *y < surface - h).map(|(_, rho)| cell * (1.0 - rest_density / rho)).sum()
}

/// The order p of error ∝ resolution^−p: minus the least-squares slope of ln(error) against
/// ln(resolution). None with fewer than two usable (finite, positive) points.
pub fn convergence_order(resolutions: &[f64], errors: &[f64]) -> Option<f64> {
    let points: Vec<(f64, f64)> = resolutions
        .iter()
        .zip(errors)
        .filter(|(n, e)| **n > 0.0 && **e > 0.0 && e.is_finite())
        .map(|(n, e)| (n.ln(), e.ln()))
        .collect();
    if points.len() < 2 {
        return None;
    }
    let count = points.len() as f64;
    let (mean_x, mean_y) = points.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0 / count, y + p.1 / count));
    let spread: f64 = points.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    if spread == 0.0 {
        return None;
    }
    let covariance: f64 = points.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    Some(-covariance / spread)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn water_compression_counts_only_the_particles_below_the_surface_s_layers() {
        // Two particles pressed 1 % and 4 % over ρ0 deep down, one at ρ0, one 0.1 under a
        // surface at 1 with h = 0.2 whose short sum must not count, cells of 0.5.
        let particles = [(0.1, 1010.0), (0.2, 1040.0), (0.3, 1000.0), (0.9, 700.0)];
        let saved = water_compression(particles, 1000.0, 0.5, 1.0, 0.2);
        let exact = 0.5 * (1.0 - 1000.0 / 1010.0) + 0.5 * (1.0 - 1000.0 / 1040.0);
        assert!((saved - exact).abs() < 1e-15, "{saved} against {exact}");
        assert_eq!(water_compression([(0.9, 2000.0)], 1000.0, 0.5, 1.0, 0.2), 0.0);
    }

    #[test]
    fn bin_means_average_each_bin_and_clamp_the_ends() {
        let samples = [(-0.1, 1.0), (0.2, 3.0), (0.5, 4.0), (0.7, 6.0), (9.0, 10.0)];
        // Width 0.5, 3 bins: [−0.1, 0.2] in the first, 0.5 and 0.7 in the second, 9 in the last.
        let means = bin_means(samples.into_iter(), 0.5, 3);
        assert_eq!(means, vec![(0.25, 2.0), (0.75, 5.0), (1.25, 10.0)]);
        assert_eq!(bin_means([(0.1, 1.0)].into_iter(), 0.5, 3), vec![(0.25, 1.0)], "empty bins left out");
    }

    #[test]
    fn relative_l2_and_max_relative_on_hand_worked_values() {
        // errors (1, −1, 0) against (3, 4, 0): √(2 / 25)
        let l2 = relative_l2(&[4.0, 3.0, 0.0], &[3.0, 4.0, 0.0]);
        assert!((l2 - (2.0f64 / 25.0).sqrt()).abs() < 1e-15);
        // |4 − 3| / 3 is the larger of 1/3 and 1/4; the exact zero is left out.
        assert!((max_relative(&[4.0, 3.0, 7.0], &[3.0, 4.0, 0.0]) - 1.0 / 3.0).abs() < 1e-15);
        assert!(relative_l2(&[], &[]).is_nan() && max_relative(&[1.0], &[0.0]).is_nan());
        assert_eq!(relative_l2(&[1.0, 2.0], &[1.0, 2.0]), 0.0);
    }

    #[test]
    fn rms_measures_on_hand_worked_values() {
        // differences (1, −3): √((1 + 9) / 2) = √5
        assert!((rms_difference(&[2.0, 1.0], &[1.0, 4.0]) - 5.0f64.sqrt()).abs() < 1e-15);
        // relative (+10 %, −30 %): √((0.01 + 0.09) / 2)
        assert!((relative_rms(&[1.1, 2.1], &[1.0, 3.0]) - 0.05f64.sqrt()).abs() < 1e-12);
        assert!(rms_difference(&[], &[]).is_nan());
    }

    #[test]
    fn connected_reach_stops_at_the_first_gap() {
        // steps 0.1, 0.3, 0.3 then a gap of 0.8 ≥ 0.5 to a detached drop
        assert_eq!(connected_reach([0.7, 0.1, 0.4, 1.5], 0.0, 0.5), 0.7);
        assert_eq!(connected_reach([0.6], 0.0, 0.5), 0.0, "nothing within a gap of the wall");
        assert_eq!(connected_reach([], 1.0, 0.5), 1.0);
        // Points behind the origin and NaNs are ignored; a step of exactly max_gap breaks.
        assert_eq!(connected_reach([-0.3, f64::NAN, 0.25, 0.75], 0.0, 0.5), 0.25);
        // A lattice of spacing s from the wall: its last point, s/2 short of the block's face.
        let s = 0.1;
        let reach = connected_reach((0..10).map(|i| (i as f64 + 0.5) * s), 0.0, 2.0 * s);
        assert!((reach - 0.95).abs() < 1e-12);
    }

    #[test]
    fn convergence_order_is_the_log_log_slope() {
        // error = 3 n^−2 exactly
        let n: [f64; 3] = [10.0, 20.0, 40.0];
        let e: Vec<f64> = n.iter().map(|n| 3.0 * n.powf(-2.0)).collect();
        assert!((convergence_order(&n, &e).unwrap() - 2.0).abs() < 1e-12);
        // Growing error: a negative order. Unusable points are dropped.
        let order = convergence_order(&[10.0, 20.0, 40.0], &[0.1, 0.2, f64::NAN]).unwrap();
        assert!((order + 1.0).abs() < 1e-12);
        assert_eq!(convergence_order(&[10.0], &[0.1]), None);
        assert_eq!(convergence_order(&[10.0, 10.0], &[0.1, 0.2]), None);
    }
}
