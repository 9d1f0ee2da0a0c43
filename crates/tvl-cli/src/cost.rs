//! Costs are money: `tvl solve` and `tvl optimize` compare them to the cent
//! and print them with their cents below 100 (docs/language.md, `cost`).
//!
//! A track's cost is a floating-point sum (`per_m3 × thickness × width` over
//! its components), so two designs of the same price can differ in the last
//! bits (0.1 + 0.2 against 0.3). Compared exactly, such a tie would go to
//! whichever sum rounded lower instead of to the quieter design.

use std::cmp::Ordering;

/// Above this a cent is finer than the 1e-9 relative rounding of the sums, so
/// costs are compared to ten significant digits instead.
const CENTS_BELOW: f64 = 1e7;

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

/// A cost for people: with its cents below 100 or when it has cents
/// (`47.25`, `0.30`, `438.50`), without them for whole amounts from 100 on
/// (`438`).
pub fn display(cost: f64) -> String {
    let k = key(cost);
    if !k.is_finite() {
        return format!("{k}");
    }
    let whole = k.abs() >= CENTS_BELOW || (k * 100.0).round() % 100.0 == 0.0;
    if k.abs() < 100.0 || !whole {
        format!("{k:.2}")
    } else {
        format!("{k:.0}")
    }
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

    #[test]
    fn costs_print_with_cents_below_100() {
        assert_eq!(display(47.25), "47.25");
        assert_eq!(display(47.25000000000001), "47.25");
        assert_eq!(display(0.1 + 0.2), "0.30");
        assert_eq!(display(47.0), "47.00");
        assert_eq!(display(438.0), "438");
        assert_eq!(display(438.5), "438.50");
        assert_eq!(display(1e8 + 0.25), "100000000");
    }
}
