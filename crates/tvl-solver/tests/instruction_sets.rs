//! The block sweep in every instruction set this CPU has, against the scalar
//! reference path (moved from `sweep.rs` when that file was split: the
//! models are written as text, and the parser links the solver's library).

use num_complex::Complex64;
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{instruction_set, Plan};

/// The instruction sets a block can run in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Isa {
    /// The target's baseline, forced with [`tvl_solver::SweepWork::use_baseline`].
    Baseline,
    /// The best this CPU has (AVX2 with FMA when [`instruction_set`] says so).
    Detected,
}

fn has_avx2() -> bool {
    instruction_set() == "avx2+fma"
}

/// Tracks covering every branch of the block: rigid, dashpot and cone
/// floors, mats, thin layers on the series branch, many slices.
const TRACKS: &str = "
track dashpot {
  mass_spring wagon mass=21300kg f0=3Hz damp=0.1
  mass_spring axle mass=1200kg k=5e8 damp=0.1
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=0.15 sublayers=7
  mat mat thickness=0.085m rho=500kg/m3 s=24MN/m3 damp=0.15
  layer thin thickness=1mm rho=2000kg/m3 E=150MPa damp=0.15
  rock floor rho=2700kg/m3 cp=5000m/s coupling=dashpot
  load axle 1kN
}
track rigid {
  mass sleeper mass=300kg
  spread angle=26.6deg area=0.78m2
  layer a thickness=0.3m rho=1900kg/m3 E=100MPa damp=5%
  spring pad k=80MN/m damp=10%
  layer b thickness=2m rho=1900kg/m3 E=100MPa damp=5%
  rock floor rho=2700kg/m3 cp=5000m/s coupling=rigid
  load sleeper 1kN
}
track cone {
  mass sleeper mass=300kg
  spread angle=26.6deg area=0.78m2
  layer a thickness=0.3m rho=1900kg/m3 E=100MPa damp=5%
  rock floor rho=2700kg/m3 cp=5000m/s nu=0.25 coupling=cone
  load sleeper 1kN
}
";

/// Per frequency: every displacement (with `full`), the floor force and
/// acceleration, as three groups.
fn run(plan: &Plan, hz: &[f64], isa: Isa, full: bool) -> Vec<[Vec<Complex64>; 3]> {
    let mut work = plan.sweep_work();
    if isa == Isa::Baseline {
        work.use_baseline();
    }
    let mut out = Vec::new();
    if full {
        plan.sweep(hz, &mut work, |_, r| {
            out.push([r.displacement.to_vec(), vec![r.floor.force], vec![r.floor.acceleration]])
        })
    } else {
        plan.sweep_floor(hz, &mut work, |_, f| out.push([vec![], vec![f.force], vec![f.acceleration]]))
    }
    .unwrap();
    assert_eq!(work.fallback_blocks(), 0, "every block ran on the block path");
    out
}

/// The scalar path frequency by frequency (`plan.solve_at`, or
/// `plan.floor_at` without `full`), grouped as [`run`] groups the blocks.
fn scalar(plan: &Plan, hz: &[f64], full: bool) -> Vec<[Vec<Complex64>; 3]> {
    let mut work = plan.work();
    hz.iter()
        .map(|&f| {
            let omega = std::f64::consts::TAU * f;
            if full {
                let r = plan.solve_at(omega, &mut work).unwrap();
                [r.displacement.to_vec(), vec![r.floor.force], vec![r.floor.acceleration]]
            } else {
                let r = plan.floor_at(omega, &mut work).unwrap();
                [vec![], vec![r.force], vec![r.acceleration]]
            }
        })
        .collect()
}

