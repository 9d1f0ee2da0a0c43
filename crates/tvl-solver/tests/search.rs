//! The shared-elimination design search against each design solved alone
//! through the ordinary plan ([`tvl_solver::search::direct`]), on random
//! chains, alternatives and floors: every design's floor force and velocity
//! agree to 1e-11 (relative to the spectrum's largest value).
//!
//! Not bit for bit: the search condenses the chain below the last choice
//! bottom-up, once per alternative, where the ordinary solver eliminates it
//! top-down, and on a stiff element over a soft one (a 10^10 N/m spring on a
//! 5 MN/m³ mat) both carry the rounding of the stamped entries, ε times the
//! stiffness contrast, differently. The largest difference seen so far is
//! printed (`PROPTEST_CASES=3000 cargo test -p tvl-solver --test search --
//! --nocapture`); docs/performance.md quotes it.

mod common;

use std::sync::Mutex;

use common::*;
use proptest::prelude::*;
use tvl_parser::ir::{Component, ComponentKind, Grid, Track};
use tvl_solver::search::{self, Slot, Space};
use tvl_solver::Floor;

/// The largest relative difference of any design so far.
static LARGEST: Mutex<f64> = Mutex::new(0.0);

/// One component of a random chain: a kind and its alternatives.
#[derive(Debug, Clone)]
struct Part {
    kinds: Vec<ComponentKind>,
}

fn spring_part() -> impl Strategy<Value = ComponentKind> {
    (1e7..1e10f64, 0.0..0.3f64).prop_map(|(k, xi)| spring(k, xi.max(0.01)))
}

fn mat_part() -> impl Strategy<Value = ComponentKind> {
    (0.01..0.1f64, 5e6..5e7f64, 0.05..0.2f64).prop_map(|(t, s, xi)| mat(t, s, 500.0, xi))
}

fn layer_part() -> impl Strategy<Value = ComponentKind> {
    (0.1..2.0f64, 1500.0..2200.0f64, 2e7..3e8f64, 0.02..0.2f64, 1u32..4)
        .prop_map(|(t, rho, e, xi, n)| layer_n(t, rho, e, xi, n))
}

fn below_spread() -> impl Strategy<Value = Part> {
    let one = prop_oneof![mat_part(), layer_part(), spring_part()];
    prop::collection::vec(one, 1..4).prop_map(|kinds| Part { kinds })
}

/// The floor under the chain: 0 rigid (the paper's), 1 a dashpot, 2 Wolf's cone.
fn chain() -> impl Strategy<Value = (Vec<Part>, u8, bool, Vec<bool>)> {
    (prop::collection::vec(below_spread(), 1..6), 0u8..3, any::<bool>(), prop::collection::vec(any::<bool>(), 8))
}

fn build(parts: &[Part], floor: u8, cone: bool) -> Track {
    let mut b = TrackBuilder::new("t")
        .add("wagon", mass_spring(20_000.0, 8e6, 0.1))
        .add("axle", mass_spring(1_200.0, 5e8, 0.1))
        .add("sleeper", mass(300.0));
    b = if cone { b.cone_spread(26.6, 2.6, 0.3) } else { b.spread(26.6, 2.6, 0.3) };
    for (i, p) in parts.iter().enumerate() {
        b = b.add(&format!("c{i}"), p.kinds[0].clone());
    }
    let floor = match floor {
        0 => rock(2700.0, 5000.0),
        1 => rock_dashpot(2700.0, 5000.0),
        _ => rock_cone(2700.0, 5000.0, 0.25),
    };
    let mut t = b.add("floor", floor).load("axle", 1000.0).build();
    t.grid = Grid::default();
    t
}

fn component(t: &Track, ci: usize, kind: ComponentKind) -> Component {
    Component { name: t.components[ci].name.clone(), source: t.components[ci].source, node: 0, kind }
}

/// The picks of design `i` (mixed radix, the first slot slowest).
fn picks(counts: &[usize], mut i: usize) -> Vec<usize> {
    let mut p = vec![0; counts.len()];
    for k in (0..counts.len()).rev() {
        p[k] = i % counts[k];
        i /= counts[k];
    }
    p
}

fn max_rel(a: &[Floor], b: &[Floor]) -> f64 {
    let scale = |f: &dyn Fn(&Floor) -> f64| b.iter().map(f).fold(0.0, f64::max);
    let sf = scale(&|x| x.force.norm());
    let sv = scale(&|x| x.velocity.norm());
    a.iter()
        .zip(b)
        .map(|(x, y)| ((x.force - y.force).norm() / sf).max((x.velocity - y.velocity).norm() / sv))
        .fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn shared_equals_design_by_design((parts, floor, cone, chosen) in chain(), alt in prop::collection::vec(below_spread(), 6), sleeper in any::<bool>()) {
        let track = build(&parts, floor, cone);
        let first = 3; // wagon, axle, sleeper, then the parts
        let mut slots = Vec::new();
        for (i, p) in parts.iter().enumerate() {
            if !chosen[i] {
                continue;
            }
            let ci = first + i;
            let mut kinds = vec![p.kinds[0].clone()];
            kinds.extend(alt[i % alt.len()].kinds.iter().cloned());
            slots.push(Slot { component: ci, alternatives: kinds.into_iter().map(|k| component(&track, ci, k)).collect() });
        }
        if sleeper {
            let ci = 2;
            slots.push(Slot { component: ci, alternatives: [300.0, 150.0].iter().map(|&m| component(&track, ci, mass(m))).collect() });
        }
        prop_assume!(!slots.is_empty());
        let counts: Vec<usize> = slots.iter().map(|s| s.alternatives.len()).collect();
        let space = Space::new(track, slots).unwrap();
        let hz: Vec<f64> = (0..40).map(|i| 5.0 + 12.5 * i as f64).collect();
        let seen = Mutex::new(Vec::new());
        // One thread: one worker, whose segment cache then serves many designs.
        let threads = if sleeper { 1 } else { 2 };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let sinks = pool.install(|| search::search(
            &space,
            &hz,
            Vec::new,
            |s: &mut Vec<(Vec<usize>, Vec<Floor>)>, p, f| s.push((p.to_vec(), f.to_vec())),
            &|_| {},
        )).unwrap();
        for s in sinks {
            seen.lock().unwrap().extend(s);
        }
        let seen = seen.into_inner().unwrap();
        let n: usize = counts.iter().product();
        prop_assert_eq!(seen.len(), n);
        let mut all: Vec<Vec<usize>> = seen.iter().map(|s| s.0.clone()).collect();
        all.sort();
        all.dedup();
        prop_assert_eq!(all.len(), n, "every design once");
        for (p, floor) in &seen {
            let alone = search::direct(&space, p, &hz).unwrap();
            let r = max_rel(floor, &alone);
            let mut largest = LARGEST.lock().unwrap();
            if r > *largest {
                *largest = r;
                eprintln!("largest difference so far: {r:.2e}");
            }
            drop(largest);
            prop_assert!(r < 1e-11, "design {:?}: {}", p, r);
        }
        // Design 0 is the track as written.
        let written = search::direct(&space, &picks(&counts, 0), &hz).unwrap();
        let plan = tvl_solver::Plan::new(space.base()).unwrap();
        let mut work = plan.work();
        for (f, w) in hz.iter().zip(&written) {
            let x = plan.floor_at(TAU * f, &mut work).unwrap();
            prop_assert!((x.force - w.force).norm() <= 1e-12 * x.force.norm());
        }
    }
}
