//! What a solve produces (docs/model.md): depths, areas, footprint,
//! floor quantities, band levels, insertion losses, and the errors of tracks
//! that cannot be solved.
mod common;

use common::*;
use num_complex::Complex64;
use tvl_parser::ir::{Bands, Comparison, ComponentKind, Grid, Model, SourceId, Track};
use tvl_solver::bands::BandLayout;
use tvl_solver::kinds::rock::{Coupling, Rock};
use tvl_solver::{solve_model, solve_track, solve_track_with, Plan, SolveError, SolveOptions};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-300)
}

/// Depth starts at 0 where the spread stands and grows with layer and mat
/// thicknesses; nodes above the spread have none; sublayer nodes sit at equal
/// steps; the footprint is A at the rock node's depth.
#[test]
fn depths_areas_and_footprint() {
    let track = TrackBuilder::new("t")
        .add("wagon", mass_spring(22_500.0, 8e6, 0.1))
        .add("axle", mass_spring(1_500.0, 395e9, 0.1))
        .spread(26.6, 2.6, 0.3)
        .add("sleeper", mass(300.0))
        .add("pad", spring_s(1e9, 0.1))
        .add("ballast", layer_n(0.6, 2100.0, 200e6, 0.15, 3))
        .add("mat", mat(0.04, 20e6, 10.0, 0.15))
        .add("floor", rock(2700.0, 5000.0))
        .load("axle", 1000.0)
        .build();
    assert_eq!(track.nodes, ["wagon", "axle", "sleeper", "ballast", "ballast_1", "ballast_2", "mat", "floor"]);
    let plan = Plan::new(&track).unwrap();
    let g = plan.geometry();
    let expected = [None, None, Some(0.0), Some(0.0), Some(0.2), Some(0.4), Some(0.6), Some(0.64)];
    for (j, (d, e)) in g.node_depth.iter().zip(expected).enumerate() {
        match (d, e) {
            (None, None) => assert!(g.node_area[j].is_none()),
            (Some(d), Some(e)) => {
                assert!((d - e).abs() < 1e-15, "node {j}: {d} vs {e}");
                let t = 26.6f64.to_radians().tan();
                let a = (2.6 + 2.0 * e * t) * (0.3 + 2.0 * e * t);
                assert!(close(g.node_area[j].unwrap(), a, 1e-14));
            }
            _ => panic!("node {j}: {d:?} vs {e:?}"),
        }
    }
    assert!(close(plan.footprint(), track.spread.unwrap().area_at(0.64), 1e-15));
    // The s-spring takes the area at its depth (0), the slices and the mat at
    // their mid-depths.
    let sp = track.spread.unwrap();
    use tvl_solver::Element;
    let els = plan.elements();
    match &els[2].element {
        Element::Spring { k } => assert!(close(k.re, 1e9 * sp.area_at(0.0), 1e-15)),
        e => panic!("{e:?}"),
    }
    for (i, z) in [0.1, 0.3, 0.5].iter().enumerate() {
        match &els[3 + i].element {
            Element::Layer { area, .. } => assert!(close(*area, sp.area_at(*z), 1e-14), "slice {i}"),
            e => panic!("{e:?}"),
        }
    }
    match &els[6].element {
        Element::Mat { ki, mass } => {
            assert!(close(ki.re, 2.0 * 20e6 * sp.area_at(0.62), 1e-14));
            assert!(close(*mass, 10.0 * 0.04 * sp.area_at(0.62), 1e-14));
        }
        e => panic!("{e:?}"),
    }
    // And the solution carries them.
    let s = solve_track(&track).unwrap();
    assert_eq!(s.nodes.iter().map(|n| n.depth_m).collect::<Vec<_>>(), g.node_depth);
    assert_eq!(s.footprint_area_m2, plan.footprint());
}

