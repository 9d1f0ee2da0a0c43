//! Insertion loss is a ratio of transfer functions (eq. 8 of the paper): each
//! track's responses are divided by its applied load before the comparison,
//! so scaling one track's loads by any factor leaves every IL — per
//! frequency and per band, in the full solve, the streaming band path and a
//! sweep — unchanged, while the levels follow the loads as written.

use proptest::prelude::*;
use tvl_parser::ir::{Load, Model};
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{applied_load, solve_model, solve_model_bands, solve_sweep, SolveOptions};

/// Table 1 on a coarse log grid, a force pair on the design, a sweep of its mat.
const TEXT: &str = "
frequency 5Hz..400Hz points=160 log
bands third-octave 20Hz..315Hz
track no_mat {
  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%
  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%
  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
track with_mat {
  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%
  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%
  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%
  mat   mat           thickness=40mm rho=10kg/m3   s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
  load wagon 300N phase=40deg
  sweep mat.s 10MN/m3..40MN/m3 steps=3
}
compare with_mat against no_mat
";

fn model() -> Model {
    let c = check(TEXT, &Registry::builtin(), Plugins::Unsupported);
    c.model.unwrap_or_else(|| panic!("{:?}", c.diagnostics))
}

/// Every IL the model produces: narrow band, bands (full and streamed) and
/// the sweep's bands, in one list.
fn all_il(m: &Model) -> Vec<f64> {
    let mut out = Vec::new();
    let full = solve_model(m).unwrap();
    for c in &full.comparisons {
        out.extend(&c.il_force_db);
        out.extend(&c.il_acceleration_db);
        out.extend(&c.bands.il_force_db);
        out.extend(&c.bands.il_acceleration_db);
    }
    let streamed = solve_model_bands(m, SolveOptions::threads(1)).unwrap();
    for c in &streamed.comparisons {
        out.extend(&c.bands.il_force_db);
        out.extend(&c.bands.il_acceleration_db);
    }
    let sweep = solve_sweep(m, &m.sweeps[0], SolveOptions::threads(1), &|_| {}).unwrap();
    for c in &sweep.comparisons {
        out.extend(c.il_force_db.iter().flatten());
        out.extend(c.il_acceleration_db.iter().flatten());
    }
    out
}

/// Scale every load of track `t` by `c` = gain · e^{i phase} (its sweep points
/// are made from the track, so they carry the scaled loads too).
fn scaled(m: &Model, t: usize, gain: f64, phase: f64) -> Model {
    let scale = |loads: &mut Vec<Load>| {
        for l in loads {
            l.amplitude *= gain;
            l.phase += phase;
        }
    };
    let mut m = m.clone();
    scale(&mut m.tracks[t].loads);
    m
}

fn worst_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn il_does_not_depend_on_the_written_load() {
    let m = model();
    let base = all_il(&m);
    assert!(base.iter().all(|x| x.is_finite()));
    // 2 kN against 1 kN used to add 6.02 dB to every IL.
    for (t, gain) in [(0, 2.0), (1, 2.0), (1, 0.5), (0, -3.0)] {
        let d = worst_difference(&base, &all_il(&scaled(&m, t, gain, 0.0)));
        assert!(d < 1e-12, "track {t} × {gain}: {d} dB");
    }
}

#[test]
fn levels_follow_the_load_as_written() {
    let m = model();
    let a = solve_model(&m).unwrap();
    let b = solve_model(&scaled(&m, 0, 2.0, 0.0)).unwrap();
    for (x, y) in a.tracks[0].bands.floor_velocity_db.iter().zip(&b.tracks[0].bands.floor_velocity_db) {
        assert!((y - x - 20.0 * 2f64.log10()).abs() < 1e-9);
    }
}

#[test]
fn the_applied_load_is_the_resultant_or_the_sum_where_loads_cancel() {
    let m = model();
    assert_eq!(applied_load(&m.tracks[0]), 1000.0);
    let (re, im) = (1000.0 + 300.0 * 40f64.to_radians().cos(), 300.0 * 40f64.to_radians().sin());
    assert!((applied_load(&m.tracks[1]) - re.hypot(im)).abs() < 1e-9);
    // A pair +1 kN / −1 kN has no resultant: its scale is the sum of magnitudes.
    let mut t = m.tracks[1].clone();
    t.loads[1].amplitude = -1000.0;
    t.loads[1].phase = 0.0;
    assert_eq!(applied_load(&t), 2000.0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn any_factor_leaves_every_il_unchanged(
        t in 0usize..2,
        exponent in -6.0f64..6.0,
        negative in any::<bool>(),
        phase in -3.2f64..3.2,
    ) {
        let m = model();
        let gain = if negative { -1.0 } else { 1.0 } * 10f64.powf(exponent);
        let d = worst_difference(&all_il(&m), &all_il(&scaled(&m, t, gain, phase)));
        prop_assert!(d < 1e-12, "track {} × {:e} e^i{}: {} dB", t, gain, phase, d);
    }
}
