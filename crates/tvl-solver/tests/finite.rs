//! No NaN and no infinity, anywhere in the output, for any damped model: random
//! chains of every built-in kind, on a grid from 1 Hz to 5 kHz (far past the
//! layers' first modes), rigid and dashpot floors.
mod common;

use common::*;
use proptest::prelude::*;
use tvl_parser::ir::Grid;
use tvl_solver::solve_track;

fn finite(z: &num_complex::Complex64) -> bool {
    z.re.is_finite() && z.im.is_finite()
}

proptest! {
    #![proptest_config(proptest_config(150))]

    #[test]
    fn damped_models_give_finite_numbers(
        parts in prop::collection::vec((0usize..4, 0.001..2.0f64, 1e6..1e10f64, 0.005..0.3f64, 1u32..5), 1..7),
        dashpot in any::<bool>(),
        angle in 0.0..45.0f64,
    ) {
        let mut b = TrackBuilder::new("random").add("top", mass(500.0)).spread(angle, 2.6, 0.3);
        for (i, &(kind, t, k, xi, n)) in parts.iter().enumerate() {
            let c = match kind {
                0 => mass_spring(100.0 + 1e3 * t, k, xi),
                1 => spring(k, xi),
                2 => mat(t.min(0.2), k / 10.0, 300.0, xi),
                _ => layer_n(t, 1800.0, k / 10.0, xi, n),
            };
            b = b.add(&format!("c{i}"), c);
        }
        let mut track = b
            .add("floor", if dashpot { rock_dashpot(2700.0, 5000.0) } else { rock(2700.0, 5000.0) })
            .load("top", 1000.0)
            .build();
        track.grid = Grid::Points { start: 1.0, stop: 5000.0, n: 400, log: true };
        track.bands = tvl_parser::ir::Bands { first: 0, last: 36 };
        let s = solve_track(&track).unwrap();
        prop_assert!(s.nodes.iter().all(|n| n.displacement.iter().all(finite)));
        prop_assert!(s.floor.force.iter().chain(&s.floor.velocity).chain(&s.floor.acceleration).all(finite));
        prop_assert!(s.bands.floor_velocity_db.iter().chain(&s.bands.floor_force_db).all(|x| x.is_finite()));
    }
}
