//! The quantities of `require` against closed forms (docs/model.md,
//! "Requirements"): springs in series under a load, a layer's E·A/h with
//! the prism's mid-depth area and the cone's frustum E·π r₁ r₂/h, height
//! sums, the default static load, and the static limit of the dynamic
//! stiffness.

use std::f64::consts::PI;

use tvl_parser::ir::Model;
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::rail_track::GRAVITY;
use tvl_solver::requirements::{self as req, Evaluation};

fn load(text: &str) -> Model {
    let c = check(text, &Registry::builtin(), Plugins::Unsupported);
    assert!(!c.has_errors(), "{:#?}", c.diagnostics);
    c.model.expect("checks clean")
}

fn close(a: f64, b: f64, rel: f64) {
    assert!((a - b).abs() <= rel * b.abs(), "{a} against {b} (relative {rel})");
}

/// Evaluate requirement `i` of the model's first track.
fn eval(m: &Model, i: usize) -> Evaluation {
    req::evaluate(&m.tracks[0], &m.requirements[i], None).unwrap()
}

#[test]
fn springs_in_series_under_a_load() {
    let (k1, k2, k3) = (400e6, 60e6, 250e6);
    let m = load(&format!(
        "tvl 1\ntrack t {{\n  mass top mass=2000kg\n  spring pad k={k1}N/m damp=5%\n  mass sleeper mass=300kg\n  \
         spring mat k={k2}N/m damp=10%\n  spring fill k={k3}N/m\n  spread area=1m2\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load top 1kN\n  \
         require deflection(sleeper) <= 2mm load=100kN\n  require deflection(top) <= 2mm\n  \
         require stiffness(sleeper) >= 50MN/m\n  require deflection(fill) <= 1mm load=100kN\n}}\n"
    ));
    let below = 1.0 / (1.0 / k2 + 1.0 / k3);
    // δ(sleeper) = P (1/k2 + 1/k3), whatever the damping.
    let e = eval(&m, 0);
    close(e.value, 100e3 / below, 1e-12);
    assert!(!e.pass, "{} m is over 2 mm", e.value);
    // The default load: the weight of the masses at and above `top`.
    let e = eval(&m, 1);
    close(e.value, 2000.0 * GRAVITY * (1.0 / k1 + 1.0 / below), 1e-12);
    close(req::static_load(&m.tracks[0], 0), 2000.0 * GRAVITY, 1e-15);
    close(req::static_load(&m.tracks[0], 1), 2300.0 * GRAVITY, 1e-15);
    let e = eval(&m, 2);
    close(e.value, below, 1e-12);
    assert_eq!(e.pass, below >= 50e6);
    close(eval(&m, 3).value, 100e3 / k3, 1e-12);
}

/// A layer of one slice under a prism: E·A(h/2)/h; of n slices, the slices
/// in series, each with its own mid-depth area. Under a cone: the exact
/// frustum E·π r₁ r₂ / h.
#[test]
fn a_layer_is_ea_over_h_with_the_spreading_area() {
    let (e, h, th) = (150e6, 0.6, 26.6f64.to_radians());
    let (l, b) = (2.6, 0.3);
    let area = |z: f64| (l + 2.0 * z * th.tan()) * (b + 2.0 * z * th.tan());
    for n in [1usize, 4] {
        let m = load(&format!(
            "tvl 1\ntrack t {{\n  mass sleeper mass=300kg\n  spread angle=26.6deg length=2.6m width=0.3m\n  \
             layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15% sublayers={n}\n  \
             rock floor rho=2700kg/m3 cp=5000m/s\n  load sleeper 1kN\n  require stiffness(sleeper) >= 1MN/m\n}}\n"
        ));
        let hs = h / n as f64;
        let compliance: f64 = (0..n).map(|i| hs / (e * area((i as f64 + 0.5) * hs))).sum();
        close(eval(&m, 0).value, 1.0 / compliance, 1e-12);
    }
    let m = load(
        "tvl 1\ntrack t {\n  mass sleeper mass=300kg\n  spread angle=26.6deg length=2.6m width=0.3m shape=cone\n  \
         layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%\n  \
         rock floor rho=2700kg/m3 cp=5000m/s\n  load sleeper 1kN\n  require stiffness(sleeper) >= 1MN/m\n}\n",
    );
    let r1 = (l * b / PI).sqrt();
    let r2 = r1 + h * th.tan();
    close(eval(&m, 0).value, e * PI * r1 * r2 / h, 1e-12);
}

#[test]
fn heights_sum_the_thicknesses_below_the_node() {
    let m = load(
        "tvl 1\ntrack t {\n  mass_spring axle mass=1200kg k=500MN/m damp=10%\n  mass sleeper mass=300kg\n  \
         spread angle=26.6deg length=2.6m width=0.3m\n  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa \
         sublayers=3\n  mat mat thickness=85mm s=24MN/m3 damp=15%\n  \
         layer fill thickness=1.6m rho=1900kg/m3 E=100MPa\n  rock floor rho=2700kg/m3 cp=5000m/s\n  \
         load axle 1kN\n  require height(sleeper) <= 2.2m\n  require height(ballast_2) <= 2.2m\n  \
         require height(fill) <= 1m\n}\n",
    );
    let e = eval(&m, 0);
    close(e.value, 0.6 + 0.085 + 1.6, 1e-12);
    assert!(!e.pass);
    close(eval(&m, 1).value, 0.2 + 0.085 + 1.6, 1e-12);
    let e = eval(&m, 2);
    close(e.value, 1.6, 1e-12);
    assert!(!e.pass);
    let t = &m.tracks[0];
    let z = req::node_depths(t);
    assert_eq!(z.len(), t.nodes.len());
    close(z[z.len() - 1], 2.285, 1e-12);
}

