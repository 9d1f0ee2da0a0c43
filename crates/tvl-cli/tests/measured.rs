//! `measured` end to end: the example with its datasheet table solves
//! through `tvl solve`, from any working folder (the table is read beside the
//! .tvl file); `tvl check` refuses a grid outside the table, naming both
//! ranges, and writes nothing to stdout; a table outside the folder needs
//! `--allow-path`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/measured-pad.tvl")
}

fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-cli-measured-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_example_solves_and_its_mat_isolates_above_its_resonance() {
    let out =
        tvl().current_dir(std::env::temp_dir()).args(["solve", "--format", "json"]).arg(example()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    let cmp = &j["comparisons"][0];
    let bands: Vec<f64> = cmp["bands"]["nominal_hz"]
        .as_array()
        .or_else(|| j["tracks"][0]["bands"]["nominal_hz"].as_array())
        .expect("band centres")
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let il: Vec<f64> = cmp["bands"]["il_acceleration_db"]
        .as_array()
        .expect("insertion loss")
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(bands.len(), il.len());
    // A soft mat (about 0.02–0.04 N/mm3 on the footprint) amplifies near its
    // resonance (some 20–30 Hz) and isolates well above it.
    let at = |f: f64| il[bands.iter().position(|&b| (b - f).abs() < 1e-9).unwrap()];
    assert!(at(125.0) > 10.0, "IL at 125 Hz = {} dB", at(125.0));
    assert!(at(20.0) < 0.0, "IL at 20 Hz = {} dB", at(20.0));
}

#[test]
fn check_refuses_a_grid_outside_the_table() {
    let dir = folder("outside");
    std::fs::copy(example().with_extension("csv"), dir.join("measured-pad.csv")).unwrap();
    let text = std::fs::read_to_string(example()).unwrap().replace("frequency 5Hz..250Hz", "frequency 2Hz..300Hz");
    std::fs::write(dir.join("m.tvl"), text).unwrap();
    let out = tvl().arg("check").arg(dir.join("m.tvl")).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty() || !String::from_utf8_lossy(&out.stdout).contains("ok"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("tvl::frequency"), "{err}");
    assert!(err.contains("defined from 5 to 250 Hz") && err.contains("runs from 2 to 300 Hz"), "{err}");
    assert!(err.contains("extend the table down to 2 Hz and up to 300 Hz"), "{err}");
}

#[test]
fn a_table_outside_the_folder_needs_allow_path() {
    let dir = folder("allow");
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::create_dir_all(dir.join("model")).unwrap();
    std::fs::copy(example().with_extension("csv"), dir.join("data/pad.csv")).unwrap();
    let text = std::fs::read_to_string(example()).unwrap().replace("measured-pad.csv", "../data/pad.csv");
    std::fs::write(dir.join("model/m.tvl"), text).unwrap();
    let refused = tvl().arg("check").arg(dir.join("model/m.tvl")).output().unwrap();
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--allow-path"));
    let allowed =
        tvl().arg("check").arg("--allow-path").arg(dir.join("data")).arg(dir.join("model/m.tvl")).output().unwrap();
    assert!(allowed.status.success(), "{}", String::from_utf8_lossy(&allowed.stderr));
}