/// The floor relations: rigid v_t = F/(ρ_t C_t A_t); dashpot v_t = iωU_N and
/// F = ρCA·v_t; always a_t = iω v_t; U_N = 0 on a rigid floor.
#[test]
fn floor_relations() {
    for coupling in [Coupling::Rigid, Coupling::Dashpot, Coupling::Cone { nu: 0.25 }] {
        let mut track = table1(true);
        track.components.last_mut().unwrap().kind = ComponentKind::new(Rock { rho: 2700.0, cp: 5000.0, coupling });
        let plan = Plan::new(&track).unwrap();
        let z = 2700.0 * 5000.0 * plan.footprint();
        assert!(close(plan.rock_impedance(), z, 1e-15));
        for f in [10.0, 20.0, 100.0, 400.0] {
            let omega = TAU * f;
            let (u, floor) = solve_hz(&track, f);
            let iw = Complex64::new(0.0, omega);
            assert!(rel(floor.acceleration, iw * floor.velocity) < 1e-15);
            match coupling {
                Coupling::Rigid => {
                    assert_eq!(*u.last().unwrap(), Complex64::new(0.0, 0.0));
                    assert!(rel(floor.velocity, floor.force / z) < 1e-15);
                }
                Coupling::Dashpot => {
                    assert!(rel(floor.velocity, iw * u.last().unwrap()) < 1e-15);
                    assert!(rel(floor.force, z * floor.velocity) < 1e-15);
                }
                Coupling::Cone { .. } => {
                    let s = plan.cone_floor_model().unwrap().at(omega);
                    assert!(rel(floor.velocity, iw * u.last().unwrap()) < 1e-15);
                    assert!(rel(floor.force, s * u.last().unwrap()) < 1e-15);
                }
            }
        }
    }
}

/// Linearity in the loads: a phase of 90° multiplies every response by i, and
/// a force pair superposes.
#[test]
fn loads_superpose_with_their_phases() {
    let base = table1(false);
    let mut turned = base.clone();
    turned.loads[0].phase = std::f64::consts::FRAC_PI_2;
    let mut pair = base.clone();
    let mut extra = pair.loads[0];
    extra.component = 0;
    extra.node = 0;
    extra.amplitude = -300.0;
    pair.loads.push(extra);
    let mut only_extra = base.clone();
    only_extra.loads = vec![extra];
    for f in [10.0, 55.0, 300.0] {
        let (u, fl) = solve_hz(&base, f);
        let (ut, ft) = solve_hz(&turned, f);
        assert!(rel(ft.force, Complex64::i() * fl.force) < 1e-14);
        assert!(u.iter().zip(&ut).all(|(a, b)| (Complex64::i() * a - b).norm() <= 1e-14 * a.norm()));
        let (_, fp) = solve_hz(&pair, f);
        let (_, fe) = solve_hz(&only_extra, f);
        assert!(rel(fp.force, fl.force + fe.force) < 1e-12);
    }
}

/// A load on the rock node goes straight into the floor (rigid), and a chain
/// that is only a rock under a spread still has a floor.
#[test]
fn loads_on_the_rock_node() {
    let mut track = table1(false);
    let rock_index = track.components.len() - 1;
    let rock_node = track.nodes.len() - 1;
    let mut l = track.loads[0];
    l.component = rock_index;
    l.node = rock_node;
    l.amplitude = 250.0;
    track.loads.push(l);
    let (_, floor) = solve_hz(&track, 0.01);
    assert!(rel(floor.force, Complex64::new(1250.0, 0.0)) < 1e-6);

    for coupling in [Coupling::Rigid, Coupling::Dashpot] {
        let mut b = TrackBuilder::new("bare").spread(0.0, 2.0, 1.0);
        b = b.add("floor", ComponentKind::new(Rock { rho: 2700.0, cp: 5000.0, coupling })).load("floor", 100.0);
        let t = b.build();
        let (u, floor) = solve_hz(&t, 50.0);
        assert!(rel(floor.force, Complex64::new(100.0, 0.0)) < 1e-15, "{coupling:?}");
        assert!(rel(floor.velocity, Complex64::new(100.0 / (2700.0 * 5000.0 * 2.0), 0.0)) < 1e-15);
        if coupling == Coupling::Dashpot {
            assert!(u[0].norm() > 0.0);
        }
    }
}

