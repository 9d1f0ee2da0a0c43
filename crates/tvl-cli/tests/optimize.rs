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

/// A tighter limit, so that the optimum is neither the cheapest nor the
/// quietest design.
fn base() -> String {
    std::fs::read_to_string(example()).unwrap().replace("limit 32dBA", "limit 20dBA")
}

#[test]
fn optimum_matches_an_independent_exhaustive_search() {
    let text = base();
    let path = tmp("tight.tvl");
    std::fs::write(&path, &text).unwrap();
    let out = tvl().args(["optimize", "--format", "json"]).arg(&path).output().unwrap();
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

    // 22 × 22 × 21 = 10 164 designs: refused, not sampled.
    let many: Vec<String> = (0..22).map(|i| format!("{}m", 0.5 + 0.05 * i as f64)).collect();
    let moduli: Vec<String> = (0..22).map(|i| format!("{}MN/m3", 10 + i)).collect();
    let ballast: Vec<String> = (0..21).map(|i| format!("{}m", 0.3 + 0.02 * i as f64)).collect();
    let text = base()
        .replace("choose fill.thickness 0.8m 1.2m 1.6m", &format!("choose fill.thickness {}", many.join(" ")))
        .replace("choose mat.s 10MN/m3 24MN/m3 40MN/m3", &format!("choose mat.s {}", moduli.join(" ")))
        .replace("choose ballast.thickness 0.45m 0.6m", &format!("choose ballast.thickness {}", ballast.join(" ")));
    let path = tmp("many.tvl");
    std::fs::write(&path, text).unwrap();
    let out = tvl().arg("optimize").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("more than 10000 designs") && err.contains("10164"), "{err}");

    // No limit: a usage error.
    let path = tmp("nolimit.tvl");
    std::fs::write(&path, base().replace("limit 20dBA transfer=building", "")).unwrap();
    let out = tvl().arg("optimize").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
}

/// Fewer than 10 000 designs can still be hours of work (here 9600 designs of
/// a 10^4-slice fill): refused at once, with the estimate, instead of running.
#[test]
fn too_much_work_is_refused_before_it_starts() {
    let thick: Vec<String> = (0..60).map(|i| format!("{:.2}m", 0.8 + 0.01 * i as f64)).collect();
    let beds: Vec<String> = (0..80).map(|i| format!("{}MN/m3", 10 + i)).collect();
    let text = base()
        .replace("rho=1900kg/m3 E=100MPa damp=15%", "rho=1900kg/m3 E=100MPa damp=15% sublayers=10000")
        .replace("choose fill.thickness 0.8m 1.2m 1.6m", &format!("choose fill.thickness {}", thick.join(" ")))
        .replace("choose mat.s 10MN/m3 24MN/m3 40MN/m3", &format!("choose mat.s {}", beds.join(" ")));
    assert!(text.contains("sublayers=10000") && text.contains("89MN/m3"), "the example changed");
    let path = tmp("work.tvl");
    std::fs::write(&path, text).unwrap();
    let start = std::time::Instant::now();
    let out = tvl().arg("optimize").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("9600 designs")
            && err.contains("element-frequencies")
            && err.contains("more than the limit of 5.0e9"),
        "{err}"
    );
    assert!(err.contains("tvl::too_large") && err.contains("track `"), "{err}");
    assert!(start.elapsed() < std::time::Duration::from_secs(10), "refused only after {:?}", start.elapsed());
}