/// As f → 0 the dynamic stiffness below a node tends to the static one
/// (undamped, rigid floor: equal; damped: times |1 + 2iξ|).
#[test]
fn the_static_limit_of_the_dynamic_stiffness_is_the_static_stiffness() {
    for (damp, coupling) in [("0%", "rigid"), ("10%", "rigid"), ("10%", "dashpot")] {
        let m = load(&format!(
            "tvl 1\ntrack t {{\n  mass sleeper mass=300kg\n  spread angle=26.6deg length=2.6m width=0.3m\n  \
             layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp={damp} sublayers=2\n  \
             mat mat thickness=85mm s=24MN/m3 damp={damp}\n  layer fill thickness=1.6m rho=1900kg/m3 E=100MPa \
             damp={damp}\n  rock floor rho=2700kg/m3 cp=5000m/s coupling={coupling}\n  load sleeper 1kN\n}}\n"
        ));
        let t = &m.tracks[0];
        let node = req::node_index(t, "sleeper").unwrap();
        let k0 = req::static_stiffness(t, node).unwrap();
        let k = req::dynamic_stiffness(t, node, &[1e-6]).unwrap()[0];
        if coupling == "rigid" {
            let xi: f64 = if damp == "0%" { 0.0 } else { 0.1 };
            close(k.norm(), k0 * (1.0 + 4.0 * xi * xi).sqrt(), 1e-9);
            close(k.re, k0, 1e-9);
        } else {
            // A dashpot floor has no static stiffness: K → 0 as ω → 0.
            assert!(k.norm() < 1e-3 * k0, "{k} against {k0}");
        }
        // And it is the force per unit displacement of the node from below:
        // at 40 Hz against a direct solve of the chain loaded at the node
        // (the sleeper's mass taken off: its −mω² is the node's, not below).
        let f = 40.0;
        let w = 2.0 * PI * f;
        let plan = tvl_solver::Plan::new(t).unwrap();
        let mut work = plan.work();
        let r = plan.solve_at(w, &mut work).unwrap();
        let kd = 1.0 / r.displacement[node] * 1e3 + 300.0 * w * w;
        let kb = req::dynamic_stiffness(t, node, &[f]).unwrap()[0];
        assert!((kb - kd).norm() <= 1e-9 * kd.norm(), "{kb} against {kd}");
    }
}

#[test]
fn the_resonance_is_the_peak_of_the_floor_force() {
    // A mass on a spring on a rigid floor: the floor force per unit load
    // peaks at the grid frequency nearest √(k/m)/2π (lightly damped).
    let m = load(
        "tvl 1\nfrequency 1Hz..100Hz step=0.1Hz\nbands third-octave 2Hz..80Hz\ntrack t {\n  mass top mass=1000kg\n  \
         spring s k=3.948e6N/m damp=1%\n  spread area=1m2\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load top 1kN\n  require resonance(top) in 9Hz..11Hz\n}\n",
    );
    let f0 = (3.948e6f64 / 1000.0).sqrt() / (2.0 * PI);
    let e = eval(&m, 0);
    assert!((e.value - f0).abs() <= 0.1, "{} Hz against {f0} Hz", e.value);
    assert!(e.pass);
}

/// With a rail: at the rail, the beam on its supports of static stiffness
/// K_s = 1/(1/k_pad + 1/k_bed) (continuous: the Winkler beam's
/// δ = Pβ/(2k), k = K_s/spacing, β = (k/4EI)^¼); at the sleeper, the share of
/// the load its support carries over the stiffness below it.
#[test]
fn the_rail_deflects_as_a_beam_on_its_supports() {
    let (kp, kb, ei, d): (f64, f64, f64, f64) = (250e6, 80e6, 6.4e6, 0.6);
    let m = load(&format!(
        "tvl 1\ntrack t {{\n  mass_spring wheel mass=600kg k=1.4GN/m\n  rail rail EI=6.4MN*m2 mass=60kg/m spacing=0.6m \
         loss=2%\n  spring pad k={kp}N/m damp=10%\n  mass sleeper mass=150kg\n  spring bed k={kb}N/m damp=10%\n  \
         spread area=1m2\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load wheel 1kN\n  \
         require deflection(rail) <= 5mm load=100kN\n  require deflection(sleeper) <= 5mm load=100kN\n}}\n"
    ));
    let ks = 1.0 / (1.0 / kp + 1.0 / kb);
    let k = ks / d;
    let beta = (k / (4.0 * ei)).powf(0.25);
    let winkler = 100e3 * beta / (2.0 * k);
    let e = eval(&m, 0);
    close(e.value, winkler, 1e-6);
    // The sleeper: its share of the load over the bed, below the rail's deflection.
    let s = eval(&m, 1).value;
    assert!(s > 0.0 && s < e.value, "{s} against {}", e.value);
    let share = s * kb / 100e3;
    assert!(share > 0.0 && share < 1.0, "{share}");
    // The default load: the vehicle's masses above the rail.
    let mut r = m.requirements[0].clone();
    r.quantity = tvl_parser::ir::Required::Deflection { load: None };
    let d = req::evaluate(&m.tracks[0], &r, None).unwrap().value;
    close(d, winkler / 100e3 * 600.0 * GRAVITY, 1e-6);
}
