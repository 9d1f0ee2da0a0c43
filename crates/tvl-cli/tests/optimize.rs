//! `tvl optimize` against an exhaustive search written here independently:
//! every combination of the example's `choose` values is written into the file
//! by hand, solved with `tvl solve --format json`, and the cheapest design that
//! meets the limit picked from those results.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/optimize.tvl")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-optimize-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The example without its `require` statements: these tests are of the
/// search against the limit alone (tests/requirements.rs has the requirements).
fn unconstrained() -> String {
    let text = std::fs::read_to_string(example()).unwrap();
    text.lines().filter(|l| !l.trim_start().starts_with("require ")).map(|l| format!("{l}\n")).collect()
}

/// A tighter limit, so that the optimum is neither the cheapest nor the
/// quietest design.
fn base() -> String {
    unconstrained().replace("limit 32dBA", "limit 20dBA")
}

#[test]
fn optimum_matches_an_independent_exhaustive_search() {
    let text = base();
    let path = tmp("tight.tvl");
    std::fs::write(&path, &text).unwrap();
    let out = tvl().args(["optimize", "--format", "json", "--all"]).arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["designs"], 18);

    // The exhaustive search: write each design, solve it, keep the cheapest
    // that passes.
    let without_choose: String =
        text.lines().filter(|l| !l.trim_start().starts_with("choose")).map(|l| format!("{l}\n")).collect();
    let mut best: Option<(f64, f64, String)> = None;
    let mut count = 0;
    for fill in ["0.8m", "1.2m", "1.6m"] {
        for s in ["10MN/m3", "24MN/m3", "40MN/m3"] {
            for ballast in ["0.45m", "0.6m"] {
                let design = without_choose
                    .replace("layer fill      thickness=1.6m", &format!("layer fill      thickness={fill}"))
                    .replace("thickness=85mm s=24MN/m3", &format!("thickness=85mm s={s}"))
                    .replace("layer ballast   thickness=0.6m", &format!("layer ballast   thickness={ballast}"));
                let p = tmp("design.tvl");
                std::fs::write(&p, &design).unwrap();
                let out = tvl().args(["solve", "--format", "json"]).arg(&p).output().unwrap();
                assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
                let r: Value = serde_json::from_slice(&out.stdout).unwrap();
                let a = &r["limit"]["tracks"][0];
                let (level, cost) = (a["total_dba"].as_f64().unwrap(), a["cost_per_m"].as_f64().unwrap());
                // Ballast and fill per m3 over 4.5 m, the mat per m.
                let t = |x: &str| x.trim_end_matches('m').parse::<f64>().unwrap();
                assert!((cost - (40.0 * 4.5 * t(ballast) + 25.0 * 4.5 * t(fill) + 150.0)).abs() < 1e-6);
                count += 1;
                let key = format!("fill.thickness={fill} mat.s={s} ballast.thickness={ballast}");
                if level <= 20.0 && best.as_ref().is_none_or(|b| (cost, level) < (b.0, b.1)) {
                    best = Some((cost, level, key));
                }
            }
        }
    }
    assert_eq!(count, 18);
    let (cost, level, key) = best.expect("some design passes");
    let c = &j["cheapest"];
    let got: Vec<String> = c["choices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| format!("{}={}", p[0].as_str().unwrap(), p[1].as_str().unwrap()))
        .collect();
    assert_eq!(got.join(" "), key);
    assert!((c["cost_per_m"].as_f64().unwrap() - cost).abs() < 1e-9);
    assert!((c["total_dba"].as_f64().unwrap() - level).abs() < 1e-9, "{c} vs {level}");
    // Neither the cheapest nor the quietest of all designs.
    let all = j["all"].as_array().unwrap();
    let min_cost = all.iter().map(|d| d["cost_per_m"].as_f64().unwrap()).fold(f64::INFINITY, f64::min);
    let min_level = all.iter().map(|d| d["total_dba"].as_f64().unwrap()).fold(f64::INFINITY, f64::min);
    assert!(cost > min_cost && level > min_level, "{cost} {level}");

    // The Pareto front: cost rising, level falling, every design dominated by
    // (or on) it.
    let front = j["pareto"].as_array().unwrap();
    for w in front.windows(2) {
        assert!(w[1]["cost_per_m"].as_f64() > w[0]["cost_per_m"].as_f64());
        assert!(w[1]["total_dba"].as_f64() < w[0]["total_dba"].as_f64());
    }
    for d in all {
        let (dc, dl) = (d["cost_per_m"].as_f64().unwrap(), d["total_dba"].as_f64().unwrap());
        assert!(front
            .iter()
            .any(|f| f["cost_per_m"].as_f64().unwrap() <= dc && f["total_dba"].as_f64().unwrap() <= dl));
    }
}

