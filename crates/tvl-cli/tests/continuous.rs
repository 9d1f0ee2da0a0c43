//! Continuous choices (`choose P FROM..TO tol=…`) in `tvl optimize`: the
//! answer of a case solved in closed form, combined with discrete choices
//! against an exhaustive fine-grid search, a non-monotone level, no
//! compliant value, ties, and the checker's diagnostics.

use std::path::PathBuf;
use std::process::Command;

use num_complex::Complex64;
use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-continuous-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// (exit code, stdout as JSON or Null, stdout, stderr).
fn run(args: &[&str], text: &str, name: &str) -> (i32, Value, String, String) {
    let path = tmp(name);
    std::fs::write(&path, text).unwrap();
    let out = tvl().args(args).arg(&path).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let j = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    (out.status.code().unwrap_or(-1), j, stdout, err)
}

/// A value as written (`1.2345m`) in SI metres.
fn metres(s: &str) -> f64 {
    s.strip_suffix('m').unwrap().parse().unwrap()
}

// The closed-form case: a mass m under a force F on one layer (thickness h,
// area A, density ρ, modulus E(1 + 2iξ)) on a rigid rock of impedance
// ρ_r c_p A; one grid point (63 Hz), whose cell covers the one band (63 Hz):
// the band value is that point's.
const M: f64 = 10000.0;
const F: f64 = 1000.0;
const A: f64 = 1.0;
const RHO: f64 = 2000.0;
const E: f64 = 5e8;
const XI: f64 = 0.05;
const ROCK: f64 = 2700.0 * 5000.0;
const HZ: f64 = 63.0;
const TRANSFER_DB: f64 = -40.0;

/// IEC 61672-1:2013 (E.6): the A-weighting at f, normalised at 1 kHz, its
/// poles from the standard's design frequencies (E.1–E.5).
fn a_weighting(f: f64) -> f64 {
    let (fr, fl, fh, d, fa) = (1000.0f64, 10f64.powf(1.5), 10f64.powf(3.9), 0.5f64.sqrt(), 10f64.powf(2.45));
    let c = fl * fl * fh * fh;
    let b = (fr * fr + fl * fl * fh * fh / (fr * fr) - d * (fl * fl + fh * fh)) / (1.0 - d);
    let f1 = ((-b - (b * b - 4.0 * c).sqrt()) / 2.0).sqrt();
    let f4 = ((-b + (b * b - 4.0 * c).sqrt()) / 2.0).sqrt();
    let f2 = (3.0 - 5f64.sqrt()) / 2.0 * fa;
    let f3 = (3.0 + 5f64.sqrt()) / 2.0 * fa;
    let r = |f: f64| {
        let q = f * f;
        20.0 * ((f4 * f4 * q * q) / ((q + f1 * f1) * ((q + f2 * f2) * (q + f3 * f3)).sqrt() * (q + f4 * f4))).log10()
    };
    r(f) - r(1000.0)
}

/// The room level in dB(A) of the closed-form case at thickness h: the rod's
/// dynamic stiffness S·x·[[cot x, −csc x], …] (S = E*A/h, x = κh, κ = ω/C*,
/// C* = √(E*/ρ)), the top node solved with the bottom held (rigid coupling),
/// the force into the rock over its impedance.
fn closed_form(h: f64) -> f64 {
    let w = std::f64::consts::TAU * HZ;
    let e = Complex64::new(E, 2.0 * XI * E);
    let c = (e / RHO).sqrt();
    let x = w / c * h;
    let s = e * A / h;
    let k11 = s * x * x.cos() / x.sin();
    let k12 = -s * x / x.sin();
    let u0 = F / (k11 - M * w * w);
    let v = (k12 * u0).norm() / (ROCK * A);
    let centre = 10f64.powf(18.0 / 10.0); // the 63 Hz band's exact centre
    20.0 * (v / 1e-9).log10() + TRANSFER_DB + a_weighting(centre)
}

fn closed_file(limit: f64, choose: &str, thickness: &str) -> String {
    format!(
        "tvl 1
frequency 40Hz..86Hz step=23Hz
bands third-octave 63Hz..63Hz
transfer room method=empirical 63Hz={TRANSFER_DB}dB
limit {limit}dBA transfer=room
track t {{
  mass top mass={M}kg
  spread angle=0deg length=1m width=1m
  layer fill thickness={thickness} rho={RHO}kg/m3 E={E}Pa damp={}%
  rock floor rho=2700kg/m3 cp=5000m/s
  load top {F}N
  cost fill per_m3=25 width=1m
  {choose}
}}
",
        XI * 100.0
    )
}

