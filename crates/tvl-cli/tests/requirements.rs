//! `require` in `tvl optimize` and `tvl solve`, against an independent
//! exhaustive evaluation: every design written out as its own file (the
//! chosen values in its component statements, no `choose`), solved with
//! `tvl solve --format json`, its requirements read from that output and
//! ranked here. Requirements that bind (they change the cheapest design) and
//! that do not (every design meets them), and a file where none complies.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-requirements-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const HEAD: &str = "tvl 1
frequency 10Hz..500Hz points=120
bands third-octave 20Hz..315Hz
transfer building method=empirical 20Hz=-38.1dB 25Hz=-38.1dB 31.5Hz=-38.2dB 40Hz=-38.2dB 50Hz=-38.3dB \\
  63Hz=-38.4dB 80Hz=-38.5dB 100Hz=-38.6dB 125Hz=-38.8dB 160Hz=-39.0dB 200Hz=-39.3dB 250Hz=-39.6dB 315Hz=-40.1dB
limit 32dBA transfer=building
track t {
  mass_spring wagon mass=22500kg f0=3Hz damp=10%
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
";

/// (component, its statement with `{}` for the value, the values, their thickness in m).
type Choice = (&'static str, &'static str, &'static [&'static str], &'static [f64]);

const CHOICES: [Choice; 3] = [
    ("ballast", "  layer ballast thickness={} rho=2100kg/m3 E=200MPa damp=15%\n", &["0.45m", "0.6m"], &[0.45, 0.6]),
    ("mat", "  mat mat thickness=85mm s={} damp=15%\n", &["10MN/m3", "24MN/m3", "40MN/m3"], &[0.085, 0.085, 0.085]),
    (
        "fill",
        "  layer fill thickness={} rho=1900kg/m3 E=100MPa damp=15%\n",
        &["0.8m", "1.2m", "1.6m"],
        &[0.8, 1.2, 1.6],
    ),
];

const TAIL: &str = "  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  spectrum axle 20Hz=6kN 25Hz=5.6kN 31.5Hz=5.2kN 40Hz=4.8kN 50Hz=4.4kN 63Hz=4kN 80Hz=3.7kN \\
    100Hz=3.4kN 125Hz=3.1kN 160Hz=2.8kN 200Hz=2.5kN 250Hz=2.2kN 315Hz=2kN
  cost ballast per_m3=40 width=4.5m
  cost fill per_m3=25 width=4.5m
  cost mat per_m=150
";

/// Requirements that bind: the soft mat deflects more than 5 mm under the
/// weight of the masses above the sleeper, and the 1.6 m fill makes the
/// track deeper than 2.2 m.
const BINDING: &str = "  require deflection(sleeper) <= 5mm\n  require height(sleeper) <= 2.2m\n";
/// Requirements every design meets.
const LOOSE: &str =
    "  require resonance(axle) in 1Hz..500Hz\n  require stiffness(sleeper, 20Hz..80Hz) >= 1MN/m\n  require stiffness(sleeper) >= 1MN/m\n";

/// The file with `choose` statements and the requirements `req`.
fn file(req: &str) -> String {
    let mut s = HEAD.to_string();
    for (_, line, values, _) in CHOICES {
        s += &line.replace("{}", values[values.len() - 1]);
    }
    s += TAIL;
    s += req;
    for (name, line, values, _) in CHOICES {
        let param = line.split_whitespace().find(|w| w.contains("{}")).unwrap().split('=').next().unwrap();
        s += &format!("  choose {name}.{param} {}\n", values.join(" "));
    }
    s + "}\n"
}

/// One design as its own file.
fn design(req: &str, pick: &[usize]) -> String {
    let mut s = HEAD.to_string();
    for ((_, line, values, _), &k) in CHOICES.iter().zip(pick) {
        s += &line.replace("{}", values[k]);
    }
    s + TAIL + req + "}\n"
}

fn run(args: &[&str], text: &str, name: &str) -> (i32, Value, String) {
    let path = tmp(name);
    std::fs::write(&path, text).unwrap();
    let out = tvl().args(args).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let j = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    (out.status.code().unwrap_or(-1), j, err)
}

/// One design solved alone.
struct Alone {
    pick: Vec<usize>,
    cost: f64,
    level: f64,
    /// Meets the limit and every requirement.
    pass: bool,
    /// The requirements as `tvl solve` gives them.
    requirements: Vec<Value>,
}

fn exhaustive(req: &str, tag: &str) -> Vec<Alone> {
    let mut all = Vec::new();
    for a in 0..2 {
        for b in 0..3 {
            for c in 0..3 {
                let pick = vec![a, b, c];
                let (code, j, err) =
                    run(&["solve", "--format", "json"], &design(req, &pick), &format!("{tag}-one.tvl"));
                assert_eq!(code, 0, "{err}");
                let t = &j["limit"]["tracks"][0];
                let requirements = j["requirements"][0]["requirements"].as_array().cloned().unwrap_or_default();
                let met = requirements.iter().all(|r| r["pass"] == true);
                all.push(Alone {
                    pick,
                    cost: t["cost_per_m"].as_f64().unwrap(),
                    level: t["total_dba"].as_f64().unwrap(),
                    pass: t["pass"] == true && met,
                    requirements,
                });
            }
        }
    }
    all
}

fn pick_of(d: &Value) -> Vec<usize> {
    d["choices"]
        .as_array()
        .unwrap()
        .iter()
        .zip(CHOICES)
        .map(|(c, (_, _, values, _))| values.iter().position(|v| *v == c[1].as_str().unwrap()).unwrap())
        .collect()
}

fn cheapest(all: &[Alone]) -> Option<&Alone> {
    all.iter().filter(|d| d.pass).min_by(|x, y| {
        let cents = |c: f64| (c * 100.0).round();
        cents(x.cost).total_cmp(&cents(y.cost)).then(x.level.total_cmp(&y.level))
    })
}

/// `tvl optimize --all` against the designs solved alone: every design's
/// requirements (value, bounds, verdict), compliance, the cheapest.
fn agrees(req: &str, tag: &str) -> Vec<usize> {
    let (code, j, err) = run(&["optimize", "--format", "json", "--all"], &file(req), &format!("{tag}.tvl"));
    assert_eq!(code, 0, "{err}");
    let all = exhaustive(req, tag);
    assert_eq!(j["designs"], 18);
    for d in j["all"].as_array().unwrap() {
        let p = pick_of(d);
        let e = all.iter().find(|x| x.pick == p).unwrap();
        assert_eq!(d["pass"], e.pass, "{d}");
        let got = d["requirements"].as_array().cloned().unwrap_or_default();
        assert_eq!(got.len(), e.requirements.len(), "{d}");
        for (g, w) in got.iter().zip(&e.requirements) {
            for k in ["requirement", "quantity", "node", "unit", "pass", "lower", "upper"] {
                assert_eq!(g[k], w[k], "{k} of {g} against {w}");
            }
            let (a, b) = (g["value"].as_f64().unwrap(), w["value"].as_f64().unwrap());
            assert!((a - b).abs() <= 1e-9 * b.abs(), "{g} against {w}");
            // The height, in closed form.
            if g["quantity"] == "height" {
                let h: f64 = CHOICES.iter().zip(&p).map(|((_, _, _, t), &k)| t[k]).sum::<f64>() + 0.1;
                assert!((a - h).abs() < 1e-12, "{a} against {h}");
            }
        }
    }
    assert_eq!(j["compliant"], all.iter().filter(|d| d.pass).count());
    match cheapest(&all) {
        Some(want) => {
            assert_eq!(pick_of(&j["cheapest"]), want.pick, "{tag}");
            assert!((j["cheapest"]["total_dba"].as_f64().unwrap() - want.level).abs() < 1e-9);
            pick_of(&j["cheapest"])
        }
        None => {
            assert!(j["cheapest"].is_null(), "{}", j["cheapest"]);
            vec![]
        }
    }
}

#[test]
fn requirements_that_bind_and_that_do_not_match_the_exhaustive_search() {
    let free = agrees("", "free");
    let loose = agrees(LOOSE, "loose");
    let bound = agrees(BINDING, "binding");
    let both = agrees(&format!("{BINDING}{LOOSE}"), "both");
    assert_eq!(loose, free, "requirements every design meets change nothing");
    assert_ne!(bound, free, "the deflection binds: {free:?} → {bound:?}");
    assert_eq!(free[1], 0, "unconstrained, the soft mat wins");
    assert_ne!(bound[1], 0, "the soft mat deflects more than 5 mm");
    assert_ne!(bound[2], 2, "the 1.6 m fill is deeper than 2.2 m");
    assert_eq!(both, bound);
}

#[test]
fn no_compliant_design() {
    let req = "  require height(sleeper) <= 0.5m\n";
    assert!(agrees(req, "none").is_empty());
    let (code, j, err) = run(&["optimize", "--format", "json", "--require-limit"], &file(req), "none.tvl");
    assert_eq!(code, 1, "{err}");
    assert_eq!(j["compliant"], 0);
    let (code, _, err) = run(&["optimize"], &file(req), "none.tvl");
    assert_eq!(code, 0, "{err}");
}

#[test]
fn solve_shows_and_enforces_the_requirements() {
    // The design as written: 0.6 m ballast, 1.6 m fill: 2.385 m deep.
    let text = design(BINDING, &[1, 2, 2]);
    let path = tmp("solve.tvl");
    std::fs::write(&path, &text).unwrap();
    let out = tvl().args(["solve"]).arg(&path).output().unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0));
    assert!(table.contains("requirements of track t: 1 of 2 met"), "{table}");
    assert!(table.contains("height(sleeper) <= 2.2m: 2.385 m FAIL"), "{table}");
    let out = tvl().args(["solve", "--require-limit"]).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("a requirement is not met: t: height(sleeper) <= 2.2m"), "{err}");
    // Met: status 0.
    let ok = design("  require height(sleeper) <= 2.5m\n", &[1, 2, 2]);
    let (code, j, err) = run(&["solve", "--format", "json", "--require-limit"], &ok, "ok.tvl");
    assert_eq!(code, 0, "{err}");
    assert_eq!(j["requirements"][0]["track"], "t");
    assert_eq!(j["requirements"][0]["requirements"][0]["upper"], 2.5);
    // A file with requirements and no limit: --require-limit checks them.
    let nolimit = ok.replace("limit 32dBA transfer=building\n", "");
    let (code, _, err) = run(&["solve", "--require-limit"], &nolimit, "nolimit.tvl");
    assert_eq!(code, 0, "{err}");
    // The CSV: a `requirements` table.
    let out = tvl().args(["solve", "--format", "csv", "--bands"]).arg(&path).output().unwrap();
    let csv = String::from_utf8_lossy(&out.stdout);
    assert!(csv.lines().any(|l| l.starts_with("requirements,t,,sleeper,") && l.contains(",height_pass,0,")), "{csv}");
}

