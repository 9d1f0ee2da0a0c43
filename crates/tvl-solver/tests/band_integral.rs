//! A band value is the band's mean energy (1/(f_u − f_l))·∫|X|² df, estimated
//! with each grid point weighted by its cell (midpoint to midpoint) clipped at
//! the band edges. On an analytic spectrum with a closed-form band integral,
//! linear and logarithmic grids of 5, 50 and 5000 points per band converge to
//! it, and to each other; a band the grid covers only in part is the mean over
//! the covered part; the streaming path gives the in-memory path's values.

use num_complex::Complex64;
use tvl_parser::ir::{Bands, Grid};
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{solve_model_bands, solve_model_floor, BandLayout, SolveOptions};

/// A resonance, |X(f)|² = 1/(1 + ((f − f0)/γ)²), and its integral.
const F0: f64 = 97.0;
const GAMMA: f64 = 6.0;

fn x(f: f64) -> Complex64 {
    // Any phase: only |X|² enters.
    Complex64::from_polar((1.0 / (1.0 + ((f - F0) / GAMMA).powi(2))).sqrt(), f / 17.0)
}

fn mean_energy(lo: f64, hi: f64) -> f64 {
    GAMMA * (((hi - F0) / GAMMA).atan() - ((lo - F0) / GAMMA).atan()) / (hi - lo)
}

/// The band values of `x` on `grid` for bands 16 … 24 (40–250 Hz), as tvl
/// computes them, against the closed form: the largest relative error.
fn error_on(grid: Grid) -> (Vec<f64>, f64) {
    let f = grid.frequencies();
    let bands = Bands { first: 16, last: 24 };
    let layout = BandLayout::new(&bands, &f).unwrap();
    let values: Vec<Complex64> = f.iter().map(|&f| x(f)).collect();
    let rms = layout.rms(&values);
    assert_eq!(rms, layout.rms_on(&f, &values));
    let mut worst = 0.0f64;
    for (n, v) in bands.numbers().zip(&rms) {
        let (lo, hi) = Bands::edges(n);
        worst = worst.max((v * v / mean_energy(lo, hi) - 1.0).abs());
    }
    (rms, worst)
}

/// Grids from 30 Hz to 300 Hz with `per_band` points per third-octave band:
/// linear with the step of the 100 Hz band's width / per_band, and log with
/// ratio 10^(0.1/per_band).
fn grids(per_band: usize) -> (Grid, Grid) {
    let (lo, hi) = Bands::edges(20);
    let step = (hi - lo) / per_band as f64;
    let lin = Grid::Points { start: 30.0, stop: 300.0, n: ((270.0 / step).round() as usize) + 1, log: false };
    let log = Grid::Points { start: 30.0, stop: 300.0, n: (10.0 * per_band as f64).round() as usize + 1, log: true };
    (lin, log)
}

#[test]
fn linear_and_log_grids_converge_to_the_band_integral() {
    let mut last: Option<(f64, f64, f64)> = None;
    for per_band in [5, 50, 5000] {
        let (lin, log) = grids(per_band);
        let (a, ea) = error_on(lin);
        let (b, eb) = error_on(log);
        let between = a.iter().zip(&b).map(|(x, y)| (x * x / (y * y) - 1.0).abs()).fold(0.0, f64::max);
        eprintln!("{per_band:>5} points per band: linear {ea:.2e}, log {eb:.2e}, between {between:.2e}");
        if let Some((pa, pb, pd)) = last {
            // Second order: 10× the points, ~100× less error.
            assert!(ea < pa / 30.0 && eb < pb / 30.0, "{ea} {eb} after {pa} {pb}");
            assert!(between < pd / 30.0, "{between} after {pd}");
        }
        last = Some((ea, eb, between));
    }
    let (ea, eb, between) = last.unwrap();
    assert!(ea < 1e-7 && eb < 1e-7 && between < 1e-7, "{ea} {eb} {between}");
}