/// The block sweep (the fast path: lanes, phasor tables) gives what the scalar
/// reference path gives, on uniform and log grids, for every node; and results
/// do not depend on the thread count.
#[test]
fn sweep_matches_scalar_and_threads_do_not_matter() {
    for grid in [
        Grid::Points { start: 10.0, stop: 500.0, n: 20_001, log: false },
        Grid::Points { start: 1.0, stop: 2000.0, n: 3001, log: true },
        Grid::Step { start: 10.0, stop: 500.0, step: 0.37 },
    ] {
        for mut track in [table2_alt3(), table1(true), {
            let mut t = table1(false);
            t.components.last_mut().unwrap().kind =
                ComponentKind::new(Rock { rho: 2700.0, cp: 5000.0, coupling: Coupling::Dashpot });
            t
        }] {
            track.grid = grid;
            track.bands = Bands { first: 11, last: 26 };
            let one = solve_track_with(&track, SolveOptions::threads(1)).unwrap();
            let two = solve_track_with(&track, SolveOptions::threads(2)).unwrap();
            assert!(one == two, "thread count changed the results");
            // Floor only: the same floor, bands and IL inputs, no displacements.
            let floor_only = tvl_solver::solve_track_floor(&track, SolveOptions::threads(2)).unwrap();
            assert!(floor_only.floor == one.floor && floor_only.bands == one.bands);
            assert!(floor_only.nodes.iter().all(|n| n.displacement.is_empty()));
            assert_eq!(floor_only.nodes.len(), one.nodes.len());
            let plan = Plan::new(&track).unwrap();
            let mut work = plan.work();
            let mut worst = 0.0f64;
            for (i, f) in one.frequency_hz.iter().enumerate() {
                let r = plan.solve_at(TAU * f, &mut work).unwrap();
                let scale = r.displacement.iter().map(|u| u.norm()).fold(0.0, f64::max);
                for (node, u) in one.nodes.iter().zip(r.displacement) {
                    worst = worst.max((node.displacement[i] - u).norm() / scale);
                }
                worst = worst.max(rel(one.floor.force[i], r.floor.force));
            }
            println!("{} on {grid:?}: sweep vs scalar max rel {worst:.2e}", track.name);
            // Identical bits when the phasors are computed per lane (log grid);
            // on uniform grids the tabulated phasors differ by ~1e-15, which the
            // chain's conditioning (a 395 GN/m axle on a 20 MN/m³ mat) amplifies.
            assert!(worst < 1e-10, "{worst:e}");
            // The floor-only sweep agrees with the full one.
            let mut sw = plan.sweep_work();
            let hz = track.grid.frequencies();
            plan.sweep_floor(&hz, &mut sw, |i, fl| {
                assert!(rel(fl.force, one.floor.force[i]) < 1e-10);
            })
            .unwrap();
        }
    }
}

