//! Properties every linear, passive, reciprocal chain has, and the detection of
//! a singular system.
mod common;

use common::*;
use num_complex::Complex64;
use proptest::prelude::*;
use tvl_parser::ir::{ComponentKind, Grid, Track};
use tvl_solver::kinds::rock::{Coupling, Rock};
use tvl_solver::{solve_track, Plan, SolveError};

/// A random damped chain (every element has ξ > 0), rigid or dashpot floor.
fn damped_chain() -> impl Strategy<Value = Track> {
    let component = prop_oneof![
        (1.0..5000.0f64, 1e6..1e10f64, 0.01..0.3f64).prop_map(|(m, k, xi)| mass_spring(m, k, xi)),
        (1e6..1e10f64, 0.01..0.3f64).prop_map(|(k, xi)| spring(k, xi)),
        (0.01..0.1f64, 5e6..1e9f64, 0.0..800.0f64, 0.01..0.3f64).prop_map(|(t, s, rho, xi)| mat(t, s, rho, xi)),
        (0.05..2.0f64, 300.0..2500.0f64, 1e7..1e9f64, 0.01..0.3f64, 1u32..4)
            .prop_map(|(t, rho, e, xi, n)| layer_n(t, rho, e, xi, n)),
    ];
    (prop::collection::vec((component, 0.0..1000.0f64), 1..8), any::<bool>(), 0.0..40.0f64).prop_map(
        |(components, dashpot, angle)| {
            let mut b = TrackBuilder::new("random").spread(angle, 2.6, 0.3);
            for (i, (c, m)) in components.into_iter().enumerate() {
                b = b.add(&format!("m{i}"), mass(m)).add(&format!("c{i}"), c);
            }
            b.add("floor", if dashpot { rock_dashpot(2700.0, 5000.0) } else { rock(2700.0, 5000.0) }).build()
        },
    )
}

/// The nodes a load can act on: the top node of each component.
fn loadable(track: &Track) -> Vec<(String, usize)> {
    track.components.iter().filter(|c| !c.kind.is::<Rock>()).map(|c| (c.name.clone(), c.node)).collect()
}

proptest! {
    #![proptest_config(proptest_config(200))]

    /// Maxwell–Betti reciprocity: K is symmetric, so the displacement at node j
    /// under a unit load at node i equals the displacement at i under a unit load
    /// at j.
    #[test]
    fn reciprocity(track in damped_chain(), i in any::<prop::sample::Index>(), j in any::<prop::sample::Index>(),
                   hz in 1.0..500.0f64) {
        let nodes = loadable(&track);
        let (ni, i_node) = nodes[i.index(nodes.len())].clone();
        let (nj, j_node) = nodes[j.index(nodes.len())].clone();
        let (ui, _) = solve_hz(&TrackBuilderExt::with_load(&track, &ni), hz);
        let (uj, _) = solve_hz(&TrackBuilderExt::with_load(&track, &nj), hz);
        let scale = ui.iter().chain(&uj).map(|u| u.norm()).fold(0.0, f64::max);
        let diff = (ui[j_node] - uj[i_node]).norm();
        prop_assert!(diff <= 1e-10 * scale, "U_j(i) = {}, U_i(j) = {}", ui[j_node], uj[i_node]);
    }

    /// Passivity: with hysteretic damping ξ > 0 everywhere (and radiation into a
    /// dashpot floor) the chain only absorbs power, so the power the loads put in,
    /// ½ Σ Re(conj(F)·iωU), is positive at every frequency, for loads of any phase.
    #[test]
    fn passivity(track in damped_chain(), loads in prop::collection::vec((any::<prop::sample::Index>(),
                 -2000.0..2000.0f64, 0.0..6.3f64), 1..4)) {
        let nodes = loadable(&track);
        let mut track = track;
        for (ix, amplitude, phase) in loads {
            let (name, _) = &nodes[ix.index(nodes.len())];
            track = TrackBuilderExt::add_load(&track, name, amplitude, phase);
        }
        let plan = Plan::new(&track).unwrap();
        let mut work = plan.work();
        for k in 0..50 {
            let hz = 10.0 * (1.0 + k as f64);
            let omega = TAU * hz;
            let r = plan.solve_at(omega, &mut work).unwrap();
            let power: f64 = plan.loads().iter().zip(r.displacement)
                .map(|(f, u)| (f.conj() * Complex64::new(0.0, omega) * u).re).sum();
            let scale: f64 = plan.loads().iter().zip(r.displacement).map(|(f, u)| f.norm() * omega * u.norm()).sum();
            prop_assert!(power > 1e-12 * scale, "power {power} at {hz} Hz (scale {scale})");
        }
    }
}

/// Test-side helpers to re-load a built track.
struct TrackBuilderExt;

