//! Costs are money: `tvl solve` and `tvl optimize` compare them to the cent
//! (docs/language.md, `cost`); [`crate::number::money`] prints them.
//!
//! A track's cost is a floating-point sum (`per_m3 × thickness × width` over
//! its components), so two designs of the same price can differ in the last
//! bits (0.1 + 0.2 against 0.3). Compared exactly, such a tie would go to
//! whichever sum rounded lower instead of to the quieter design.

use std::cmp::Ordering;

/// Above this a cent is finer than the 1e-9 relative rounding of the sums, so
/// costs are compared to ten significant digits instead.
pub const CENTS_BELOW: f64 = 1e7;

/// The cost as it is compared: rounded to the cent, or to ten significant
/// digits from 1e7 on. Two costs tie when their keys are equal; as a key (not
/// a tolerance) it orders every list the same way whatever its order.
pub fn key(cost: f64) -> f64 {
    if !cost.is_finite() {
        return cost;
    }
    if cost.abs() < CENTS_BELOW {
        (cost * 100.0).round() / 100.0
    } else {
        format!("{cost:.9e}").parse().unwrap_or(cost)
    }
}

/// Orders costs by [`key`]: `Equal` for a tie to the cent.
pub fn cmp(a: f64, b: f64) -> Ordering {
    key(a).total_cmp(&key(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_that_differ_in_the_last_bits_tie() {
        assert_eq!(cmp(47.25, 47.25000000000001), Ordering::Equal);
        assert_eq!(cmp(0.1 + 0.2, 0.3), Ordering::Equal);
        assert_ne!(0.1 + 0.2, 0.3);
        assert_eq!(cmp(3.0 * 1.1e9, 3.3e9), Ordering::Equal);
        assert_eq!(cmp(47.25, 47.26), Ordering::Less);
        assert_eq!(cmp(2e7, 2e7 + 1.0), Ordering::Less);
    }
}
