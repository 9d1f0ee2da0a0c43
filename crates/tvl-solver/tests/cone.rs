//! Beyond the paper: exact conical spreading (`spread … shape=cone`, frustum
//! layers) and Wolf's cone model of the floor (`rock … coupling=cone`).

mod common;

use std::f64::consts::{PI, TAU};

use common::*;
use num_complex::Complex64;
use tvl_parser::ir::{ComponentKind, Track};
use tvl_solver::cone::ConeFloor;
use tvl_solver::element::{damped, frustum_stiffness, Frustum};
use tvl_solver::kinds::rock::{Coupling, Rock};
use tvl_solver::{DynamicStiffness, Plan, Rod};

fn sci(x: &[f64]) -> String {
    x.iter().map(|v| format!("{v:.3e}")).collect::<Vec<_>>().join(", ")
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

fn max_rel(a: &DynamicStiffness, b: &DynamicStiffness) -> f64 {
    let scale = b.iter().flatten().fold(0.0f64, |m, k| m.max(k.norm()));
    a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| (x - y).norm() / scale).fold(0.0, f64::max)
}

/// Two 2×2 stiffnesses in series (the middle node condensed out).
fn series(a: DynamicStiffness, b: DynamicStiffness) -> DynamicStiffness {
    let d = a[1][1] + b[0][0];
    let k11 = a[0][0] - a[0][1] * a[1][0] / d;
    let k12 = -a[0][1] * b[0][1] / d;
    let k22 = b[1][1] - b[1][0] * b[0][1] / d;
    [[k11, k12], [k12, k22]]
}

const E: f64 = 150e6;
const RHO: f64 = 1800.0;
const XI: f64 = 0.05;

/// The frustum of a cone from radius r1, thickness h, half-angle θ.
fn frustum(r1: f64, h: f64, theta: f64, omega: f64) -> DynamicStiffness {
    let t = theta.tan();
    let rod = Rod::new(h, RHO, E, XI);
    frustum_stiffness(&rod, &Frustum::new(r1, r1 + h * t, t, damped(E, XI)), omega)
}

/// The same cone as `n` prismatic slices, each with the area at its mid-depth.
fn prisms(r1: f64, h: f64, theta: f64, omega: f64, n: usize) -> DynamicStiffness {
    let (t, hs) = (theta.tan(), h / n as f64);
    let rod = Rod::new(hs, RHO, E, XI);
    let slice = |i: usize| {
        let r = r1 + (i as f64 + 0.5) * hs * t;
        let (p, q) = rod.stiffness_per_area(omega);
        let a = PI * r * r;
        [[p * a, q * a], [q * a, p * a]]
    };
    (1..n).fold(slice(0), |k, i| series(k, slice(i)))
}

#[test]
fn the_frustum_is_the_limit_of_many_prismatic_slices() {
    let (r1, h, theta) = (0.5, 2.0, 30f64.to_radians());
    let mut last = f64::NAN;
    for f in [5.0, 80.0, 300.0] {
        let omega = TAU * f;
        let exact = frustum(r1, h, theta, omega);
        let mut errors = vec![];
        for n in [8, 16, 32, 64, 128, 256] {
            errors.push(max_rel(&prisms(r1, h, theta, omega, n), &exact));
        }
        let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("f = {f} Hz: errors {}, orders {orders:.3?}", sci(&errors));
        assert!(errors.last().unwrap() < &2e-4, "{errors:?}");
        for o in &orders[2..] {
            assert!((o - 2.0).abs() < 0.05, "second order expected: {orders:?}");
        }
        last = *errors.last().unwrap();
    }
    assert!(last.is_finite());
}