/// The solver's A-weighting poles (crates/tvl-solver/src/levels.rs) differ
/// from the ones the standard's design frequencies give (above) by up to
/// 1e-8 relative, 1e-7 dB at 63 Hz: the closed form is compared to this.
const A_WEIGHTING_SLACK_DB: f64 = 1e-6;

/// The closed form is what `tvl solve` computes for a written thickness.
#[test]
fn the_closed_form_is_the_solver_s_level() {
    for h in [0.5, 1.1, 2.0] {
        let (code, j, _, err) =
            run(&["solve", "--format", "json"], &closed_file(60.0, "", &format!("{h}m")), "solve.tvl");
        assert_eq!(code, 0, "{err}");
        let level = j["limit"]["tracks"][0]["total_dba"].as_f64().unwrap();
        let exact = closed_form(h);
        assert!((level - exact).abs() < A_WEIGHTING_SLACK_DB, "h = {h}: tvl {level}, closed form {exact}");
    }
}

/// The thickness at which the closed-form level meets `limit` (it falls with h
/// over the range: checked on a fine grid), to 1e-12 m by bisection.
fn crossing(limit: f64, lo: f64, hi: f64) -> f64 {
    let grid: Vec<f64> = (0..=1000).map(|i| closed_form(lo + (hi - lo) * i as f64 / 1000.0)).collect();
    assert!(grid.windows(2).all(|w| w[1] < w[0]), "the closed-form level falls with the thickness");
    let (mut a, mut b) = (lo, hi);
    while b - a > 1e-12 {
        let m = 0.5 * (a + b);
        if closed_form(m) <= limit {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

#[test]
fn bisection_finds_the_closed_form_crossing_within_the_tolerance() {
    let (lo, hi) = (0.5, 2.0);
    // A limit met at a thickness inside the range, written with 3 decimals.
    let limit = ((closed_form(0.9) * 1000.0).round()) / 1000.0;
    // The crossing, bounded for the A-weighting's slack.
    let (first, last) =
        (crossing(limit + A_WEIGHTING_SLACK_DB, lo, hi), crossing(limit - A_WEIGHTING_SLACK_DB, lo, hi));
    assert!(last - first < 1e-6, "the slack moves the crossing by {} m", last - first);
    for (tol, tol_m) in [("1mm", 1e-3), ("0.01mm", 1e-5)] {
        let text = closed_file(limit, &format!("choose fill.thickness 0.5m..2m tol={tol}"), "1m");
        let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "closed.tvl");
        assert_eq!(code, 0, "{err}");
        let best = &j["cheapest"];
        let value = metres(best["choices"][0][1].as_str().unwrap());
        // The compliant end of a bracket at most `tol` wide around the crossing
        // (values are written with one decimal more than the tolerance needs).
        assert!(value >= first, "tol {tol}: {value} below the crossing {first}");
        assert!(value <= last + tol_m * 1.05, "tol {tol}: {value} more than the tolerance above {last}");
        let level = best["total_dba"].as_f64().unwrap();
        assert!((level - closed_form(value)).abs() < A_WEIGHTING_SLACK_DB && level <= limit);
        assert!((best["cost_per_m"].as_f64().unwrap() - 25.0 * value).abs() < 1e-9);
        let c = &j["continuous"][0];
        assert_eq!(c["method"], "bisection");
        assert_eq!(c["not_monotone"], 0);
        assert!(c["warning"].is_null());
        let bracket = c["answer"]["brackets"][0].as_array().expect("a bisected answer has a bracket");
        let (fail, ok) = (metres(bracket[0].as_str().unwrap()), metres(bracket[1].as_str().unwrap()));
        assert_eq!(ok, value);
        assert!(fail < last && first <= ok && ok - fail <= tol_m * (1.0 + 1e-9), "{fail}..{ok} around {first}");
        assert!(closed_form(fail) > limit);
    }
}

/// The example chain with the fill's thickness continuous and the mat and the
/// ballast discrete: per discrete design, the continuous answer against the
/// cheapest compliant value of a fine grid (step = the tolerance) searched
/// exhaustively as discrete values.
#[test]
fn combined_with_discrete_choices_matches_a_fine_grid() {
    let example = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/optimize.tvl")).unwrap();
    let j = against_fine_grid(&example, "values");
    assert_eq!(j["continuous"][0]["designs"], 6);
    // The Pareto front and the sensitivity read the evaluated values.
    assert!(j["pareto"].as_array().unwrap().len() > 1);
    let fill = &j["sensitivity"][0];
    assert_eq!(fill["choice"], "fill.thickness");
    assert!(fill["values"].as_array().unwrap().len() >= 5);
    // The tidy CSV carries the value of each design in the choice's column.
    let (code, _, csv, err) =
        run(&["optimize", "--format", "csv"], &example.replace(DISCRETE_FILL, CONTINUOUS_FILL), "cont.tvl");
    assert_eq!(code, 0, "{err}");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "fill.thickness").expect("a column per choice");
    let value = j["cheapest"]["choices"][0][1].as_str().unwrap();
    assert!(csv.lines().any(|l| l.split(',').nth(col) == Some(value)), "{value} in the CSV");
}

/// The same with the ballast a whole-component alternative (another layer,
/// its own price) instead of a list of thicknesses.
#[test]
fn combined_with_whole_alternatives_matches_a_fine_grid() {
    let example = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/optimize.tvl")).unwrap();
    let text = example.replace(
        "choose ballast.thickness 0.45m 0.6m",
        "choose ballast as layer thickness=0.45m rho=2100kg/m3 E=300MPa damp=15% cost per_m3=60 width=4.5m",
    );
    assert!(text.contains("E=300MPa"));
    let j = against_fine_grid(&text, "alternatives");
    assert_eq!(j["continuous"][0]["designs"], 6);
}

const DISCRETE_FILL: &str = "choose fill.thickness 0.8m 1.2m 1.6m";
const CONTINUOUS_FILL: &str = "choose fill.thickness 0.4m..2m tol=5mm";

/// `base` (with the discrete fill of examples/optimize.tvl) searched with the
/// fill as a 5 mm range and as every value of a 5 mm grid; each discrete
/// design's answer within the tolerance of the grid's. The range's JSON.
fn against_fine_grid(base: &str, tag: &str) -> Value {
    assert!(base.contains(DISCRETE_FILL));
    let (lo, hi, step) = (0.4f64, 2.0f64, 0.005f64);
    let continuous = base.replace(DISCRETE_FILL, CONTINUOUS_FILL);
    let n = ((hi - lo) / step).round() as usize;
    let grid: Vec<String> =
        (0..=n).map(|i| format!("{}m", ((lo + step * i as f64) * 1000.0).round() / 1000.0)).collect();
    let fine = base.replace(DISCRETE_FILL, &format!("choose fill.thickness {}", grid.join(" ")));
    let (code, j, _, err) = run(&["optimize", "--format", "json", "--top", "100"], &continuous, &format!("{tag}.tvl"));
    assert_eq!(code, 0, "{err}");
    let (code, all, _, err) = run(&["optimize", "--format", "json", "--all"], &fine, &format!("{tag}-fine.tvl"));
    assert_eq!(code, 0, "{err}");
    let key = |d: &Value| format!("{} {}", d["choices"][1][1], d["choices"][2][1]);
    // The fine grid's answer per discrete design: its cheapest compliant value.
    let mut best: std::collections::BTreeMap<String, f64> = Default::default();
    for d in all["all"].as_array().unwrap() {
        if d["pass"].as_bool().unwrap() {
            let x = metres(d["choices"][0][1].as_str().unwrap());
            let e = best.entry(key(d)).or_insert(x);
            *e = e.min(x);
        }
    }
    let shortlist = j["shortlist"].as_array().unwrap();
    assert_eq!(shortlist.len(), best.len(), "one answer per discrete design with a compliant value");
    for d in shortlist {
        let x = metres(d["choices"][0][1].as_str().unwrap());
        let g = best[&key(d)];
        // The crossing lies in (g − step, g]; the answer within tol above it.
        assert!(x > g - step - 1e-9 && x <= g + 5e-3 + 1e-9, "{}: continuous {x}, grid {g}", key(d));
        assert!(d["pass"].as_bool().unwrap());
    }
    // The cheapest is the grid's to within the cost of the tolerance (each
    // design's value is within it of the grid's: 25 EUR/m3 × 4.5 m × 5 mm).
    let cheapest = j["cheapest"]["cost_per_m"].as_f64().unwrap();
    let grid_cheapest = all["cheapest"]["cost_per_m"].as_f64().unwrap();
    assert!((cheapest - grid_cheapest).abs() <= 25.0 * 4.5 * 0.005 + 1e-9, "{cheapest} against {grid_cheapest}");
    assert_eq!(j["continuous"][0]["not_monotone"], 0);
    j
}

/// A thick, soft layer whose level oscillates with the thickness (its
/// standing waves): the search says the answer is not guaranteed, and still
/// answers with an evaluated compliant value.
#[test]
fn a_non_monotone_level_is_said_and_still_answered() {
    let text = closed_file(60.0, "choose fill.thickness 0.5m..6m tol=1mm", "1m").replace("E=500000000Pa", "E=20MPa");
    assert!(text.contains("E=20MPa"));
    let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "wavy.tvl");
    assert_eq!(code, 0, "{err}");
    let c = &j["continuous"][0];
    assert_eq!(c["not_monotone"], 1, "{c}");
    assert!(c["warning"].as_str().unwrap().contains("not monotone"));
    assert!(err.contains("warning") && err.contains("not monotone"), "{err}");
    assert!(j["cheapest"]["pass"].as_bool().unwrap());
}

