//! `file="….csv"` band values of `transfer`, `spectrum` and `roughness`: read
//! relative to the folder of the .tvl file, they give the same model as the
//! same values written inline. (Bad files are fixtures under `tests/fixtures`.)

use std::path::{Path, PathBuf};

use tvl_parser::{check, check_in, ir, Code, Plugins, Registry};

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