#[test]
fn static_limit_is_the_frustum_spring() {
    for (r1, h, deg) in [(0.5, 2.0, 30.0), (1.2, 0.3, 45.0), (0.1, 5.0, 60.0)] {
        let theta: f64 = f64::to_radians(deg);
        let r2 = r1 + h * theta.tan();
        let k = damped(E, XI) * (PI * r1 * r2 / h);
        let expected = [[k, -k], [-k, k]];
        let got = frustum(r1, h, theta, 0.0);
        let err = max_rel(&got, &expected);
        println!("r1 {r1}, h {h}, θ {deg}°: static error {err:.2e}");
        assert!(err < 1e-14, "{err}");
        // And at a very low frequency, departing as ω² (the frustum's inertia;
        // amplified in K22 where E*A₂/h and E*π r₂ tanθ nearly cancel).
        let (e3, e4) =
            (max_rel(&frustum(r1, h, theta, 1e-3), &expected), max_rel(&frustum(r1, h, theta, 1e-4), &expected));
        assert!(e3 < 1e-7 && e4 <= e3 / 50.0 + 1e-15, "{e3} {e4}");
    }
}

#[test]
fn small_angle_tends_to_the_rod() {
    let (r1, h) = (0.7, 1.5);
    let a = PI * r1 * r1;
    let rod = Rod::new(h, RHO, E, XI);
    for f in [1.0, 50.0, 500.0, 5000.0] {
        let omega = TAU * f;
        let (p, q) = rod.stiffness_per_area(omega);
        let expected = [[p * a, q * a], [q * a, p * a]];
        let exact0 = frustum(r1, h, 0.0, omega);
        assert_eq!(exact0, expected, "θ = 0 is the rod exactly");
        let mut prev = f64::INFINITY;
        for theta in [1e-3, 1e-6, 1e-9, 1e-12] {
            let err = max_rel(&frustum(r1, h, theta, omega), &expected);
            // The area changes by about 2hθ/r₁ over the frustum: the limit is first order.
            assert!(err < prev.max(1e-15) && err < 2.2 * h * theta / r1 + 1e-14, "θ {theta}: {err}");
            prev = err;
        }
        println!("f = {f}: θ = 1e-12 error {prev:.2e}");
        assert!(prev < 1e-9, "{prev}");
    }
}

#[test]
fn the_frustum_is_symmetric_and_passive() {
    for f in [1.0, 30.0, 200.0, 1000.0, 1e5] {
        let k = frustum(0.4, 1.0, 40f64.to_radians(), TAU * f);
        assert_eq!(k[0][1], k[1][0]);
        assert!(k.iter().flatten().all(|v| v.re.is_finite() && v.im.is_finite()));
        // Damped: the imaginary part of the matrix is positive semi-definite.
        let (a, b, c) = (k[0][0].im, k[0][1].im, k[1][1].im);
        assert!(a >= 0.0 && c >= 0.0 && a * c - b * b >= -1e-9 * (a * c).abs(), "{f}: {k:?}");
    }
    // A very thick damped frustum: K11 → E*A₁(iκ + 1/z₁), the cone's radiation.
    let (r1, theta) = (0.4, 40f64.to_radians());
    let omega = TAU * 100.0;
    let c_star = (damped(E, XI) / RHO).sqrt();
    let kappa = omega / c_star;
    let z1 = r1 / theta.tan();
    let k11 = damped(E, XI) * PI * r1 * r1 * (Complex64::i() * kappa + 1.0 / z1);
    let thick = frustum(r1, 1e4, theta, omega);
    assert!(rel(thick[0][0], k11) < 1e-12, "{}", rel(thick[0][0], k11));
}

fn cone_track(sublayers: u32, theta_deg: f64, load_at: &str, coupling: Option<Coupling>) -> Track {
    let rock_kind = match coupling {
        None => rock(2700.0, 5000.0),
        Some(c) => ComponentKind::new(Rock { rho: 2700.0, cp: 5000.0, coupling: c }),
    };
    TrackBuilder::new("cone")
        .add("wheel", mass(600.0))
        .add("pad", spring(200e6, 0.05))
        .add("sleeper", mass(150.0))
        .cone_spread(theta_deg, 2.6, 0.3)
        .add("ballast", layer_n(0.6, 1800.0, 150e6, 0.04, sublayers))
        .add("mat", mat(0.02, 20e6, 1000.0, 0.1))
        .add("fill", layer_n(1.0, 2000.0, 400e6, 0.03, sublayers))
        .add("floor", rock_kind)
        .load(load_at, 1000.0)
        .build()
}