impl TrackBuilderExt {
    /// The track with its loads replaced by 1 N on component `name`.
    fn with_load(track: &Track, name: &str) -> Track {
        let mut t = track.clone();
        t.loads.clear();
        Self::add_load(&t, name, 1.0, 0.0)
    }

    fn add_load(track: &Track, name: &str, amplitude: f64, phase: f64) -> Track {
        let mut t = track.clone();
        let (ci, c) = t.components.iter().enumerate().find(|(_, c)| c.name == name).unwrap();
        let load =
            tvl_parser::ir::Load { component: ci, node: c.node, amplitude, phase, source: tvl_parser::ir::SourceId(7) };
        t.loads.push(load);
        t
    }
}

/// A dashpot floor iωρCA becomes a rigid floor as the rock impedance grows:
/// F_floor and v_t converge to the rigid ones, the difference falling as
/// 1/(ρC) (first order).
#[test]
fn dashpot_tends_to_rigid_as_rock_impedance_grows() {
    let rigid = table1(true);
    let hz: Vec<f64> = (1..=50).map(|i| 10.0 * i as f64).collect();
    let floor = |t: &Track| -> Vec<tvl_solver::Floor> { hz.iter().map(|&f| solve_hz(t, f).1).collect() };
    let mut diffs = vec![];
    for scale in [1.0, 10.0, 100.0, 1000.0, 10_000.0] {
        let (mut d, mut r) = (rigid.clone(), rigid.clone());
        for (t, coupling) in [(&mut d, Coupling::Dashpot), (&mut r, Coupling::Rigid)] {
            let last = t.components.last_mut().unwrap();
            last.kind = ComponentKind::new(Rock { rho: 2700.0 * scale, cp: 5000.0, coupling });
        }
        let (fd, fr) = (floor(&d), floor(&r));
        let diff = fd
            .iter()
            .zip(&fr)
            .map(|(a, b)| {
                rel(a.force, b.force).max(rel(a.velocity, b.velocity)).max(rel(a.acceleration, b.acceleration))
            })
            .fold(0.0, f64::max);
        diffs.push(diff);
    }
    let ratios: Vec<f64> = diffs.windows(2).map(|w| w[0] / w[1]).collect();
    println!("dashpot vs rigid as ρC grows ×10: max rel differences {diffs:?}, ratios {ratios:.3?}");
    assert!(ratios.iter().all(|r| (8.0..12.5).contains(r)), "{ratios:?}");
    assert!(diffs[diffs.len() - 1] < 1e-4);
}

/// An undamped mass_spring exactly at its resonance on a rigid floor: K = [k − mω²]
/// = [0], an exactly singular system, reported with its frequency (through the
/// block sweep and on the scalar path).
#[test]
fn undamped_resonance_on_rigid_floor_is_singular() {
    let (m, f0) = (1000.0, 20.0);
    let omega = TAU * f0;
    let track = TrackBuilder::new("resonant")
        .grid(Grid::Step { start: 16.0, stop: 30.0, step: 1.0 })
        .bands(12, 14)
        .spread(0.0, 1.0, 1.0)
        .add("wagon", mass_spring(m, m * (omega * omega), 0.0))
        .add("floor", rock(2700.0, 5000.0))
        .load("wagon", 1.0)
        .build();
    match solve_track(&track) {
        Err(SolveError::Singular { track: name, frequency_hz, source }) => {
            assert_eq!((name.as_str(), frequency_hz, source), ("resonant", 20.0, track.source));
        }
        other => panic!("expected a singular error, got {other:?}"),
    }
    let plan = Plan::new(&track).unwrap();
    let err = plan.solve_at(omega, &mut plan.work()).unwrap_err();
    assert!(matches!(err, SolveError::Singular { frequency_hz, .. } if (frequency_hz - 20.0).abs() < 1e-12), "{err}");
    assert!(err.to_string().contains("singular at 20"), "{err}");
    assert!(plan.floor_at(omega, &mut plan.work()).is_err());
    // Just off resonance it solves (a huge but finite response).
    assert!(plan.solve_at(omega * (1.0 + 1e-12), &mut plan.work()).is_ok());
}

/// A zero-stiffness construct: a massless mass_spring with k = 0 holds nothing,
/// K = 0 at every frequency, and the first frequency of the grid is reported.
#[test]
fn zero_stiffness_chain_is_singular() {
    let track = TrackBuilder::new("nothing")
        .spread(0.0, 1.0, 1.0)
        .add("ghost", mass_spring(0.0, 0.0, 0.0))
        .add("floor", rock(2700.0, 5000.0))
        .load("ghost", 1.0)
        .build();
    match solve_track(&track) {
        Err(SolveError::Singular { frequency_hz, .. }) => assert_eq!(frequency_hz, 10.0),
        other => panic!("expected a singular error, got {other:?}"),
    }
    // A zero spring under a sprung mass is not singular at ω > 0: the upper part
    // K = [[k* − mω², −k*], [−k*, k*]] has det = −mω²k* ≠ 0. It just transmits
    // nothing to the floor.
    let detached = TrackBuilder::new("detached")
        .spread(0.0, 1.0, 1.0)
        .add("top", mass_spring(100.0, 1e7, 0.1))
        .add("gap", spring(0.0, 0.0))
        .add("floor", rock(2700.0, 5000.0))
        .load("top", 1.0)
        .build();
    let (_, floor) = solve_hz(&detached, 50.0);
    assert_eq!(floor.force, Complex64::new(0.0, 0.0));
}

