//! What stands at a place in a document, from the text of its line (which may
//! not parse yet: editors ask while the user types) and from the syntax tree
//! of the rest of the file.

use tvl_parser::syntax::{self, Ident, Item, LogicalLine, StmtKind, SyntaxTree, TrackBlock};
use tvl_parser::Span;

/// A word of a statement: a run of non-blank characters (a quoted string is one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token<'a> {
    pub text: &'a str,
    pub span: Span,
}

/// The logical line (continuations joined) around an offset, cut into words.
#[derive(Debug, Clone)]
pub struct LineAt<'a> {
    /// The words before any comment.
    pub tokens: Vec<Token<'a>>,
    /// Where the line's comment starts, if it has one.
    pub comment: Option<usize>,
    pub offset: usize,
}

impl<'a> LineAt<'a> {
    /// The logical line holding `offset`.
    pub fn new(text: &'a str, offset: usize) -> Self {
        let offset = offset.min(text.len());
        let (lines, _) = syntax::logical_lines(text);
        let i = lines.partition_point(|l| l.start <= offset);
        let line = match i.checked_sub(1).map(|i| lines[i]) {
            Some(l) if offset <= l.end => l,
            // Past the last line, or on the empty line after a final newline.
            _ => LogicalLine { start: offset, end: offset },
        };
        let (tokens, comment) = tokenize(text, line);
        LineAt { tokens, comment, offset }
    }

    pub fn in_comment(&self) -> bool {
        self.comment.is_some_and(|c| self.offset > c)
    }

    /// The word the offset is in or touches (its end counts), if any.
    pub fn token_at(&self) -> Option<(usize, Token<'a>)> {
        self.tokens.iter().copied().enumerate().find(|(_, t)| t.span.start <= self.offset && self.offset <= t.span.end)
    }

    /// For hover: the word under the offset (its end does not count unless
    /// nothing else is there).
    pub fn token_under(&self) -> Option<(usize, Token<'a>)> {
        self.tokens
            .iter()
            .copied()
            .enumerate()
            .find(|(_, t)| t.span.start <= self.offset && self.offset < t.span.end)
            .or_else(|| self.token_at())
    }

    /// The index of the word being typed at the offset: the word it touches,
    /// or the next word when the offset stands in blank space.
    pub fn index_at(&self) -> usize {
        match self.token_at() {
            Some((i, _)) => i,
            None => self.tokens.iter().filter(|t| t.span.end < self.offset).count(),
        }
    }

    /// The part of the word at the offset that lies before it (what the user
    /// typed so far), with its start.
    pub fn typed(&self) -> (&'a str, usize) {
        match self.token_at() {
            Some((_, t)) => (&t.text[..self.offset - t.span.start], t.span.start),
            None => ("", self.offset),
        }
    }

    pub fn first(&self) -> Option<&'a str> {
        self.tokens.first().map(|t| t.text)
    }
}

fn tokenize(text: &str, line: LogicalLine) -> (Vec<Token<'_>>, Option<usize>) {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = line.start;
    let end = line.end.min(text.len());
    while i < end {
        let b = bytes[i];
        if b == b'#' {
            return (tokens, Some(i));
        }
        if b.is_ascii_whitespace() || (b == b'\\' && bytes.get(i + 1).is_some_and(|c| *c == b'\n' || *c == b'\r')) {
            i += 1;
            continue;
        }
        let start = i;
        let mut in_string = false;
        while i < end {
            let c = bytes[i];
            let continuation = c == b'\\' && bytes.get(i + 1).is_some_and(|c| *c == b'\n' || *c == b'\r');
            if c == b'"' {
                in_string = !in_string;
            } else if !in_string && (c.is_ascii_whitespace() || c == b'#' || continuation) {
                break;
            }
            i += 1;
        }
        // `i` stops on ASCII bytes only, so it is a character boundary.
        tokens.push(Token { text: &text[start..i], span: Span::new(start, i) });
    }
    (tokens, None)
}

/// The innermost track block whose header or body holds the offset (an
/// unclosed block runs to the end of the file).
pub fn enclosing_track(tree: &SyntaxTree, offset: usize) -> Option<&TrackBlock> {
    let mut items: &[Item] = &tree.items;
    let mut found = None;
    loop {
        let inner = items.iter().find_map(|i| match i {
            Item::Track(t) if t.header.start <= offset && t.close.is_none_or(|c| offset < c.end) => Some(t),
            _ => None,
        });
        match inner {
            Some(t) => {
                found = Some(t);
                items = &t.body;
            }
            None => return found,
        }
    }
}

