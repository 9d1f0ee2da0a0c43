//! The language reference must not fall behind the code: every diagnostic code,
//! every built-in kind and every parameter of each kind (and of `spread`,
//! `load` and `frequency`) must be documented in `docs/language.md`.

use tvl_parser::registry::{builtin_kinds, KindSchema};
use tvl_parser::{Code, Registry, MAX_GRID_POINTS};

fn reference() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/language.md");
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"))
}

/// The text of the section whose heading line is exactly `heading`, up to the
/// next heading of the same or a higher level.
fn section<'a>(doc: &'a str, heading: &str) -> Option<&'a str> {
    let level = heading.chars().take_while(|&c| c == '#').count();
    let mut start = None;
    let mut offset = 0;
    for line in doc.split_inclusive('\n') {
        let trimmed = line.trim_end();
        if let Some(s) = start {
            let hashes = trimmed.chars().take_while(|&c| c == '#').count();
            if hashes > 0 && hashes <= level && trimmed[hashes..].starts_with(' ') {
                return Some(&doc[s..offset]);
            }
        } else if trimmed == heading {
            start = Some(offset + line.len());
        }
        offset += line.len();
    }
    start.map(|s| &doc[s..])
}

/// Every parameter of `schema` is named, in backticks, in its section.
fn params_documented(doc: &str, heading: &str, schema: &KindSchema, missing: &mut Vec<String>) {
    let Some(text) = section(doc, heading) else {
        missing.push(format!("no section `{heading}`"));
        return;
    };
    for p in &schema.params {
        if !text.contains(&format!("`{}`", p.name)) {
            missing.push(format!("parameter `{}` of `{}` (section `{heading}`)", p.name, schema.name));
        }
    }
}

#[test]
fn every_diagnostic_code_has_a_section() {
    let doc = reference();
    let missing: Vec<&str> =
        Code::ALL.iter().map(Code::as_str).filter(|code| section(&doc, &format!("#### `{code}`")).is_none()).collect();
    assert!(missing.is_empty(), "docs/language.md has no `#### `CODE`` section for: {missing:?}");
}

#[test]
fn every_builtin_kind_and_parameter_is_documented() {
    let doc = reference();
    let registry = Registry::builtin();
    let mut missing = Vec::new();
    for kind in builtin_kinds() {
        let schema = registry.get(kind).unwrap_or_else(|| panic!("built-in kind `{kind}` is not registered"));
        params_documented(&doc, &format!("### `{kind}`"), schema, &mut missing);
    }
    params_documented(&doc, "### `spread`", registry.spread_schema(), &mut missing);
    params_documented(&doc, "### `load`", registry.load_schema(), &mut missing);
    params_documented(&doc, "### `frequency`", registry.frequency_schema(), &mut missing);
    assert!(missing.is_empty(), "docs/language.md does not document: {missing:#?}");
}

#[test]
fn the_grid_limit_is_stated() {
    let doc = reference();
    let digits = MAX_GRID_POINTS.to_string();
    // 2000000 written plainly or with thin/normal spaces as thousands separators.
    let spaced: String = digits
        .chars()
        .rev()
        .collect::<Vec<_>>()
        .chunks(3)
        .map(|c| c.iter().rev().collect::<String>())
        .rev()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        doc.contains(&digits) || doc.contains(&spaced),
        "docs/language.md does not state the grid limit of {MAX_GRID_POINTS} points"
    );
}

#[test]
fn the_section_finder_works() {
    let doc = "## A\n### `mass`\nx `mass`\n### `mass_spring`\ny `k`\n## B\n";
    assert_eq!(section(doc, "### `mass`"), Some("x `mass`\n"));
    assert_eq!(section(doc, "### `mass_spring`"), Some("y `k`\n"));
    assert_eq!(section(doc, "### `mat`"), None);
    assert_eq!(section(doc, "## B"), Some(""));
}

/// Every statement of the table (`tvl_parser::statements`) is named where §1
/// says which statement a line is, has its own `###` section, and has a row
/// in the table of §2 whose "where" agrees with its scope.
#[test]
fn every_statement_is_documented_where_the_table_says() {
    use tvl_parser::statements::{Scope, STATEMENTS};
    let doc = reference();
    let first_word = &doc[doc.find("**Which statement a line is**").expect("§1 says which statement a line is")..];
    let first_word = &first_word[..first_word.find("\n\n").unwrap_or(first_word.len())];
    // §2 up to §3 (`section` would stop at a `# comment` in a code block).
    let start = doc.find("\n## 2. Statements\n").expect("a section `## 2. Statements`");
    let statements = &doc[start..start + doc[start..].find("\n## 3. ").expect("a section `## 3.`")];
    let mut missing = Vec::new();
    for s in STATEMENTS {
        let kw = format!("`{}`", s.keyword);
        if !first_word.contains(&kw) {
            missing.push(format!("{kw} in §1, \"Which statement a line is\""));
        }
        let heading = statements.lines().any(|l| l.starts_with("### ") && l.contains(&kw));
        if !heading {
            missing.push(format!("a `### ` heading naming {kw}"));
        }
        let rows: Vec<&str> = statements
            .lines()
            .filter(|l| {
                l.starts_with("| ") && l.split(" | ").next().is_some_and(|c| c.contains(&format!("`{} ", s.keyword)))
            })
            .collect();
        if rows.is_empty() {
            missing.push(format!("a row of the §2 table for {kw}"));
        }
        for row in rows {
            let place = row.split(" | ").nth(1).unwrap_or("");
            let (top, track) = (place.contains("top level"), place.contains("in a track"));
            let agrees = match s.scope {
                Scope::TopLevel => top && !track,
                Scope::Track => track && !top,
                Scope::Both => top && track,
            };
            if !agrees {
                missing.push(format!("{kw}: the §2 row says `{place}`, the table {:?}", s.scope));
            }
        }
    }
    assert!(missing.is_empty(), "docs/language.md and the statement table disagree: {missing:#?}");
}