/// An undamped mat exactly at its internal resonance 2kᵢ = mω² has an infinite
/// stiffness: a singular system that names the mat.
#[test]
fn undamped_mat_at_its_internal_resonance_names_the_mat() {
    // ω = 1024 rad/s, k_static = 2^20 N/m, kᵢ = 2^21, m = 4 kg: 2kᵢ − mω² = 0 exactly.
    let omega = 1024.0;
    let track = TrackBuilder::new("mat")
        .spread(0.0, 1.0, 1.0)
        .add("sleeper", mass_spring(300.0, 5e8, 0.1))
        .add(
            "mat",
            ComponentKind::new(tvl_solver::kinds::mat::Mat {
                thickness: 0.05,
                stiffness: tvl_solver::kinds::spring::Stiffness::Total(1048576.0),
                mass: tvl_solver::kinds::mat::MatMass::Total(4.0),
                damping: 0.0,
            }),
        )
        .add("floor", rock(2700.0, 5000.0))
        .load("sleeper", 1.0)
        .build();
    let plan = Plan::new(&track).unwrap();
    let mat = track.components[1].source;
    match plan.solve_at(omega, &mut plan.work()) {
        Err(SolveError::Singular { source, .. }) => assert_eq!(source, mat),
        other => panic!("expected a singular error naming the mat, got {other:?}"),
    }
}

/// A damped mat of an absurd density: its stiffness leaves the floating-point
/// range. A damped element has no resonance of its own, so that is an
/// overflow naming the mat, not a singular system with advice to add damping.
#[test]
fn a_damped_mat_of_absurd_density_is_an_overflow_naming_it() {
    let track = TrackBuilder::new("heavy")
        .spread(0.0, 1.0, 1.0)
        .add("sleeper", mass_spring(300.0, 5e8, 0.1))
        .add("mat", mat(0.04, 2e7, 1e300, 0.15))
        .add("floor", rock(2700.0, 5000.0))
        .load("sleeper", 1.0)
        .build();
    let mat = track.components[1].source;
    match solve_track(&track) {
        Err(SolveError::Overflow { source, .. }) => assert_eq!(source, mat),
        other => panic!("expected an overflow naming the mat, got {other:?}"),
    }
}

/// A damped layer a billionth of a nanometre thick: every stiffness is finite,
/// but the layer's E·A/h is 1e20 times the others and elimination meets an
/// exact zero by rounding. That is ill-conditioning at the stiffest part, not a
/// resonance.
#[test]
fn a_zero_pivot_from_rounding_is_ill_conditioned_not_singular() {
    let track = TrackBuilder::new("thin")
        .grid(Grid::Step { start: 1.0, stop: 50.0, step: 0.01 })
        .bands(12, 14)
        .spread(0.0, 1.0, 1.0)
        .add("wagon", mass_spring(22500.0, 8e6, 0.1))
        .add("axle", mass_spring(1500.0, 3.95e11, 0.1))
        .add("film", layer(1e-20, 2100.0, 2e8, 0.15))
        .add("ballast", layer(0.3, 2100.0, 1.6e8, 0.15))
        .add("floor", rock(2700.0, 5000.0))
        .load("axle", 1.0)
        .build();
    let film = track.components[2].source;
    match solve_track(&track) {
        Err(SolveError::IllConditioned { source, ratio, .. }) => {
            assert_eq!(source, film);
            assert!(ratio > tvl_solver::plan::ILL_CONDITIONED, "{ratio}");
        }
        other => panic!("expected an ill-conditioned system naming the film, got {other:?}"),
    }
}

/// A load near the largest double: the system is regular, but the response
/// overflows; that is reported as an overflow, not as a singular system with
/// advice to add damping.
#[test]
fn an_overflowing_response_is_not_called_singular() {
    let track = TrackBuilder::new("huge")
        .spread(0.0, 1.0, 1.0)
        .add("wagon", mass_spring(1000.0, 1e7, 0.1))
        .add("floor", rock(2700.0, 5000.0))
        .load("wagon", 1e308)
        .build();
    match solve_track(&track) {
        Err(SolveError::Overflow { track: name, .. }) => assert_eq!(name, "huge"),
        other => panic!("expected an overflow, got {other:?}"),
    }
}
