//! Units and dimensions of quantities (docs/language.md, "Units").
//!
//! A unit expression is unit atoms joined by `*` or `/`, read left to right
//! (`a/b*c` is a·c/b, `a/b/c` is a/(b·c)). Each atom is an optional SI prefix
//! (`n µ u m c k M G`), a base unit (`m g t s Hz N Pa % deg ° rad`) and an
//! optional integer power (`m3`, `m^3`, `m³`, `m^-1`, `m⁻¹`). Units are
//! case-sensitive: `m` is milli, `M` is mega.
//!
//! [`parse_unit`] turns the unit text glued to a number into a [`Unit`]: the
//! factor to SI and the [`Dimension`]. A mistake is a [`UnitError`] whose byte
//! span points into the unit text, with a `help` where a fix can be suggested.
//!
//! This module knows nothing of parameters or files; the caller adds the offset
//! of the unit text in the source to the span.

//!
//! The module is split by concern: [`Dimension`] (`dimension`), the table of
//! unit atoms and prefixes (`atoms`), the parser of unit expressions
//! (`parse`), and the suggestions for a unit it does not know (`spelling`).

use std::fmt;

mod atoms;
mod dimension;
mod parse;
mod spelling;
#[cfg(test)]
mod tests;

pub use atoms::known_atoms;
pub use dimension::Dimension;
pub use parse::parse_unit;
pub use spelling::suggest;

/// A parsed unit: a value in this unit is `number * factor` in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub factor: f64,
    pub dim: Dimension,
}

impl Unit {
    /// The unit of a bare number: factor 1, no dimension.
    pub const ONE: Unit = Unit { factor: 1.0, dim: Dimension::NONE };

    /// `number` in this unit, in SI. Where the factor is the reciprocal of a
    /// power of ten (`mm`, `%`, `g`) this divides by that power, so `85mm` gives
    /// exactly the double nearest to 0.085 and `15%` the one nearest to 0.15.
    pub fn to_si(&self, number: f64) -> f64 {
        if self.factor > 0.0 && self.factor < 1.0 {
            let inv = 1.0 / self.factor;
            if inv <= 1e22 && inv.fract() == 0.0 && 1.0 / inv == self.factor {
                return number / inv;
            }
        }
        number * self.factor
    }
}

/// A mistake in a unit expression. `offset` and `len` are in bytes within the
/// unit text given to [`parse_unit`] and point at the offending atom (or, for a
/// missing atom, at the `*` or `/` next to the gap).
#[derive(Debug, Clone, PartialEq)]
pub struct UnitError {
    pub offset: usize,
    pub len: usize,
    pub message: String,
    pub help: Option<String>,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for UnitError {}

impl UnitError {
    pub(super) fn new(offset: usize, len: usize, message: impl Into<String>) -> Self {
        UnitError { offset, len, message: message.into(), help: None }
    }

    pub(super) fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}
