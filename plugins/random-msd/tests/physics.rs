//! The physics of `random_msd` against numbers: the deterministic limit, the
//! generator's determinism, symmetry, passivity, and the apparent damping that
//! grows with the scatter (paper §3.2, Fig. 4(d)).

use std::f64::consts::PI;
use std::path::Path;

use random_msd::assembly::{self, Subsystem};
use random_msd::fit::apparent_damping;
use random_msd::RandomMsd;
use tvl_plugin::abi::STATUS_INVALID_PARAMETERS;
use tvl_plugin::host;
use tvl_plugin::{Complex, ComponentKind, Dimension, DynamicStiffness};

// A ballast-like layer: 0.4 m, 200 MPa, 2100 kg/m³ on 1.5 m².
const H: f64 = 0.4;
const E: f64 = 200e6;
const RHO: f64 = 2100.0;
const AREA: f64 = 1.5;

fn values(n: usize, cov: f64, seed: u64, damp: f64) -> [f64; 7] {
    [H, n as f64, cov, seed as f64, E, RHO, damp]
}

fn kind(n: usize, cov: f64, seed: u64, damp: f64, omega: f64) -> DynamicStiffness {
    RandomMsd::stiffness(&values(n, cov, seed, damp), omega, AREA, 1.0).unwrap()
}

/// The blocked resonance of the layer, 2·cp/h rad/s (f = cp/(πh) ≈ 246 Hz).
fn w_layer() -> f64 {
    2.0 * (E / RHO).sqrt() / H
}

fn omegas() -> impl Iterator<Item = f64> {
    // 1 Hz … 2 kHz, dense around the resonance
    (0..=400).map(|i| 2.0 * PI * 10f64.powf(i as f64 / 400.0 * 3.3))
}

fn rel(a: Complex, b: Complex) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn zero_cov_is_n_identical_subsystems_equal_to_one_of_the_total() {
    let whole = Subsystem::mean_of_layer(E, RHO, H, AREA, 1, 0.02);
    assert_eq!(whole.static_stiffness(), E * AREA / H);
    assert_eq!(whole.m, RHO * H * AREA);
    for n in [1, 2, 3, 10, 100, 1000] {
        let mean = Subsystem::mean_of_layer(E, RHO, H, AREA, n, 0.02);
        let subs = assembly::assemble(mean, n, 0.0, 77);
        assert_eq!(subs.len(), n);
        assert!(subs.iter().all(|s| *s == mean), "n = {n}: not identical");
        let mut worst: f64 = 0.0;
        for w in omegas().chain([w_layer()]) {
            let sum = assembly::stiffness(&subs, w);
            let one = whole.stiffness(w);
            let via_kind = kind(n, 0.0, 77, 0.02, w);
            for (a, b) in [(sum.k11, one.k11), (sum.k12, one.k12), (via_kind.k11, one.k11), (via_kind.k12, one.k12)] {
                worst = worst.max(rel(a, b));
            }
        }
        assert!(worst < 1e-12, "n = {n}: relative difference {worst:e}");
    }
}

#[test]
fn same_seed_same_numbers_on_every_call_and_thread() {
    let w = 0.9 * w_layer();
    let reference = kind(300, 0.3, 12345, 0.02, w);
    // the kind (with its per-thread memo) agrees with the assembly bit for bit
    let mean = Subsystem::mean_of_layer(E, RHO, H, AREA, 300, 0.02);
    assert_eq!(assembly::stiffness(&assembly::assemble(mean, 300, 0.3, 12345), w), reference);
    // interleaved with other parameters, which replace the memo
    for _ in 0..3 {
        assert_eq!(kind(300, 0.3, 12345, 0.02, w), reference);
        let _ = kind(300, 0.3, 12346, 0.02, w);
        let _ = kind(299, 0.3, 12345, 0.02, w);
    }
    std::thread::scope(|s| {
        for t in 0..4u64 {
            s.spawn(move || {
                for i in 0..50 {
                    let _ = kind(10 + i, 0.2, t, 0.02, w);
                    assert_eq!(kind(300, 0.3, 12345, 0.02, w), reference);
                }
            });
        }
    });
    assert_eq!(assembly::factors(64, 0.25, 9), assembly::factors(64, 0.25, 9));
    // another seed or another cov is another layer
    assert_ne!(kind(300, 0.3, 12346, 0.02, w), reference);
    assert_ne!(kind(300, 0.31, 12345, 0.02, w), reference);
}

#[test]
fn the_stiffness_is_symmetric() {
    for w in omegas() {
        let k = kind(50, 0.4, 3, 0.05, w);
        assert_eq!(k.k12, k.k21);
        assert_eq!(k.k11, k.k22);
        assert!([k.k11, k.k12].iter().all(|z| z.is_finite()));
    }
}

