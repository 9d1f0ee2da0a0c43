//! The geolayer (eq. 3) as a continuum: splitting it into slices changes
//! nothing when the area is constant, and chains of lumped masses and springs
//! converge to it at the order their quadrature of the mass has.
mod common;

use common::*;
use num_complex::Complex64;
use tvl_parser::ir::Track;

const RHO: f64 = 2000.0;
const E: f64 = 150e6;
const XI: f64 = 0.05;
const H: f64 = 0.6;
const TOP_MASS: f64 = 400.0;

fn frequencies() -> Vec<f64> {
    (0..50).map(|i| 10.0 + 10.0 * i as f64).collect()
}

/// A mass on one layer on a rigid rock, force on the mass.
fn on_layer(sublayers: u32, angle_deg: f64) -> Track {
    TrackBuilder::new("layer")
        .spread(angle_deg, 1.0, 1.0)
        .add("top", mass(TOP_MASS))
        .add("soil", layer_n(H, RHO, E, XI, sublayers))
        .add("floor", rock(2700.0, 5000.0))
        .load("top", 1.0)
        .build()
}

/// Top displacement and floor force over the test frequencies.
fn response(track: &Track) -> Vec<(Complex64, Complex64)> {
    let plan = tvl_solver::Plan::new(track).unwrap();
    let mut work = plan.work();
    frequencies()
        .iter()
        .map(|f| {
            let r = plan.solve_at(TAU * f, &mut work).unwrap();
            (r.displacement[0], r.floor.force)
        })
        .collect()
}

fn max_rel(a: &[(Complex64, Complex64)], b: &[(Complex64, Complex64)]) -> f64 {
    a.iter().zip(b).map(|((ua, fa), (ub, fb))| rel(*ua, *ub).max(rel(*fa, *fb))).fold(0.0, f64::max)
}

/// With a constant area (angle 0) a rod split into 2000 slices is the same rod:
/// the exact 2-ports compose exactly, so only rounding separates them. (The
/// floor is ~1e-9: a slice's inertia is the difference K11 + K12 ≈ E*A/h·x²/2
/// with x² ~ 1e-7 per slice, which the assembled K keeps to eps/x².)
#[test]
fn two_thousand_sublayers_are_one_layer() {
    let one = response(&on_layer(1, 0.0));
    let many = response(&on_layer(2000, 0.0));
    let err = max_rel(&many, &one);
    println!("1 layer vs 2000 sublayers (angle 0): max rel difference {err:.2e}");
    assert!(err < 3e-9, "{err:e}");
    // The sweep path agrees too.
    let mut track = on_layer(2000, 0.0);
    track.bands = tvl_parser::ir::Bands { first: 10, last: 10 };
    track.grid = tvl_parser::ir::Grid::Step { start: 10.0, stop: 500.0, step: 10.0 };
    let s = tvl_solver::solve_track(&track).unwrap();
    let swept: Vec<_> = (0..50).map(|i| (s.nodes[0].displacement[i], s.floor.force[i])).collect();
    let err = max_rel(&swept, &one);
    println!("2000 sublayers, block sweep vs 1 layer: {err:.2e}");
    assert!(err < 3e-9, "{err:e}");
}

/// With spreading, more slices resolve A(z) better: the midpoint areas converge
/// at second order (differences between n and 2n slices shrink ~4×).
#[test]
fn sublayers_under_spreading_converge_at_second_order() {
    let r: Vec<_> = [4u32, 8, 16, 32].iter().map(|&n| response(&on_layer(n, 26.6))).collect();
    let d: Vec<f64> = r.windows(2).map(|w| max_rel(&w[0], &w[1])).collect();
    let orders: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("spread sublayers: differences {d:?}, orders {orders:.3?}");
    assert!(orders.iter().all(|p| (1.8..2.2).contains(p)), "{orders:?}");
}

/// The layer as n springs k = E*A/(h/n) with lumped masses ρA h/n: half a slice
/// at each end and a whole one inside (trapezoidal lumping) converges to the
/// exact rod at second order in 1/n; putting each slice's whole mass on its top
/// node (`mass_spring` lumps) only at first order.
#[test]
fn lumped_chains_converge_to_the_layer() {
    let exact = response(&on_layer(1, 0.0));
    let lumped = |n: usize, trapezoidal: bool| {
        let slice_mass = RHO * H / n as f64;
        let k = E * n as f64 / H;
        let mut b = TrackBuilder::new("lumped").spread(0.0, 1.0, 1.0).add("top", mass(TOP_MASS));
        for i in 0..n {
            b = if trapezoidal {
                let m = if i == 0 { slice_mass / 2.0 } else { slice_mass };
                b.add(&format!("m{i}"), mass(m)).add(&format!("k{i}"), spring(k, XI))
            } else {
                b.add(&format!("m{i}"), mass_spring(slice_mass, k, XI))
            };
        }
        let track = b.add("floor", rock(2700.0, 5000.0)).load("top", 1.0).build();
        max_rel(&response(&track), &exact)
    };
    for (trapezoidal, order) in [(true, 2.0), (false, 1.0)] {
        let errors: Vec<f64> = [32, 64, 128, 256, 512].iter().map(|&n| lumped(n, trapezoidal)).collect();
        let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("lumps (trapezoidal: {trapezoidal}): errors {errors:?}, orders {orders:.3?}");
        assert!(errors.windows(2).all(|w| w[1] < w[0]), "errors must fall: {errors:?}");
        let last = orders[orders.len() - 1];
        assert!((last - order).abs() < 0.1, "order {last} (expected {order})");
    }
}
