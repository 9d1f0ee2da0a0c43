//! Test fixture, not an example: a plugin whose kind `panicky` panics on
//! demand, so tvl-plugin's tests can check that a panic becomes status 4 with
//! its message and never unwinds into (or aborts) the host.
//!
//! `mode=0`: `panic!` with a literal; `mode=1`: with a formatted `String`;
//! `mode=2`: `panic_any` with a non-string payload; anything else: a unit spring.

use tvl_plugin::{Complex, ComponentKind, Dimension, DynamicStiffness, KindError, Param};

pub struct Panicky;

impl ComponentKind for Panicky {
    const NAME: &'static str = "panicky";
    const DOC: &'static str = "panics on demand (test fixture)";
    const PARAMS: &'static [Param] = &[Param::optional("mode", Dimension::DIMENSIONLESS, 0.0, "how to fail").integer()];

    fn stiffness(values: &[f64], omega: f64, _area: f64, _depth: f64) -> Result<DynamicStiffness, KindError> {
        match values.first().copied().unwrap_or(0.0) as i64 {
            0 => panic!("deliberate panic"),
            1 => panic!("deliberate panic at ω = {omega}"),
            2 => std::panic::panic_any(42_i32),
            _ => Ok(DynamicStiffness::spring(Complex::ONE)),
        }
    }
}

tvl_plugin::export_plugin! {
    name: "test-panic",
    version: "0.0.0",
    kinds: [Panicky],
}
