//! How numbers and counts read in messages: a value a user typed comes back as they would write
//! it (`0.025`, `1e-30`, `1e30`, never thirty zeros), a derived value to a few significant digits
//! in the same style, and a count agrees with its noun (`1 particle`, `2 particles`).

/// `value` as a person writes it: plain decimals between 1e-4 and 1e6, scientific notation
/// (the shortest that reads back as the same f64) outside, `0` for zero.
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-4..1e6).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A derived value (not one the user typed) to `digits` significant digits, then as [`number`]
/// writes it: `rounded(0.15000000009, 4)` is `0.15`, `rounded(17320.508, 4)` is `17320`.
pub fn rounded(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return number(value);
    }
    let text = format!("{value:.*e}", digits.saturating_sub(1));
    number(text.parse().unwrap_or(value))
}

/// `count` followed by `noun`, with an `s` unless the count is one: `count(1, "frame")` is
/// `1 frame`, `count(3, "frame")` is `3 frames`.
pub fn count(count: u64, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_typed() {
        assert_eq!(number(1e-30), "1e-30");
        assert_eq!(number(1e30), "1e30");
        assert_eq!(number(-2.5e-7), "-2.5e-7");
        assert_eq!(number(0.025), "0.025");
        assert_eq!(number(1000.0), "1000");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(123456.5), "123456.5");
        assert_eq!(number(1e6), "1e6");
        assert_eq!(number(f64::INFINITY), "inf");
        assert_eq!(number(f64::NAN), "NaN");
    }

    #[test]
    fn derived_values_are_rounded_to_their_digits() {
        assert_eq!(rounded(0.15000000009227357, 4), "0.15");
        assert_eq!(rounded(17320.508075688773, 4), "17320");
        assert_eq!(rounded(-0.010000000000000009, 4), "-0.01");
        assert_eq!(rounded(0.03333333333333333, 4), "0.03333");
        assert_eq!(rounded(9.99944e-5, 6), "9.99944e-5");
        assert_eq!(rounded(0.0, 4), "0");
    }

    #[test]
    fn counts_agree_with_their_noun() {
        assert_eq!(count(1, "particle"), "1 particle");
        assert_eq!(count(0, "particle"), "0 particles");
        assert_eq!(count(2, "frame"), "2 frames");
    }
}
