//! `profile` statements (depth-dependent E, paper §3.1 Fig. 3): table
//! interpolation and its ends, the confining-stress law against a hand
//! computation, `sublayers=auto` against its criterion and its convergence, and
//! a constant profile giving exactly the plain layer.

use tvl_parser::ir::Model;
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::solve_model;

fn model(text: &str) -> Model {
    let c = check(text, &Registry::builtin(), Plugins::Unsupported);
    assert!(!c.has_errors(), "{:#?}", c.diagnostics);
    c.model.unwrap()
}

fn track(profiles: &str, layers: &str) -> String {
    format!(
        "frequency 10Hz..400Hz step=1Hz
{profiles}
track t {{
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
{layers}
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}}
"
    )
}

/// (sublayers, slice E or the plain E for each slice) of component `name`.
fn slices(m: &Model, name: &str) -> (u32, Vec<f64>) {
    let c = m.tracks[0].components.iter().find(|c| c.name == name).unwrap();
    let Some(tvl_solver::kinds::layer::Layer { sublayers, e, slice_e, .. }) = c.kind.get() else {
        panic!("not a layer")
    };
    (*sublayers, slice_e.clone().unwrap_or_else(|| vec![*e; *sublayers as usize]))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn table_interpolates_linearly_and_is_constant_beyond_its_ends() {
    let m = model(&track(
        "profile ballast_E table 0m=120MPa 0.5m=160MPa 1.0m=190MPa\nprofile deep_E table 0.2m=100MPa 0.4m=200MPa",
        "  layer a thickness=1.5m rho=1800kg/m3 E=ballast_E damp=5% sublayers=3\n  \
         layer b thickness=0.6m rho=1800kg/m3 E=deep_E damp=5% sublayers=3",
    ));
    // Mid-slice depths 0.25, 0.75, 1.25 m: 140, 175 and 190 MPa (beyond the end).
    let (n, e) = slices(&m, "a");
    assert_eq!(n, 3);
    for (got, want) in e.iter().zip([140e6, 175e6, 190e6]) {
        assert!(close(*got, want, 1e-12), "{got} vs {want}");
    }
    // Layer b starts at 1.5 m: past deep_E's last point, 200 MPa in every slice
    // (a constant profile: no per-slice list).
    let (n, e) = slices(&m, "b");
    assert_eq!((n, e), (3, vec![200e6; 3]));
    // The same table above its first point: 100 MPa, then 150, 200.
    let m = model(&track(
        "profile deep_E table 0.2m=100MPa 0.4m=200MPa",
        "  layer b thickness=0.6m rho=1800kg/m3 E=deep_E damp=5% sublayers=3",
    ));
    let (_, e) = slices(&m, "b");
    for (got, want) in e.iter().zip([100e6, 150e6, 200e6]) {
        assert!(close(*got, want, 1e-12), "{got} vs {want}");
    }
}

#[test]
fn stress_law_matches_a_hand_computation_at_two_depths() {
    // Above: 0.5 m at 2000 kg/m3. The fill's slices have mid-depths 0.75 m and
    // 1.25 m. By hand: tan 26.6° = 0.50076; A(z) = (2.6 + 2z tanθ)(0.3 + 2z tanθ)
    // = 3.52254 m², 5.97780 m²; σ_v = 2000·9.81·0.5 + 1900·9.81·(z − 0.5) +
    // 100 kN/A = 42858.40 Pa, 40517.81 Pa; p = σ_v(1 + 2·0.5)/3 = 28572.26 Pa,
    // 27011.87 Pa; E = 80 MPa·√(p/100 kPa) = 42.762424 MPa, 41.578360 MPa.
    let m = model(&track(
        "profile fill_E law E_ref=80MPa p_ref=100kPa n=0.5 K0=0.5 axle=100kN",
        "  layer top thickness=0.5m rho=2000kg/m3 E=100MPa damp=5%\n  \
         layer fill thickness=1m rho=1900kg/m3 E=fill_E damp=5% sublayers=2",
    ));
    let (n, e) = slices(&m, "fill");
    assert_eq!(n, 2);
    assert!(close(e[0], 42.762424e6, 1e-7), "{}", e[0]);
    assert!(close(e[1], 41.578360e6, 1e-7), "{}", e[1]);
}

const STEEP: &str = "profile steep_E table 0m=50MPa 2m=200MPa";

fn steep(sublayers: &str) -> String {
    track(STEEP, &format!("  layer fill thickness=2m rho=1900kg/m3 E=steep_E damp=5% sublayers={sublayers}"))
}

#[test]
fn auto_sublayers_meets_its_criterion_with_the_fewest_slices() {
    let (n, _) = slices(&model(&steep("auto")), "fill");
    let e = |z: f64| 50e6 + 150e6 * z / 2.0;
    let worst = |n: u32| {
        let h = 2.0 / n as f64;
        (0..n).map(|i| (e((i + 1) as f64 * h) - e(i as f64 * h)) / e(i as f64 * h)).fold(0.0, f64::max)
    };
    assert!(worst(n) <= 0.05, "{n} slices: {}", worst(n));
    assert!(worst(n - 1) > 0.05, "{} slices would do", n - 1);
    // The first slice, 50 → 50 + 75 MPa·h, sets n: 75h/50 ≤ 0.05 → h ≤ 1/30 m.
    assert_eq!(n, 60);
}

#[test]
fn auto_sublayers_converges() {
    let db = |s: &str| {
        let sol = solve_model(&model(&steep(s))).unwrap();
        sol.tracks[0].bands.floor_force_db.clone()
    };
    let (auto, fine) = (db("auto"), db("240"));
    let coarse = db("4");
    let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let (d_auto, d_coarse) = (diff(&auto, &fine), diff(&coarse, &fine));
    eprintln!("max band difference to 240 slices: auto {d_auto:.4} dB, 4 slices {d_coarse:.4} dB");
    assert!(d_auto < 0.1, "{d_auto}");
    assert!(d_auto <= d_coarse);
}

#[test]
fn constant_profile_is_exactly_the_plain_layer() {
    let plain = model(&track("", "  layer fill thickness=2m rho=1900kg/m3 E=150MPa damp=5% sublayers=3"));
    for p in ["profile c table 0m=150MPa", "profile c table 0m=150MPa 3m=150MPa", "profile c law E_ref=150MPa n=0"] {
        for sub in ["3", "auto"] {
            let m = model(&track(p, &format!("  layer fill thickness=2m rho=1900kg/m3 E=c damp=5% sublayers={sub}")));
            let want = if sub == "auto" { 1 } else { 3 };
            let plain = if sub == "auto" {
                model(&track("", "  layer fill thickness=2m rho=1900kg/m3 E=150MPa damp=5%"))
            } else {
                plain.clone()
            };
            assert_eq!(slices(&m, "fill").0, want);
            assert_eq!(m.tracks[0].components[3].kind, plain.tracks[0].components[3].kind, "{p} {sub}");
            let (a, b) = (solve_model(&m).unwrap(), solve_model(&plain).unwrap());
            assert_eq!(a.tracks[0].bands.floor_force_db, b.tracks[0].bands.floor_force_db);
        }
    }
}
