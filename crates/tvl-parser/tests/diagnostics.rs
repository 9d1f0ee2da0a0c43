//! One insta snapshot per bad input under `tests/fixtures/`: the source and
//! every diagnostic rendered as miette draws it (fixed width, no colour), plus
//! the code, line and column of each, so a reviewer sees input and message
//! together.

use tvl_parser::diagnostic::line_column;
use tvl_parser::render::{self, Style};
use tvl_parser::{check_bytes_in, Plugins, Registry};

/// Fixtures may read CSV files beside them (`file="…"`); only `.tvl` files
/// are fixtures.
fn fixture_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn render_fixture(name: &str, bytes: &[u8]) -> String {
    let (text, checked) = check_bytes_in(bytes, &Registry::builtin(), Plugins::Unsupported, Some(&fixture_dir()));
    let mut out = String::new();
    out.push_str("── source ──\n");
    for (i, line) in text.lines().enumerate() {
        out.push_str(&format!("{:>3} │ {line}\n", i + 1));
    }
    out.push_str("── diagnostics ──\n");
    for d in &checked.diagnostics {
        let (line, col) = line_column(&text, d.span.start);
        out.push_str(&format!("{} at {line}:{col} (bytes {}..{})\n", d.code, d.span.start, d.span.end));
    }
    out.push_str("── rendered ──\n");
    for d in &checked.diagnostics {
        out.push_str(&render::human(d, name, &text, Style::plain()));
    }
    out
}

#[test]
fn bad_inputs() {
    insta::glob!("fixtures/*.tvl", |path| {
        let bytes = std::fs::read(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let (_, checked) = check_bytes_in(&bytes, &Registry::builtin(), Plugins::Unsupported, Some(&fixture_dir()));
        // A fixture whose name starts with `warn-` must check without errors;
        // every other fixture is a bad input and must produce at least one error.
        if name.starts_with("warn-") {
            assert!(!checked.has_errors(), "{name}: expected only warnings");
            assert!(!checked.diagnostics.is_empty(), "{name}: expected a warning");
        } else {
            assert!(checked.has_errors(), "{name}: expected an error");
        }
        // The code named in the file name's prefix must be among the diagnostics:
        // `range-damp.tvl` must yield `tvl::range`.
        let expected = name.split('-').next().unwrap().to_string();
        let codes: Vec<&str> = checked.diagnostics.iter().map(|d| d.code.as_str()).collect();
        let wanted = match expected.as_str() {
            "multi" | "misc" => None,
            "warn" => Some("tvl::warning::".to_string()),
            other => Some(format!("tvl::{other}")),
        };
        if let Some(w) = wanted {
            assert!(codes.iter().any(|c| c.starts_with(&w)), "{name}: wanted {w}, got {codes:?}");
        }
        insta::assert_snapshot!(render_fixture(&name, &bytes));
    });
}

#[test]
fn examples_check_clean() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "tvl") {
            let bytes = std::fs::read(&path).unwrap();
            let (_, checked) =
                check_bytes_in(&bytes, &Registry::builtin(), Plugins::Unsupported, Some(std::path::Path::new(dir)));
            let errs: Vec<_> = checked.diagnostics.iter().filter(|d| d.is_error()).collect();
            if path.file_name().unwrap().to_string_lossy().contains("plugin") {
                continue;
            }
            assert!(errs.is_empty(), "{}: {errs:#?}", path.display());
            assert!(checked.model.is_some());
            n += 1;
        }
    }
    assert!(n >= 4, "expected the paper's examples, found {n}");
}

/// Loads that differ only by one factor (amplitude, sign or phase) excite the
/// same way: the IL divides each track by its applied load, and no
/// `tvl::warning::different_excitation` is given. The same file with the
/// second track's sleeper load at another phase is warned about.
#[test]
fn proportional_loads_compare_one_excitation() {
    let text = |phase: &str| {
        format!(
            "track r {{
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
  load sleeper 500N phase=30deg
}}
track t {{
  mass_spring axle mass=1500kg k=395GN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper -1kN phase={phase}
  load axle -2kN phase=10deg
}}
compare t against r
"
        )
    };
    let codes = |phase: &str| -> Vec<&'static str> {
        let checked = tvl_parser::check(&text(phase), &Registry::builtin(), Plugins::Unsupported);
        assert!(!checked.has_errors());
        checked.diagnostics.iter().map(|d| d.code.as_str()).collect()
    };
    assert_eq!(codes("40deg"), Vec::<&str>::new());
    assert_eq!(codes("50deg"), ["tvl::warning::different_excitation"]);
}
