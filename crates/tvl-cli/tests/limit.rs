//! `limit` and `transfer` end to end: the room level in dB(A) recomputed
//! independently from the JSON band levels (with the IEC 61672-1 table values
//! of the A-weighting), and the exit codes of `tvl solve --require-limit`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name)
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// IEC 61672-1 Table 3, A-weighting at 20 Hz … 315 Hz (nominal), dB.
const IEC_A: [f64; 13] = [-50.5, -44.7, -39.4, -34.6, -30.2, -26.2, -22.5, -19.1, -16.1, -13.4, -10.9, -8.6, -6.6];

#[test]
fn room_level_is_the_energy_sum_of_a_weighted_bands() {
    let out = tvl().args(["solve", "--format", "json"]).arg(example("noise-limit.tvl")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    let limit = &j["limit"];
    assert_eq!(limit["limit_dba"], 32.0);
    assert_eq!(limit["transfer"], "building");
    assert_eq!(limit["transfer_method"], "empirical");
    assert_eq!(limit["all_pass"], false);
    // The transfer as written in the example.
    let transfer = [-38.1, -38.1, -38.2, -38.2, -38.3, -38.4, -38.5, -38.6, -38.8, -39.0, -39.3, -39.6, -40.1];
    let mut totals = Vec::new();
    for (a, t) in limit["tracks"].as_array().unwrap().iter().zip(j["tracks"].as_array().unwrap()) {
        assert_eq!(a["track"], t["name"]);
        let lv = floats(&t["bands"]["floor_velocity_db"]);
        let din = floats(&t["bands"]["floor_velocity_db_re_5e8"]);
        assert_eq!(floats(&a["floor_velocity_db"]), lv);
        let sum: f64 = lv
            .iter()
            .zip(&din)
            .zip(transfer.iter().zip(IEC_A))
            .map(|((l, d), (tr, aw))| {
                assert!((l - d - 20.0 * 50f64.log10()).abs() < 1e-9, "re 5e-8 is 33.98 dB below re 1e-9");
                10f64.powf((l + tr + aw) / 10.0)
            })
            .sum();
        let total = 10.0 * sum.log10();
        let got = a["total_dba"].as_f64().unwrap();
        // The table is rounded to 0.1 dB: the sum agrees within that.
        assert!((got - total).abs() < 0.1, "{}: {got} vs {total}", a["track"]);
        let margin = a["margin_db"].as_f64().unwrap();
        assert!((margin - (32.0 - got)).abs() < 1e-9);
        assert_eq!(a["pass"], got <= 32.0);
        totals.push(got);
    }
    // The mat takes the room level from above the limit to below it.
    assert!(totals[0] > 32.0 && totals[1] < 32.0, "{totals:?}");
    // Costs per metre: ballast 2 × 0.3 m × 4.5 m × 40, plus the mat's 150.
    let costs: Vec<f64> =
        limit["tracks"].as_array().unwrap().iter().map(|a| a["cost_per_m"].as_f64().unwrap()).collect();
    assert!((costs[0] - 108.0).abs() < 1e-9 && (costs[1] - 258.0).abs() < 1e-9, "{costs:?}");
    assert_eq!(limit["cheapest_passing"], "with_mat");
}

#[test]
fn require_limit_exit_codes() {
    // One track fails: status 1, and it is named.
    let out = tvl().args(["solve", "--require-limit"]).arg(example("noise-limit.tvl")).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no_mat") && !err.contains("with_mat"), "{err}");
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("transfer building (empirical method)"), "{table}");
    assert!(table.contains("track no_mat — ") && table.contains("FAIL"), "{table}");
    assert!(table.contains("PASS, margin +"), "{table}");

    // Without the failing track: status 0.
    let text = std::fs::read_to_string(example("noise-limit.tvl")).unwrap();
    let start = text.find("track no_mat {").unwrap();
    let end = start + text[start..].find("}\n").unwrap() + 2;
    let passing = format!("{}{}", &text[..start], &text[end..]).replace("compare with_mat against no_mat\n", "");
    let dir = std::env::temp_dir().join(format!("tvl-limit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("passing.tvl");
    std::fs::write(&path, passing).unwrap();
    let out = tvl().args(["solve", "--require-limit"]).arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));

    // No `limit` statement: a usage error.
    let out = tvl().args(["solve", "--require-limit"]).arg(example("table1.tvl")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no `limit` statement"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn band_csv_has_the_assessment() {
    let out = tvl().args(["solve", "--format", "csv", "--bands"]).arg(example("noise-limit.tvl")).output().unwrap();
    assert!(out.status.success());
    let csv = String::from_utf8(out.stdout).unwrap();
    let pass = |track: &str| {
        let start = format!("limit,{track},,,written,building,empirical,,,,,pass,");
        csv.lines().find_map(|l| l.strip_prefix(start.as_str())).map(str::to_string)
    };
    assert_eq!(pass("no_mat").as_deref(), Some("0,,,building"), "{csv}");
    assert_eq!(pass("with_mat").as_deref(), Some("1,,,building"), "{csv}");
    assert!(csv.contains("\nlimit,,,,,building,empirical,,,,,limit_dba,32,,dB(A),building\n"), "{csv}");
    for q in ["floor_velocity_db", "transfer_db", "room_db", "a_weighting_db", "room_dba"] {
        assert!(csv.contains(&format!(",{q},")), "{q}");
    }
}
