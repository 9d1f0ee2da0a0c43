//! The pivoted tridiagonal solve (LAPACK ?gtsv style) against a dense LU with
//! partial pivoting (faer) on random chains, including frequencies exactly at
//! undamped resonances of a sub-chain, where the dynamic stiffness has a zero
//! on its diagonal and plain Thomas elimination would divide by it.
mod common;

use common::*;
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64;
use tvl_parser::ir::Track;
use tvl_solver::Coupling;
use tvl_solver::{tridiagonal, Plan};

/// xorshift64*: a small deterministic generator for the random chains.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    /// Log-uniform in [lo, hi].
    fn log(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.next()).exp()
    }
    fn pick(&mut self, n: usize) -> usize {
        ((self.next() * n as f64) as usize).min(n - 1)
    }
}

/// A random chain, and a frequency at which part of it is exactly (or as
/// exactly as rounding allows) at an undamped resonance.
fn random_chain(rng: &mut Rng) -> (Track, f64) {
    let f_res = rng.range(5.0, 400.0);
    let w2 = (TAU * f_res) * (TAU * f_res);
    let damp = |rng: &mut Rng| if rng.next() < 0.3 { 0.0 } else { rng.range(0.01, 0.3) };
    let mut b = TrackBuilder::new("random").spread(rng.range(0.0, 40.0), 2.6, 0.3);
    let mut names = vec![];
    // The top: an undamped mass on its spring exactly at its resonance (its
    // diagonal entry k − mω² is exactly 0), or a random one.
    let m = rng.log(10.0, 30_000.0);
    let top =
        if rng.next() < 0.5 { mass_spring(m, m * w2, 0.0) } else { mass_spring(m, rng.log(1e6, 1e10), damp(rng)) };
    b = b.add("c0", top);
    names.push("c0".to_string());
    // At least one more component: a resonant top alone on a rigid floor is singular.
    for i in 1..2 + rng.pick(11) {
        let name = format!("c{i}");
        let kind = match rng.pick(6) {
            0 => mass_spring(rng.log(1.0, 5000.0), rng.log(1e6, 1e11), damp(rng)),
            1 => spring(rng.log(1e6, 1e11), damp(rng)),
            2 => mass(rng.log(1.0, 2000.0)),
            3 => mat(rng.range(0.01, 0.1), rng.log(5e6, 1e9), rng.range(0.0, 800.0), damp(rng)),
            4 => layer_n(
                rng.range(0.05, 2.0),
                rng.range(300.0, 2500.0),
                rng.log(1e7, 1e9),
                damp(rng),
                1 + rng.pick(3) as u32,
            ),
            _ => {
                // An undamped spring–mass–spring whose middle node is at rest
                // stiffness zero: k1 + k2 − mω² = 0 up to rounding.
                let (k1, k2) = (rng.log(1e6, 1e9), rng.log(1e6, 1e9));
                b = b.add(&format!("{name}_a"), spring(k1, 0.0));
                names.push(format!("{name}_a"));
                mass((k1 + k2) / w2)
            }
        };
        let is_mass = kind.is::<tvl_solver::kinds::mass::Mass>();
        b = b.add(&name, kind);
        if is_mass {
            // A spring below, so that the mass's node is not the rock's.
            b = b.add(&format!("{name}_b"), spring(rng.log(1e6, 1e9), 0.0));
        }
        names.push(name);
    }
    let coupling = if rng.next() < 0.5 { rock(2700.0, 5000.0) } else { rock_dashpot(2700.0, 5000.0) };
    b = b.add("floor", coupling);
    for _ in 0..1 + rng.pick(3) {
        let name = names[rng.pick(names.len())].clone();
        b = b.load_phase(&name, rng.range(-2000.0, 2000.0), rng.range(0.0, 6.3));
    }
    (b.build(), f_res)
}

#[derive(Default)]
struct Stats {
    systems: usize,
    max_residual: f64,
    max_vs_dense: f64,
    max_sweep_vs_scalar: f64,
    max_baseline_vs_scalar: f64,
    thomas_failures: usize,
}

