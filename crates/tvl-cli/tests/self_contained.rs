//! The repository stands on its own: no tracked file cites a document that is
//! not part of it — the first version's private specification (by its name in
//! capitals, or its file name), the working notes it came with, a text copy of
//! the paper, or a folder beside the checkout. A reference is to the paper by
//! title and equation, or to the repository's own docs.
//!
//! Every tracked file is scanned as bytes (fuzz inputs and snapshots too: a
//! grep of the repository must come back empty); the patterns are spelled in
//! pieces here so that this file does not match itself.

use std::path::{Path, PathBuf};
use std::process::Command;

/// What no file may contain, with why.
fn forbidden() -> Vec<(String, &'static str)> {
    vec![
        (["SP", "EC"].concat(), "the first version's specification, which is not in the repository"),
        ([".", "./shared"].concat(), "a folder beside the checkout"),
        (["shared", "/"].concat(), "the folder of working notes beside the checkout"),
        (["paper", ".txt"].concat(), "a text copy of the paper (cite the paper by title and equation)"),
        (["STYLE", ".md"].concat(), "a working note that is not in the repository"),
        (["/wo", "rk/"].concat(), "an absolute path of one machine"),
    ]
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("the workspace root")
}

/// The files git tracks; without git (a source archive), every file but
/// `target/` and `.git/`.
fn tracked(root: &Path) -> Vec<PathBuf> {
    let out = Command::new("git").args(["ls-files", "-z"]).current_dir(root).output();
    if let Some(out) = out.ok().filter(|o| o.status.success() && !o.stdout.is_empty()) {
        return out
            .stdout
            .split(|&b| b == 0)
            .filter(|p| !p.is_empty())
            .map(|p| root.join(String::from_utf8_lossy(p).as_ref()))
            .collect();
    }
    let mut files = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            let name = entry.file_name();
            if entry.file_type().is_ok_and(|t| t.is_dir()) {
                if name != "target" && name != ".git" {
                    dirs.push(path);
                }
            } else {
                files.push(path);
            }
        }
    }
    files
}

/// Whether `word` stands in `text` as a word of its own: the capitals of a
/// citation inside an identifier (`KindSpec`, `SPECIAL`) are not one.
fn find_word(text: &[u8], word: &[u8]) -> Option<usize> {
    let is_word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let alphabetic = word.iter().all(u8::is_ascii_alphabetic);
    (0..text.len().saturating_sub(word.len() - 1)).find(|&i| {
        text[i..].starts_with(word)
            && (!alphabetic
                || ((i == 0 || !is_word(text[i - 1])) && text.get(i + word.len()).is_none_or(|&b| !is_word(b))))
    })
}

#[test]
fn no_file_points_outside_the_repository() {
    let root = root();
    let files = tracked(&root);
    assert!(files.len() > 50, "found only {} files under {}", files.len(), root.display());
    let patterns = forbidden();
    let mut found = Vec::new();
    for file in &files {
        let Ok(bytes) = std::fs::read(file) else { continue };
        for (pattern, why) in &patterns {
            if let Some(at) = find_word(&bytes, pattern.as_bytes()) {
                let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
                let shown = file.strip_prefix(&root).unwrap_or(file).display().to_string();
                found.push(format!("{shown}:{line}: `{pattern}` ({why})"));
            }
        }
    }
    assert!(
        found.is_empty(),
        "{} reference(s) to documents outside the repository:\n{}",
        found.len(),
        found.join("\n")
    );
}

#[test]
fn the_scan_finds_what_it_looks_for() {
    let spec = ["SP", "EC"].concat();
    assert!(find_word(format!("as {spec} §3 says").as_bytes(), spec.as_bytes()).is_some());
    assert!(find_word(format!("({spec}-style)").as_bytes(), spec.as_bytes()).is_some());
    assert!(find_word(b"KindSpec and SPECIAL", spec.as_bytes()).is_none());
    let up = [".", "./shared"].concat();
    assert_eq!(find_word(format!("see {up}/peers").as_bytes(), up.as_bytes()), Some(4));
}
