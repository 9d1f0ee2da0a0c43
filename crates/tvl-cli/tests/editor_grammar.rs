//! The VS Code extension's TextMate grammar (`editors/vscode/syntaxes/`) and
//! its test's expectations name the statement keywords and the built-in kinds
//! of the language; this test keeps those lists equal to the statement table
//! (`tvl_parser::statements`) and the registry's built-in kinds.
//!
//! The lists are generated: run
//!
//! ```text
//! TVL_UPDATE_GRAMMAR=1 cargo test -p tvl-cli --test editor_grammar
//! ```
//!
//! to rewrite them in place (the rest of each file, the regular expressions
//! around the lists included, is left as written); without the variable the
//! test fails with the lines that differ. The lists it keeps:
//!
//! - the grammar's `keyword` pattern: every statement keyword without a
//!   pattern of its own (a repository entry whose match begins
//!   `^\s*(WORD)\b`, such as `track` or `load`);
//! - the first `component` pattern: the built-in kinds, longest first;
//! - the second `component` pattern (a plugin kind: any other first word):
//!   the words it must not take, every reserved word (`KEYWORDS`);
//! - `KINDS` and `KEYWORDS` in `editors/vscode/test/grammar.test.js`.

use std::path::{Path, PathBuf};

use serde_json::Value;
use tvl_parser::statements::{KEYWORDS, STATEMENTS};
use tvl_parser::Registry;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const GRAMMAR: &str = "editors/vscode/syntaxes/tvl.tmLanguage.json";
const GRAMMAR_TEST: &str = "editors/vscode/test/grammar.test.js";

/// The built-in kinds, by the registry (not a copied list).
fn builtin_kinds() -> Vec<String> {
    Registry::builtin().kinds().filter(|k| k.is_builtin()).map(|k| k.name.clone()).collect()
}

/// `text` with the alternation that follows the first `open` (up to the next
/// `)`) replaced by `words` joined with `|`.
fn splice(text: &str, open: &str, words: &[&str]) -> Result<String, String> {
    let start = text.find(open).ok_or_else(|| format!("no `{open}` in {text:?}"))? + open.len();
    let end = start + text[start..].find(')').ok_or_else(|| format!("no `)` after `{open}` in {text:?}"))?;
    Ok(format!("{}{}{}", &text[..start], words.join("|"), &text[end..]))
}

