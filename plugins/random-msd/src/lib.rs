//! Example tvl plugin: `random_msd`, a granular layer modelled as `n`
//! parallel spring–mass–spring subsystems with random stiffness and mass —
//! the mechanism of the paper's §3.2 (Fig. 4) by which inhomogeneity gives a
//! granular layer much more *apparent* damping than its low material damping.
//!
//! The layer of thickness h, Young's modulus E, density ρ and loaded area A
//! (at its mid-depth) has the static stiffness E·A/h and the mass ρ·h·A. They
//! are shared among n load paths ([`assembly::Subsystem::mean_of_layer`]),
//! each path's stiffness and mass scattered by lognormal factors of
//! coefficient of variation `cov` drawn from a seeded generator
//! ([`assembly::factors`], [`prng`]), each path eq. (1) of the paper with
//! hysteretic damping k* = k(1 + 2iξ), and the paths summed into one 2×2
//! dynamic stiffness ([`assembly::stiffness`]).
//!
//! The assembly, the fit and the generator live in the `tvl-random-assembly`
//! crate, which `tvl damping` uses too; this crate re-exports them
//! ([`assembly`] builds and sums the subsystems, [`fit`] measures the apparent
//! damping of a response, [`fit::apparent_damping`]) and adds the plugin kind.
//! It is a `cdylib` (the plugin) and an `rlib` (for its examples and tests).
//! It depends only on the `tvl-plugin` SDK and that crate, never on the
//! parser or the solver.

pub use tvl_random_assembly::{assembly, fit, prng};

use std::cell::RefCell;
use std::rc::Rc;

use tvl_plugin::{ComponentKind, Dimension, DynamicStiffness, KindError, Param};

use assembly::Subsystem;

/// The largest `n` accepted: a million load paths is far beyond what a
/// smooth response needs (a few hundred) and still cheap per call.
pub const MAX_SUBSYSTEMS: f64 = 1_000_000.0;
/// The largest `seed` accepted: every integer up to it is exact in a double.
pub const MAX_SEED: f64 = 9_007_199_254_740_991.0; // 2⁵³ − 1

/// The `random_msd` kind.
pub struct RandomMsd;

impl ComponentKind for RandomMsd {
    const NAME: &'static str = "random_msd";
    const DOC: &'static str =
        "granular layer as n parallel random spring-mass-spring subsystems (paper §3.2, Fig. 4): apparent damping";
    const HAS_THICKNESS: bool = true;
    const PARAMS: &'static [Param] = &[
        Param::required("thickness", Dimension::LENGTH, "layer thickness h").greater_than(0.0),
        Param::required("n", Dimension::DIMENSIONLESS, "number of parallel subsystems (load paths)")
            .at_least(1.0)
            .at_most(MAX_SUBSYSTEMS)
            .integer(),
        Param::required(
            "cov",
            Dimension::DIMENSIONLESS,
            "coefficient of variation of the subsystems' stiffness and mass",
        )
        .at_least(0.0)
        .less_than(1.0),
        Param::optional("seed", Dimension::DIMENSIONLESS, 0.0, "seed of the random generator (same seed, same layer)")
            .at_least(0.0)
            .at_most(MAX_SEED)
            .integer(),
        Param::required("E", Dimension::PRESSURE, "mean Young's modulus: static stiffness E·A/h").greater_than(0.0),
        Param::required("rho", Dimension::DENSITY, "mean density: mass ρ·h·A").at_least(0.0),
        Param::optional("damp", Dimension::DIMENSIONLESS, 0.02, "material damping ratio ξ of every subsystem")
            .at_least(0.0)
            .less_than(1.0),
    ];

    fn stiffness(values: &[f64], omega: f64, area: f64, _depth: f64) -> Result<DynamicStiffness, KindError> {
        let &[thickness, n, cov, seed, e, rho, damp] = values else {
            return Err(KindError::internal(format!("expected 7 parameter values, got {}", values.len())));
        };
        if !(area.is_finite() && area > 0.0) {
            return Err(KindError::invalid_parameters("random_msd needs a spread above it"));
        }
        if !omega.is_finite() {
            return Err(KindError::out_of_range(format!("angular frequency {omega} is not finite")));
        }
        // The host has checked the ranges: n and seed are integers in range.
        let n = n as usize;
        let mean = Subsystem::mean_of_layer(e, rho, thickness, area, n, damp);
        let factors = cached_factors(n, cov, seed as u64);
        let k = assembly::stiffness_of(
            factors.iter().map(|&(fk, fm)| Subsystem { k: mean.k * fk, m: mean.m * fm, damp }),
            omega,
        );
        if ![k.k11, k.k12].iter().all(|z| z.is_finite()) {
            return Err(KindError::out_of_range(format!(
                "a subsystem is exactly at its undamped resonance at ω = {omega} rad/s: give damp > 0"
            )));
        }
        Ok(k)
    }
}

/// [`assembly::factors`], remembered per thread for the last `(n, cov,
/// seed)`: the host calls once per frequency with the same parameters, and
/// drawing is dearer than summing. A memo of a pure function: the numbers
/// are the same with or without it, on every thread.
fn cached_factors(n: usize, cov: f64, seed: u64) -> Rc<Vec<(f64, f64)>> {
    type Memo = Option<((usize, u64, u64), Rc<Vec<(f64, f64)>>)>;
    thread_local! {
        static LAST: RefCell<Memo> = const { RefCell::new(None) };
    }
    let key = (n, cov.to_bits(), seed);
    LAST.with(|last| {
        let mut last = last.borrow_mut();
        match &*last {
            Some((k, f)) if *k == key => Rc::clone(f),
            _ => {
                let f = Rc::new(assembly::factors(n, cov, seed));
                *last = Some((key, Rc::clone(&f)));
                f
            }
        }
    })
}

tvl_plugin::export_plugin! {
    name: "random-msd",
    version: env!("CARGO_PKG_VERSION"),
    kinds: [RandomMsd],
}