/// Plain Thomas elimination (no pivoting), to show what the pivoting is for.
fn thomas(diag: &[Complex64], off: &[Complex64], b: &[Complex64]) -> Vec<Complex64> {
    let n = diag.len();
    let (mut d, mut x) = (diag.to_vec(), b.to_vec());
    for k in 1..n {
        let m = off[k - 1] / d[k - 1];
        d[k] -= m * off[k - 1];
        x[k] = x[k] - m * x[k - 1];
    }
    x[n - 1] /= d[n - 1];
    for k in (0..n - 1).rev() {
        x[k] = (x[k] - off[k] * x[k + 1]) / d[k];
    }
    x
}

fn check(track: &Track, hz: f64, stats: &mut Stats) {
    let plan = Plan::new(track).unwrap();
    let mut work = plan.work();
    let omega = TAU * hz;
    let a = plan.assemble(omega, &mut work).unwrap();
    let n = a.unknowns;
    if n == 0 {
        return;
    }
    let (diag, off, loads) = (a.diag[..n].to_vec(), a.off.to_vec(), a.loads[..n].to_vec());
    let dense = Mat::<Complex64>::from_fn(n, n, |i, j| {
        if i == j {
            diag[i]
        } else if i + 1 == j {
            off[i]
        } else if j + 1 == i {
            off[j]
        } else {
            Complex64::new(0.0, 0.0)
        }
    });
    let rhs = Mat::<Complex64>::from_fn(n, 1, |i, _| loads[i]);
    let reference = dense.partial_piv_lu().solve(&rhs);
    let mut x = loads.clone();
    let mut lu = tridiagonal::LuWork::new(n);
    tridiagonal::solve(&diag, &off, &mut x, &mut lu).expect("not singular");
    // Relative residual ‖Kx − b‖∞ / (‖K‖∞ ‖x‖∞).
    let norm = |v: &[Complex64]| v.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let k_norm = (0..n)
        .map(|i| {
            diag[i].norm() + if i > 0 { off[i - 1].norm() } else { 0.0 } + if i + 1 < n { off[i].norm() } else { 0.0 }
        })
        .fold(0.0, f64::max);
    let residual: Vec<Complex64> = (0..n)
        .map(|i| {
            let mut r = diag[i] * x[i] - loads[i];
            if i > 0 {
                r += off[i - 1] * x[i - 1];
            }
            if i + 1 < n {
                r += off[i] * x[i + 1];
            }
            r
        })
        .collect();
    let rel_residual = norm(&residual) / (k_norm * norm(&x));
    if !thomas(&diag, &off, &loads).iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        stats.thomas_failures += 1;
    }
    let dense_x: Vec<Complex64> = (0..n).map(|i| reference[(i, 0)]).collect();
    let diff: Vec<Complex64> = x.iter().zip(&dense_x).map(|(a, b)| a - b).collect();
    let vs_dense = norm(&diff) / norm(&dense_x);
    assert!(rel_residual < 1e-10, "residual {rel_residual:e} at {hz} Hz for {track:#?}");
    assert!(vs_dense < 1e-9, "vs dense {vs_dense:e} at {hz} Hz for {track:#?}");
    // The plan's scalar and block paths solve the same system.
    let scalar = plan.solve_at(omega, &mut work).unwrap().displacement.to_vec();
    let d1: Vec<Complex64> = scalar[..n].iter().zip(&x).map(|(a, b)| a - b).collect();
    assert!(norm(&d1) <= 1e-15 * norm(&x), "scalar path differs");
    // The block path: the baseline copy does the scalar path's operations (so
    // agrees to rounding of the phasor alone, here none: one frequency per
    // block is seeded directly), the CPU's best copy may fuse multiply–adds.
    for baseline in [true, false] {
        let mut sweep = plan.sweep_work();
        if baseline {
            sweep.use_baseline();
        }
        let mut swept = vec![];
        plan.sweep(&[hz], &mut sweep, |_, r| swept = r.displacement.to_vec()).unwrap();
        let d2: Vec<Complex64> = swept.iter().zip(&scalar).map(|(a, b)| a - b).collect();
        let rel = norm(&d2) / norm(&scalar);
        if baseline {
            stats.max_baseline_vs_scalar = stats.max_baseline_vs_scalar.max(rel);
        } else {
            stats.max_sweep_vs_scalar = stats.max_sweep_vs_scalar.max(rel);
        }
    }
    stats.systems += 1;
    stats.max_residual = stats.max_residual.max(rel_residual);
    stats.max_vs_dense = stats.max_vs_dense.max(vs_dense);
    if plan.coupling() == Coupling::Rigid {
        assert_eq!(scalar[n], Complex64::new(0.0, 0.0));
    }
}

