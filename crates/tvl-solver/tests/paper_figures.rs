//! The figures docs/validation.md states about the paper's cases, computed from
//! the examples as they are, so that the text cannot drift from the code:
//! `cargo test -p tvl-solver --test paper_figures -- --nocapture` prints them.

use std::path::Path;

use tvl_parser::ir::Model;
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{solve_model, ModelSolution};

fn example(name: &str) -> (Model, ModelSolution) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name);
    let c = check(&std::fs::read_to_string(&path).unwrap(), &Registry::builtin(), Plugins::Unsupported);
    let model = c.model.unwrap_or_else(|| panic!("{name}: {:?}", c.diagnostics));
    let sol = solve_model(&model).unwrap();
    (model, sol)
}

/// Local maxima (i, value) of `y` with `lo ≤ f ≤ hi`.
fn peaks(f: &[f64], y: &[f64], lo: f64, hi: f64) -> Vec<(usize, f64)> {
    (1..f.len() - 1)
        .filter(|&i| (lo..=hi).contains(&f[i]) && y[i] > y[i - 1] && y[i] > y[i + 1])
        .map(|i| (i, y[i]))
        .collect()
}

/// Table 1 / Fig. 5(b): the dip of the IL near 150 Hz is the with-mat track's
/// resonance, not a mode of the reference track: the with-mat track's floor
/// force per newton peaks there and the reference's has no peak in 100–250 Hz.
#[test]
fn table1_dip_is_the_with_mat_tracks_resonance() {
    let (_, s) = example("table1.tvl");
    let (r, t, c) = (&s.tracks[0], &s.tracks[1], &s.comparisons[0]);
    let f = &t.frequency_hz;
    let neg_il: Vec<f64> = c.il_force_db.iter().map(|x| -x).collect();
    let dips = peaks(f, &neg_il, 100.0, 250.0);
    let mag = |x: &[tvl_solver::Complex64]| x.iter().map(|z| z.norm()).collect::<Vec<f64>>();
    let t_peaks = peaks(f, &mag(&t.floor.force), 100.0, 250.0);
    let r_peaks = peaks(f, &mag(&r.floor.force), 100.0, 250.0);
    println!(
        "table1: IL_F dip at {:?} Hz; with_mat floor force peaks at {:?} Hz; no_mat at {:?} Hz",
        dips.iter().map(|d| f[d.0]).collect::<Vec<_>>(),
        t_peaks.iter().map(|d| f[d.0]).collect::<Vec<_>>(),
        r_peaks.iter().map(|d| f[d.0]).collect::<Vec<_>>()
    );
    assert_eq!(dips.len(), 1);
    assert_eq!(t_peaks.len(), 1);
    assert!(r_peaks.is_empty());
    let (dip, peak) = (f[dips[0].0], f[t_peaks[0].0]);
    assert!((140.0..=148.0).contains(&peak) && (145.0..=155.0).contains(&dip), "{peak} {dip}");
    assert!((peak - dip).abs() / peak < 0.05, "{dip} vs {peak}");
}

/// Table 2 / Fig. 7: IL_a − IL_F is one constant in narrow band, 20 lg(A_T/A_R)
/// (the three designs are equally deep); in bands it varies a little, because
/// a band RMS of a = iωF/(ρcA) weights the band's points by ω².
#[test]
fn table2_il_a_minus_il_f() {
    for name in ["table2-rail.tvl", "table2-axle.tvl"] {
        let (_, s) = example(name);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut blo, mut bhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for c in &s.comparisons {
            let footprint =
                20.0 * (s.tracks[c.track].footprint_area_m2 / s.tracks[c.reference].footprint_area_m2).log10();
            for (a, f) in c.il_acceleration_db.iter().zip(&c.il_force_db) {
                assert!((a - f - footprint).abs() < 1e-9);
                lo = lo.min(a - f);
                hi = hi.max(a - f);
            }
            for (a, f) in c.bands.il_acceleration_db.iter().zip(&c.bands.il_force_db) {
                blo = blo.min(a - f);
                bhi = bhi.max(a - f);
            }
        }
        println!("{name}: IL_a − IL_F narrow band {lo:.4}–{hi:.4} dB, bands {blo:.2}–{bhi:.2} dB");
        assert!(hi - lo < 1e-9 && (lo - 12.17).abs() < 0.005, "{lo} {hi}");
        assert!((11.7..12.0).contains(&blo) && (12.5..12.8).contains(&bhi), "{blo} {bhi}");
    }
}

