//! The built-in kind `measured`: a stiffness per frequency from a CSV table.
//! Its interpolation against a hand computation, a flat table against the
//! built-in `spring` in every response of a whole model, its two layouts
//! and two stiffness conventions against each other and their formulas, and
//! its sweeps and streamed solves against per-point full solves.

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use tvl_parser::{check_in, ir, Plugins, Registry};
use tvl_solver::kinds::measured::{Convention, Measured, MeasuredElement};
use tvl_solver::{
    solve_model, solve_model_bands, solve_model_floor, solve_sweep, Complex64, FrequencyFunction, ModelSolution,
    SolveOptions,
};

/// A fresh folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-measured-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn model(text: &str, dir: &Path) -> ir::Model {
    let c = check_in(text, &Registry::builtin(), Plugins::Unsupported, Some(dir));
    assert!(!c.has_errors(), "{:#?}", c.diagnostics);
    c.model.unwrap()
}

/// The `measured` data of the component named `name` of the first track.
fn measured_of(m: &ir::Model, name: &str) -> Measured {
    let c = m.tracks[0].components.iter().find(|c| c.name == name).unwrap();
    c.kind.get::<Measured>().expect("a measured component").clone()
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm().max(f64::MIN_POSITIVE)
}

/// k* of an element at `f` Hz (its K11).
fn k_at(e: &MeasuredElement, f: f64) -> Complex64 {
    let k = e.stiffness(TAU * f).unwrap();
    assert_eq!(k[0][1], -k[0][0]);
    assert_eq!(k[1][1], k[0][0]);
    k[0][0]
}

fn table(rows: &[(f64, f64, f64)]) -> Measured {
    Measured {
        frequencies: rows.iter().map(|r| r.0).collect(),
        storage: rows.iter().map(|r| r.1).collect(),
        loss: rows.iter().map(|r| r.2).collect(),
        per_area: false,
        thickness: 0.0,
        convention: Convention::Storage,
    }
}

const TRACK_TOP: &str = "  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
";
const TRACK_BOTTOM: &str = "  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
";

fn one_track(pad: &str, extra: &str) -> String {
    format!(
        "frequency 5Hz..200Hz step=0.5Hz\nbands third-octave 6.3Hz..160Hz\ntrack t {{\n{TRACK_TOP}  {pad}\n{TRACK_BOTTOM}  {extra}\n}}\n"
    )
}

#[test]
fn interpolation_is_log_log_in_k_and_linear_in_log_f_for_eta() {
    let rows = [(5.0, 2.0e7, 0.10), (10.0, 3.0e7, 0.20), (40.0, 5.0e7, 0.30)];
    let e = MeasuredElement { table: Arc::new(table(&rows)), area: 1.0 };
    let hand = |f: f64| -> Complex64 {
        let (a, b) = if f <= 10.0 { (rows[0], rows[1]) } else { (rows[1], rows[2]) };
        let t = (f.ln() - a.0.ln()) / (b.0.ln() - a.0.ln());
        let k = (a.1.ln() + t * (b.1.ln() - a.1.ln())).exp();
        let eta = a.2 + t * (b.2 - a.2);
        Complex64::new(k, k * eta)
    };
    for f in [5.5, 7.0, 9.99, 12.0, 20.0, 39.0] {
        let got = k_at(&e, f);
        assert!(rel(got, hand(f)) < 1e-12, "at {f} Hz: {got} against {}", hand(f));
    }
    // Exact at the rows, the ends included.
    for (f, k, eta) in rows {
        assert!(rel(k_at(&e, f), Complex64::new(k, k * eta)) < 1e-12, "at the row {f} Hz");
    }
    // Geometric middle of a decade-like step: k′ is the geometric mean, η the mean.
    let mid = k_at(&e, (5.0f64 * 10.0).sqrt());
    let k = (2.0e7f64 * 3.0e7).sqrt();
    assert!(rel(mid, Complex64::new(k, k * 0.15)) < 1e-12);
    // An area multiplies the whole k*.
    let twice = MeasuredElement { table: Arc::new(table(&rows)), area: 2.0 };
    assert!(rel(k_at(&twice, 7.0), 2.0 * hand(7.0)) < 1e-12);
    // Outside the table: an error, not an extrapolation.
    assert!(e.stiffness(TAU * 4.0).is_err());
    assert!(e.stiffness(TAU * 41.0).is_err());
}

