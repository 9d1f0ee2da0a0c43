//! A sweep point is its track with the swept values: each point's band levels
//! and band IL must equal those of the same track written out by hand, and the
//! result must not depend on the number of threads.

use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{solve_model_floor, solve_sweep, SolveOptions};

fn model(text: &str) -> tvl_parser::ir::Model {
    let c = check(text, &Registry::builtin(), Plugins::Unsupported);
    assert!(!c.has_errors(), "{:#?}", c.diagnostics);
    c.model.unwrap()
}

const REFERENCE: &str = "
track ref {
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}
";

fn with_mat(s: &str, h: &str, extra: &str) -> String {
    format!(
        "{REFERENCE}
track t {{
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  mat mat thickness={h} s={s} rho=500kg/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  {extra}
}}
compare t against ref
"
    )
}

#[test]
fn each_point_equals_the_track_written_out() {
    let swept = model(&with_mat(
        "20MN/m3",
        "85mm",
        "sweep mat.s 10MN/m3..40MN/m3 steps=3 log\n  sweep mat.thickness 50mm..100mm steps=2",
    ));
    let sweep = &swept.sweeps[0];
    assert_eq!(sweep.parameters, ["mat.s", "mat.thickness"]);
    assert_eq!(sweep.len(), 6);
    let sol = solve_sweep(&swept, sweep, SolveOptions::threads(1), &|_| {}).unwrap();
    let s_values = ["10MN/m3", "20MN/m3", "40MN/m3"];
    let h_values = ["50mm", "100mm"];
    let mut worst = 0.0f64;
    for (i, s) in s_values.iter().enumerate() {
        for (j, h) in h_values.iter().enumerate() {
            let p = i * 2 + j;
            assert!((sweep.point(p)[0] - [10e6, 20e6, 40e6][i]).abs() < 1e-6 * 40e6);
            assert!((sweep.point(p)[1] - [0.05, 0.1][j]).abs() < 1e-15);
            let direct = solve_model_floor(&model(&with_mat(s, h, "")), SolveOptions::threads(1)).unwrap();
            let lv = &direct.tracks[1].bands.floor_velocity_db;
            let il = &direct.comparisons[0].bands.il_acceleration_db;
            for (a, b) in lv.iter().zip(&sol.floor_velocity_db[p]) {
                worst = worst.max((a - b).abs());
            }
            for (a, b) in il.iter().zip(&sol.comparisons[0].il_acceleration_db[p]) {
                worst = worst.max((a - b).abs());
            }
        }
    }
    // The log-spaced middle value differs from 20 MN/m3 only by rounding.
    assert!(worst < 1e-9, "largest difference {worst} dB");
}

#[test]
fn threads_do_not_change_the_result() {
    let m = model(&with_mat("20MN/m3", "85mm", "sweep mat.s 5MN/m3..100MN/m3 steps=40"));
    let one = solve_sweep(&m, &m.sweeps[0], SolveOptions::threads(1), &|_| {}).unwrap();
    let two = solve_sweep(&m, &m.sweeps[0], SolveOptions::threads(2), &|_| {}).unwrap();
    assert_eq!(one, two);
}

/// A point that cannot be solved is named by its values in the error.
#[test]
fn a_failing_point_is_named() {
    let m = model(&with_mat("20MN/m3", "85mm", "sweep ballast.E 1MPa..1e308Pa steps=5 log"));
    let err = solve_sweep(&m, &m.sweeps[0], SolveOptions::threads(1), &|_| {}).unwrap_err();
    assert!(err.to_string().contains("track `t` at the sweep point `ballast.E = "), "{err}");
    // It points at the layer or the sweep statement, never at the whole track.
    assert_ne!(err.source(), Some(m.tracks[m.sweeps[0].track].source), "{err:?}");
}
