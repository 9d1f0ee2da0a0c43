//! Replays the committed fuzzing corpus (`fuzz/corpus/`, minimised with
//! `cargo fuzz cmin`) on stable Rust, so CI keeps what the fuzzers found:
//! parse + check, the unit parser and the formatter must never panic, spans
//! stay inside the text, and formatting is idempotent.

use std::path::{Path, PathBuf};

use tvl_parser::units::parse_unit;
use tvl_parser::{check_bytes, format::format, Plugins, Registry};

fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

#[test]
fn check_corpus() {
    let files = corpus("check");
    assert!(files.len() >= 50, "the check corpus is unexpectedly small: {}", files.len());
    let registry = Registry::builtin();
    for path in files {
        let data = std::fs::read(&path).unwrap();
        let (text, checked) = check_bytes(&data, &registry, Plugins::Unsupported);
        for d in &checked.diagnostics {
            assert!(
                d.span.end <= text.len() && text.is_char_boundary(d.span.start) && text.is_char_boundary(d.span.end),
                "{}: span {:?} outside the text",
                path.display(),
                d.span
            );
        }
    }
}

#[test]
fn units_corpus() {
    for path in corpus("units") {
        let data = std::fs::read(&path).unwrap();
        if let Ok(text) = std::str::from_utf8(&data) {
            if let Err(e) = parse_unit(text) {
                assert!(e.offset + e.len <= text.len(), "{}", path.display());
            }
        }
    }
}

#[test]
fn format_corpus() {
    let registry = Registry::builtin();
    for path in corpus("format") {
        let data = std::fs::read(&path).unwrap();
        if let Ok(text) = std::str::from_utf8(&data) {
            if let Ok(once) = format(text, &registry) {
                assert_eq!(format(&once, &registry).ok().as_deref(), Some(once.as_str()), "{}", path.display());
            }
        }
    }
}
