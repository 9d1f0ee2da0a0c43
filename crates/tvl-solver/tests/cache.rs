//! The layer-stiffness cache of a family of models ([`StampCache`]): a
//! variant solved through a cache that an earlier model of the family filled
//! equals the variant solved fresh, bit for bit — on random chains and
//! grids (uniform, several chunks, geometric), rigid, dashpot and cone
//! floors, one and two threads — and a sweep in which a block falls back to
//! the scalar path reads nothing that the fresh sweep would compute otherwise.

mod common;

use common::*;
use proptest::prelude::*;
use tvl_parser::ir::{ComponentKind, Grid, Model, Track};
use tvl_solver::kinds::rock::{Coupling, Rock};
use tvl_solver::{solve_model_bands, solve_model_bands_in, Floor, Plan, SolveOptions, StampCache};

fn part() -> impl Strategy<Value = ComponentKind> {
    prop_oneof![
        (0.01..0.1f64, 5e6..5e7f64, 0.05..0.2f64).prop_map(|(t, s, xi)| mat(t, s, 500.0, xi)),
        (0.1..2.0f64, 1500.0..2200.0f64, 2e7..3e8f64, 0.02..0.2f64, 1u32..4)
            .prop_map(|(t, rho, e, xi, n)| layer_n(t, rho, e, xi, n)),
        (1e7..1e10f64, 0.01..0.3f64).prop_map(|(k, xi)| spring(k, xi)),
    ]
}

fn grid() -> impl Strategy<Value = Grid> {
    prop_oneof![
        Just(Grid::default()),
        // Past one chunk of the streaming path (2048 points).
        (2049usize..4200).prop_map(|n| Grid::Points { start: 10.0, stop: 500.0, n, log: false }),
        // Not uniform: phasors per lane.
        (40usize..600).prop_map(|n| Grid::Points { start: 10.0, stop: 500.0, n, log: true }),
    ]
}

fn build(parts: &[ComponentKind], floor: u8, cone: bool, grid: &Grid) -> Track {
    let mut b = TrackBuilder::new("t")
        .add("wagon", mass_spring(20_000.0, 8e6, 0.1))
        .add("axle", mass_spring(1_200.0, 5e8, 0.1))
        .add("sleeper", mass(300.0));
    b = if cone { b.cone_spread(26.6, 2.6, 0.3) } else { b.spread(26.6, 2.6, 0.3) };
    for (i, p) in parts.iter().enumerate() {
        b = b.add(&format!("c{i}"), p.clone());
    }
    let floor = match floor {
        0 => rock(2700.0, 5000.0),
        1 => rock_dashpot(2700.0, 5000.0),
        _ => ComponentKind::new(Rock { rho: 2700.0, cp: 5000.0, coupling: Coupling::Cone { nu: 0.25 } }),
    };
    b.add("floor", floor).load("axle", 1000.0).grid(*grid).build()
}

fn model(track: Track) -> Model {
    Model {
        tracks: vec![track],
        comparisons: vec![],
        sweeps: vec![],
        transfers: vec![],
        limits: vec![],
        excitations: vec![],
        costs: vec![],
        choices: vec![],
        requirements: vec![],
    }
}

proptest! {
    #![proptest_config(proptest_config(48))]
    #[test]
    fn a_variant_through_the_cache_equals_it_solved_fresh(
        parts in prop::collection::vec(part(), 1..7),
        changed in any::<prop::sample::Index>(),
        new in part(),
        others in prop::collection::vec((any::<prop::sample::Index>(), part()), 3),
        floor in 0u8..3,
        cone in any::<bool>(),
        grid in grid(),
        threads in 1usize..3,
    ) {
        let options = SolveOptions::threads(threads);
        let cache = StampCache::new();
        let base = model(build(&parts, floor, cone, &grid));
        let fresh_base = solve_model_bands(&base, options);
        // The first solve of a grid notes it, the second records.
        prop_assert_eq!(&solve_model_bands_in(&base, options, Some(&cache)), &fresh_base);
        prop_assert!(cache.is_empty(), "a family solved once holds nothing");
        prop_assert_eq!(&solve_model_bands_in(&base, options, Some(&cache)), &fresh_base);
        let layers = parts.iter().filter(|p| p.get::<tvl_solver::kinds::layer::Layer>().is_some()).count();
        if fresh_base.is_ok() && layers > 0 {
            prop_assert!(!cache.is_empty(), "the base's layers are kept");
        }
        // A variant: one component replaced, the others as they were.
        let mut variant_parts = parts.clone();
        variant_parts[changed.index(parts.len())] = new;
        let variant = model(build(&variant_parts, floor, cone, &grid));
        let fresh = solve_model_bands(&variant, options);
        let (reads, filled) = (cache.reads(), !cache.is_empty());
        let cached = solve_model_bands_in(&variant, options, Some(&cache));
        prop_assert_eq!(&cached, &fresh);
        let kept = variant_parts.iter().zip(&parts).any(|(a, b)| a == b && a.get::<tvl_solver::kinds::layer::Layer>().is_some());
        if filled && kept {
            prop_assert!(cache.reads() > reads, "an unchanged layer is read");
        }
        // And the base again, read from the cache now.
        prop_assert_eq!(&solve_model_bands_in(&base, options, Some(&cache)), &fresh_base);
        // Variants that differ from the recorded ones at other rows.
        for (i, kind) in &others {
            let mut p = parts.clone();
            p[i.index(parts.len())] = kind.clone();
            let v = model(build(&p, floor, cone, &grid));
            prop_assert_eq!(&solve_model_bands_in(&v, options, Some(&cache)), &solve_model_bands(&v, options));
        }
        prop_assert!(cache.bytes() <= StampCache::MAX_BYTES);
    }
}