#[test]
fn no_compliant_value_in_the_range() {
    let text = closed_file(0.0, "choose fill.thickness 0.5m..2m tol=1mm", "1m");
    let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "none.tvl");
    assert_eq!(code, 0, "{err}");
    assert!(j["cheapest"].is_null());
    assert_eq!(j["compliant"], 0);
    assert_eq!(j["continuous"][0]["none_compliant"], 1);
    assert!(j["continuous"][0]["answer"].is_null());
    let (code, _, out, err) = run(&["optimize", "--require-limit"], &text, "none.tvl");
    assert_eq!(code, 1, "{err}");
    assert!(out.contains("no value in the range meets the limit"), "{out}");
    assert!(err.contains("no design meets the limit"), "{err}");
}

/// A range whose cost does not change (the layer priced per metre, whatever
/// its thickness): every value costs the same, so the quietest value wins,
/// the thickest end, and nothing is bisected.
#[test]
fn a_tie_in_cost_takes_the_quietest_value_without_bisecting() {
    let text = closed_file(60.0, "choose fill.thickness 0.5m..2m tol=1mm", "1m")
        .replace("cost fill per_m3=25 width=1m", "cost fill per_m=30");
    let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "tie.tvl");
    assert_eq!(code, 0, "{err}");
    assert_eq!(j["cheapest"]["choices"][0][1], "2m");
    assert_eq!(j["cheapest"]["cost_per_m"], 30.0);
    let c = &j["continuous"][0];
    assert_eq!(c["evaluations"], 9, "the samples only");
    assert!(c["answer"]["brackets"][0].is_null());
}