/// 1500 random chains, each at the frequency where a sub-chain is at an
/// undamped resonance and at two random frequencies.
#[test]
fn pivoted_tridiagonal_matches_dense_lu_on_random_chains() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut stats = Stats::default();
    let mut zero_diagonals = 0;
    for _ in 0..1500 {
        let (track, f_res) = random_chain(&mut rng);
        let plan = Plan::new(&track).unwrap();
        let mut work = plan.work();
        let a = plan.assemble(TAU * f_res, &mut work).unwrap();
        zero_diagonals += a.diag[..a.unknowns].iter().filter(|d| d.norm() == 0.0).count();
        for hz in [f_res, rng.range(1.0, 500.0), rng.log(0.1, 2000.0)] {
            check(&track, hz, &mut stats);
        }
    }
    println!(
        "{} systems ({zero_diagonals} with an exactly zero diagonal entry, {} where plain Thomas gives \
         non-finite values): max relative residual {:.2e}, max difference from dense LU {:.2e}, block sweep vs \
         scalar {:.2e} (baseline copy {:.2e})",
        stats.systems,
        stats.thomas_failures,
        stats.max_residual,
        stats.max_vs_dense,
        stats.max_sweep_vs_scalar,
        stats.max_baseline_vs_scalar
    );
    assert!(stats.thomas_failures > 100, "{}", stats.thomas_failures);
    assert!(stats.systems >= 4000);
    assert!(zero_diagonals > 300, "the test must hit exact resonances: {zero_diagonals}");
    // The baseline copy rounds as the scalar path does; the AVX2 copy fuses
    // multiply–adds, which at these exact resonances is amplified as much as
    // the difference between the pivoted and the dense LU, and held to its bound.
    assert!(stats.max_baseline_vs_scalar < 1e-12, "{:e}", stats.max_baseline_vs_scalar);
    assert!(stats.max_sweep_vs_scalar < 1e-9, "{:e}", stats.max_sweep_vs_scalar);
}