/// The components of a track: (kind, name), top to bottom.
pub fn components(track: &TrackBlock) -> impl Iterator<Item = (&Ident, &Ident)> {
    track.body.iter().filter_map(|i| match i {
        Item::Stmt(s) => match &s.kind {
            StmtKind::Component { kind, name, .. } => Some((kind, name)),
            _ => None,
        },
        Item::Track(_) => None,
    })
}

/// The tracks at the top of the file.
pub fn tracks(tree: &SyntaxTree) -> impl Iterator<Item = &TrackBlock> {
    tree.items.iter().filter_map(|i| match i {
        Item::Track(t) => Some(t),
        Item::Stmt(_) => None,
    })
}

/// The length of the number a word starts with (the grammar's `number`
/// rule), 0 if it starts with none.
pub fn number_prefix(word: &str) -> usize {
    let b = word.as_bytes();
    let mut i = 0;
    if matches!(b.first(), Some(b'+' | b'-')) {
        i += 1;
    }
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i > s
    };
    let int = digits(&mut i);
    let mut frac = false;
    if i < b.len() && b[i] == b'.' && b.get(i + 1) != Some(&b'.') {
        let mut j = i + 1;
        frac = digits(&mut j);
        if int || frac {
            i = j;
        }
    }
    if !int && !frac {
        return 0;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if matches!(b.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if digits(&mut j) {
            i = j;
        }
    }
    i
}

/// Largest document the server analyses, bytes: a check takes 25–80 bytes of
/// memory per byte of text (docs/performance.md), and the server re-checks on
/// every edit.
pub const MAX_DOCUMENT: usize = 4 << 20;

/// Check a document within the editor's limits ([`tvl_parser::Limits::EDITOR`]:
/// a tenth of the command line's elements and memory), so that no file can
/// make the server allocate without bound: an oversized document or model is
/// a `tvl::too_large` diagnostic, never a dead server.
pub fn check_document(
    text: &str,
    registry: &tvl_parser::Registry,
    plugins: tvl_parser::Plugins<'_>,
    dir: Option<&std::path::Path>,
) -> tvl_parser::Checked {
    if text.len() > MAX_DOCUMENT {
        let d = tvl_parser::Diagnostic::new(
            tvl_parser::Code::TooLarge,
            Span::new(0, 0),
            format!(
                "the document has {}, more than the {} the editor analyses",
                tvl_parser::budget::bytes(text.len() as f64),
                tvl_parser::budget::bytes(MAX_DOCUMENT as f64)
            ),
        )
        .with_label("not analysed")
        .with_help("run `tvl check` on the saved file (it reads up to 12 MB), or split the file");
        return tvl_parser::Checked {
            model: None,
            diagnostics: vec![d],
            sources: Vec::new(),
            tree: SyntaxTree::default(),
            registry: registry.clone(),
        };
    }
    tvl_parser::check_limited(text, registry, plugins, dir, crate::files::allowed_paths(), &tvl_parser::Limits::EDITOR)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_of_a_continued_line() {
        let text = "track t {\n  layer b thickness=1 \\\n   rho=2 # c\n}\n";
        let at = LineAt::new(text, text.find("rho").unwrap() + 1);
        let words: Vec<&str> = at.tokens.iter().map(|t| t.text).collect();
        assert_eq!(words, ["layer", "b", "thickness=1", "rho=2"]);
        assert_eq!(at.index_at(), 3);
        assert_eq!(at.typed().0, "r");
        assert!(!at.in_comment());
    }

    #[test]
    fn blank_space_starts_a_new_word() {
        let text = "  load ";
        let at = LineAt::new(text, text.len());
        assert_eq!(at.index_at(), 1);
        assert_eq!(at.typed(), ("", text.len()));
    }

    #[test]
    fn numbers() {
        assert_eq!(number_prefix("200MPa"), 3);
        assert_eq!(number_prefix("-1.5e3kN"), 6);
        assert_eq!(number_prefix("1e"), 1);
        assert_eq!(number_prefix(".5"), 2);
        assert_eq!(number_prefix("10..20"), 2);
        assert_eq!(number_prefix("abc"), 0);
    }

    #[test]
    fn innermost_track() {
        let text = "track a {\n  mass m mass=1\n}\ntrack b {\n  mass n mass=1\n";
        let (tree, _) = syntax::parse(text);
        let t = enclosing_track(&tree, text.find("n mass").unwrap()).unwrap();
        assert_eq!(t.name.as_ref().unwrap().text, "b");
        assert!(enclosing_track(&tree, text.find('}').unwrap() + 1).is_none());
    }
}
