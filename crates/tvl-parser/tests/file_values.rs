//! `file="….csv"` band values of `transfer`, `spectrum` and `roughness`: read
//! relative to the folder of the .tvl file, they give the same model as the
//! same values written inline. (Bad files are fixtures under `tests/fixtures`.)

use std::path::{Path, PathBuf};

use tvl_parser::{check, check_in, check_with, ir, Code, Plugins, Registry};

/// A fresh folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-file-values-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const TRACK: &str = "  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
";

fn file(transfer: &str, excitation: &str) -> String {
    format!(
        "bands third-octave 20Hz..40Hz\n{transfer}\nlimit 32dBA transfer=building\ntrack t {{\n{TRACK}  {excitation}\n}}\n"
    )
}

fn model(text: &str, dir: Option<&Path>) -> ir::Model {
    let c = check_in(text, &Registry::builtin(), Plugins::Unsupported, dir);
    assert!(!c.has_errors(), "{:#?}", c.diagnostics);
    c.model.unwrap()
}

#[test]
fn csv_values_equal_inline_values() {
    let dir = folder("equal");
    std::fs::write(
        dir.join("transfer.csv"),
        "band,transfer_db\n# from the 2026 survey\n20,-38.1dB\n25, -38.1 dB\n\n31.62,-38.2  # exact centre\n40Hz,-38.2\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::write(dir.join("data/forces.csv"), "20,1.2kN\n25,1100N\n31.5,1 kN\n40,900\n").unwrap();
    std::fs::write(dir.join("roughness.csv"), "band,dB re 1um\n20,30\n25,28dB\n31.5,26\n40,24\n").unwrap();

    let inline_t = "transfer building method=measured 20Hz=-38.1dB 25Hz=-38.1dB 31.5Hz=-38.2dB 40Hz=-38.2dB";
    let file_t = "transfer building method=measured file=\"transfer.csv\"";
    let inline_s = "spectrum sleeper 20Hz=1.2kN 25Hz=1.1kN 31.5Hz=1kN 40Hz=900N";
    let file_s = "spectrum sleeper file=\"data/forces.csv\"";
    let a = model(&file(inline_t, inline_s), None);
    let b = model(&file(file_t, file_s), Some(&dir));
    assert_eq!(a.transfers[0].bands, b.transfers[0].bands);
    assert_eq!(a.excitations[0].kind, b.excitations[0].kind);

    let inline_r = "roughness sleeper wheel_mass=600kg contact=1.4GN/m 20Hz=30dB 25Hz=28dB 31.5Hz=26dB 40Hz=24dB";
    let file_r = "roughness sleeper wheel_mass=600kg contact=1.4GN/m file=\"roughness.csv\"";
    let a = model(&file(inline_t, inline_r), None);
    let b = model(&file(inline_t, file_r), Some(&dir));
    assert_eq!(a.excitations[0].kind, b.excitations[0].kind);

    // Inline bands and a file may be combined.
    std::fs::write(dir.join("part.csv"), "31.5,-38.2\n40,-38.2\n").unwrap();
    let mixed = "transfer building method=measured 20Hz=-38.1dB 25Hz=-38.1dB file=\"part.csv\"";
    let c = model(&file(mixed, inline_s), Some(&dir));
    assert_eq!(c.transfers[0].bands, a.transfers[0].bands);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_value_needs_the_folder_of_the_file() {
    let text = file("transfer building method=measured file=\"transfer.csv\"", "");
    let c = check(&text, &Registry::builtin(), Plugins::Unsupported);
    assert!(c.model.is_none());
    let d = c.diagnostics.iter().find(|d| d.code == Code::Structure).expect("a structure error");
    assert_eq!(&text[d.span.start..d.span.end], "transfer.csv");
}

#[test]
fn every_problem_of_the_file_is_reported_at_the_file_value() {
    let dir = folder("problems");
    std::fs::write(dir.join("t.csv"), "band,value\n20,-38\n22,-38\n25\n25,-38\n25,-37\n31.5,-38MPa\nx,1\n").unwrap();
    std::fs::write(dir.join("bin.csv"), [0xff, 0xfe, 0x00]).unwrap();
    std::fs::write(dir.join("empty.csv"), "# nothing yet\nband,value\n").unwrap();
    let text = file("transfer building method=measured file=\"t.csv\"", "");
    let c = check_in(&text, &Registry::builtin(), Plugins::Unsupported, Some(&dir));
    let at = text.find("t.csv").unwrap();
    let got: Vec<(Code, &str)> = c.diagnostics.iter().map(|d| (d.code, d.message.as_str())).collect();
    for d in &c.diagnostics {
        assert_eq!(d.span.start, at, "{d:?}");
    }
    assert_eq!(
        got,
        [
            (Code::Frequency, "`t.csv` line 3: 22 Hz is not a third-octave band"),
            (Code::Syntax, "`t.csv` line 4: expected `band,value`, found `25`"),
            (Code::DuplicateParam, "`t.csv` line 6: the 25 Hz band is given twice"),
            (Code::Dimension, "`t.csv` line 7: expected a level in `dB`, found a pressure (MPa)"),
            (Code::Syntax, "`t.csv` line 8: expected `band,value`, found `x,1`"),
        ]
    );
    for (name, code, message) in [
        ("bin.csv", Code::Syntax, "`bin.csv` is not valid UTF-8"),
        ("empty.csv", Code::MissingParam, "`empty.csv` has no `band,value` rows"),
        ("nope.csv", Code::UnknownName, "cannot read `nope.csv`: no such file"),
        (".", Code::UnknownName, "cannot read `.`: it is a directory"),
    ] {
        let text = file(&format!("transfer building method=measured file=\"{name}\""), "");
        let c = check_in(&text, &Registry::builtin(), Plugins::Unsupported, Some(&dir));
        let got: Vec<(Code, &str)> = c.diagnostics.iter().map(|d| (d.code, d.message.as_str())).collect();
        assert_eq!(got, [(code, message)], "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The messages of checking a `transfer … file="{name}"` in `dir`.
fn messages(name: &str, dir: &Path, allowed: &[PathBuf]) -> Vec<String> {
    let text = file(&format!("transfer building method=measured file=\"{name}\""), "");
    let c = check_with(&text, &Registry::builtin(), Plugins::Unsupported, Some(dir), allowed);
    c.diagnostics.iter().map(|d| d.message.clone()).collect()
}

#[test]
fn a_data_file_outside_the_folder_is_refused_unless_allowed() {
    let root = folder("outside");
    let model = root.join("model");
    let data = root.join("data");
    std::fs::create_dir_all(model.join("sub")).unwrap();
    std::fs::create_dir_all(&data).unwrap();
    let csv = "band,value\n20,-38\n25,-38\n31.5,-38\n40,-38\n";
    std::fs::write(data.join("t.csv"), csv).unwrap();
    std::fs::write(model.join("sub/t.csv"), csv).unwrap();
    let absolute = data.join("t.csv").display().to_string();
    #[cfg(unix)]
    std::os::unix::fs::symlink(data.join("t.csv"), model.join("link.csv")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&data, model.join("linked-dir")).unwrap();
    let mut refused = vec![
        ("../data/t.csv", "the path leads out of the folder of the .tvl file"),
        ("sub/../../data/t.csv", "the path leads out of the folder of the .tvl file"),
        ("../data/missing.csv", "the path leads out of the folder of the .tvl file"),
        ("../nowhere/missing.csv", "the path leads out of the folder of the .tvl file"),
        (absolute.as_str(), "an absolute path is refused"),
    ];
    if cfg!(unix) {
        refused.push(("link.csv", "the path leads out of the folder of the .tvl file"));
        refused.push(("linked-dir/t.csv", "the path leads out of the folder of the .tvl file"));
    }
    for (name, why) in &refused {
        let got = messages(name, &model, &[]);
        assert_eq!(got, [format!("cannot read `{name}`: {why}")], "{name}");
        // Allowed: read as any file inside.
        assert_eq!(
            messages(name, &model, std::slice::from_ref(&data)).len(),
            usize::from(name.contains("missing")),
            "{name}"
        );
    }
    // Inside, through `..` that stays inside, is read.
    assert!(messages("sub/../sub/t.csv", &model, &[]).is_empty());
    assert!(messages("sub/t.csv", &model, &[]).is_empty());
    // The same rule for `check_in` (the language server's default).
    let text = file("transfer building method=measured file=\"../data/t.csv\"", "");
    assert!(check_in(&text, &Registry::builtin(), Plugins::Unsupported, Some(&model)).has_errors());
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_data_file_is_not_echoed_and_cannot_write_escape_sequences() {
    let dir = folder("echo");
    let long = "9".repeat(5000);
    std::fs::write(
        dir.join("t.csv"),
        format!("band,value\n20,-38\n\x1b[2J\x1b]0;owned\x07,1\n25,{long}\n31.5,-38{}\n", "x".repeat(300)),
    )
    .unwrap();
    let got = messages("t.csv", &dir, &[]);
    assert_eq!(got.len(), 3, "{got:#?}");
    assert!(
        got[0].starts_with("`t.csv` line 3: expected `band,value`, found `\\u{1b}[2J\\u{1b}]0;owned\\u{7},1`"),
        "{}",
        got[0]
    );
    for m in &got {
        assert!(!m.chars().any(|c| c.is_control()), "{m:?}");
        assert!(m.len() < 200, "a data file echoed at length: {} bytes", m.len());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