/// The block sweep (8 frequencies at a time, assembly fused into the pivoted
/// elimination, lanes that interchange rows next to lanes that do not) against
/// the scalar path frequency by frequency, with and without back substitution,
/// on 500 random chains over a uniform grid through an exact resonance. The
/// two differ by rounding only: the block forms e^{−iωa} from a table, sums
/// areas in another order and (in its AVX2 copy) fuses multiply–adds, which
/// the systems' condition (up to ~10^5 at the exact resonances) amplifies; the
/// bound is the one the dense LU is held to.
#[test]
fn block_sweeps_match_the_scalar_path_on_random_chains() {
    let norm = |v: &[Complex64]| v.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let (mut full, mut floor) = (Vec::new(), Vec::new());
    let (mut blocks, mut fallbacks) = (0, 0);
    for _ in 0..500 {
        let (track, f_res) = random_chain(&mut rng);
        let plan = Plan::new(&track).unwrap();
        let step = rng.range(0.01, 2.0);
        let offset = rng.pick(24) as f64;
        let grid: Vec<f64> = (0..24).map(|i| f_res + (i as f64 - offset) * step).filter(|&f| f > 0.0).collect();
        let mut work = plan.work();
        let mut sweep = plan.sweep_work();
        plan.sweep(&grid, &mut sweep, |i, r| {
            let scalar = plan.solve_at(TAU * grid[i], &mut work).unwrap();
            let diff: Vec<Complex64> = r.displacement.iter().zip(scalar.displacement).map(|(a, b)| a - b).collect();
            full.push(norm(&diff) / norm(scalar.displacement));
            let f = scalar.floor.force;
            floor.push((r.floor.force - f).norm() / f.norm());
        })
        .unwrap();
        plan.sweep_floor(&grid, &mut sweep, |i, r| {
            let f = plan.floor_at(TAU * grid[i], &mut work).unwrap().force;
            floor.push((r.force - f).norm() / f.norm());
        })
        .unwrap();
        blocks += 2 * grid.len().div_ceil(tvl_solver::LANES);
        fallbacks += sweep.fallback_blocks();
    }
    // Most blocks must have run on the block path (the rest, at exact
    // resonances, on the scalar one), or the comparison would be empty.
    println!("{fallbacks} of {blocks} blocks fell back to the scalar path");
    assert!(fallbacks * 4 < blocks, "{fallbacks} of {blocks}");
    let quantile = |v: &mut Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q) as usize]
    };
    let points = full.len();
    let (f50, f99, fmax) = (quantile(&mut full, 0.5), quantile(&mut full, 0.99), quantile(&mut full, 1.0));
    let (g50, gmax) = (quantile(&mut floor, 0.5), quantile(&mut floor, 1.0));
    println!(
        "{points} points, block vs scalar: displacements median {f50:.1e}, 99 % {f99:.1e}, max {fmax:.1e}; \
         floor force median {g50:.1e}, max {gmax:.1e}"
    );
    assert!(points > 10_000, "{points}");
    assert!(f50 < 1e-14 && g50 < 1e-14, "{f50:e} {g50:e}");
    assert!(f99 < 1e-12, "{f99:e}");
    assert!(fmax < 1e-9 && gmax < 1e-9, "{fmax:e} {gmax:e}");
}

/// Down 400 m of damped soil the load reaching the floor falls from 10^−7 of
/// the applied one at 10 Hz to far below 10^−300 at 500 Hz. The block sweep
/// sets a carried load under 10^−280 of the applied one to zero (so it never
/// computes with subnormal numbers); above 10^−270 it must equal the scalar
/// path, and below give a floor force as negligible and finite.
#[test]
fn a_load_that_dies_out_down_a_long_chain_is_negligible_not_slow() {
    let mut text = String::from("track deep {\n  mass m mass=300kg\n  spread angle=0deg area=1m2\n");
    for i in 0..400 {
        text.push_str(&format!("  layer l{i} thickness=1m rho=1900kg/m3 E=100MPa damp=15%\n"));
    }
    text.push_str("  rock floor rho=2700kg/m3 cp=5000m/s\n  load m 1kN\n}\n");
    let checked = tvl_parser::check(&text, &tvl_parser::Registry::builtin(), tvl_parser::Plugins::Unsupported);
    assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
    let plan = Plan::new(&checked.model.unwrap().tracks[0]).unwrap();
    let grid: Vec<f64> = (0..491).map(|i| 10.0 + i as f64).collect();
    let (mut work, mut sweep) = (plan.work(), plan.sweep_work());
    let (mut compared, mut negligible) = (0, 0);
    plan.sweep_floor(&grid, &mut sweep, |i, floor| {
        let exact = plan.floor_at(TAU * grid[i], &mut work).unwrap().force;
        assert!(floor.force.re.is_finite() && floor.force.im.is_finite());
        if exact.norm() > 1e-270 * 1e3 {
            let rel = (floor.force - exact).norm() / exact.norm();
            assert!(rel < 1e-9, "{} Hz: {rel:e}", grid[i]);
            compared += 1;
        } else {
            assert!(floor.force.norm() < 1e-270 * 1e3, "{} Hz: {}", grid[i], floor.force);
            negligible += 1;
        }
    })
    .unwrap();
    assert!(compared > 50 && negligible > 50, "{compared} compared, {negligible} negligible");
}