#[test]
fn the_layer_is_passive() {
    // Dissipated power ½ω Uᴴ Im(K) U ≥ 0 for every U: Im K positive
    // semi-definite, so Im K11 ≥ 0 at the driving point and
    // Im K11 · Im K22 ≥ (Im K12)².
    for (n, cov, seed, damp) in [(1, 0.0, 0, 0.02), (5, 0.3, 1, 0.01), (200, 0.5, 2, 0.02), (1000, 0.1, 3, 0.2)] {
        for w in omegas().chain([w_layer()]) {
            let k = kind(n, cov, seed, damp, w);
            let (a, b) = (k.k11.im, k.k12.im);
            let scale = k.k11.abs().max(k.k12.abs());
            assert!(a >= 0.0, "n {n} cov {cov} ω {w}: Im K11 = {a}");
            assert!(a * a - b * b >= -1e-12 * scale * scale, "n {n} cov {cov} ω {w}: Im K = [[{a}, {b}], …]");
        }
    }
    // without damping it is lossless (below and above its resonances)
    let k = kind(20, 0.3, 4, 0.0, 0.3 * w_layer());
    assert_eq!((k.k11.im, k.k12.im), (0.0, 0.0));
}

#[test]
fn static_stiffness_and_mass_are_kept_exactly() {
    for (n, cov) in [(3, 0.5), (100, 0.3), (1000, 0.05)] {
        let mean = Subsystem::mean_of_layer(E, RHO, H, AREA, n, 0.0);
        let subs = assembly::assemble(mean, n, cov, 8);
        let t = assembly::total(&subs);
        assert!((t.static_stiffness() / (E * AREA / H) - 1.0).abs() < 1e-12);
        assert!((t.m / (RHO * H * AREA) - 1.0).abs() < 1e-12);
        // static limit: the springs in parallel
        let k0 = assembly::stiffness(&subs, 1e-3);
        assert!(rel(k0.k11, Complex::real(E * AREA / H)) < 1e-9);
        // and the scatter is there: the sample cov of the stiffness
        let m = t.k / n as f64;
        let var = subs.iter().map(|s| (s.k - m).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        let c = var.sqrt() / m;
        assert!(c > 0.4 * cov && c < 1.6 * cov, "n {n}: sample cov {c} for {cov}");
    }
}

#[test]
fn apparent_damping_is_the_material_damping_without_scatter_and_grows_with_cov() {
    let mean = Subsystem::mean_of_layer(E, RHO, H, AREA, 1000, 0.02);
    let d0 = apparent_damping(&assembly::assemble(mean, 1000, 0.0, 1)).unwrap();
    assert!((d0.half_power.damping - 0.02).abs() < 1e-9, "{d0:?}");
    assert!((d0.least_squares.damping - 0.02).abs() < 1e-9, "{d0:?}");
    assert!((d0.half_power.resonance / w_layer() - 1.0).abs() < 1e-9, "{d0:?}");
    let mut last = d0;
    for cov in [0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5] {
        let d = apparent_damping(&assembly::assemble(mean, 1000, cov, 1)).unwrap();
        eprintln!("cov {cov}: {d:?}");
        assert!(d.half_power.damping > last.half_power.damping, "cov {cov}: {d:?} after {last:?}");
        assert!(d.least_squares.damping > last.least_squares.damping, "cov {cov}: {d:?} after {last:?}");
        last = d;
    }
    // a scatter of 30 % or more is worth well over the 2 % of the material
    let d = apparent_damping(&assembly::assemble(mean, 1000, 0.3, 1)).unwrap();
    assert!(d.half_power.damping > 0.1, "{d:?}");
}

#[test]
fn a_layer_without_a_spread_is_refused_with_status_1() {
    for area in [f64::NAN, 0.0, -1.0, f64::INFINITY] {
        let e = RandomMsd::stiffness(&values(10, 0.1, 0, 0.02), 100.0, area, f64::NAN).unwrap_err();
        assert_eq!(e.status(), STATUS_INVALID_PARAMETERS);
        assert_eq!(e.message(), "random_msd needs a spread above it");
    }
}

#[test]
fn the_exported_descriptor_passes_the_host_checks() {
    let entry = random_msd::tvl_plugin_entry();
    // SAFETY: the descriptor the SDK built for this very crate, static and
    // valid for the rest of the program.
    let p = unsafe { host::read_descriptor(Path::new("random-msd"), entry, &["mat", "layer"]) }.unwrap();
    assert_eq!((p.name.as_str(), p.version.as_str()), ("random-msd", env!("CARGO_PKG_VERSION")));
    let k = &p.kinds[0];
    assert_eq!(k.name, "random_msd");
    assert!(k.has_thickness);
    let names: Vec<_> = k.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["thickness", "n", "cov", "seed", "E", "rho", "damp"]);
    assert_eq!(k.params[0].dimension, Dimension::LENGTH);
    assert!(k.params[1].integer && k.params[1].required() && k.params[1].range_text() == "[1, 1000000]");
    assert_eq!(k.params[2].range_text(), "[0, 1)");
    assert!(k.params[3].integer && k.params[3].default == Some(0.0));
    assert_eq!(k.params[4].dimension, Dimension::PRESSURE);
    assert_eq!(k.params[5].dimension, Dimension::DENSITY);
    assert_eq!(k.params[6].default, Some(0.02));
    // and through the host's checks of the result
    let out = k.stiffness(&values(10, 0.2, 5, 0.02), 1000.0, AREA, 0.2).unwrap();
    let direct = kind(10, 0.2, 5, 0.02, 1000.0);
    assert_eq!(out[0], (direct.k11.re, direct.k11.im));
    let e = k.stiffness(&values(10, 0.2, 5, 0.02), 1000.0, f64::NAN, f64::NAN).unwrap_err();
    assert!(e.to_string().contains("random_msd needs a spread above it"), "{e}");
}