/// Band values are the root of the band's mean energy, each point weighted by
/// its cell's share of the band; the points of a band are lo ≤ f < hi; levels
/// are dB re 1 N and re 1e-9 m/s.
#[test]
fn band_levels_are_rms_over_the_band() {
    let mut track = table1(true);
    track.grid = Grid::Step { start: 10.0, stop: 500.0, step: 0.5 };
    let s = solve_track(&track).unwrap();
    let b = &s.bands;
    assert_eq!(
        b.layout.nominal_hz,
        [20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0]
    );
    for (k, n) in (13..=25).enumerate() {
        let (lo, hi) = Bands::edges(n);
        // Each point weighs its 0.5 Hz cell's share of the band.
        let share = |f: f64| ((f + 0.25).min(hi) - (f - 0.25).max(lo)).max(0.0) / (hi - lo);
        let rms = |x: &[Complex64]| {
            (0..s.frequency_hz.len()).map(|i| share(s.frequency_hz[i]) * x[i].norm_sqr()).sum::<f64>().sqrt()
        };
        assert!(close(b.floor_velocity_db[k], 20.0 * (rms(&s.floor.velocity) / 1e-9).log10(), 1e-12));
        assert!(close(b.floor_force_db[k], 20.0 * rms(&s.floor.force).log10(), 1e-12));
        assert!(close(b.floor_acceleration_rms[k], rms(&s.floor.acceleration), 1e-12));
    }
    // The edges: lo is inside, hi is not.
    let (lo, hi) = Bands::edges(20);
    let layout = BandLayout::new(&Bands { first: 20, last: 20 }, &[lo * 0.999, lo, 100.0, hi, hi * 1.001]).unwrap();
    assert_eq!(layout.points.len(), 1);
    assert_eq!(layout.points[0], 1..3);
    assert_eq!(BandLayout::new(&Bands { first: 20, last: 21 }, &[lo, 100.0]), Err(21));
}

/// Insertion loss (the paper's eq. 8): IL_F = 20 lg|F_R/F_T| and IL_a = 20 lg|a_R/a_T|
/// per frequency; on a rigid floor IL_a − IL_F = 20 lg(A_T/A_R), the footprint
/// difference. Band IL is evaluated on the band RMS values. And Table 1 has the
/// shape the paper's Fig. 5(b) shows: the mat resonance near 20 Hz (IL < 0), tens of dB by 100 Hz.
#[test]
fn insertion_loss_of_table1() {
    let model = Model {
        tracks: vec![table1(false), table1(true)],
        comparisons: vec![Comparison { track: 1, reference: 0, source: SourceId(42) }],
        sweeps: Vec::new(),
        transfers: Vec::new(),
        limits: Vec::new(),
        excitations: Vec::new(),
        costs: Vec::new(),
        choices: Vec::new(),
        requirements: Vec::new(),
    };
    let s = solve_model(&model).unwrap();
    let (r, t, c) = (&s.tracks[0], &s.tracks[1], &s.comparisons[0]);
    assert_eq!((c.track, c.reference, c.source), (1, 0, SourceId(42)));
    let footprint_db = 20.0 * (t.footprint_area_m2 / r.footprint_area_m2).log10();
    for i in 0..r.frequency_hz.len() {
        let il_f = 20.0 * (r.floor.force[i].norm() / t.floor.force[i].norm()).log10();
        let il_a = 20.0 * (r.floor.acceleration[i].norm() / t.floor.acceleration[i].norm()).log10();
        assert!((c.il_force_db[i] - il_f).abs() < 1e-12 && (c.il_acceleration_db[i] - il_a).abs() < 1e-12);
        assert!((c.il_acceleration_db[i] - c.il_force_db[i] - footprint_db).abs() < 1e-9);
    }
    for k in 0..c.bands.layout.number.len() {
        let il = 20.0 * (r.bands.floor_force_rms[k] / t.bands.floor_force_rms[k]).log10();
        assert!((c.bands.il_force_db[k] - il).abs() < 1e-12);
        let il = 20.0 * (r.bands.floor_acceleration_rms[k] / t.bands.floor_acceleration_rms[k]).log10();
        assert!((c.bands.il_acceleration_db[k] - il).abs() < 1e-12);
    }
    let at = |f: f64| c.il_force_db[r.frequency_hz.iter().position(|&x| x == f).unwrap()];
    let (i_min, min) =
        c.il_force_db.iter().enumerate().fold((0, f64::MAX), |m, (i, &v)| if v < m.1 { (i, v) } else { m });
    println!(
        "table1 IL_F: min {min:.2} dB at {} Hz; at 100 Hz {:.1} dB; at 315 Hz {:.1} dB",
        r.frequency_hz[i_min],
        at(100.0),
        at(315.0)
    );
    assert!(min < 0.0 && (12.0..=30.0).contains(&r.frequency_hz[i_min]), "mat resonance");
    assert!(at(100.0) > 10.0 && at(315.0) > at(100.0), "IL must rise steeply above the resonance");
    // The wagon mode near 3 Hz: the wagon's response peaks there.
    let plan = Plan::new(&table1(true)).unwrap();
    let mut work = plan.work();
    let peak = (100..=600)
        .map(|i| i as f64 / 100.0)
        .max_by(|a, b| {
            let ua = plan.solve_at(TAU * a, &mut work).unwrap().displacement[0].norm();
            let ub = plan.solve_at(TAU * b, &mut work).unwrap().displacement[0].norm();
            ua.total_cmp(&ub)
        })
        .unwrap();
    println!("wagon mode at {peak} Hz");
    assert!((2.7..=3.3).contains(&peak), "{peak}");
}