/// The word a pattern is dedicated to: `^\s*(WORD)\b…`.
fn dedicated_word(pattern: &str) -> Option<&str> {
    let rest = pattern.strip_prefix("^\\s*(")?;
    let word = &rest[..rest.find(')')?];
    (!word.is_empty() && word.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')).then_some(word)
}

/// A JSON string's text as the file writes it (escaped, with its quotes).
fn json_string(s: &str) -> String {
    serde_json::to_string(s).expect("a string serialises")
}

/// The grammar's lists, regenerated: (old, new) pairs of JSON string values.
fn grammar_edits(grammar: &Value) -> Result<Vec<(String, String)>, String> {
    let repo = grammar["repository"].as_object().ok_or("the grammar has no `repository`")?;
    let mut dedicated = Vec::new();
    for (name, entry) in repo {
        if name == "keyword" || name == "component" {
            continue;
        }
        let pattern = entry["match"].as_str().or(entry["begin"].as_str()).unwrap_or("");
        if let Some(word) = dedicated_word(pattern) {
            if !STATEMENTS.iter().any(|s| s.keyword == word) {
                return Err(format!("the grammar's `{name}` pattern is for `{word}`, which is no statement keyword"));
            }
            dedicated.push(word.to_string());
        }
    }
    let keywords: Vec<&str> =
        STATEMENTS.iter().map(|s| s.keyword).filter(|k| !dedicated.iter().any(|d| d == k)).collect();
    let mut kinds = builtin_kinds();
    kinds.sort_by_key(|k| std::cmp::Reverse(k.len()));
    let kinds: Vec<&str> = kinds.iter().map(String::as_str).collect();

    let at = |path: &[&str], index: Option<usize>| -> Result<String, String> {
        let mut v = &repo[path[0]];
        for p in &path[1..] {
            v = &v[*p];
        }
        if let Some(i) = index {
            v = &v[i];
        }
        v["match"].as_str().map(str::to_string).ok_or_else(|| format!("no `match` at repository.{}", path.join(".")))
    };
    let keyword = at(&["keyword"], None)?;
    let kind = at(&["component", "patterns"], Some(0))?;
    let plugin_kind = at(&["component", "patterns"], Some(1))?;
    Ok(vec![
        (keyword.clone(), splice(&keyword, "^\\s*(", &keywords)?),
        (kind.clone(), splice(&kind, "^\\s*(", &kinds)?),
        (plugin_kind.clone(), splice(&plugin_kind, "(?!(?:", &KEYWORDS)?),
    ])
}

/// `const NAME = [...];` of the grammar test, regenerated.
fn js_list(name: &str, words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
    format!("const {name} = [{}];", quoted.join(", "))
}

/// `text` with each `(old, new)` applied; each `old` must occur exactly once.
fn apply(text: &str, edits: &[(String, String)], file: &str) -> Result<String, String> {
    let mut out = text.to_string();
    for (old, new) in edits {
        match out.matches(old.as_str()).count() {
            1 => out = out.replacen(old.as_str(), new, 1),
            n => return Err(format!("{file}: `{old}` occurs {n} times, not once")),
        }
    }
    Ok(out)
}

/// The lines of `new` that differ from `old`.
fn diff(old: &str, new: &str) -> String {
    let mut out = String::new();
    for (a, b) in old.lines().zip(new.lines()) {
        if a != b {
            out.push_str(&format!("- {a}\n+ {b}\n"));
        }
    }
    out
}

/// Each file's regenerated text.
fn regenerated() -> Vec<(PathBuf, String, String)> {
    let root = workspace();
    let path = root.join(GRAMMAR);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let grammar: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{GRAMMAR} is not JSON: {e}"));
    let edits: Vec<(String, String)> = grammar_edits(&grammar)
        .unwrap_or_else(|e| panic!("{GRAMMAR}: {e}"))
        .into_iter()
        .map(|(old, new)| (json_string(&old), json_string(&new)))
        .collect();
    let new = apply(&text, &edits, GRAMMAR).unwrap_or_else(|e| panic!("{e}"));
    let grammar_file = (path, text, new);

    let path = root.join(GRAMMAR_TEST);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let kinds = builtin_kinds();
    let kinds: Vec<&str> = kinds.iter().map(String::as_str).collect();
    let keywords: Vec<&str> = STATEMENTS.iter().map(|s| s.keyword).collect();
    let mut edits = Vec::new();
    for (name, words) in [("KINDS", &kinds), ("KEYWORDS", &keywords)] {
        let prefix = format!("const {name} = [");
        let line = text
            .lines()
            .find(|l| l.starts_with(&prefix))
            .unwrap_or_else(|| panic!("{GRAMMAR_TEST} has no line `{prefix}…];`"));
        edits.push((line.to_string(), js_list(name, words)));
    }
    let new = apply(&text, &edits, GRAMMAR_TEST).unwrap_or_else(|e| panic!("{e}"));
    vec![grammar_file, (path, text, new)]
}

#[test]
fn the_editor_grammar_lists_the_table_keywords_and_the_builtin_kinds() {
    let update = std::env::var_os("TVL_UPDATE_GRAMMAR").is_some_and(|v| v == "1");
    let mut stale = String::new();
    for (path, old, new) in regenerated() {
        if old == new {
            continue;
        }
        if update {
            std::fs::write(&path, &new).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        } else {
            stale.push_str(&format!("{}:\n{}", path.display(), diff(&old, &new)));
        }
    }
    assert!(
        stale.is_empty(),
        "the editor grammar is out of date with the statement table or the built-in kinds; run\n  \
         TVL_UPDATE_GRAMMAR=1 cargo test -p tvl-cli --test editor_grammar\nto rewrite it:\n{stale}"
    );
}

#[test]
fn splicing_replaces_only_the_alternation() {
    assert_eq!(splice(r"^\s*(a|b)\b(x)", r"^\s*(", &["c", "d"]).unwrap(), r"^\s*(c|d)\b(x)");
    assert_eq!(splice(r"^\s*(?!(?:a)\b)(y)", "(?!(?:", &["b", "c"]).unwrap(), r"^\s*(?!(?:b|c)\b)(y)");
    assert!(splice("no group", "(?!(?:", &["a"]).is_err());
    assert_eq!(dedicated_word(r"^\s*(track)\b(?:\s+x)?"), Some("track"));
    assert_eq!(dedicated_word(r"^\s*(a|b)\b"), None);
    assert_eq!(dedicated_word(r"\}"), None);
}
