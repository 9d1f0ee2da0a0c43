//! The unit atoms tvl knows: each base unit (its dimension, its factor to
//! SI, the prefixes and powers it takes), the SI prefixes, and the lookup of
//! an atom's body (prefix + base).

use super::Dimension;

/// Which prefixes a base unit takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Prefixes {
    /// n µ u m c k M G
    All,
    /// k M G (the tonne: kt, Mt, Gt)
    Multiples,
    /// n µ u m (mrad, µrad)
    SubMultiples,
    /// none (`%`, `deg`, `°`)
    None,
}

/// A base unit atom without prefix.
pub(super) struct Base {
    pub(super) symbol: &'static str,
    pub(super) dim: Dimension,
    /// Decimal part of the factor to SI: 10^exp10.
    pub(super) exp10: i32,
    /// Non-decimal part of the factor to SI (π/180 for degrees, else 1).
    pub(super) mantissa: f64,
    pub(super) prefixes: Prefixes,
    /// Whether a power other than 1 is allowed.
    pub(super) powers: bool,
}

pub(super) const DEG: f64 = std::f64::consts::PI / 180.0;

pub(super) const BASES: &[Base] = &[
    Base { symbol: "m", dim: Dimension::LENGTH, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "g", dim: Dimension::MASS, exp10: -3, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "t", dim: Dimension::MASS, exp10: 3, mantissa: 1.0, prefixes: Prefixes::Multiples, powers: true },
    Base { symbol: "s", dim: Dimension::TIME, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "Hz", dim: Dimension::FREQUENCY, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "N", dim: Dimension::FORCE, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "Pa", dim: Dimension::PRESSURE, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "%", dim: Dimension::RATIO, exp10: -2, mantissa: 1.0, prefixes: Prefixes::None, powers: false },
    Base { symbol: "deg", dim: Dimension::ANGLE, exp10: 0, mantissa: DEG, prefixes: Prefixes::None, powers: false },
    Base { symbol: "°", dim: Dimension::ANGLE, exp10: 0, mantissa: DEG, prefixes: Prefixes::None, powers: false },
    Base {
        symbol: "rad",
        dim: Dimension::ANGLE,
        exp10: 0,
        mantissa: 1.0,
        prefixes: Prefixes::SubMultiples,
        powers: true,
    },
];

/// SI prefixes and their powers of ten. Both U+00B5 (micro sign) and U+03BC
/// (Greek mu) are micro, as is the ASCII `u`.
pub(super) const PREFIXES: &[(&str, i32)] =
    &[("n", -9), ("\u{b5}", -6), ("\u{3bc}", -6), ("u", -6), ("m", -3), ("c", -2), ("k", 3), ("M", 6), ("G", 9)];

pub(super) fn prefix_allowed(rule: Prefixes, prefix: &str) -> bool {
    match rule {
        Prefixes::All => true,
        Prefixes::Multiples => matches!(prefix, "k" | "M" | "G"),
        Prefixes::SubMultiples => matches!(prefix, "n" | "\u{b5}" | "\u{3bc}" | "u" | "m"),
        Prefixes::None => false,
    }
}

/// Every unit atom (with its prefixes) known, for completion and did-you-mean,
/// the common ones first. The Greek mu (U+03BC) spelling of micro is accepted
/// but not listed (it looks the same as the micro sign `µ` listed).
pub fn known_atoms() -> &'static [&'static str] {
    KNOWN_ATOMS
}

#[rustfmt::skip]
pub(super) const KNOWN_ATOMS: &[&str] = &[
    // base units
    "m", "g", "t", "s", "Hz", "N", "Pa", "%", "deg", "°", "rad",
    // the common prefixed ones
    "kg", "mm", "cm", "km", "kN", "MN", "GN", "kPa", "MPa", "GPa", "ms", "kHz", "mrad",
    // length
    "nm", "µm", "um", "Mm", "Gm",
    // mass
    "ng", "µg", "ug", "mg", "cg", "Mg", "Gg", "kt", "Mt", "Gt",
    // time
    "ns", "µs", "us", "cs", "ks", "Ms", "Gs",
    // frequency
    "nHz", "µHz", "uHz", "mHz", "cHz", "MHz", "GHz",
    // force
    "nN", "µN", "uN", "mN", "cN",
    // pressure
    "nPa", "µPa", "uPa", "mPa", "cPa",
    // angle
    "nrad", "µrad", "urad",
];

/// A resolved atom: its base and prefix exponent.
pub(super) struct Atom {
    pub(super) base: &'static Base,
    pub(super) prefix_exp10: i32,
}

pub(super) enum Lookup {
    Found(Atom),
    /// A known base with a prefix it does not take.
    BadPrefix {
        prefix: &'static str,
        base: &'static Base,
    },
    Unknown,
}

/// Resolve an atom body (no power): first the whole text as a base unit, then
/// prefix + base.
pub(super) fn lookup(body: &str) -> Lookup {
    if let Some(base) = BASES.iter().find(|b| b.symbol == body) {
        return Lookup::Found(Atom { base, prefix_exp10: 0 });
    }
    let mut bad = None;
    for &(prefix, exp) in PREFIXES {
        let Some(rest) = body.strip_prefix(prefix) else {
            continue;
        };
        if let Some(base) = BASES.iter().find(|b| b.symbol == rest) {
            if prefix_allowed(base.prefixes, prefix) {
                return Lookup::Found(Atom { base, prefix_exp10: exp });
            }
            bad.get_or_insert(Lookup::BadPrefix { prefix, base });
        }
    }
    bad.unwrap_or(Lookup::Unknown)
}

/// 10^e, correctly rounded: exact for 0 ≤ e ≤ 22, and one correctly rounded
/// division for -22 ≤ e < 0 (so `10^-3` is the same double as the literal
/// `1e-3`).
pub(super) fn pow10(e: i32) -> f64 {
    if (0..=22).contains(&e) {
        let mut v = 1.0;
        for _ in 0..e {
            v *= 10.0;
        }
        v
    } else if (-22..0).contains(&e) {
        1.0 / pow10(-e)
    } else {
        format!("1e{e}").parse().unwrap_or(f64::NAN)
    }
}