/// examples/optimize.tvl: its requirements change the cheapest design, as
/// its comment says (the soft mat deflects 8.4–10.6 mm, the 24 MN/m3 one
/// 4.8 mm; no design with the 1.6 m fill fits 2.2 m).
#[test]
fn the_example_s_requirements_change_its_cheapest_design() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/optimize.tvl");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\n  require deflection(sleeper) <= 5mm\n"));
    let without: String =
        text.lines().filter(|l| !l.trim_start().starts_with("require ")).map(|l| l.to_string() + "\n").collect();
    let (code, j, err) = run(&["optimize", "--format", "json", "--all"], &text, "example.tvl");
    assert_eq!(code, 0, "{err}");
    let (_, free, _) = run(&["optimize", "--format", "json"], &without, "example-free.tvl");
    let mat = |d: &Value| d["choices"][1][1].as_str().unwrap().to_string();
    assert_eq!(mat(&free["cheapest"]), "10MN/m3");
    assert_eq!(mat(&j["cheapest"]), "24MN/m3");
    let d = j["cheapest"]["requirements"][0]["value"].as_f64().unwrap();
    assert!((d - 4.8e-3).abs() < 0.05e-3, "{d}");
    for d in j["all"].as_array().unwrap() {
        let deflection = d["requirements"][0]["value"].as_f64().unwrap();
        if mat(d) == "10MN/m3" {
            assert!((8.4e-3..=10.6e-3).contains(&deflection), "{deflection}");
        }
        if d["choices"][0][1] == "1.6m" {
            assert_eq!(d["requirements"][1]["pass"], false, "{d}");
            assert_eq!(d["pass"], false);
        }
    }
}
