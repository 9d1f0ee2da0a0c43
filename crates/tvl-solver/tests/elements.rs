//! Element stiffnesses (the paper's eqs. 1–3) against closed forms and limits, and the
//! checks on plugin results.
mod common;

use std::sync::{Arc, Mutex};

use common::*;
use num_complex::Complex64;
use tvl_parser::ir::{ComponentKind, External, ExternalStiffness, RawStiffness, SourceId};
use tvl_solver::element::{x_cot_csc, x_cot_csc_series, ROD_SERIES_BELOW};
use tvl_solver::{Element, Plan, Rod, SolveError};

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// A single mass_spring on a rigid rock, force on the mass: the force
/// transmissibility is F_floor/F = k*/(k* − mω²) (eq. 2 with U₂ = 0), across
/// the resonance, on the scalar path and on the block sweep.
#[test]
fn mass_spring_on_rock_transmits_k_over_k_minus_m_omega2() {
    let (m, k, xi) = (1500.0, 4e7, 0.05);
    let mut track = TrackBuilder::new("sdof")
        .spread(0.0, 1.0, 1.0)
        .add("axle", mass_spring(m, k, xi))
        .add("floor", rock(2700.0, 5000.0))
        .load("axle", 1000.0)
        .build();
    track.grid = tvl_parser::ir::Grid::Step { start: 1.0, stop: 500.0, step: 0.5 };
    let plan = Plan::new(&track).unwrap();
    let mut work = plan.work();
    let hz = track.grid.frequencies();
    let kstar = c(k, 2.0 * xi * k);
    let expected = |f: f64| kstar / (kstar - m * (TAU * f).powi(2));
    let mut worst = 0.0f64;
    for &f in &hz {
        let r = plan.solve_at(TAU * f, &mut work).unwrap();
        worst = worst.max(rel(r.floor.force / 1000.0, expected(f)));
    }
    let mut sweep = plan.sweep_work();
    plan.sweep_floor(&hz, &mut sweep, |i, floor| worst = worst.max(rel(floor.force / 1000.0, expected(hz[i]))))
        .unwrap();
    println!("mass_spring transmissibility: max rel error {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// A mat (eq. 1) is two springs kᵢ = 2k* in series with its mass between them:
/// the same chain written as spring–mass–spring gives the same floor force.
#[test]
fn mat_is_spring_mass_spring() {
    let (t, s, rho, xi) = (0.085, 24e6, 500.0, 0.15);
    let spread = (26.6, 2.6, 0.3);
    let with_mat = TrackBuilder::new("mat")
        .spread(spread.0, spread.1, spread.2)
        .add("sleeper", mass_spring(300.0, 5e8, 0.1))
        .add("mat", mat(t, s, rho, xi))
        .add("floor", rock(2700.0, 5000.0))
        .load("sleeper", 1000.0)
        .build();
    let sp = with_mat.spread.unwrap();
    let area = sp.area_at(t / 2.0);
    let ki = 2.0 * s * area;
    let explicit = TrackBuilder::new("explicit")
        .spread(spread.0, spread.1, spread.2)
        .add("sleeper", mass_spring(300.0, 5e8, 0.1))
        .add("upper", spring(ki, xi))
        .add("middle", mass(rho * t * area))
        .add("lower", spring(ki, xi))
        .add("floor", rock(2700.0, 5000.0))
        .load("sleeper", 1000.0)
        .build();
    let mut worst = 0.0f64;
    for f in (1..=50).map(|i| i as f64 * 10.0) {
        let (_, a) = solve_hz(&with_mat, f);
        let (_, b) = solve_hz(&explicit, f);
        worst = worst.max(rel(a.force, b.force));
    }
    println!("mat vs spring-mass-spring: max rel difference {worst:.2e}");
    assert!(worst < 1e-10, "{worst:e}");
}

/// The layer kernel x·cot x, x·csc x: the series and the exponential form agree
/// where they meet (|x| = 0.05) to 1e-13, and both agree with num-complex's
/// tan/sin where those are accurate.
#[test]
fn layer_series_and_exponential_forms_meet() {
    // At the switch radius, the series (used below it) and the exponential form
    // (used above it) computed at the same x.
    let mut worst_switch = 0.0f64;
    for k in 0..=32 {
        // Damped rods have Im x ≤ 0: sweep the lower half plane.
        let arg = -std::f64::consts::PI * k as f64 / 32.0;
        let x = Complex64::from_polar(ROD_SERIES_BELOW, arg);
        let (sc, ss) = x_cot_csc_series(x);
        let (ec, es) = x_cot_csc(x * (1.0 + 1e-15));
        let (tc, ts) = (x / x.tan(), x / x.sin());
        worst_switch = worst_switch.max(rel(sc, ec)).max(rel(ss, es)).max(rel(sc, tc)).max(rel(ss, ts));
    }
    // Straddle the switch explicitly: just below uses the series, just above the
    // exponential form; the value must be continuous.
    let mut worst_jump = 0.0f64;
    for k in 0..=16 {
        let arg = -std::f64::consts::PI * k as f64 / 16.0;
        let below = x_cot_csc(Complex64::from_polar(ROD_SERIES_BELOW * (1.0 - 1e-12), arg));
        let above = x_cot_csc(Complex64::from_polar(ROD_SERIES_BELOW * (1.0 + 1e-12), arg));
        worst_jump = worst_jump.max(rel(below.0, above.0)).max(rel(below.1, above.1));
    }
    let mut worst_ref = 0.0f64;
    for (re, im) in [(0.3, -0.01), (1.0, -0.2), (2.0, -0.5), (3.0, -0.05), (0.07, -0.001)] {
        let x = c(re, im);
        let (xcot, xcsc) = x_cot_csc(x);
        worst_ref = worst_ref.max(rel(xcot, x / x.tan())).max(rel(xcsc, x / x.sin()));
    }
    println!("series vs exponential at the switch: {worst_switch:.2e}; jump across it: {worst_jump:.2e}; vs tan/sin: {worst_ref:.2e}");
    assert!(worst_switch < 1e-13 && worst_jump < 1e-13, "{worst_switch:e} {worst_jump:e}");
    assert!(worst_ref < 1e-13, "{worst_ref:e}");
}

/// A thin layer at low frequency is the static spring E*A/h: K11 = E*A/h·(1 −
/// x²/3), −K12 = E*A/h·(1 + x²/6) with x = κh (the leading inertia terms, a
/// third and a sixth of the layer's mass), and exactly E*A/h at ω = 0.
#[test]
fn thin_layer_tends_to_the_static_spring() {
    let (h, rho, e, xi, area) = (0.3, 2100.0, 200e6, 0.15, 2.0);
    let rod = Rod::new(h, rho, e, xi);
    let kstat = c(e, 2.0 * xi * e) * area / h;
    let k0 = Element::Layer { rod, area }.stiffness(0.0).unwrap();
    assert!(rel(k0[0][0], kstat) < 1e-15 && rel(-k0[0][1], kstat) < 1e-15);
    let mut worst = 0.0f64;
    for f in [1e-3, 0.1, 1.0] {
        let omega = TAU * f;
        let k = Element::Layer { rod, area }.stiffness(omega).unwrap();
        let x2 = (omega * rod.slowness).powi(2);
        // Next terms are x⁴/45 and 7x⁴/360: far below these tolerances.
        worst = worst.max(rel(k[0][0] / kstat - 1.0, -x2 / 3.0)).max(rel(-k[0][1] / kstat - 1.0, x2 / 6.0));
        assert_eq!(k[0][1], k[1][0]);
    }
    println!("thin layer: inertia corrections vs -x²/3, x²/6: max rel {worst:.2e}");
    assert!(worst < 1e-4, "{worst:e}");
}

/// A very thick damped layer: waves die before they come back, so the layer
/// looks like a semi-infinite rod: K11 → iωρC*A (its radiation impedance), K12 →
/// 0, all finite — even when κh is enormous.
#[test]
fn thick_damped_layer_is_the_radiation_impedance() {
    let (rho, e, xi, area) = (1900.0, 100e6, 0.1, 3.0);
    let cstar = (c(e, 2.0 * xi * e) / rho).sqrt();
    let mut worst = 0.0f64;
    for h in [1e3, 1e5, 1e9] {
        for f in [10.0, 100.0, 500.0] {
            let omega = TAU * f;
            let k = Element::Layer { rod: Rod::new(h, rho, e, xi), area }.stiffness(omega).unwrap();
            let radiation = c(0.0, omega) * rho * cstar * area;
            assert!(k.iter().flatten().all(|v| v.re.is_finite() && v.im.is_finite()));
            // |K12/K11| = |csc κh / cot κh| ≈ 2 e^{Im κh}: the wave that crosses the layer.
            let decay = (omega * Rod::new(h, rho, e, xi).slowness.im).exp();
            assert!(k[0][1].norm() <= 2.5 * decay * k[0][0].norm(), "K12 = {}", k[0][1]);
            worst = worst.max(rel(k[0][0], radiation));
        }
    }
    println!("thick layer K11 vs iωρC*A: max rel {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
    // The same layer in a chain: a mass on it sees the radiation impedance.
    let (m, f) = (500.0, 80.0);
    let track = TrackBuilder::new("halfspace")
        .spread(0.0, 3.0, 1.0)
        .add("block", mass(m))
        .add("soil", layer(1e6, rho, e, xi))
        .add("floor", rock(2700.0, 5000.0))
        .load("block", 1.0)
        .build();
    let (u, _) = solve_hz(&track, f);
    let omega = TAU * f;
    let expected = 1.0 / (c(0.0, omega) * rho * cstar * area - m * omega * omega);
    println!("mass on thick layer: U rel {:.2e}", rel(u[0], expected));
    assert!(rel(u[0], expected) < 1e-12);
}

/// A mock plugin kind: a spring of stiffness values[0], optionally broken.
#[derive(Debug)]
struct MockSpring {
    fault: Fault,
    calls: Mutex<Vec<(f64, f64, f64)>>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Fault {
    None,
    Err,
    NaN,
    Asymmetric(f64),
}

impl ExternalStiffness for MockSpring {
    fn plugin_name(&self) -> &str {
        "mock_plugin"
    }
    fn kind_name(&self) -> &str {
        "mock_spring"
    }
    fn stiffness(&self, values: &[f64], omega: f64, area: f64, depth: f64) -> Result<RawStiffness, String> {
        self.calls.lock().unwrap().push((omega, area, depth));
        let k = values[0];
        let mut k21 = [-k, 0.0];
        match self.fault {
            Fault::None => {}
            Fault::Err => return Err("the rubber melted".into()),
            Fault::NaN if omega > TAU * 100.0 => return Ok([[f64::NAN, 0.0], [-k, 0.0], [-k, 0.0], [k, 0.0]]),
            Fault::NaN => {}
            Fault::Asymmetric(r) => k21[0] *= 1.0 + r,
        }
        Ok([[k, 0.0], [-k, 0.0], k21, [k, 0.0]])
    }
}

fn mock(fault: Fault) -> Arc<MockSpring> {
    Arc::new(MockSpring { fault, calls: Mutex::new(vec![]) })
}

fn external(kind: Arc<MockSpring>, k: f64, thickness: Option<f64>) -> ComponentKind {
    ComponentKind::new(External { kind, values: vec![k], thickness })
}

fn plugin_track(kind: Arc<MockSpring>, above_spread: bool, thickness: Option<f64>) -> tvl_parser::ir::Track {
    let mut b = TrackBuilder::new("plugged").add("axle", mass_spring(1500.0, 4e8, 0.1));
    if above_spread {
        b = b.add("pad", external(kind, 3e8, thickness)).spread(0.0, 2.0, 1.0);
    } else {
        b = b
            .spread(26.6, 2.6, 0.3)
            .add("ballast", layer(0.3, 2100.0, 200e6, 0.15))
            .add("pad", external(kind, 3e8, thickness));
    }
    b.add("below", layer(0.2, 2000.0, 150e6, 0.15)).add("floor", rock(2700.0, 5000.0)).load("axle", 1000.0).build()
}

/// A plugin kind that is a plain spring gives exactly what the built-in spring
/// gives; it is called with the area and depth at its top (no thickness) below
/// the spread, and NaN for both above it.
#[test]
fn plugin_spring_equals_builtin_spring() {
    for above in [true, false] {
        let kind = mock(Fault::None);
        let track = plugin_track(kind.clone(), above, None);
        let mut builtin = track.clone();
        builtin.components.iter_mut().find(|c| c.name == "pad").unwrap().kind = spring(3e8, 0.0);
        for f in [10.0, 63.0, 315.0] {
            let (ua, fa) = solve_hz(&track, f);
            let (ub, fb) = solve_hz(&builtin, f);
            assert!(rel(fa.force, fb.force) < 1e-14, "{} vs {}", fa.force, fb.force);
            assert!(ua.iter().zip(&ub).all(|(a, b)| (a - b).norm() <= 1e-14 * b.norm()));
        }
        let calls = kind.calls.lock().unwrap();
        let (_, area, depth) = calls[0];
        if above {
            assert!(area.is_nan() && depth.is_nan(), "above the spread: {area} {depth}");
        } else {
            let spread = track.spread.unwrap();
            assert!((depth - 0.3).abs() < 1e-15, "depth {depth}");
            assert!((area - spread.area_at(0.3)).abs() < 1e-12, "area {area}");
        }
    }
}

/// A plugin kind with a thickness is called with the depth and area at its
/// middle, and pushes the layers below it down by its thickness.
#[test]
fn plugin_with_thickness_is_called_at_mid_depth_and_advances_depth() {
    let kind = mock(Fault::None);
    let track = plugin_track(kind.clone(), false, Some(0.1));
    let plan = Plan::new(&track).unwrap();
    let mut work = plan.work();
    plan.solve_at(TAU * 50.0, &mut work).unwrap();
    let (omega, area, depth) = kind.calls.lock().unwrap()[0];
    let spread = track.spread.unwrap();
    assert_eq!(omega, TAU * 50.0);
    assert!((depth - 0.35).abs() < 1e-15 && (area - spread.area_at(0.35)).abs() < 1e-12, "{depth} {area}");
    let g = plan.geometry();
    let below = track.nodes.iter().position(|n| n == "below").unwrap();
    assert!((g.node_depth[below].unwrap() - 0.4).abs() < 1e-15);
    assert!((plan.footprint() - spread.area_at(0.6)).abs() < 1e-12);
}

/// A failing plugin is an error naming the plugin, the kind, the component and
/// the frequency — on the scalar path and on the sweep.
#[test]
fn plugin_faults_are_errors_naming_plugin_kind_component_and_frequency() {
    for (fault, first_bad_hz, needle) in [
        (Fault::Err, 10.0, "the rubber melted"),
        (Fault::NaN, 101.0, "non-finite"),
        (Fault::Asymmetric(1e-6), 10.0, "non-symmetric"),
    ] {
        let track = plugin_track(mock(fault), false, Some(0.1));
        let pad = track.components.iter().find(|c| c.name == "pad").unwrap().source;
        let err = tvl_solver::solve_track(&track).unwrap_err();
        match &err {
            SolveError::Plugin { plugin, kind, component, frequency_hz, message, .. } => {
                assert_eq!((plugin.as_str(), kind.as_str(), *component), ("mock_plugin", "mock_spring", pad));
                assert_eq!(*frequency_hz, first_bad_hz, "{fault:?}");
                assert!(message.contains(needle), "{message}");
            }
            other => panic!("expected a plugin error, got {other:?}"),
        }
        assert!(err.to_string().contains("mock_plugin") && err.to_string().contains("mock_spring"));
        assert_eq!(err.source(), Some(pad));
    }
    // Asymmetry within 1e-9 · max|K| is rounding, and accepted.
    assert!(tvl_solver::solve_track(&plugin_track(mock(Fault::Asymmetric(1e-12)), false, None)).is_ok());
    let _ = SourceId(0);
}
