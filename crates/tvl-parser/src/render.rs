//! Rendering diagnostics: human (miette's graphical report) and JSON (docs/outputs.md, docs/schema/check.schema.json).

use std::borrow::Cow;
use std::fmt;

use miette::{
    GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteError, MietteSpanContents, SourceCode, SourceSpan,
    SpanContents,
};
use serde::Serialize;

use crate::diagnostic::{line_column, Diagnostic, Severity};

/// A diagnostic with its source, as miette wants it.
struct Report<'a> {
    diag: &'a Diagnostic,
    source: Source,
}

/// The named source text. miette 7 counts the column of the `file:line:col`
/// header in bytes; docs/language.md promises characters (as [`line_column`] counts), so
/// this source hands miette the character column.
struct Source {
    name: String,
    text: String,
}

impl SourceCode for Source {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let inner = self.text.read_span(span, context_lines_before, context_lines_after)?;
        // miette gives a non-zero column only for the span's own line (no
        // context before); that is the one to recount.
        let column = if inner.column() == 0 {
            0
        } else {
            let (_, col) = line_column(&self.text, span.offset());
            col - 1
        };
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            inner.data(),
            *inner.span(),
            inner.line(),
            column,
            inner.line_count(),
        )))
    }
}

impl fmt::Debug for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&escape_controls(&self.diag.message))
    }
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&escape_controls(&self.diag.message))
    }
}

impl std::error::Error for Report<'_> {}

impl miette::Diagnostic for Report<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(self.diag.code.as_str()))
    }
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diag.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }
    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.diag.help.as_ref().map(|h| Box::new(escape_controls(h)) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        Some(&self.source)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let label = self.diag.label.as_deref().map(|l| escape_controls(l).into_owned());
        let primary = LabeledSpan::new_primary_with_span(label, self.diag.span);
        let related = self
            .diag
            .related
            .iter()
            .map(|(s, t)| LabeledSpan::new_with_span(Some(escape_controls(t).into_owned()), *s));
        Some(Box::new(std::iter::once(primary).chain(related)))
    }
}

/// How to draw a human report.
#[derive(Debug, Clone, Copy)]
pub struct Style {
    pub color: bool,
    pub unicode: bool,
    pub width: usize,
}

impl Style {
    /// Fixed width, no colour: for snapshots and logs.
    pub fn plain() -> Self {
        Style { color: false, unicode: true, width: 100 }
    }
}

/// Render one diagnostic as miette draws it: file, line and column, the source
/// underlined, the message and the help.
pub fn human(diag: &Diagnostic, file: &str, source: &str, style: Style) -> String {
    let theme = match (style.unicode, style.color) {
        (true, true) => GraphicalTheme::unicode(),
        (true, false) => GraphicalTheme::unicode_nocolor(),
        (false, true) => GraphicalTheme::ascii(),
        (false, false) => GraphicalTheme::none(),
    };
    let handler = GraphicalReportHandler::new_themed(theme).with_width(style.width).with_context_lines(1);
    // miette draws a lone `\r` (old Mac line ends) as part of the line; the
    // parser and `line_column` end a line there. The same byte as `\n` keeps
    // every span valid.
    let text = inert_source(&lone_cr_to_lf(source));
    let report = Report { diag, source: Source { name: escape_controls(file).into_owned(), text } };
    let mut out = String::new();
    if handler.render_report(&mut out, &report).is_err() {
        out = format!("{}: {}\n", diag.code, escape_controls(&diag.message));
    }
    out
}