#[test]
fn a_read_table_equals_its_numbers_in_si() {
    let dir = folder("read");
    std::fs::write(
        dir.join("pad.csv"),
        "# a comment\nfrequency,stiffness,loss\n4Hz,80MN/m,0.2\n\n100, 100kN/mm , 25%  # a percent is a ratio\n250Hz,1.2e8N/m,0.3\n",
    )
    .unwrap();
    let m = model(&one_track("measured pad file=\"pad.csv\"", ""), &dir);
    let d = measured_of(&m, "pad");
    assert_eq!(d.frequencies, [4.0, 100.0, 250.0]);
    assert_eq!(d.storage, [8.0e7, 1.0e8, 1.2e8]);
    assert_eq!(d.loss, [0.2, 0.25, 0.3]);
    assert!(!d.per_area);
}

/// Every response of two solutions (node displacements, floor spectra, band
/// values) agrees to `tol` relative.
fn same_responses(a: &ModelSolution, b: &ModelSolution, tol: f64) {
    let mut worst = 0.0f64;
    let mut count = 0usize;
    for (ta, tb) in a.tracks.iter().zip(&b.tracks) {
        assert_eq!(ta.nodes.len(), tb.nodes.len());
        for (na, nb) in ta.nodes.iter().zip(&tb.nodes) {
            assert_eq!(na.area_m2, nb.area_m2);
            for (x, y) in na.displacement.iter().zip(&nb.displacement) {
                worst = worst.max(rel(*x, *y));
                count += 1;
            }
        }
        for (xs, ys) in [
            (&ta.floor.force, &tb.floor.force),
            (&ta.floor.velocity, &tb.floor.velocity),
            (&ta.floor.acceleration, &tb.floor.acceleration),
        ] {
            for (x, y) in xs.iter().zip(ys) {
                worst = worst.max(rel(*x, *y));
                count += 1;
            }
        }
        for (xs, ys) in [
            (&ta.bands.floor_force_rms, &tb.bands.floor_force_rms),
            (&ta.bands.floor_velocity_rms, &tb.bands.floor_velocity_rms),
            (&ta.bands.floor_acceleration_rms, &tb.bands.floor_acceleration_rms),
        ] {
            for (x, y) in xs.iter().zip(ys) {
                worst = worst.max((x - y).abs() / y.abs());
                count += 1;
            }
        }
    }
    assert!(count > 1000, "only {count} responses compared");
    assert!(worst < tol, "largest relative difference {worst:e}");
}

#[test]
fn a_flat_table_of_total_stiffness_is_a_spring() {
    let dir = folder("flat-total");
    std::fs::write(dir.join("pad.csv"), "frequency,stiffness,loss\n1,60MN/m,0.24\n50,60MN/m,0.24\n300,60MN/m,0.24\n")
        .unwrap();
    let measured = solve_model(&model(&one_track("measured pad file=\"pad.csv\"", ""), &dir)).unwrap();
    let spring = solve_model(&model(&one_track("spring pad k=60MN/m loss=0.24", ""), &dir)).unwrap();
    same_responses(&measured, &spring, 1e-12);
}

#[test]
fn a_flat_table_of_bed_modulus_is_a_spring_per_area() {
    let dir = folder("flat-area");
    std::fs::write(dir.join("pad.csv"), "frequency,stiffness,loss\n1,0.03N/mm3,0.3\n300,0.03N/mm3,0.3\n").unwrap();
    let measured = solve_model(&model(&one_track("measured pad file=\"pad.csv\"", ""), &dir)).unwrap();
    let spring = solve_model(&model(&one_track("spring pad s=30MN/m3 loss=0.3", ""), &dir)).unwrap();
    same_responses(&measured, &spring, 1e-12);
}

#[test]
fn real_and_imaginary_parts_equal_stiffness_and_loss() {
    let dir = folder("layouts");
    std::fs::write(dir.join("a.csv"), "frequency,stiffness,loss\n5,40MN/m,0.125\n50,50MN/m,0.25\n250,80MN/m,0.375\n")
        .unwrap();
    std::fs::write(
        dir.join("b.csv"),
        "Frequency,Real,Imag\n5Hz,40MN/m,5MN/m\n50Hz,50MN/m,12.5MN/m\n250Hz,80MN/m,30MN/m\n",
    )
    .unwrap();
    let a = model(&one_track("measured pad file=\"a.csv\"", ""), &dir);
    let b = model(&one_track("measured pad file=\"b.csv\"", ""), &dir);
    let (da, db) = (measured_of(&a, "pad"), measured_of(&b, "pad"));
    assert_eq!(da.frequencies, db.frequencies);
    assert_eq!(da.storage, db.storage);
    for (x, y) in da.loss.iter().zip(&db.loss) {
        assert!((x - y).abs() <= 1e-15 * x, "{x} {y}");
    }
    same_responses(&solve_model(&a).unwrap(), &solve_model(&b).unwrap(), 1e-12);
}

