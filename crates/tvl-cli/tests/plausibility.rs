//! `--deny-warnings`, and the small things of issue 13 a new user met: `tvl -h`
//! names every command, a missing file in `--format json`, `--cov 30`, sweep
//! tables in the file's units.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = tvl().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const BASE: &str = "\
tvl 1
frequency 10Hz..500Hz step=5Hz
transfer building method=empirical 20Hz=-38dB 25Hz=-38dB 31.5Hz=-38dB 40Hz=-38dB 50Hz=-38dB 63Hz=-38dB \\
  80Hz=-38dB 100Hz=-38dB 125Hz=-38dB 160Hz=-38dB 200Hz=-38dB 250Hz=-38dB 315Hz=-38dB
limit 60dBA transfer=building
track t {
  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%
  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=200MPa damp=15%
  mat   mat     thickness=40mm s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
  choose mat.thickness 40mm 50mm
  cost mat per_m=150
}
";

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tvl-plausibility-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn deny_warnings_exits_1_on_every_mistyped_value() {
    let dir = temp_dir("deny");
    let clean = write(&dir, "clean.tvl", BASE);
    let clean = clean.to_str().unwrap();
    for cmd in ["check", "solve", "optimize"] {
        let (code, _, err) = run(&[cmd, "--deny-warnings", clean]);
        assert_eq!(code, 0, "{cmd} on a clean file: {err}");
    }
    for (i, (from, to, line, unit)) in [
        ("s=20MN/m3", "s=0.02", 11, "N/mm3"),
        ("thickness=40mm s", "thickness=25 s", 11, "25mm"),
        ("thickness=40mm s", "thickness=40m s", 11, "40mm"),
        ("E=200MPa", "E=200", 10, "200MPa"),
        ("rho=2100kg/m3", "rho=2.1", 10, "t/m3"),
    ]
    .into_iter()
    .enumerate()
    {
        let text = BASE.replacen(from, to, 1);
        let path = write(&dir, &format!("m{i}.tvl"), &text);
        let path = path.to_str().unwrap();
        // Without the flag: a warning, exit 0.
        let (code, _, err) = run(&["check", path]);
        assert_eq!(code, 0, "{to}: {err}");
        assert!(err.contains("tvl::warning::implausible"), "{to}: {err}");
        let (_, json, _) = run(&["check", "--format", "json", path]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let d = &v["diagnostics"][0];
        assert_eq!(d["code"], "tvl::warning::implausible", "{to}: {json}");
        assert_eq!(d["line"], line, "{to}: {json}");
        assert!(d["help"].as_str().unwrap().contains(unit), "{to}: {json}");
        for cmd in ["check", "solve", "optimize"] {
            let out = dir.join(format!("out{i}-{cmd}.txt"));
            let mut args = vec![cmd, "--deny-warnings", path];
            if cmd != "check" {
                args.extend(["-o", out.to_str().unwrap()]);
            }
            let (code, stdout, err) = run(&args);
            assert_eq!(code, 1, "{cmd} --deny-warnings {to}: {err}");
            assert!(err.contains("tvl::warning::implausible"), "{cmd}: {err}");
            if cmd != "check" {
                assert!(stdout.is_empty() && !out.exists(), "{cmd} wrote something: {stdout}");
                assert!(err.contains("--deny-warnings"), "{cmd}: {err}");
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_short_help_names_every_command() {
    let (code, out, _) = run(&["-h"]);
    assert_eq!(code, 0);
    let about = out.lines().next().unwrap();
    for cmd in ["check", "solve", "plot", "fmt", "damping", "optimize", "lsp"] {
        assert!(about.contains(cmd), "the first line should name `{cmd}`: {about}");
        assert!(out.contains(&format!("\n  {cmd} ")), "`{cmd}` missing from the command list:\n{out}");
    }
    for cmd in ["check", "solve", "optimize"] {
        let (_, out, _) = run(&[cmd, "--help"]);
        assert!(out.contains("--deny-warnings"), "{cmd} --help: {out}");
    }
}

#[test]
fn a_missing_file_is_a_json_io_diagnostic() {
    let (code, out, _) = run(&["check", "--format", "json", "no/such/file.tvl"]);
    assert_eq!(code, 2);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let d = &v["diagnostics"].as_array().unwrap()[..];
    assert_eq!(d.len(), 1, "{out}");
    assert_eq!(d[0]["code"], "tvl::io");
    assert_eq!(d[0]["severity"], "error");
    assert_eq!(d[0]["file"], "no/such/file.tvl");
    assert!(d[0]["message"].as_str().unwrap().contains("no such file"), "{out}");
}

#[test]
fn cov_takes_a_percentage_and_a_bare_30_says_how() {
    let (code, out, err) = run(&["damping", "--subsystems", "20", "--cov", "30%"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("30.0 %"), "{out}");
    let (code, _, err) = run(&["damping", "--subsystems", "20", "--cov", "30"]);
    assert_eq!(code, 2);
    assert!(err.contains("`30%`") && err.contains("`0.3`"), "{err}");
}

#[test]
fn sweep_tables_show_values_in_the_units_written() {
    let dir = temp_dir("sweep");
    let text = BASE
        .replacen(
            "  choose mat.thickness 40mm 50mm\n",
            "  sweep mat.s 10MN/m3..40MN/m3 steps=2\n  sweep mat.thickness 25mm..50mm steps=2\n",
            1,
        )
        .replacen("limit 60dBA transfer=building\n", "", 1);
    let path = write(&dir, "s.tvl", &text);
    let (code, out, err) = run(&["solve", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let at = out.find("sweep of t over").unwrap_or_else(|| panic!("{out}"));
    let table = &out[at..];
    assert!(table.contains("mat.s (MN/m3)") && table.contains("mat.thickness (mm)"), "{table}");
    let row = table.lines().nth(2).unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(&cells[..2], ["10", "25"], "{row}");
    std::fs::remove_dir_all(&dir).unwrap();
}
