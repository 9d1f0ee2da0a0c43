//! Diagnostics: one type for errors and warnings, with a stable code, a byte
//! span, a message, an optional label and help line, and related spans.
//! Rendering (miette, JSON) works from this type alone.

use std::fmt;

use serde::Serialize;

/// A byte range `start..end` in the source text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end: end.max(start) }
    }
    pub fn len(&self) -> usize {
        self.end - self.start
    }
    pub fn is_empty(&self) -> bool {
        self.start == self.end
    }
    /// The smallest span covering both.
    pub fn join(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
}

impl From<Span> for miette::SourceSpan {
    fn from(s: Span) -> Self {
        (s.start, s.len()).into()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// The stable diagnostic codes (docs/language.md, "Diagnostics").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Code {
    Syntax,
    Unit,
    Dimension,
    UnknownKind,
    UnknownParam,
    MissingParam,
    DuplicateParam,
    ConflictingParams,
    Range,
    DuplicateName,
    UnknownName,
    Structure,
    Frequency,
    Plugin,
    Singular,
    /// A solve left the floating-point range: a response, or the dynamic
    /// stiffness of a damped component (so no resonance), beyond about 1.8e308.
    Overflow,
    /// The work or memory a file asks for is above a documented limit
    /// (crate::budget).
    TooLarge,
    /// `damp` above 0.5.
    WarnHighDamping,
    /// A `layer` with `rho` below 1 kg/m³ (the paper's "nearly massless ballast").
    WarnNearlyMassless,
    /// A plugin component that was not checked because plugins were not loaded.
    WarnPluginNotLoaded,
    /// A `choose` that lists one value (or one alternative) twice.
    WarnDuplicateChoice,
    /// A band the frequency grid covers only in part: its value is the mean
    /// over the covered part.
    WarnPartialBand,
    /// Two compared tracks excited at different nodes or by loads of a
    /// different shape: the insertion loss compares different excitations.
    WarnDifferentExcitation,
    /// A value outside its parameter's typical range, or a model whose values
    /// are each fine but cannot be meant together (a chain deeper than 20 m).
    WarnImplausible,
}

impl Code {
    pub const ALL: [Code; 24] = [
        Code::Syntax,
        Code::Unit,
        Code::Dimension,
        Code::UnknownKind,
        Code::UnknownParam,
        Code::MissingParam,
        Code::DuplicateParam,
        Code::ConflictingParams,
        Code::Range,
        Code::DuplicateName,
        Code::UnknownName,
        Code::Structure,
        Code::Frequency,
        Code::Plugin,
        Code::Singular,
        Code::Overflow,
        Code::TooLarge,
        Code::WarnHighDamping,
        Code::WarnNearlyMassless,
        Code::WarnPluginNotLoaded,
        Code::WarnDuplicateChoice,
        Code::WarnPartialBand,
        Code::WarnDifferentExcitation,
        Code::WarnImplausible,
    ];

    pub fn as_str(&self) -> &'static str {
        match self {
            Code::Syntax => "tvl::syntax",
            Code::Unit => "tvl::unit",
            Code::Dimension => "tvl::dimension",
            Code::UnknownKind => "tvl::unknown_kind",
            Code::UnknownParam => "tvl::unknown_param",
            Code::MissingParam => "tvl::missing_param",
            Code::DuplicateParam => "tvl::duplicate_param",
            Code::ConflictingParams => "tvl::conflicting_params",
            Code::Range => "tvl::range",
            Code::DuplicateName => "tvl::duplicate_name",
            Code::UnknownName => "tvl::unknown_name",
            Code::Structure => "tvl::structure",
            Code::Frequency => "tvl::frequency",
            Code::Plugin => "tvl::plugin",
            Code::Singular => "tvl::singular",
            Code::Overflow => "tvl::overflow",
            Code::TooLarge => "tvl::too_large",
            Code::WarnHighDamping => "tvl::warning::high_damping",
            Code::WarnNearlyMassless => "tvl::warning::nearly_massless",
            Code::WarnPluginNotLoaded => "tvl::warning::plugin_not_loaded",
            Code::WarnDuplicateChoice => "tvl::warning::duplicate_choice",
            Code::WarnPartialBand => "tvl::warning::partial_band",
            Code::WarnDifferentExcitation => "tvl::warning::different_excitation",
            Code::WarnImplausible => "tvl::warning::implausible",
        }
    }