/// Per group (displacements, force, acceleration) and frequency: the
/// largest difference of `got` from `reference` relative to the group's
/// largest value in `reference`.
fn relative_differences(got: &[[Vec<Complex64>; 3]], reference: &[[Vec<Complex64>; 3]]) -> Vec<f64> {
    assert_eq!(got.len(), reference.len());
    got.iter()
        .flatten()
        .zip(reference.iter().flatten())
        .filter(|(a, _)| !a.is_empty())
        .map(|(a, b)| {
            assert_eq!(a.len(), b.len());
            let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
            let diff = a.iter().zip(b).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max);
            diff / scale
        })
        .collect()
}

/// Median and largest of `diffs`; every one must be finite.
fn median_and_max(mut diffs: Vec<f64>) -> (f64, f64) {
    assert!(!diffs.is_empty());
    assert!(diffs.iter().all(|d| d.is_finite()), "{diffs:?}");
    diffs.sort_by(f64::total_cmp);
    (diffs[diffs.len() / 2], diffs[diffs.len() - 1])
}

/// Every instruction set this CPU has agrees with the scalar path, and
/// the AVX2 copy with the baseline one: on every track of [`TRACKS`]
/// (dashpot, rigid and cone floors), on a uniform and a logarithmic grid,
/// with and without back substitution.
///
/// The baseline copy rounds as the scalar path does, except that it forms
/// e^{−iωa} from a table and sums in another order; it is held to the
/// scalar path on every host (median below 1e-14, at most 1e-11; measured
/// 6.7e-16 and 5.0e-13), so a host without AVX2 still checks the block
/// path. The AVX2 copy rounds a product and a sum once (fused
/// multiply–add) where the baseline rounds twice, so the two differ by
/// rounding only: median below 1e-14 and at most 1e-10 relative to the
/// group's largest value (measured 3.8e-16 and 8.2e-12) (the largest differences are on the dashpot
/// floor at 1–3 Hz, where the chain nearly floats, K → singular as ω → 0,
/// and rounding is amplified). Each copy on its own is deterministic.
#[test]
fn every_instruction_set_agrees_with_the_scalar_path() {
    let checked = check(TRACKS, &Registry::builtin(), Plugins::Unsupported);
    assert!(!checked.has_errors(), "{:#?}", checked.diagnostics);
    let model = checked.model.unwrap();
    let uniform: Vec<f64> = (0..1000).map(|i| 0.5 + 0.997 * i as f64).collect();
    let log: Vec<f64> = (0..300).map(|i| 10f64.powf(i as f64 / 60.0)).collect();
    let (mut baseline_vs_scalar, mut avx2_vs_baseline) = (Vec::new(), Vec::new());
    for track in &model.tracks {
        let plan = Plan::new(track).unwrap();
        for hz in [&uniform, &log] {
            for full in [false, true] {
                let reference = scalar(&plan, hz, full);
                let baseline = run(&plan, hz, Isa::Baseline, full);
                assert!(baseline == run(&plan, hz, Isa::Baseline, full), "the baseline copy is not deterministic");
                baseline_vs_scalar.extend(relative_differences(&baseline, &reference));
                if has_avx2() {
                    let got = run(&plan, hz, Isa::Detected, full);
                    assert!(got == run(&plan, hz, Isa::Detected, full), "the AVX2 copy is not deterministic");
                    avx2_vs_baseline.extend(relative_differences(&got, &baseline));
                }
            }
        }
    }
    let (median, worst) = median_and_max(baseline_vs_scalar);
    eprintln!("baseline against scalar: relative difference median {median:.1e}, max {worst:.1e}");
    assert!(median < 1e-14, "baseline against scalar: median {median:e}");
    assert!(worst < 1e-11, "baseline against scalar: max {worst:e}");
    if avx2_vs_baseline.is_empty() {
        eprintln!("this CPU runs only the baseline copy; it was compared with the scalar path");
    } else {
        let (median, worst) = median_and_max(avx2_vs_baseline);
        eprintln!("AVX2 against baseline: relative difference median {median:.1e}, max {worst:.1e}");
        assert!(median < 1e-14, "AVX2 against baseline: median {median:e}");
        assert!(worst < 1e-10, "AVX2 against baseline: max {worst:e}");
    }
}
