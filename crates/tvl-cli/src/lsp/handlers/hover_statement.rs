//! Hover on a statement keyword, or on a word with a meaning inside a
//! statement (`against`, `log`, `table`, …): the statement table's forms,
//! meaning and place (`tvl_parser::statements`). The LSP only shows them.

use tvl_parser::statements::{Statement, StatementInfo};

/// The hover of the keyword `word` that starts a line; `None` when it is no
/// statement keyword.
pub fn keyword(word: &str) -> Option<String> {
    Statement::from_keyword(word).map(|s| describe(s.info()))
}

/// The hover of `word` inside the statement that the keyword `first` starts.
pub fn word(first: &str, word: &str) -> Option<String> {
    let w = Statement::from_keyword(first)?.info().word(word)?;
    Some(format!("**`{}`** — {}", w.word, w.doc))
}

/// A statement's forms, meaning and place, in Markdown (also the
/// documentation of its completion item).
pub fn describe(s: &StatementInfo) -> String {
    let forms: Vec<String> = s.forms().map(|f| format!("`{f}`")).collect();
    format!("{} — {}\n\n*Where:* {}", forms.join(" or "), s.doc, s.scope.describe())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_keyword_hovers_with_its_forms_and_place() {
        for s in tvl_parser::statements::STATEMENTS {
            let text = keyword(s.keyword).unwrap();
            assert!(text.starts_with(&format!("`{} ", s.keyword)), "{text}");
            assert!(text.contains(s.doc) && text.contains(s.scope.describe()), "{text}");
            for w in s.words {
                assert!(word(s.keyword, w.word).unwrap().contains(w.doc));
            }
        }
        assert_eq!(keyword("layer"), None, "a kind is no keyword");
        assert_eq!(word("compare", "log"), None);
    }
}