#[test]
fn table_plot_and_refusal() {
    let svg = tmp("pareto.svg");
    let out = tvl().arg("optimize").arg(example()).arg("--plot").arg(&svg).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.contains("18 designs") && table.contains("cheapest design that meets the limit: mat_on_fill with"));
    assert!(table.contains("Pareto front"));
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("polyline") && svg.contains("limit 32.0 dB(A)"));

    // 22 × 22 × 21 = 10 164 designs: more than the old cap of 10 000, searched.
    let many: Vec<String> = (0..22).map(|i| format!("{}m", 0.5 + 0.05 * i as f64)).collect();
    let moduli: Vec<String> = (0..22).map(|i| format!("{}MN/m3", 10 + i)).collect();
    let ballast: Vec<String> = (0..21).map(|i| format!("{}m", 0.3 + 0.02 * i as f64)).collect();
    let text = base()
        .replace("choose fill.thickness 0.8m 1.2m 1.6m", &format!("choose fill.thickness {}", many.join(" ")))
        .replace("choose mat.s 10MN/m3 24MN/m3 40MN/m3", &format!("choose mat.s {}", moduli.join(" ")))
        .replace("choose ballast.thickness 0.45m 0.6m", &format!("choose ballast.thickness {}", ballast.join(" ")));
    let path = tmp("many.tvl");
    std::fs::write(&path, text).unwrap();
    let out = tvl().args(["optimize", "--top", "3"]).arg(&path).output().unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(table.contains("10164 designs") && table.contains("Shortlist (the 3 cheapest"), "{table}");

    // No limit: a usage error.
    let path = tmp("nolimit.tvl");
    std::fs::write(&path, base().replace("limit 20dBA transfer=building", "")).unwrap();
    let out = tvl().arg("optimize").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A search can be hours of work (here 192 000 designs, each eliminating
/// the 10^4 slices of a fill below every other choice): refused at once,
/// with the estimate, instead of running.
#[test]
fn too_much_work_is_refused_before_it_starts() {
    let thick: Vec<String> = (0..60).map(|i| format!("{:.2}m", 0.8 + 0.01 * i as f64)).collect();
    let beds: Vec<String> = (0..80).map(|i| format!("{}MN/m3", 10 + i)).collect();
    let ballast: Vec<String> = (0..40).map(|i| format!("{:.2}m", 0.3 + 0.01 * i as f64)).collect();
    let text = base()
        .replace("rho=1900kg/m3 E=100MPa damp=15%", "rho=1900kg/m3 E=100MPa damp=15% sublayers=10000")
        .replace("choose fill.thickness 0.8m 1.2m 1.6m", &format!("choose fill.thickness {}", thick.join(" ")))
        .replace("choose mat.s 10MN/m3 24MN/m3 40MN/m3", &format!("choose mat.s {}", beds.join(" ")))
        .replace("choose ballast.thickness 0.45m 0.6m", &format!("choose ballast.thickness {}", ballast.join(" ")));
    assert!(text.contains("sublayers=10000") && text.contains("89MN/m3"), "the example changed");
    let path = tmp("work.tvl");
    std::fs::write(&path, text).unwrap();
    let start = std::time::Instant::now();
    let out = tvl().arg("optimize").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("192000 designs") && err.contains("more than the limit of 1 h"), "{err}");
    assert!(err.contains("tvl::too_large") && err.contains("track `"), "{err}");
    assert!(start.elapsed() < std::time::Duration::from_secs(10), "refused only after {:?}", start.elapsed());
}

// ------------------------------------------------------------ ties in cost