#[test]
fn magnitude_is_converted_to_storage_by_its_formula() {
    let dir = folder("magnitude");
    let rows = [(5.0, 40e6, 0.2), (20.0, 55e6, 0.3), (200.0, 90e6, 0.5)];
    let mut csv = String::from("frequency,stiffness,loss\n");
    for (f, k, eta) in rows {
        csv.push_str(&format!("{f},{}MN/m,{eta}\n", k / 1e6));
    }
    std::fs::write(dir.join("pad.csv"), csv).unwrap();
    let m = model(&one_track("measured pad file=\"pad.csv\" stiffness=magnitude", ""), &dir);
    let d = measured_of(&m, "pad");
    assert_eq!(d.convention, Convention::Magnitude);
    let e = MeasuredElement { table: Arc::new(d.clone()), area: 1.0 };
    for (f, k, eta) in rows {
        let want = Complex64::new(k, k * eta) / (1.0 + eta * eta).sqrt();
        assert!(rel(k_at(&e, f), want) < 1e-12, "at {f} Hz");
        // |k*| is the column.
        assert!((k_at(&e, f).norm() - k).abs() < 1e-12 * k);
    }
    // Between rows, k′ (the converted storage stiffness) is interpolated log–log.
    let s = |i: usize| rows[i].1 / (1.0 + rows[i].2 * rows[i].2).sqrt();
    let f = 10.0f64;
    let t = (f / 5.0).ln() / (20.0f64 / 5.0).ln();
    let k = (s(0).ln() + t * (s(1).ln() - s(0).ln())).exp();
    let eta = 0.2 + t * 0.1;
    assert!(rel(k_at(&e, f), Complex64::new(k, k * eta)) < 1e-12);
    // The storage convention of the same file differs by the factor.
    let storage = measured_of(&model(&one_track("measured pad file=\"pad.csv\"", ""), &dir), "pad");
    assert_eq!(storage.storage[0], 40e6);
    assert!((d.storage[0] - 40e6 / 1.04f64.sqrt()).abs() < 1e-12 * 40e6);
}

const DATASHEET: &str = "frequency,stiffness,loss
5Hz,0.020N/mm3,0.15
20Hz,0.025N/mm3,0.18
80Hz,0.032N/mm3,0.22
250Hz,0.040N/mm3,0.25
";

#[test]
fn a_sweep_over_a_measured_pad_equals_per_point_solves() {
    let dir = folder("sweep");
    std::fs::write(dir.join("pad.csv"), DATASHEET).unwrap();
    let pad = "measured pad file=\"pad.csv\" thickness=25mm";
    let swept = model(&one_track(pad, "sweep ballast.E 100MPa..200MPa steps=3"), &dir);
    let sweep = &swept.sweeps[0];
    let sol = solve_sweep(&swept, sweep, SolveOptions::threads(1), &|_| {}).unwrap();
    let mut worst = 0.0f64;
    for (p, e) in ["100MPa", "150MPa", "200MPa"].iter().enumerate() {
        let text = one_track(pad, "").replace("E=150MPa", &format!("E={e}"));
        let direct = solve_model_floor(&model(&text, &dir), SolveOptions::threads(1)).unwrap();
        let lv = &direct.tracks[0].bands.floor_velocity_db;
        assert_eq!(lv.len(), sol.floor_velocity_db[p].len());
        for (a, b) in lv.iter().zip(&sol.floor_velocity_db[p]) {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-9, "largest difference {worst} dB");
}

#[test]
fn streamed_bands_equal_the_full_solve() {
    let dir = folder("stream");
    std::fs::write(dir.join("pad.csv"), DATASHEET).unwrap();
    let m = model(&one_track("measured pad file=\"pad.csv\" thickness=25mm", ""), &dir);
    let full = solve_model_floor(&m, SolveOptions::threads(1)).unwrap();
    let streamed = solve_model_bands(&m, SolveOptions::threads(2)).unwrap();
    for (x, y) in full.tracks[0].bands.floor_velocity_db.iter().zip(&streamed.tracks[0].bands.floor_velocity_db) {
        assert!((x - y).abs() < 1e-9, "{x} {y}");
    }
    // And the mat changes the response: its table is what the solve reads.
    let stiffer = DATASHEET.replace("0.0", "0.1");
    std::fs::write(dir.join("pad.csv"), stiffer).unwrap();
    let m2 = model(&one_track("measured pad file=\"pad.csv\" thickness=25mm", ""), &dir);
    let other = solve_model_floor(&m2, SolveOptions::threads(1)).unwrap();
    assert_ne!(full.tracks[0].bands.floor_velocity_db, other.tracks[0].bands.floor_velocity_db);
}
