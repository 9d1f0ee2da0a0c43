//! The static limit: as ω → 0 inertia vanishes, so the force the chain puts
//! into the rock equals the sum of the applied loads (docs/model.md: the floor force equals the
//! applied force in the static limit).
mod common;

use common::*;
use proptest::prelude::*;
use tvl_parser::ir::Track;

/// Table 1 without the mat, 1 kN on the axle, at 0.01 Hz: the inertia forces
/// ω²·M·U are 2e-7 of the load, so F_floor = ΣF to 1e-6.
#[test]
fn table1_floor_force_is_the_load_at_0_01_hz() {
    let track = table1(false);
    let (_, floor) = solve_hz(&track, 0.01);
    let err = rel(floor.force, total_load(&track));
    println!("table1 reference: |F_floor/F - 1| = {err:.3e}");
    assert!(err < 1e-6, "rel error {err:e}");
}

/// Table 1 with the 20 MN/m³ mat is soft enough that at 0.01 Hz the wagon and
/// axle (24 t) riding on the track's static stiffness k still add
/// ω²·M/k ≈ 1.7e-6 to F_floor/F: the deviation is that inertia (within the
/// ~10 % the layers' own mass adds), and it vanishes as ω².
#[test]
fn table1_with_mat_deviates_from_static_by_the_riding_inertia() {
    let track = table1(true);
    let omega = TAU * 0.01;
    let (_, floor) = solve_hz(&track, 0.01);
    let deviation = floor.force / total_load(&track) - 1.0;
    // Static stiffness under the axle: two ballast layers and the mat in series,
    // areas at mid-depth of the 26.6° spread under 2.6 m × 0.3 m.
    let spread = track.spread.unwrap();
    let a = |z: f64| spread.area_at(z);
    let e = |e: f64, xi: f64| num_complex::Complex64::new(e, 2.0 * xi * e);
    let flex = 0.3 / (e(200e6, 0.15) * a(0.15)) + 0.3 / (e(160e6, 0.15) * a(0.45)) + 1.0 / (e(20e6, 0.15) * a(0.62));
    let predicted = omega * omega * (22_500.0 + 1_500.0) * flex;
    let mismatch = rel(deviation, predicted);
    println!("table1 with mat: F/ΣF - 1 = {deviation:.3e}, ω²M/k = {predicted:.3e}, mismatch {mismatch:.3}");
    assert!(mismatch < 0.15, "deviation {deviation} vs inertia {predicted}");
    let (_, floor) = solve_hz(&track, 0.001);
    let low = (floor.force / total_load(&track) - 1.0).norm();
    println!("at 0.001 Hz: |F/ΣF - 1| = {low:.3e}");
    assert!(low < 1e-7 && low < deviation.norm() / 90.0);
}

/// A random chain of realistic stiff components (resonances far above
/// 0.01 Hz): mass_spring, spring, mass, mat, layer, with 1–3 loads of any phase.
fn chain() -> impl Strategy<Value = Track> {
    let component = prop_oneof![
        (1.0..3000.0f64, 1e8..1e11f64, 0.0..0.3f64).prop_map(|(m, k, xi)| mass_spring(m, k, xi)),
        (1e8..1e11f64, 0.0..0.3f64).prop_map(|(k, xi)| spring(k, xi)),
        (0.0..500.0f64).prop_map(mass),
        (0.01..0.1f64, 1e8..1e10f64, 0.0..1000.0f64, 0.0..0.3f64).prop_map(|(t, s, rho, xi)| mat(t, s, rho, xi)),
        (0.1..1.0f64, 500.0..2500.0f64, 1e8..1e9f64, 0.0..0.3f64, 1u32..4)
            .prop_map(|(t, rho, e, xi, n)| layer_n(t, rho, e, xi, n)),
    ];
    (
        prop::collection::vec(component, 1..8),
        prop::collection::vec((any::<prop::sample::Index>(), -2000.0..2000.0f64, 0.0..6.3f64), 1..4),
        0.0..40.0f64,
    )
        .prop_map(|(components, loads, angle)| {
            let mut b = TrackBuilder::new("random").spread(angle, 2.6, 0.3);
            let mut names = vec![];
            for (i, c) in components.into_iter().enumerate() {
                let name = format!("c{i}");
                b = b.add(&name, c);
                names.push(name);
            }
            b = b.add("floor", rock(2700.0, 5000.0));
            for (ix, amplitude, phase) in loads {
                b = b.load_phase(&names[ix.index(names.len())], amplitude, phase);
            }
            b.build()
        })
}

proptest! {
    #![proptest_config(proptest_config(300))]

    /// Random stiff chains at 0.01 Hz: the floor force is the sum of the loads
    /// (unless the loads cancel, then it is as small as they are).
    #[test]
    fn random_chains_transmit_the_total_load_statically(track in chain()) {
        let (_, floor) = solve_hz(&track, 0.01);
        let total = total_load(&track);
        let scale = track.loads.iter().map(|l| l.amplitude.abs()).sum::<f64>();
        let err = (floor.force - total).norm() / total.norm().max(1e-3 * scale);
        prop_assert!(err < 1e-6, "rel error {err:e}: F = {}, ΣF = {total}", floor.force);
    }
}