#[test]
fn frustum_slices_join_exactly_and_both_paths_agree() {
    let freqs: Vec<f64> = (0..64).map(|i| 2.0 + 9.0 * i as f64).collect();
    for coupling in [None, Some(Coupling::Dashpot), Some(Coupling::Cone { nu: 0.25 })] {
        let one = Plan::new(&cone_track(1, 35.0, "wheel", coupling)).unwrap();
        let many = Plan::new(&cone_track(16, 35.0, "wheel", coupling)).unwrap();
        let r_t = (2.6f64 * 0.3 / PI).sqrt() + 1.62 * 35f64.to_radians().tan();
        assert!((one.footprint() / (PI * r_t * r_t) - 1.0).abs() < 1e-14, "{}", one.footprint());
        let (mut w1, mut w2) = (one.work(), many.work());
        let mut worst: f64 = 0.0;
        for &f in &freqs {
            let a = one.solve_at(TAU * f, &mut w1).unwrap().floor.force;
            let b = many.solve_at(TAU * f, &mut w2).unwrap().floor.force;
            worst = worst.max(rel(b, a));
        }
        println!("{coupling:?}: 1 frustum against 16 frustum slices: {worst:.2e}");
        assert!(worst < 1e-9, "{worst}");
        // The blocked fast path against the scalar reference path.
        let mut sw = many.sweep_work();
        let mut scalar = many.work();
        let mut fast: f64 = 0.0;
        many.sweep(&freqs, &mut sw, |i, r| {
            let s = many.solve_at(TAU * freqs[i], &mut scalar).unwrap();
            fast = fast.max(rel(r.floor.force, s.floor.force));
            for (u, v) in r.displacement.iter().zip(s.displacement) {
                fast = fast.max((u - v).norm() / s.displacement[0].norm());
            }
        })
        .unwrap();
        println!("{coupling:?}: fast path against scalar: {fast:.2e}");
        assert!(fast < 1e-10, "{fast}");
    }
}