/// Four designs (mat A or B, rockfill or LECA), priced per metre so that two
/// of them cost the same in money, 12.13, through different floating-point
/// sums: 0.1 + 2.03 + 10 is 12.129999999999999 and 0.1 + 0.72 + 11.31 is
/// 12.13. The one whose sum rounds lower is the louder: compared exactly, it
/// would be taken for the cheaper.
const TIE_HEAD: &str = "tvl 1
frequency 10Hz..500Hz step=1Hz
bands third-octave 20Hz..315Hz
transfer building method=empirical 20Hz=-38.1dB 25Hz=-38.1dB 31.5Hz=-38.2dB 40Hz=-38.2dB 50Hz=-38.3dB \\
  63Hz=-38.4dB 80Hz=-38.5dB 100Hz=-38.6dB 125Hz=-38.8dB 160Hz=-39.0dB 200Hz=-39.3dB 250Hz=-39.6dB 315Hz=-40.1dB
limit 27dBA transfer=building
";
const TIE_TOP: &str = "  mass_spring wagon mass=22500kg f0=3Hz damp=10%
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=200MPa damp=15%
";
const TIE_BOTTOM: &str = "  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  spectrum axle 20Hz=6kN 25Hz=5.6kN 31.5Hz=5.2kN 40Hz=4.8kN 50Hz=4.4kN 63Hz=4kN 80Hz=3.7kN \\
    100Hz=3.4kN 125Hz=3.1kN 160Hz=2.8kN 200Hz=2.5kN 250Hz=2.2kN 315Hz=2kN
  cost ballast per_m=0.1
";
/// (statement, price per metre as written) of each alternative.
const TIE_MATS: [(&str, &str); 2] =
    [("mat mat thickness=85mm s=24MN/m3 damp=15%", "10"), ("mat mat thickness=50mm s=10MN/m3 damp=12%", "11.31")];
const TIE_FILLS: [(&str, &str); 2] = [
    ("layer fill thickness=1.2m rho=1900kg/m3 E=100MPa damp=15%", "0.72"),
    ("layer fill thickness=1.2m rho=400kg/m3 E=20MPa damp=10%", "2.03"),
];

/// Every number that follows `key` in a JSON text, parsed exactly.
fn exact_numbers(text: &str, key: &str) -> Vec<f64> {
    text.split(key)
        .skip(1)
        .filter_map(|rest| {
            let end = rest.find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c))).unwrap_or(rest.len());
            rest[..end].parse().ok()
        })
        .collect()
}

/// A price as written, in whole cents, without floating point.
fn cents(price: &str) -> i64 {
    let (whole, frac) = price.split_once('.').unwrap_or((price, ""));
    let frac = format!("{frac:0<2}");
    whole.parse::<i64>().unwrap() * 100 + frac[..2].parse::<i64>().unwrap()
}