/// Tracks that cannot be solved are errors, never panics.
#[test]
fn unsolvable_tracks_are_errors() {
    // No spread: the floor velocity has no footprint.
    let t = TrackBuilder::new("bare")
        .add("axle", mass_spring(1500.0, 4e8, 0.1))
        .add("floor", rock(2700.0, 5000.0))
        .load("axle", 1.0)
        .build();
    assert!(matches!(solve_track(&t), Err(SolveError::NoFootprint { .. })));
    // A layer above the spread (the parser forbids it; the solver still copes).
    let mut t = TrackBuilder::new("late")
        .add("ballast", layer(0.3, 2100.0, 200e6, 0.15))
        .spread(0.0, 1.0, 1.0)
        .add("floor", rock(2700.0, 5000.0))
        .build();
    let ballast = t.components[0].source;
    assert_eq!(Plan::new(&t).unwrap_err(), SolveError::NeedsSpread { track: "late".into(), component: ballast });
    // A band without grid points.
    t = table1(false);
    t.grid = Grid::Step { start: 10.0, stop: 500.0, step: 10.0 };
    match solve_track(&t) {
        Err(SolveError::EmptyBand { band, nominal_hz, .. }) => assert_eq!((band, nominal_hz), (14, 25.0)),
        other => panic!("{other:?}"),
    }
    // Compared tracks on different grids.
    let mut other = table1(true);
    other.grid = Grid::Step { start: 10.0, stop: 500.0, step: 0.5 };
    let model = Model {
        tracks: vec![table1(false), other],
        comparisons: vec![Comparison { track: 1, reference: 0, source: SourceId(5) }],
        sweeps: Vec::new(),
        transfers: Vec::new(),
        limits: Vec::new(),
        excitations: Vec::new(),
        costs: Vec::new(),
        choices: Vec::new(),
        requirements: Vec::new(),
    };
    assert!(matches!(solve_model(&model), Err(SolveError::GridMismatch { source: SourceId(5), .. })));
    // Broken IR: a component on the wrong node, loads past the end.
    let mut broken: Track = table1(false);
    broken.components[2].node = 5;
    assert!(matches!(Plan::new(&broken), Err(SolveError::InvalidModel { .. })));
    let mut broken: Track = table1(false);
    broken.loads[0].node = 99;
    assert!(matches!(Plan::new(&broken), Err(SolveError::InvalidModel { .. })));
    let mut broken: Track = table1(false);
    broken.nodes.pop();
    assert!(matches!(Plan::new(&broken), Err(SolveError::InvalidModel { .. })));
}

/// A plan is shared between threads (one `Work` each), so it must be Send + Sync.
#[test]
fn plans_can_be_shared_between_threads() {
    fn shareable<T: Send + Sync>() {}
    shareable::<Plan>();
    shareable::<tvl_solver::TrackSolution>();
}