/// Whether `c` could steer a terminal: the C0 and C1 control characters
/// (ESC, CSI, BEL, backspace, …) and DEL, but not the tab and line ends a
/// text is made of; and the bidirectional overrides and isolates, which
/// reorder what is shown.
fn is_hazard(c: char) -> bool {
    (c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
        || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `s` with every character that could steer a terminal (and a carriage
/// return, which would overwrite the line) written as an escape, `\u{1b}`:
/// for messages, labels, help and names shown to a person. The text of a
/// diagnostic stays as it is (`--format json` carries it unchanged); this is
/// applied where it is drawn.
pub fn escape_controls(s: &str) -> Cow<'_, str> {
    if !s.chars().any(|c| is_hazard(c) || c == '\r') {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if is_hazard(c) || c == '\r' {
            out.push_str(&c.escape_unicode().to_string());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// The source as drawn under a diagnostic: each character that could steer a
/// terminal replaced by `?`s or `\u{fffd}` of the same length in bytes, so
/// every span stays where it was.
fn inert_source(source: &str) -> String {
    if !source.chars().any(is_hazard) {
        return source.to_string();
    }
    source
        .chars()
        .map(|c| {
            if !is_hazard(c) {
                return Cow::Owned(c.to_string());
            }
            match c.len_utf8() {
                1 => Cow::Borrowed("?"),
                2 => Cow::Borrowed("??"),
                3 => Cow::Borrowed("\u{fffd}"),
                _ => Cow::Borrowed("????"),
            }
        })
        .collect()
}

fn lone_cr_to_lf(source: &str) -> String {
    if !source.contains('\r') {
        return source.to_string();
    }
    let bytes = source.as_bytes();
    let mut out = String::with_capacity(source.len());
    for (i, c) in source.char_indices() {
        out.push(if c == '\r' && bytes.get(i + 1) != Some(&b'\n') { '\n' } else { c });
    }
    out
}

#[derive(Debug, Clone, Serialize)]
pub struct JsonSpan {
    pub offset: usize,
    pub length: usize,
}

/// One entry of `tvl check --format json` (docs/schema/check.schema.json).
#[derive(Debug, Clone, Serialize)]
pub struct JsonDiagnostic {
    pub code: String,
    pub severity: Severity,
    pub message: String,
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub span: JsonSpan,
    pub help: Option<String>,
}

pub fn json(diag: &Diagnostic, file: &str, source: &str) -> JsonDiagnostic {
    json_at(diag, file, line_column(source, diag.span.start))
}

/// [`json`] for every diagnostic of one file, with one line index.
pub fn json_all(diags: &[Diagnostic], file: &str, source: &str) -> Vec<JsonDiagnostic> {
    let index = crate::diagnostic::LineIndex::new(source);
    diags.iter().map(|d| json_at(d, file, index.line_column(d.span.start))).collect()
}

fn json_at(diag: &Diagnostic, file: &str, (line, column): (usize, usize)) -> JsonDiagnostic {
    JsonDiagnostic {
        code: diag.code.as_str().to_string(),
        severity: diag.severity,
        message: diag.message.clone(),
        file: file.to_string(),
        line,
        column,
        span: JsonSpan { offset: diag.span.start, length: diag.span.len() },
        help: diag.help.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostic::{Code, Span};

    #[test]
    fn control_characters_never_reach_the_terminal() {
        // ESC sequences, BEL, a C1 CSI, a bidi override and a lone CR, in the
        // source, the message, the label, the help, a related label and the name.
        let source = "# \u{1b}[2J\u{1b}]0;title\u{7}\ntrack t\u{9b}31m {\n  mass m \u{202e}mass=1kg\r\n}\n";
        let start = source.find("track").unwrap();
        let d = Diagnostic::new(Code::Syntax, Span::new(start, start + 9), "bad \u{1b}[31mname\r")
            .with_label("here \u{1b}[1m")
            .with_related(Span::new(0, 3), "and \u{7} here")
            .with_help("help \u{1b}[0m");
        let out = human(&d, "f\u{1b}[8m.tvl", source, Style::plain());
        assert!(!out.chars().any(|c| c.is_control() && c != '\n'), "{out:?}");
        assert!(!out.contains('\u{202e}'), "{out:?}");
        assert!(out.contains("bad \\u{1b}[31mname\\u{d}"), "{out}");
        assert!(out.contains("help \\u{1b}[0m"), "{out}");
        assert!(out.contains("f\\u{1b}[8m.tvl"), "{out}");
        // The spans still point where they did.
        assert!(out.contains("track t??31m {"), "{out}");
    }

    #[test]
    fn plain_text_is_borrowed_unchanged() {
        assert!(matches!(escape_controls("kind `x`: ok\ttab"), Cow::Borrowed(_)));
        assert_eq!(escape_controls("a\u{1b}b"), "a\\u{1b}b");
    }
}