fn table2() -> Track {
    build(
        &[layer(0.6, 1800.0, 150e6, 0.15), layer_n(0.8, 500.0, 20e6, 0.15, 2), mat(0.085, 24e6, 500.0, 0.15)],
        0,
        false,
        &Grid::default(),
    )
}

fn floors(plan: &Plan, hz: &[f64], fail: usize, cache: Option<&StampCache>) -> (Vec<Floor>, usize) {
    let mut work = plan.sweep_work();
    work.fail_at_block(fail);
    let zero = tvl_solver::Complex64::new(0.0, 0.0);
    let mut out = vec![Floor { force: zero, velocity: zero, acceleration: zero }; hz.len()];
    match cache {
        Some(c) => plan.sweep_floor_in(hz, &mut work, c, |i, f| out[i] = f),
        None => plan.sweep_floor(hz, &mut work, |i, f| out[i] = f),
    }
    .unwrap();
    (out, work.fallback_blocks())
}

/// After a block falls back, the blocks up to the next reseed compute their
/// phasors from a new seed: the cache must not hand them the values of a
/// clean sweep, and a sweep that fell back must keep nothing.
#[test]
fn a_fallback_reads_and_keeps_nothing_it_should_not() {
    let track = table2();
    let plan = Plan::new(&track).unwrap();
    let hz: Vec<f64> = track.grid.frequencies();
    for fail in [0, 5, 17, 40] {
        let (fresh, fallbacks) = floors(&plan, &hz, fail, None);
        assert_eq!(fallbacks, 1);
        let (clean, _) = floors(&plan, &hz, usize::MAX, None);
        assert_ne!(fresh, clean, "the fallback changes the phasor chain after it (block {fail})");
        // A sweep that falls back keeps nothing.
        let cache = StampCache::new();
        assert_eq!(floors(&plan, &hz, fail, Some(&cache)).0, fresh);
        assert!(cache.is_empty(), "a sweep that fell back keeps nothing");
        // A clean sweep keeps its layers; a sweep read from them that falls
        // back equals the same sweep fresh.
        assert_eq!(floors(&plan, &hz, usize::MAX, Some(&cache)).0, clean);
        assert_eq!(cache.len(), 2, "the two layers' rods");
        let reads = cache.reads();
        assert_eq!(floors(&plan, &hz, fail, Some(&cache)).0, fresh, "block {fail}");
        assert!(cache.reads() >= reads + 2);
        assert_eq!(floors(&plan, &hz, usize::MAX, Some(&cache)).0, clean);
    }
}

/// The cache is bounded: filled past its limit by layers that never repeat,
/// it is emptied and goes on.
#[test]
fn the_cache_stays_within_its_memory() {
    let cache = StampCache::new();
    let grid = Grid::Points { start: 10.0, stop: 500.0, n: StampCache::MAX_POINTS, log: false };
    let mut peak = 0;
    for i in 0..40 {
        let e = 1e8 * (1.0 + i as f64 * 0.01);
        let m = model(build(&[layer_n(0.6, 1800.0, e, 0.15, 1), layer(0.4, 1900.0, e * 1.1, 0.1)], 0, false, &grid));
        let r = solve_model_bands_in(&m, SolveOptions::threads(1), Some(&cache)).unwrap();
        assert_eq!(r, solve_model_bands(&m, SolveOptions::threads(1)).unwrap());
        peak = peak.max(cache.bytes());
        assert!(cache.bytes() <= StampCache::MAX_BYTES);
    }
    assert!(peak > StampCache::MAX_BYTES / 2, "the limit was reached: {peak}");
    // A grid above the limit is solved without the cache.
    let big = Grid::Points { start: 10.0, stop: 500.0, n: StampCache::MAX_POINTS + 1, log: false };
    cache.clear();
    let m = model(build(&[layer(0.6, 1800.0, 1e8, 0.15)], 0, false, &big));
    solve_model_bands_in(&m, SolveOptions::threads(1), Some(&cache)).unwrap();
    assert!(cache.is_empty());
}