/// Two ranges: the grid-and-bisection method, said to be a local optimum.
#[test]
fn two_ranges_are_searched_and_said_to_be_local() {
    let text =
        closed_file(60.0, "choose fill.thickness 0.5m..2m tol=1mm\n  choose top.mass 5000kg..10000kg tol=10kg", "1m");
    let limit = ((closed_form(0.9) * 1000.0).round()) / 1000.0;
    let text = text.replace("limit 60dBA", &format!("limit {limit}dBA"));
    let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "two.tvl");
    assert_eq!(code, 0, "{err}");
    let c = &j["continuous"][0];
    assert_eq!(c["method"], "grid-and-bisection");
    assert!(c["warning"].as_str().unwrap().contains("local optimum"));
    let best = &j["cheapest"];
    assert!(best["pass"].as_bool().unwrap());
    // The mass is free: the heaviest isolates best and the cheapest fill
    // is then at most the crossing with the mass as written.
    let fill = metres(best["choices"][0][1].as_str().unwrap());
    assert!(fill <= crossing(limit, 0.5, 2.0) + 1e-3 * 1.05, "{best}");
}

#[test]
fn check_reports_every_mistake_of_a_range() {
    let cases = [
        ("2m..0.5m", "runs downwards"),
        ("0.5m..0.5m", "holds one value"),
        ("0.5m..2m tol=2m", "must be above zero and below the range's width"),
        ("0.5m..2m tol=0m", "must be above zero"),
        ("0.5m..2m tol=1kg", "expected a length"),
        ("0.5m..2m tol=1mm tol=2mm", "`tol` is given twice"),
        ("0m..2m", "`thickness` must be"),
        ("0.5kg..2m", "expected a length"),
        ("0.5m..2m per_m3=25", "needs `width` together with `per_m3`"),
    ];
    for (range, message) in cases {
        let text = closed_file(60.0, &format!("choose fill.thickness {range}"), "1m");
        let (code, _, _, err) = run(&["check"], &text, "bad.tvl");
        assert_eq!(code, 1, "{range}: {err}");
        assert!(err.contains(message), "{range}: expected {message:?} in\n{err}");
        assert!(err.contains("help"), "{range}: every mistake has a help\n{err}");
    }
    // The range form and a discrete choice of the same parameter.
    let text = closed_file(60.0, "choose fill.thickness 0.5m..2m\n  choose fill.thickness 1m 2m", "1m");
    let (code, _, _, err) = run(&["check"], &text, "twice.tvl");
    assert_eq!(code, 1);
    assert!(err.contains("is chosen twice"), "{err}");
    // `tvl solve` uses the track as written.
    let text = closed_file(60.0, "choose fill.thickness 0.5m..2m tol=1mm", "1.1m");
    let (code, j, _, err) = run(&["solve", "--format", "json"], &text, "written.tvl");
    assert_eq!(code, 0, "{err}");
    assert!((j["limit"]["tracks"][0]["total_dba"].as_f64().unwrap() - closed_form(1.1)).abs() < A_WEIGHTING_SLACK_DB);
}

