//! `tvl plot` end to end: the built binary on the examples.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name)
}

/// A fresh folder for one test's outputs.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plot").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn tvl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tvl")).args(args).env("NO_COLOR", "1").output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A light well-formedness check: one `<svg>` root, every tag closed in order.
fn assert_well_formed(svg: &str) {
    assert!(svg.starts_with("<svg"), "not an SVG: {}", &svg[..svg.len().min(80)]);
    let mut stack: Vec<&str> = vec![];
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("unclosed tag") + i;
        let tag = &rest[i + 1..j];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop(), Some(name.trim()), "mismatched </{name}>");
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            stack.push(tag.split_whitespace().next().unwrap());
        }
        rest = &rest[j + 1..];
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
    assert!(svg.contains("<text"), "the SVG has no text");
}

/// Plot, check success and return the SVG.
fn plot_ok(file: &str, out: &Path, extra: &[&str]) -> String {
    let input = example(file);
    let mut args = vec!["plot", input.to_str().unwrap(), "--output", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = tvl(&args);
    assert_eq!(o.status.code(), Some(0), "tvl {args:?} failed: {}", stderr(&o));
    let svg = std::fs::read_to_string(out).unwrap();
    assert_well_formed(&svg);
    assert!(svg.contains("Frequency (Hz)"));
    svg
}

#[test]
fn accelerations_of_a_named_track() {
    let dir = scratch("accelerations");
    let svg = plot_ok("table1.tvl", &dir.join("acc.svg"), &["--what", "accelerations", "--track", "with_mat"]);
    assert!(svg.contains("with_mat"));
    assert!(svg.contains("table1.tvl"));
    assert!(svg.contains("Acceleration |a| (m/s²)"));
    for node in ["wagon", "unsprung", "ballast_upper", "ballast_lower", "mat", "floor (rock)"] {
        assert!(svg.contains(node), "no legend entry for node {node}");
    }
    assert!(svg.contains("10⁻¹"), "log y labels in decades");
    for tick in ["1", "2", "5", "10", "20", "50", "100", "200", "500"] {
        assert!(svg.contains(&format!("\n{tick}\n</text>")), "no frequency tick {tick}");
    }
}

#[test]
fn accelerations_default_to_the_first_track() {
    let dir = scratch("accelerations_first");
    let svg = plot_ok("table2-rail.tvl", &dir.join("acc.svg"), &["--what", "accelerations"]);
    assert!(svg.contains("track reference"));
    assert!(svg.contains("levelling"));
}

#[test]
fn insertion_loss_is_the_default_with_a_comparison() {
    let dir = scratch("insertion_loss");
    let svg = plot_ok("table2-rail.tvl", &dir.join("il.svg"), &[]);
    assert!(svg.contains("Insertion loss (dB)"));
    for c in ["alt1 vs reference", "alt2 vs reference", "alt3 vs reference"] {
        assert!(svg.contains(c), "no legend entry for {c}");
    }
    assert!(svg.contains("IL_a") && svg.contains("IL_F"), "both ILs by default");
    assert!(svg.contains("third-octave bands"));

    let svg = plot_ok("table1.tvl", &dir.join("il-a.svg"), &["--il", "acceleration"]);
    assert!(svg.contains("with_mat vs no_mat"));
    assert!(svg.contains("Insertion loss IL_a (dB)"));
    assert!(!svg.contains("IL_F"));

    let svg = plot_ok("table2-axle.tvl", &dir.join("il-f.svg"), &["--il", "force", "--track", "alt2"]);
    assert!(svg.contains("alt2 vs reference"));
    assert!(!svg.contains("alt1 vs reference"));
    assert!(svg.contains("Insertion loss IL_F (dB)"));
}

#[test]
fn floor_levels_of_every_track() {
    let dir = scratch("floor");
    let svg = plot_ok("table1.tvl", &dir.join("floor.svg"), &["--what", "floor"]);
    assert!(svg.contains("Floor velocity level"));
    assert!(svg.contains("dB re 10⁻⁹ m/s"));
    assert!(svg.contains("no_mat") && svg.contains("with_mat"));
}

#[test]
fn a_bad_track_is_a_usage_error_naming_the_tracks() {
    let dir = scratch("bad_track");
    let out = dir.join("x.svg");
    let input = example("table1.tvl");
    let o = tvl(&["plot", input.to_str().unwrap(), "--track", "nope", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("no track `nope`") && err.contains("`no_mat`") && err.contains("`with_mat`"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_missing_output_folder_fails_and_leaves_nothing() {
    let dir = scratch("missing_folder");
    let out = dir.join("absent").join("x.svg");
    let input = example("table1.tvl");
    let o = tvl(&["plot", input.to_str().unwrap(), "--output", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "something was left in {}", dir.display());
}

#[test]
fn no_comparison_means_no_insertion_loss() {
    let dir = scratch("no_comparison");
    let file = dir.join("one.tvl");
    let text = std::fs::read_to_string(example("getting-started.tvl")).unwrap();
    let text: String = text.lines().filter(|l| !l.starts_with("compare")).map(|l| format!("{l}\n")).collect();
    std::fs::write(&file, text).unwrap();
    let out = dir.join("x.svg");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let r = tvl(&["plot", f, "--what", "insertion-loss", "-o", o]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("no `compare`"), "{}", stderr(&r));
    assert!(!out.exists());
    // The default is then the accelerations of the first track.
    let r = tvl(&["plot", f, "-o", o]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_well_formed(&svg);
    assert!(svg.contains("Accelerations at the interfaces"));
}

#[test]
fn model_errors_exit_1_and_write_nothing() {
    let dir = scratch("model_error");
    let file = dir.join("bad.tvl");
    std::fs::write(&file, "tvl 1\nfrequency 10Hz..500Hz step=1Hz\ntrack t {\n  layer l thickness=1kg\n}\n").unwrap();
    let out = dir.join("x.svg");
    let r = tvl(&["plot", file.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    assert!(!out.exists());
}

#[test]
fn only_svg_is_written() {
    let dir = scratch("not_svg");
    let out = dir.join("x.png");
    let input = example("table1.tvl");
    let r = tvl(&["plot", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("SVG only"));
    assert!(!out.exists());
}
