//! Which particle counts a benchmark run measures: the default ladder (each size 4× the last, so
//! the scaling fit has even spacing in log N), the quick subset, and lists given by the user.

use anyhow::{bail, Result};

/// 16k, 65k, 262k and 1M particles (2^14 … 2^20).
pub const DEFAULT_SIZES: [usize; 4] = [1 << 14, 1 << 16, 1 << 18, 1 << 20];
/// The sizes `--quick` keeps: a few seconds each on a software adapter.
pub const QUICK_SIZES: [usize; 2] = [1 << 14, 1 << 16];

/// Parses a comma-separated list of particle counts: plain integers (`_` allowed as a separator)
/// or with a decimal suffix, `k` = 1 000 and `M` = 1 000 000 (`16k`, `1.5M`).
pub fn parse_sizes(list: &str) -> Result<Vec<usize>> {
    let sizes: Vec<usize> = list.split(',').map(|item| parse_size(item.trim())).collect::<Result<_>>()?;
    if sizes.is_empty() {
        bail!("no particle counts in `{list}`");
    }
    Ok(sizes)
}

fn parse_size(item: &str) -> Result<usize> {
    let digits = item.replace('_', "");
    let (number, scale) = match digits.strip_suffix(['k', 'K']) {
        Some(number) => (number, 1e3),
        None => match digits.strip_suffix('M') {
            Some(number) => (number, 1e6),
            None => (digits.as_str(), 1.0),
        },
    };
    let value = number.parse::<f64>().ok().map(|v| v * scale);
    match value {
        Some(count) if count.is_finite() && count >= 1.0 && count.fract() == 0.0 => Ok(count as usize),
        _ => bail!("`{item}` is not a particle count (e.g. 16384, 16k, 1M)"),
    }
}

/// The sizes of `all` that are not in `selected`, in order: those a run reports as not selected.
pub fn not_selected(all: &[usize], selected: &[usize]) -> Vec<usize> {
    all.iter().copied().filter(|n| !selected.contains(n)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_parse_with_and_without_suffixes() {
        assert_eq!(parse_sizes("16384, 65_536").unwrap(), [16_384, 65_536]);
        assert_eq!(parse_sizes("16k,1M,1.5M,2K").unwrap(), [16_000, 1_000_000, 1_500_000, 2_000]);
        for bad in ["", "0", "-5", "1.5", "abc", "16kk", "1e400", "4,,5"] {
            assert!(parse_sizes(bad).is_err(), "`{bad}` was accepted");
        }
        assert!(parse_sizes("12x").unwrap_err().to_string().contains("`12x`"));
    }

    #[test]
    fn the_quick_sizes_are_the_smallest_defaults() {
        assert_eq!(QUICK_SIZES[..], DEFAULT_SIZES[..2]);
        assert_eq!(not_selected(&DEFAULT_SIZES, &QUICK_SIZES), [1 << 18, 1 << 20]);
    }
}