/// Table 2, rail load against axle load: the narrow-band IL is the same to
/// rounding; the band values differ, because the two spectra weight a band's
/// points differently.
#[test]
fn table2_rail_against_axle() {
    let (_, rail) = example("table2-rail.tvl");
    let (_, axle) = example("table2-axle.tvl");
    let (mut narrow, mut band) = (0.0f64, 0.0f64);
    for (a, b) in rail.comparisons.iter().zip(&axle.comparisons) {
        for (x, y) in
            a.il_force_db.iter().zip(&b.il_force_db).chain(a.il_acceleration_db.iter().zip(&b.il_acceleration_db))
        {
            narrow = narrow.max((x - y).abs());
        }
        for (x, y) in a
            .bands
            .il_force_db
            .iter()
            .zip(&b.bands.il_force_db)
            .chain(a.bands.il_acceleration_db.iter().zip(&b.bands.il_acceleration_db))
        {
            band = band.max((x - y).abs());
        }
    }
    println!("table2 rail vs axle: narrow band {narrow:.1e} dB, bands up to {band:.2} dB");
    assert!(narrow < 1e-12, "{narrow}");
    assert!((2.8..3.4).contains(&band), "{band}");
}

/// The limits of eq. 7 (v_t = F_floor/(ρ_t C_t A_t), `coupling=rigid`): the
/// floor velocity per newton does not vanish as f → 0 but tends to
/// 1/(ρ_t C_t A_t); and IL_a = IL_F + 20 lg(A_T/A_R) at every frequency. Under
/// `coupling=cone` the floor velocity per newton falls with frequency (a
/// static floor does not move) and IL_a − IL_F shrinks below 20 lg(A_T/A_R).
#[test]
fn limits_of_eq_7() {
    use tvl_solver::Plan;
    let (m, _) = example("table1.tvl");
    let t = &m.tracks[0];
    let plan = Plan::new(t).unwrap();
    let mut work = plan.work();
    let &tvl_solver::kinds::rock::Rock { rho, cp, .. } = tvl_solver::kinds::rock::of(t).unwrap();
    let flat = 1.0 / (rho * cp * plan.footprint());
    let per_newton = |f: f64, work: &mut tvl_solver::Work| {
        plan.floor_at(std::f64::consts::TAU * f, work).unwrap().velocity.norm() / 1000.0
    };
    let low: Vec<f64> = [0.001, 0.01, 0.1].iter().map(|&f| per_newton(f, &mut work) / flat).collect();
    println!("table1 no_mat, rigid: v_t per newton over 1/(ρcA_t) at 0.001, 0.01, 0.1 Hz: {low:?}");
    assert!(low.iter().all(|x| (x - 1.0).abs() < 2e-3));

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table2-rail.tvl");
    let text = std::fs::read_to_string(path).unwrap().replace("cp=5000m/s", "cp=5000m/s coupling=cone nu=0.25");
    let c = check(&text, &Registry::builtin(), Plugins::Unsupported);
    let model = c.model.unwrap_or_else(|| panic!("{:?}", c.diagnostics));
    let s = solve_model(&model).unwrap();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut footprint = 0.0;
    for c in &s.comparisons {
        footprint = 20.0 * (s.tracks[c.track].footprint_area_m2 / s.tracks[c.reference].footprint_area_m2).log10();
        for (i, (a, f)) in c.il_acceleration_db.iter().zip(&c.il_force_db).enumerate() {
            let hz = s.tracks[c.track].frequency_hz[i];
            if (20.0..=315.0).contains(&hz) {
                lo = lo.min(a - f);
                hi = hi.max(a - f);
            }
        }
    }
    println!("table2-rail, coupling=cone: IL_a − IL_F {lo:.2}–{hi:.2} dB over 20–315 Hz (rigid: {footprint:.2} dB)");
    assert!((5.5..6.5).contains(&lo) && (8.7..9.7).contains(&hi) && hi < footprint, "{lo} {hi}");
}
