//! `tvl solve` on a file with sweeps: the JSON `sweeps` entry, one CSV row per
//! point, and a table per sweep.

use std::path::Path;
use std::process::Command;

fn solve(args: &[&str]) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/sweep-mat.tvl");
    let out = Command::new(env!("CARGO_BIN_EXE_tvl")).arg("solve").args(args).arg(path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn json_has_one_entry_per_sweep_with_values_and_bands_per_point() {
    let j: serde_json::Value = serde_json::from_str(&solve(&["--format", "json"])).unwrap();
    let s = &j["sweeps"][0];
    assert_eq!(s["track"], "with_mat");
    assert_eq!(s["parameters"], serde_json::json!(["mat.s", "mat.thickness"]));
    let values = s["values"].as_array().unwrap();
    assert_eq!(values.len(), 10);
    assert_eq!(values[0], serde_json::json!([1e7, 0.025]));
    let bands = &s["bands"];
    let nb = bands["nominal_hz"].as_array().unwrap().len();
    assert_eq!(nb, 13);
    let lv = bands["floor_velocity_db"].as_array().unwrap();
    assert_eq!(lv.len(), 10);
    assert!(lv.iter().all(|row| row.as_array().unwrap().len() == nb));
    let il = bands["il_acceleration_db"]["no_mat"].as_array().unwrap();
    assert_eq!(il.len(), 10);
    // A softer mat isolates better above its resonance: at 100 Hz the IL falls
    // as the bed modulus grows (points 0, 2, …, 8 have the thinner mat).
    let at_100: Vec<f64> = (0..5).map(|i| il[2 * i][7].as_f64().unwrap()).collect();
    assert!(at_100.windows(2).all(|w| w[0] > w[1]), "{at_100:?}");
}

#[test]
fn csv_has_one_row_per_point() {
    let csv = solve(&["--format", "csv", "--bands"]);
    let block: Vec<&str> = csv.split("# sweep of track with_mat").nth(1).unwrap().lines().skip(1).collect();
    assert!(block[0].starts_with("mat.s,mat.thickness,floor_velocity_db_20hz"));
    let rows: Vec<&&str> = block[1..].iter().filter(|l| !l.is_empty()).collect();
    assert_eq!(rows.len(), 10);
    assert_eq!(rows[0].split(',').count(), 2 + 13 + 2 * 13);
}

#[test]
fn the_table_has_a_section_per_sweep() {
    let t = solve(&[]);
    assert!(t.contains("sweep of with_mat over mat.s × mat.thickness (10 points"));
    assert!(t.contains("sweep of with_mat against no_mat: insertion loss IL_a"));
}

/// A band below 10 Hz is named as everywhere else (`3.15`, `1.25`), in the
/// sweep's CSV header and table, not rounded to one decimal (`3.1`, `1.2`).
#[test]
fn bands_below_10_hz_keep_their_names() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("sweep-low-bands");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/sweep-mat.tvl"))
        .unwrap()
        .replace(
            "frequency 10Hz..500Hz step=1Hz",
            "frequency 1Hz..20Hz points=200 log\nbands third-octave 1.25Hz..16Hz",
        );
    let file = dir.join("low.tvl");
    std::fs::write(&file, text).unwrap();
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_tvl")).arg("solve").args(args).arg(&file).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let csv = run(&["--format", "csv", "--bands"]);
    let header = csv.lines().find(|l| l.starts_with("mat.s,mat.thickness,")).unwrap();
    for band in ["1.25", "3.15", "6.3", "12.5"] {
        assert!(header.contains(&format!("floor_velocity_db_{band}hz,")), "{header}");
    }
    assert!(!header.contains("_3.1hz") && !header.contains("_1.2hz"), "{header}");
    let table = run(&[]);
    assert!(table.contains("   3.15   ") && table.contains("   1.25   "), "{table}");
}