    pub fn is_warning(&self) -> bool {
        self.as_str().starts_with("tvl::warning::")
    }
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// One problem in a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    pub code: Code,
    pub severity: Severity,
    pub message: String,
    pub span: Span,
    /// Text shown under the underline (defaults to a short form of the message).
    pub label: Option<String>,
    pub help: Option<String>,
    /// Other places worth showing, e.g. the first definition of a duplicate name.
    pub related: Vec<(Span, String)>,
}

impl Diagnostic {
    pub fn new(code: Code, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            code,
            severity: if code.is_warning() { Severity::Warning } else { Severity::Error },
            message: message.into(),
            span,
            label: None,
            help: None,
            related: Vec::new(),
        }
    }
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
    pub fn with_help_opt(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
    pub fn with_related(mut self, span: Span, text: impl Into<String>) -> Self {
        self.related.push((span, text.into()));
        self
    }
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// 1-based line and column (in Unicode characters) of a byte offset. Lines
/// end at `\n`, `\r\n` or a lone `\r`, as the parser and miette count them.
pub fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(source.len());
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &source.as_bytes()[..offset];
    let mut line = 1;
    let mut line_start = 0;
    for (i, &b) in before.iter().enumerate() {
        let lone_cr = b == b'\r' && source.as_bytes().get(i + 1) != Some(&b'\n');
        if b == b'\n' || lone_cr {
            line += 1;
            line_start = i + 1;
        }
    }
    let column = source[line_start..offset].chars().count() + 1;
    (line, column)
}

/// Line starts of a text, for many [`line_column`] look-ups: a binary search
/// for the line, and for an ASCII line the column without counting, so that
/// thousands of diagnostics on one megabyte-long line stay linear.
#[derive(Debug, Clone)]
pub struct LineIndex<'a> {
    source: &'a str,
    /// (start byte, whether the line is ASCII).
    lines: Vec<(usize, bool)>,
}

impl<'a> LineIndex<'a> {
    pub fn new(source: &'a str) -> Self {
        let bytes = source.as_bytes();
        let mut lines = Vec::new();
        let mut start = 0;
        let mut ascii = true;
        for (i, &b) in bytes.iter().enumerate() {
            let lone_cr = b == b'\r' && bytes.get(i + 1) != Some(&b'\n');
            if b == b'\n' || lone_cr {
                lines.push((start, ascii));
                start = i + 1;
                ascii = true;
            } else if !b.is_ascii() {
                ascii = false;
            }
        }
        lines.push((start, ascii));
        LineIndex { source, lines }
    }

    /// The same as [`line_column`].
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(self.source.len());
        while !self.source.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.lines.partition_point(|&(s, _)| s <= offset).max(1) - 1;
        let (start, ascii) = self.lines[line];
        let column = if ascii { offset - start } else { self.source[start..offset].chars().count() } + 1;
        (line + 1, column)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_index_agrees_with_line_column() {
        let s = "a\r\nbé\rcc\n\nd µ x\n";
        let idx = LineIndex::new(s);
        for o in 0..=s.len() {
            assert_eq!(idx.line_column(o), line_column(s, o), "offset {o}");
        }
    }

    #[test]
    fn columns_count_characters() {
        let s = "# äö\nlayer µ x";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, s.find('x').unwrap()), (2, 9));
    }

    #[test]
    fn lines_end_at_crlf_and_lone_cr() {
        let s = "a\r\nb\rc\nd";
        assert_eq!(line_column(s, s.find('b').unwrap()), (2, 1));
        assert_eq!(line_column(s, s.find('c').unwrap()), (3, 1));
        assert_eq!(line_column(s, s.find('d').unwrap()), (4, 1));
        // An offset on the `\n` of a `\r\n` is still on the line it ends.
        assert_eq!(line_column(s, 2), (1, 3));
    }
}
