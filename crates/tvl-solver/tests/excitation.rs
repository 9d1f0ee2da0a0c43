//! Excitation spectra (docs/model.md, "Excitation"): a force spectrum scales
//! the band response, and a roughness becomes a contact force through the
//! moving-irregularity model F = r / (α_wheel + α_track + α_contact), checked
//! against its closed form for a rail mass on a pad spring on a rigid floor.

use num_complex::Complex64;
use std::f64::consts::TAU;
use tvl_parser::ir::{Bands, Model};
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::levels::{contact_force, excited};

fn model(text: &str) -> Model {
    let c = check(text, &Registry::builtin(), Plugins::Unsupported);
    assert!(!c.has_errors(), "{:#?}", c.diagnostics);
    c.model.unwrap()
}

/// 13 band values from 20 Hz to 315 Hz, `f(k)` for band k = 0…12.
fn bands(f: impl Fn(usize) -> String) -> String {
    let noms = ["20", "25", "31.5", "40", "50", "63", "80", "100", "125", "160", "200", "250", "315"];
    noms.iter().enumerate().map(|(k, n)| format!("{n}Hz={}", f(k))).collect::<Vec<_>>().join(" ")
}

const TRACK: &str = "frequency 10Hz..500Hz step=0.5Hz
bands third-octave 20Hz..315Hz
track t {
  mass_spring rail mass=60kg k=200MN/m damp=5%
  spread angle=0deg length=2.6m width=0.3m
  rock floor rho=2700kg/m3 cp=5000m/s
  load rail 2kN
";

#[test]
fn roughness_to_force_matches_the_mass_on_a_spring() {
    let (m, k, xi, mw, kh) = (60.0, 200e6, 0.05, 600.0, 1.4e9);
    let levels = |b: usize| 10.0 - 2.0 * b as f64; // dB re 1 µm
    let text = format!(
        "{TRACK}  roughness rail wheel_mass=600kg contact=1.4GN/m {}\n}}\n",
        bands(|b| format!("{}dB", levels(b)))
    );
    let model = model(&text);
    let sol = tvl_solver::solve_model(&model).unwrap();
    let x = excited(&model, &model.excitations[0], &sol.tracks[0]).unwrap();
    assert_eq!((x.kind, x.component.as_str()), ("roughness", "rail"));
    let rho_c_a = 2700.0 * 5000.0 * 2.6 * 0.3;
    let numbers: Vec<i32> = (13..=25).collect();
    for (b, &n) in numbers.iter().enumerate() {
        let r = 1e-6 * 10f64.powf(levels(b) / 20.0);
        let (lo, hi) = Bands::edges(n);
        let (mut f2, mut v2) = (0.0, 0.0);
        // The grid 10, 10.5, … Hz, independently of the solver's band layout:
        // each point weighs its 0.5 Hz cell's share of the band.
        for i in 0..=980 {
            let f = 10.0 + 0.5 * i as f64;
            let share = ((f + 0.25).min(hi) - (f - 0.25).max(lo)).max(0.0) / (hi - lo);
            if share == 0.0 {
                continue;
            }
            let w = TAU * f;
            let ks = Complex64::new(k, 2.0 * xi * k);
            let alpha_t = 1.0 / (ks - m * w * w);
            let alpha = -1.0 / (mw * w * w) + alpha_t + 1.0 / kh;
            let force = r / alpha.norm();
            // The pad passes k*·U into the rigid floor; v = F_floor / (ρ C A).
            let v = (ks * alpha_t * force).norm() / rho_c_a;
            f2 += share * force * force;
            v2 += share * v * v;
        }
        let (f_rms, v_rms) = (f2.sqrt(), v2.sqrt());
        assert!((x.force_rms[b] / f_rms - 1.0).abs() < 1e-9, "band {n}: {} vs {f_rms}", x.force_rms[b]);
        assert!((x.velocity_rms[b] / v_rms - 1.0).abs() < 1e-9, "band {n}: {} vs {v_rms}", x.velocity_rms[b]);
    }
}

#[test]
fn contact_force_closed_form_and_limits() {
    // A stiff track and a rigid contact: F → r m_w ω² (the wheel mass driven
    // through the roughness).
    let (r, w, mw) = (1e-6, TAU * 100.0, 500.0);
    let f = contact_force(r, w, Complex64::new(0.0, 0.0), mw, f64::INFINITY);
    assert!((f / (r * mw * w * w) - 1.0).abs() < 1e-12);
    // Wheel, track and contact in series.
    let alpha_t = Complex64::new(2e-9, -1e-9);
    let f = contact_force(r, w, alpha_t, mw, 1e9);
    let expected = r / (Complex64::new(-1.0 / (mw * w * w) + 1e-9, 0.0) + alpha_t).norm();
    assert!((f / expected - 1.0).abs() < 1e-12);
}

#[test]
fn force_spectrum_scales_the_unit_response() {
    let text = format!("{TRACK}  spectrum rail {}\n}}\n", bands(|b| format!("{}kN", 1.0 + b as f64)));
    let model = model(&text);
    let sol = tvl_solver::solve_model_bands(&model, tvl_solver::SolveOptions::default()).unwrap();
    let t = &sol.tracks[0];
    let x = excited(&model, &model.excitations[0], t).unwrap();
    let (lv, _) = x.velocity_db();
    assert_eq!(lv.len(), 13);
    for (b, (l, f)) in lv.iter().zip(&x.force_rms).enumerate() {
        let f_band = 1000.0 * (1.0 + b as f64);
        // L = L_unit + 20 lg(F_band / F_unit), with the 2 kN load as the unit.
        let expected = t.bands.floor_velocity_db[b] + 20.0 * (f_band / 2000.0).log10();
        assert!((l - expected).abs() < 1e-9, "band {b}: {l} vs {expected}");
        assert!((f - f_band).abs() < 1e-9);
    }
}
