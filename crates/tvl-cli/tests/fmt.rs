//! `tvl fmt` end to end: the built binary on files in a scratch folder.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmt").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tvl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tvl")).args(args).env("NO_COLOR", "1").output().unwrap()
}

const MESSY: &str = "track t {\n mass   sleeper mass=300kg   # the sleeper\n  spread width=0.3m angle=26.6deg length=2.6m\n  layer ballast E=150MPa thickness=0.6m \\\n    rho=1800kg/m3\n  rock floor  cp=5000m/s rho=2700kg/m3\n load sleeper 1kN\n}\ncompare t against t\n";

const TIDY: &str = "track t {\n  mass sleeper mass=300kg # the sleeper\n  spread angle=26.6deg length=2.6m width=0.3m\n  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa\n  rock  floor   rho=2700kg/m3  cp=5000m/s\n  load sleeper 1kN\n}\n\ncompare t against t\n";

#[test]
fn check_lists_files_that_would_change_and_rewrites_nothing() {
    let dir = scratch("check");
    let messy = dir.join("messy.tvl");
    let tidy = dir.join("tidy.tvl");
    std::fs::write(&messy, MESSY).unwrap();
    std::fs::write(&tidy, TIDY).unwrap();
    let out = tvl(&["fmt", "--check", messy.to_str().unwrap(), tidy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("messy.tvl") && !stdout.contains("tidy.tvl"), "{stdout}");
    assert_eq!(std::fs::read_to_string(&messy).unwrap(), MESSY);

    let out = tvl(&["fmt", "--check", tidy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn rewrites_in_place_and_is_then_clean() {
    let dir = scratch("rewrite");
    let f = dir.join("t.tvl");
    std::fs::write(&f, MESSY).unwrap();
    let out = tvl(&["fmt", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(&f).unwrap(), TIDY);
    // No temporary file is left behind.
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names.len(), 1, "{names:?}");
    assert_eq!(tvl(&["fmt", "--check", f.to_str().unwrap()]).status.code(), Some(0));
}

#[test]
fn a_file_with_syntax_errors_is_left_alone() {
    let dir = scratch("syntax");
    let f = dir.join("bad.tvl");
    let bad = "track t {\n  mass = 3\n}\n";
    std::fs::write(&f, bad).unwrap();
    let out = tvl(&["fmt", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("tvl::syntax") && stderr.contains("not formatted"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&f).unwrap(), bad);
}

#[test]
fn a_missing_file_is_an_io_error() {
    let out = tvl(&["fmt", "/nonexistent/x.tvl"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn standard_input_to_standard_output() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tvl"))
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(MESSY.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), TIDY);
}

#[test]
fn the_examples_format_without_errors() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "tvl") {
            let out = tvl(&["fmt", "--check", path.to_str().unwrap()]);
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(!String::from_utf8_lossy(&out.stderr).contains("error"), "{}", path.display());
        }
    }
}