#[test]
fn a_cost_tie_made_by_floating_point_sums_goes_to_the_quieter_design() {
    // The exhaustive evaluation: every design its own track, written by hand,
    // solved by `tvl solve`; its cost added up here in cents.
    let mut hand = TIE_HEAD.to_string();
    let mut cost_cents = Vec::new();
    for m in TIE_MATS {
        for f in TIE_FILLS {
            hand += &format!(
                "track d{} {{\n{TIE_TOP}  {}\n  {}\n{TIE_BOTTOM}  cost fill per_m={}\n  cost mat per_m={}\n}}\n",
                cost_cents.len(),
                m.0,
                f.0,
                f.1,
                m.1
            );
            cost_cents.push(cents("0.1") + cents(f.1) + cents(m.1));
        }
    }
    let path = tmp("tie-by-hand.tvl");
    std::fs::write(&path, &hand).unwrap();
    let out = tvl().args(["solve", "--format", "json"]).arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let solved: Value = serde_json::from_slice(&out.stdout).unwrap();
    let tracks = solved["limit"]["tracks"].as_array().unwrap();
    let level: Vec<f64> = tracks.iter().map(|a| a["total_dba"].as_f64().unwrap()).collect();
    // Read from the text: serde_json's default float parsing may round the
    // last bit, which is the point here.
    let float_cost = exact_numbers(&String::from_utf8_lossy(&out.stdout), "\"cost_per_m\":");
    assert_eq!(float_cost.len(), 4);
    let best = (0..4)
        .filter(|&k| level[k] <= 27.0)
        .min_by(|&a, &b| cost_cents[a].cmp(&cost_cents[b]).then(level[a].total_cmp(&level[b])))
        .expect("a design passes");

    // The designed case: the optimum ties in money with a louder passing
    // design whose floating-point cost is the lower.
    let rival = (0..4).find(|&k| k != best && level[k] <= 27.0 && cost_cents[k] == cost_cents[best]);
    let rival = rival.expect("a tie in cost");
    assert_eq!(cost_cents[best], 1213);
    assert!(float_cost[rival] < float_cost[best] && level[rival] > level[best], "{float_cost:?} {level:?}");
    // `tvl solve` names the same track as the cheapest that meets the limit.
    assert_eq!(solved["limit"]["cheapest_passing"], format!("d{best}"));

    // The same four designs as `choose` lines.
    let track = format!(
        "track t {{\n{TIE_TOP}  {}\n  {}\n{TIE_BOTTOM}  cost fill per_m={}\n  cost mat per_m={}\n\
         choose mat as {} cost per_m={}\n  choose fill as {} cost per_m={}\n}}\n",
        TIE_MATS[0].0,
        TIE_FILLS[0].0,
        TIE_FILLS[0].1,
        TIE_MATS[0].1,
        TIE_MATS[1].0.replacen("mat mat", "mat", 1),
        TIE_MATS[1].1,
        TIE_FILLS[1].0.replacen("layer fill", "layer", 1),
        TIE_FILLS[1].1
    );
    let path = tmp("tie.tvl");
    std::fs::write(&path, format!("{TIE_HEAD}{track}")).unwrap();
    let out = tvl().args(["optimize", "--format", "json", "--all"]).arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    let all = j["all"].as_array().unwrap();
    assert_eq!(all.len(), 4);
    for (k, d) in all.iter().enumerate() {
        // The first `choose` (mat) varies slowest, as the hand-written order.
        assert!((d["total_dba"].as_f64().unwrap() - level[k]).abs() < 1e-9, "design {k}");
    }
    assert_eq!(j["cheapest"]["choices"], all[best]["choices"]);

    // The Pareto front: cost rising and level falling strictly, in cents; the
    // louder design of the tie is dominated at equal cost and is not on it;
    // every design is on it or dominated by a design on it.
    let key = |d: &Value| (d["cost_per_m"].as_f64().unwrap() * 100.0).round() as i64;
    let front = j["pareto"].as_array().unwrap();
    for w in front.windows(2) {
        assert!(key(&w[1]) > key(&w[0]), "{front:?}");
        assert!(w[1]["total_dba"].as_f64() < w[0]["total_dba"].as_f64(), "{front:?}");
    }
    assert!(!front.contains(&all[rival]), "{front:?}");
    for d in all {
        let on = front.contains(d);
        let dominated = all.iter().any(|e| {
            let (ce, cd) = (key(e), key(d));
            let (le, ld) = (e["total_dba"].as_f64().unwrap(), d["total_dba"].as_f64().unwrap());
            (ce <= cd && le < ld) || (ce < cd && le <= ld)
        });
        assert_eq!(on, !dominated, "{d}");
    }

    // The table prints the cents of costs below 100.
    let out = tvl().arg("optimize").arg(&path).output().unwrap();
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("cost 12.13 per m"), "{table}");
}

// ------------------------------------- check refuses what optimize refuses