/// A grid that starts inside a band gives the mean over the covered part.
#[test]
fn a_partly_covered_band_is_the_mean_over_the_covered_part() {
    let grid = Grid::Points { start: 100.0, stop: 300.0, n: 20001, log: false };
    let f = grid.frequencies();
    let layout = BandLayout::new(&Bands { first: 20, last: 21 }, &f).unwrap();
    let values: Vec<Complex64> = f.iter().map(|&f| x(f)).collect();
    let rms = layout.rms(&values);
    let (_, hi) = Bands::edges(20);
    let e = (rms[0] * rms[0] / mean_energy(100.0, hi) - 1.0).abs();
    assert!(e < 1e-6, "{e}");
    assert_eq!(layout.cells[0].covered, (100.0, hi));
}

/// The constant spectrum gives exactly its value on any grid, however
/// unevenly spaced.
#[test]
fn a_flat_spectrum_is_exact_on_any_grid() {
    let f: Vec<f64> = (0..400).map(|i| 10.0 + (i as f64).powf(1.7) * 0.13).collect();
    let layout = BandLayout::new(&Bands { first: 16, last: 22 }, &f).unwrap();
    for v in layout.rms(&vec![Complex64::new(0.6, 0.8); f.len()]) {
        assert!((v - 1.0).abs() < 1e-14);
    }
}

/// The streaming path weights each point as the in-memory path does, on a
/// log grid whose cells straddle band edges and a linear one.
#[test]
fn streaming_equals_in_memory_on_log_and_linear_grids() {
    for grid in ["frequency 3Hz..400Hz points=97 log", "frequency 12.3Hz..361Hz step=1.7Hz"] {
        let text = format!(
            "{grid}\nbands third-octave 16Hz..315Hz
track r {{
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=180MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}}
track t {{
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=180MPa damp=15%
  mat mat thickness=40mm rho=10kg/m3 s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 2kN
}}
compare t against r
"
        );
        let c = check(&text, &Registry::builtin(), Plugins::Unsupported);
        let model = c.model.unwrap_or_else(|| panic!("{:?}", c.diagnostics));
        let full = solve_model_floor(&model, SolveOptions::threads(1)).unwrap();
        for threads in [1, 2] {
            let streamed = solve_model_bands(&model, SolveOptions::threads(threads)).unwrap();
            for (a, b) in full.tracks.iter().zip(&streamed.tracks) {
                for (x, y) in [
                    (&a.bands.floor_force_rms, &b.bands.floor_force_rms),
                    (&a.bands.floor_velocity_rms, &b.bands.floor_velocity_rms),
                    (&a.bands.floor_acceleration_rms, &b.bands.floor_acceleration_rms),
                ] {
                    for (x, y) in x.iter().zip(y) {
                        assert!((x / y - 1.0).abs() < 1e-12, "{grid}: {x} vs {y}");
                    }
                }
            }
            let (a, b) = (&full.comparisons[0].bands, &streamed.comparisons[0].bands);
            for (x, y) in
                a.il_force_db.iter().zip(&b.il_force_db).chain(a.il_acceleration_db.iter().zip(&b.il_acceleration_db))
            {
                assert!((x - y).abs() < 1e-11, "{grid}: {x} vs {y}");
            }
        }
    }
}

/// How far the old band value — the plain mean of |X|² over a band's points —
/// is from the band energy on the examples' grids (docs/model.md quotes it):
/// table1's 600-point log grid, and table2-rail's 1 Hz linear grid.
#[test]
fn plain_mean_against_band_energy_on_the_examples() {
    for (name, lo, hi) in [("table1.tvl", 0.2, 0.35), ("table2-rail.tvl", 0.15, 0.35)] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name);
        let c = check(&std::fs::read_to_string(path).unwrap(), &Registry::builtin(), Plugins::Unsupported);
        let model = c.model.unwrap();
        let s = solve_model_floor(&model, SolveOptions::threads(1)).unwrap();
        let mut worst = 0.0f64;
        for t in &s.tracks {
            for (k, r) in t.bands.layout.points.iter().enumerate() {
                for (x, band) in
                    [(&t.floor.force, &t.bands.floor_force_rms), (&t.floor.velocity, &t.bands.floor_velocity_rms)]
                {
                    let plain = x[r.clone()].iter().map(|z| z.norm_sqr()).sum::<f64>() / r.len() as f64;
                    worst = worst.max((10.0 * (plain / (band[k] * band[k])).log10()).abs());
                }
            }
        }
        println!("{name}: plain mean against band energy, up to {worst:.3} dB");
        assert!((lo..hi).contains(&worst), "{name}: {worst}");
    }
}