#[test]
fn cone_with_zero_angle_is_the_prism_of_the_same_area() {
    let cone = Plan::new(&cone_track(4, 0.0, "wheel", None)).unwrap();
    let prism = {
        let mut t = cone_track(4, 0.0, "wheel", None);
        t.spread.as_mut().unwrap().shape = tvl_parser::ir::SpreadShape::Prism;
        Plan::new(&t).unwrap()
    };
    let (mut w1, mut w2) = (cone.work(), prism.work());
    let mut worst: f64 = 0.0;
    for f in [3.0, 20.0, 100.0, 400.0] {
        let a = cone.solve_at(TAU * f, &mut w1).unwrap().floor.force;
        let b = prism.solve_at(TAU * f, &mut w2).unwrap().floor.force;
        worst = worst.max(rel(a, b));
    }
    println!("θ = 0: cone against prism {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
}

#[test]
fn reciprocity_under_a_cone() {
    let nodes = ["wheel", "sleeper", "ballast", "mat", "fill"];
    for coupling in [None, Some(Coupling::Cone { nu: 0.3 })] {
        for f in [7.0, 60.0, 250.0] {
            let omega = TAU * f;
            let mut u = vec![];
            for at in nodes {
                let p = Plan::new(&cone_track(3, 30.0, at, coupling)).unwrap();
                let mut w = p.work();
                u.push(p.solve_at(omega, &mut w).unwrap().displacement.to_vec());
            }
            let idx: Vec<usize> = nodes
                .iter()
                .map(|n| {
                    let t = cone_track(3, 30.0, n, coupling);
                    t.loads[0].node
                })
                .collect();
            let scale = u.iter().flatten().fold(0.0f64, |m, x| m.max(x.norm()));
            for i in 0..nodes.len() {
                for j in 0..nodes.len() {
                    let d = (u[i][idx[j]] - u[j][idx[i]]).norm();
                    assert!(d <= 1e-10 * scale, "{coupling:?} {f} Hz {i} {j}: {d:e}");
                }
            }
        }
    }
}

// ---- Wolf's cone model of the floor ----

#[test]
fn cone_floor_hand_computed() {
    // ρ = 2500 kg/m³, cp = 4000 m/s, ν = 0.25, A₀ = 2 m².
    let c = ConeFloor::new(2500.0, 4000.0, 0.25, 2.0);
    // cs = cp √((1 − 2ν)/(2(1 − ν))) = 4000/√3 = 2309.4011 m/s, G = ρcs² = 1.33333e10 Pa,
    // r₀ = √(2/π) = 0.7978846 m, K = 4Gr₀/(1 − ν) = 5.673845e10 N/m,
    // z₀ = r₀ (π/4)(0.75)(3) = 1.409978 m, C = ρ cp A₀ = 2.0e7 N·s/m.
    assert!((ConeFloor::shear_speed(4000.0, 0.25) - 2_309.401_076_758_503).abs() < 1e-9);
    assert!((c.stiffness / 5.673_845_765_7e10 - 1.0).abs() < 1e-10, "{}", c.stiffness);
    assert!((c.apex_height / 1.409_978_404_5 - 1.0).abs() < 1e-10, "{}", c.apex_height);
    assert_eq!(c.damping, 2.0e7);
    assert_eq!(c.added_mass, 0.0);
    let s = c.at(TAU * 100.0);
    assert!((s.re - c.stiffness).abs() < 1e-6 && (s.im / (TAU * 100.0 * 2.0e7) - 1.0).abs() < 1e-15);
    // ν = 0.4 (> 1/3): c = 2cs, ΔM = 2.4(ν − 1/3)ρA₀r₀; K still 4Gr₀/(1 − ν).
    let (rho, cp, nu, a) = (2000.0, 1500.0, 0.4, 3.0);
    let c = ConeFloor::new(rho, cp, nu, a);
    let cs = ConeFloor::shear_speed(cp, nu);
    let r0 = (a / PI).sqrt();
    let g = rho * cs * cs;
    assert!((c.stiffness / (4.0 * g * r0 / (1.0 - nu)) - 1.0).abs() < 1e-14);
    assert!((c.damping / (rho * 2.0 * cs * a) - 1.0).abs() < 1e-15);
    assert!((c.added_mass / (2.4 * (nu - 1.0 / 3.0) * rho * a * r0) - 1.0).abs() < 1e-14);
    println!("ν = 0.4: K {:.6e}, C {:.6e}, ΔM {:.4} kg", c.stiffness, c.damping, c.added_mass);
}

fn cone_floor_track(coupling: Coupling) -> Track {
    TrackBuilder::new("t")
        .add("sleeper", mass(300.0))
        .spread(26.6, 2.6, 0.3)
        .add("ballast", layer_n(0.35, 1800.0, 150e6, 0.05, 2))
        .add("mat", mat(0.02, 20e6, 1000.0, 0.1))
        .add("floor", ComponentKind::new(Rock { rho: 2300.0, cp: 1200.0, coupling }))
        .load("sleeper", 1000.0)
        .build()
}

#[test]
fn cone_floor_tends_to_the_dashpot_at_high_frequency() {
    let cone = Plan::new(&cone_floor_track(Coupling::Cone { nu: 0.25 })).unwrap();
    let dash = Plan::new(&cone_floor_track(Coupling::Dashpot)).unwrap();
    let (mut w1, mut w2) = (cone.work(), dash.work());
    let mut diffs = vec![];
    let fs = [1e3, 1e4, 1e5, 1e6];
    for f in fs {
        let a = cone.solve_at(TAU * f, &mut w1).unwrap().floor;
        let b = dash.solve_at(TAU * f, &mut w2).unwrap().floor;
        diffs.push(rel(a.force, b.force));
        // The floor stiffness itself: |S − iωρcA|/|iωρcA| = K/(ωC).
        let k = cone.cone_floor_model().unwrap();
        let s = k.at(TAU * f);
        let z = Complex64::new(0.0, TAU * f * dash.rock_impedance());
        assert!((rel(s, z) / (k.stiffness / (TAU * f * k.damping)) - 1.0).abs() < 1e-9);
    }
    let ratios: Vec<f64> = diffs.windows(2).map(|w| w[0] / w[1]).collect();
    println!("relative difference of F_floor at {fs:?} Hz: {}, ratio per decade {ratios:.3?}", sci(&diffs));
    assert!(diffs[3] < 1e-3, "{diffs:?}");
    for r in ratios {
        assert!(r >= 9.0, "falls at least as 1/ω: {r}");
    }
}

#[test]
fn cone_floor_tends_to_the_static_stiffness_at_low_frequency() {
    let plan = Plan::new(&cone_floor_track(Coupling::Cone { nu: 0.25 })).unwrap();
    let k = plan.cone_floor_model().unwrap();
    let mut w = plan.work();
    let mut errs = vec![];
    for f in [1e-1, 1e-2, 1e-3] {
        let r = plan.solve_at(TAU * f, &mut w).unwrap();
        let u_n = *r.displacement.last().unwrap();
        // The whole load reaches the floor, which settles by F/K.
        errs.push(rel(u_n * k.stiffness, Complex64::new(1000.0, 0.0)));
        assert!(rel(r.floor.force, Complex64::new(1000.0, 0.0)) < 1e-4);
    }
    println!("U_N·K/ΣF − 1 at 0.1, 0.01, 0.001 Hz: {}", sci(&errs));
    // First order in ω: S(ω)/K − 1 ≈ iωC/K.
    assert!(errs[2] < 1e-5, "{errs:?}");
    assert!(errs[0] / errs[1] > 9.0, "{errs:?}");
}

#[test]
fn cone_floor_is_stiffer_than_nothing_and_softer_than_rigid() {
    // The floor velocity of a cone floor lies between zero (rigid) and the
    // dashpot's at low frequency: the static spring K holds the floor back.
    let cone = Plan::new(&cone_floor_track(Coupling::Cone { nu: 0.25 })).unwrap();
    let dash = Plan::new(&cone_floor_track(Coupling::Dashpot)).unwrap();
    let (mut w1, mut w2) = (cone.work(), dash.work());
    let a = cone.solve_at(TAU * 5.0, &mut w1).unwrap().floor.velocity.norm();
    let b = dash.solve_at(TAU * 5.0, &mut w2).unwrap().floor.velocity.norm();
    assert!(a < b, "{a} {b}");
}

#[test]
fn mat_and_spring_take_the_cone_area() {
    let t = TrackBuilder::new("t")
        .add("sleeper", mass(300.0))
        .cone_spread(30.0, 2.6, 0.3)
        .add("pad", spring_s(1e9, 0.0))
        .add("ballast", layer_n(0.5, 1800.0, 150e6, 0.05, 2))
        .add("mat", mat(0.04, 20e6, 1000.0, 0.0))
        .add("floor", rock(2700.0, 5000.0))
        .load("sleeper", 1000.0)
        .build();
    let plan = Plan::new(&t).unwrap();
    let sp = t.spread.unwrap();
    let r0 = (2.6f64 * 0.3 / PI).sqrt();
    let area = |z: f64| PI * (r0 + z * 30f64.to_radians().tan()).powi(2);
    assert!((sp.area_at(0.3) / area(0.3) - 1.0).abs() < 1e-15);
    let mut seen = 0;
    for e in plan.elements() {
        match &e.element {
            tvl_solver::Element::Spring { k } => {
                assert!((k.re / (1e9 * area(0.0)) - 1.0).abs() < 1e-15);
                seen += 1;
            }
            tvl_solver::Element::Mat { ki, mass } => {
                assert!((ki.re / (2.0 * 20e6 * area(0.52)) - 1.0).abs() < 1e-14);
                assert!((mass / (1000.0 * 0.04 * area(0.52)) - 1.0).abs() < 1e-14);
                seen += 1;
            }
            tvl_solver::Element::Frustum { frustum, .. } => {
                assert!(frustum.top_area > 0.0 && frustum.bottom_area > frustum.top_area);
                seen += 1;
            }
            other => panic!("unexpected {other:?}"),
        }
    }
    assert_eq!(seen, 4);
    assert!((plan.footprint() / area(0.54) - 1.0).abs() < 1e-14);
}
