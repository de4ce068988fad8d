//! Summaries of repeated timings: the median (robust to the odd batch slowed by another process
//! on a shared machine) and the scaling exponent of a cost against the problem size.

/// The median of `samples`; the mean of the middle two for an even count. NaN for no samples.
pub fn median(samples: &[f64]) -> f64 {
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// The exponent k of cost ∝ size^k: the least-squares slope of ln(cost) against ln(size).
/// `None` with fewer than two distinct sizes, or a size or cost that is not positive.
pub fn power_law_exponent(points: &[(f64, f64)]) -> Option<f64> {
    if points.iter().any(|&(size, cost)| !(size > 0.0 && cost > 0.0)) {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|&(size, cost)| (size.ln(), cost.ln())).collect();
    let n = logs.len() as f64;
    let mean_x = logs.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_y = logs.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    // sxx vanishes when all sizes are equal: no slope to fit.
    (sxx > 1e-12).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_ignores_outliers() {
        assert_eq!(median(&[3.0, 1.0, 100.0]), 3.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&[7.0]), 7.0);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn the_exponent_of_linear_and_quadratic_costs() {
        let sizes = [16_384.0, 65_536.0, 262_144.0, 1_048_576.0];
        let linear: Vec<_> = sizes.iter().map(|&n| (n, 3e-6 * n)).collect();
        let quadratic: Vec<_> = sizes.iter().map(|&n| (n, 2e-11 * n * n)).collect();
        assert!((power_law_exponent(&linear).unwrap() - 1.0).abs() < 1e-12);
        assert!((power_law_exponent(&quadratic).unwrap() - 2.0).abs() < 1e-12);
        let constant: Vec<_> = sizes.iter().map(|&n| (n, 5.0)).collect();
        assert!(power_law_exponent(&constant).unwrap().abs() < 1e-12);
    }

    #[test]
    fn the_exponent_needs_two_sizes_and_positive_values() {
        assert_eq!(power_law_exponent(&[]), None);
        assert_eq!(power_law_exponent(&[(1000.0, 1.0)]), None);
        assert_eq!(power_law_exponent(&[(1000.0, 1.0), (1000.0, 2.0)]), None);
        assert_eq!(power_law_exponent(&[(1000.0, 1.0), (2000.0, 0.0)]), None);
    }
}