/// The work estimate counts the bisection: 80 × 40 discrete designs with the
/// fill's thickness a range to 0.01 mm make, per design, 9 samples and
/// ⌈log2(0.2 m / 0.01 mm)⌉ + 1 + 2 = 18 bisection trials — 86 400 trials of a
/// fill of 2000 slices, refused at once with that count.
#[test]
fn the_refusal_counts_the_bisection_steps() {
    let example = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/optimize.tvl")).unwrap();
    let beds: Vec<String> = (0..80).map(|i| format!("{}MN/m3", 10 + i)).collect();
    let ballast: Vec<String> = (0..40).map(|i| format!("{:.2}m", 0.3 + 0.01 * i as f64)).collect();
    let text = example
        .replace("rho=1900kg/m3 E=100MPa damp=15%", "rho=1900kg/m3 E=100MPa damp=15% sublayers=2000")
        .replace("choose fill.thickness 0.8m 1.2m 1.6m", "choose fill.thickness 0.4m..2m tol=0.01mm")
        .replace("choose mat.s 10MN/m3 24MN/m3 40MN/m3", &format!("choose mat.s {}", beds.join(" ")))
        .replace("choose ballast.thickness 0.45m 0.6m", &format!("choose ballast.thickness {}", ballast.join(" ")));
    assert!(text.contains("sublayers=2000") && text.contains("89MN/m3") && text.contains("tol=0.01mm"));
    let (code, _, _, err) = run(&["optimize"], &text, "refused.tvl");
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("tvl::too_large") && err.contains("86400 designs"), "{err}");
    assert!(err.contains("more than the limit of 1 h"), "{err}");
}

/// A range beside `require` statements: the requirements take part in every
/// trial's compliance, and each reported design carries their values (a
/// design of the evaluated values checked as its own text).
#[test]
fn requirements_hold_for_the_continuous_answer() {
    let example = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/optimize.tvl")).unwrap();
    assert!(example.contains("require deflection(sleeper)"), "the example has its requirements");
    let text = example.replace(DISCRETE_FILL, CONTINUOUS_FILL);
    let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "cont-require.tvl");
    assert_eq!(code, 0, "{err}");
    let cheapest = &j["cheapest"];
    let reqs = cheapest["requirements"].as_array().expect("the cheapest design's requirements");
    assert!(!reqs.is_empty());
    assert!(reqs.iter().all(|r| r["pass"] == true), "{reqs:?}");
    for d in j["shortlist"].as_array().unwrap() {
        assert!(d["requirements"].as_array().unwrap().iter().all(|r| r["pass"] == true), "{d}");
    }
}

/// A range against two receivers (one with a safety margin): the bisection
/// meets both, and the answer names the receiver that binds.
#[test]
fn a_range_meets_every_receiver() {
    let example =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/continuous.tvl")).unwrap();
    let one = "limit 32dBA transfer=building";
    assert!(example.contains(one));
    let text =
        example.replace(one, "limit bedroom 32dBA transfer=building margin=1dB\nlimit office 30dBA transfer=building");
    let (code, j, _, err) = run(&["optimize", "--format", "json"], &text, "cont-receivers.tvl");
    assert_eq!(code, 0, "{err}");
    let c = &j["cheapest"];
    let receivers = c["receivers"].as_array().unwrap();
    assert_eq!(receivers.len(), 2);
    assert!(receivers.iter().all(|r| r["pass"] == true), "{receivers:?}");
    // The office's 30 dB(A) is below the bedroom's 32 − 1: it binds.
    assert_eq!(c["receiver"], "office");
    assert!(c["exceedance_db"].as_f64().unwrap() <= 0.0);
    assert!(receivers[1]["total_dba"].as_f64().unwrap() <= 30.0);
    // The bracket's other end fails: the answer is at the office's crossing.
    let b = &j["continuous"][0]["answer"]["brackets"][0];
    let (fails, meets) = (metres(b[0].as_str().unwrap()), metres(b[1].as_str().unwrap()));
    assert!(meets - fails > 0.0 && meets - fails <= 1e-3 + 1e-9, "{b}");
}