/// Each of these `choose` lines makes some design of the example fail in
/// `tvl optimize`; `tvl check` must refuse the file already, with the named
/// code. A rock chosen as another rock is fine for both.
#[test]
fn check_rejects_every_file_optimize_would_reject() {
    let example = unconstrained();
    let keep_one = |line: &str| {
        let text = example
            .replace("  choose fill.thickness 0.8m 1.2m 1.6m\n", &format!("  {line}\n"))
            .replace("  choose mat.s 10MN/m3 24MN/m3 40MN/m3\n", "")
            .replace("  choose ballast.thickness 0.45m 0.6m\n", "");
        assert!(text.contains(line) && !text.contains("choose mat.s"), "the example changed");
        text
    };
    let cases = [
        ("choose fill as spring k=100MN/m damp=10%", "tvl::structure"),
        ("choose levelling as rock rho=2700kg/m3 cp=3000m/s", "tvl::structure"),
        ("choose floor as layer thickness=1m rho=2700kg/m3 E=3GPa damp=5%", "tvl::structure"),
        ("choose sleeper as layer thickness=0.2m rho=2400kg/m3 E=30GPa damp=2%", "tvl::structure"),
        ("choose fill.thickness 0.8m 1e-300m", "tvl::range"),
        ("choose fill as layer thickness=1e-300m rho=1900kg/m3 E=100MPa damp=15%", "tvl::range"),
        ("choose wagon.mass 0kg 100kg", "tvl::range"),
        ("choose mat as spring k=30MN/m damp=15%\n  sweep mat.thickness 50mm..85mm steps=2", "tvl::structure"),
    ];
    for (i, (line, code)) in cases.iter().enumerate() {
        let path = tmp(&format!("refused{i}.tvl"));
        std::fs::write(&path, keep_one(line)).unwrap();
        let out = tvl().args(["optimize"]).arg(&path).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "optimize accepts `{line}`");
        let out = tvl().args(["check"]).arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "check accepts `{line}`:\n{err}");
        assert!(err.contains(code), "`{line}`: no {code} in:\n{err}");
    }
    let path = tmp("rock-as-rock.tvl");
    std::fs::write(&path, keep_one("choose floor as rock rho=2600kg/m3 cp=4000m/s")).unwrap();
    for cmd in ["check", "optimize"] {
        let out = tvl().arg(cmd).arg(&path).output().unwrap();
        assert!(out.status.success(), "{cmd}: {}", String::from_utf8_lossy(&out.stderr));
    }
    // A value listed twice is a warning, and both commands go on.
    let path = tmp("twice.tvl");
    std::fs::write(&path, keep_one("choose fill.thickness 0.8m 800mm")).unwrap();
    let out = tvl().arg("check").arg(&path).output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("tvl::warning::duplicate_choice"));
}

/// The structure of the Pareto figure (as `tests/plot.rs` snapshots the
/// figures of `tvl plot`): its title, axes with units, legend, the front's
/// points and step line, the limit and the cheapest design's label.
#[test]
fn the_pareto_figure_has_its_parts() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("optimize-pareto-figure");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let svg_path = dir.join("pareto.svg");
    let input = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/optimize.tvl");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_tvl"))
        .args(["optimize", input.to_str().unwrap(), "--plot", svg_path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    for part in [
        "Designs: cost against room level — optimize.tvl",
        "Cost per metre of track",
        "currency per m)",
        "Room level L_pA (dB(A))",
        "Pareto front",
        "cheapest that meets the limit",
        "limit 32.0 dB(A)",
    ] {
        assert!(svg.contains(part), "no `{part}`");
    }
    // The front as a staircase: every segment of its path is horizontal or vertical.
    let front = svg.split("<path d=\"").skip(1).find(|p| p.contains("stroke=\"#0072B2\"")).expect("no front path");
    let d = &front[..front.find('"').unwrap()];
    let pts: Vec<(f64, f64)> = d
        .split(['M', 'L'])
        .filter(|s| !s.trim().is_empty())
        .map(|s| {
            let mut it = s.split_whitespace().map(|v| v.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .collect();
    assert!(pts.len() >= 3, "{d}");
    for w in pts.windows(2) {
        assert!(
            w[0].0 == w[1].0 || w[0].1 == w[1].1,
            "a slanted segment {w:?}: a line through designs that do not exist"
        );
    }
    // PNG and PDF too, by the extension.
    for ext in ["png", "pdf"] {
        let out = dir.join(format!("pareto.{ext}"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_tvl"))
            .args(["optimize", input.to_str().unwrap(), "--plot", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(&out).unwrap();
        assert!(bytes.starts_with(if ext == "png" { b"\x89PNG" as &[u8] } else { b"%PDF-" }));
    }
}
