//! The paper's Fig. 6: the paper's validation against Wettschureck's simplified
//! model. A mass m per unit area on a massless ballast spring s_B on a mat s_M on
//! a rigid floor has IL = 20 lg|(1 − ω²m/s)/(1 − ω²m/s_B)|, s = s_B s_M/(s_B + s_M).
mod common;

use common::*;
use num_complex::Complex64;
use tvl_parser::ir::{Comparison, Grid, Model, SourceId};

/// With a constant area A (spread angle 0) the bed moduli map as: the ballast
/// layer's static stiffness E·A/h must be s_B·A, so E = s_B·h (with ρ = 1e-3
/// kg/m³ it is massless: its mass ρh = 3e-4 kg/m² against m = 800 kg/m²); the
/// mat's `s = s_M` gives k_static = s_M·A directly, and its mass is 0; the
/// sleeper mass is m·A. Then F_R/F = 1/(1 − ω²m/s_B*), F_T/F = 1/(1 − ω²m/s*),
/// and the solver's IL_F must match the closed form over 10–500 Hz.
#[test]
fn fig6_nearly_massless_ballast_matches_wettschureck() {
    let (m, h, s_b, xi_b, xi_m) = (800.0, 0.3, 100e6, 0.10, 0.15);
    let (length, width) = (2.6, 0.3);
    let area = length * width;
    let e_b = s_b * h;
    let base = |name: &str| {
        TrackBuilder::new(name)
            .grid(Grid::Step { start: 10.0, stop: 500.0, step: 1.0 })
            .spread(0.0, length, width)
            .add("sleeper", mass(m * area))
            .add("ballast", layer(h, 1e-3, e_b, xi_b))
    };
    let reference = base("reference").add("floor", rock(2700.0, 5000.0)).load("sleeper", 1000.0).build();
    let mut worst = 0.0f64;
    for s_m in [5e6, 10e6, 20e6, 50e6, 100e6, 500e6] {
        let with_mat = base("mat")
            .add("mat", ComponentKindMat::massless(0.02, s_m, xi_m))
            .add("floor", rock(2700.0, 5000.0))
            .load("sleeper", 1000.0)
            .build();
        let model = Model {
            tracks: vec![reference.clone(), with_mat],
            comparisons: vec![Comparison { track: 1, reference: 0, source: SourceId(99) }],
            sweeps: Vec::new(),
            transfers: Vec::new(),
            limits: Vec::new(),
            excitations: Vec::new(),
            costs: Vec::new(),
            choices: Vec::new(),
            requirements: Vec::new(),
        };
        let solution = tvl_solver::solve_model(&model).unwrap();
        let cmp = &solution.comparisons[0];
        let sb = Complex64::new(s_b, 2.0 * xi_b * s_b);
        let sm = Complex64::new(s_m, 2.0 * xi_m * s_m);
        let s = sb * sm / (sb + sm);
        let mut worst_here = 0.0f64;
        for (i, f) in solution.tracks[0].frequency_hz.iter().enumerate() {
            let w2 = (TAU * f).powi(2);
            let closed = 20.0 * ((1.0 - w2 * m / s) / (1.0 - w2 * m / sb)).norm().log10();
            worst_here = worst_here.max((cmp.il_force_db[i] - closed).abs());
            // Same footprint and rock: the acceleration IL is the force IL.
            assert!((cmp.il_acceleration_db[i] - cmp.il_force_db[i]).abs() < 1e-9);
        }
        println!("s_M = {:5.0} MN/m³: max |IL - closed form| = {worst_here:.2e} dB", s_m / 1e6);
        worst = worst.max(worst_here);
    }
    assert!(worst < 0.05, "{worst} dB");
    assert!(worst < 1e-3, "much better than the 0.05 dB asked: {worst} dB");
}

/// A mat with no mass (the default), thickness t, bed modulus s.
struct ComponentKindMat;

impl ComponentKindMat {
    fn massless(thickness: f64, s: f64, xi: f64) -> tvl_parser::ir::ComponentKind {
        tvl_parser::ir::ComponentKind::new(tvl_solver::kinds::mat::Mat {
            thickness,
            stiffness: tvl_solver::kinds::spring::Stiffness::PerArea(s),
            mass: tvl_solver::kinds::mat::MatMass::Total(0.0),
            damping: xi,
        })
    }
}
