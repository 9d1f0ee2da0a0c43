//! Text → syntax tree with byte spans.
//!
//! Parsing never fails outright: every logical line is parsed on its own, a line
//! that does not parse becomes a `tvl::syntax` diagnostic and parsing goes on at
//! the next statement. Track blocks are assembled afterwards from `track … {`
//! and `}` lines with an explicit stack, so deep nesting cannot overflow the
//! call stack.

use pest::error::InputLocation;
use pest::iterators::Pair;
use pest::Parser as _;

use crate::diagnostic::{Code, Diagnostic, Span};

#[derive(pest_derive::Parser)]
#[grammar = "grammar.pest"]
struct LineParser;

/// A name with its place.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ident {
    pub text: String,
    pub span: Span,
}

/// A number glued to an optional unit: `200MPa`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Quantity {
    pub number: String,
    pub number_span: Span,
    pub unit: Option<Ident>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Value {
    Quantity(Quantity),
    Name(Ident),
    Str(Ident),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Quantity(q) => q.span,
            Value::Name(i) | Value::Str(i) => i.span,
        }
    }
}

/// `key=value`, or a bare flag such as `log`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Opt {
    pub key: Ident,
    pub value: Option<Value>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RangeAst {
    pub from: Quantity,
    pub to: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StmtKind {
    Version { number: Ident },
    Frequency { range: RangeAst, options: Vec<Opt> },
    Bands { kind: Ident, range: RangeAst },
    Plugin { path: Ident },
    Spread { options: Vec<Opt> },
    Load { target: Ident, amplitude: Quantity, options: Vec<Opt> },
    Compare { tracks: Vec<Ident>, reference: Ident },
    Sweep { component: Ident, param: Ident, range: RangeAst, options: Vec<Opt> },
    Component { kind: Ident, name: Ident, params: Vec<Opt> },
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stmt {
    pub kind: StmtKind,
    /// The whole statement, without trailing comment.
    pub span: Span,
}

/// `track NAME { … }`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrackBlock {
    /// `None` when the header line did not parse (the block is still kept so
    /// its body is checked and its `}` matched).
    pub name: Option<Ident>,
    pub header: Span,
    pub body: Vec<Item>,
    pub close: Option<Span>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
#[allow(clippy::large_enum_variant)] // statements dominate; boxing them buys nothing here
pub enum Item {
    Stmt(Stmt),
    Track(TrackBlock),
}

/// A comment, kept for the formatter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    pub span: Span,
    /// Whether code stands before it on the same line.
    pub trailing: bool,
}

#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SyntaxTree {
    pub items: Vec<Item>,
    pub comments: Vec<Comment>,
}

/// One logical line: `start..end` in the source, without its final newline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogicalLine {
    pub start: usize,
    pub end: usize,
}

/// Cut the source into logical lines: a `\` right before a line break joins the
/// next physical line (outside comments and strings). Comments are collected.
pub fn logical_lines(source: &str) -> (Vec<LogicalLine>, Vec<Comment>) {
    let bytes = source.as_bytes();
    let mut lines = Vec::new();
    let mut comments = Vec::new();
    let mut start = 0;
    let mut i = 0;
    let mut in_string = false;
    let mut comment_start: Option<usize> = None;
    let mut code_on_line = false;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\n' || b == b'\r' {
            if let Some(cs) = comment_start.take() {
                comments.push(Comment { span: Span::new(cs, i), trailing: code_on_line });
            }
            in_string = false;
            code_on_line = false;
            let nl_len = if b == b'\r' && bytes.get(i + 1) == Some(&b'\n') { 2 } else { 1 };
            let continued = i > start && bytes[i - 1] == b'\\' && !in_comment_at(bytes, start, i - 1);
            if !continued {
                lines.push(LogicalLine { start, end: i });
                start = i + nl_len;
            }
            i += nl_len;
            continue;
        }
        if comment_start.is_none() {
            if b == b'"' {
                in_string = !in_string;
            } else if b == b'#' && !in_string {
                comment_start = Some(i);
            } else if !b.is_ascii_whitespace() && b != b'\\' {
                code_on_line = true;
            }
        }
        i += 1;
    }
    if let Some(cs) = comment_start {
        comments.push(Comment { span: Span::new(cs, bytes.len()), trailing: code_on_line });
    }
    if start < bytes.len() {
        lines.push(LogicalLine { start, end: bytes.len() });
    }
    (lines, comments)
}

/// Whether byte `pos` lies inside a comment of the physical line segment that
/// starts at or after `from`.
fn in_comment_at(bytes: &[u8], from: usize, pos: usize) -> bool {
    let seg_start = bytes[from..pos].iter().rposition(|&b| b == b'\n' || b == b'\r').map_or(from, |p| from + p + 1);
    let mut in_string = false;
    for &b in &bytes[seg_start..pos] {
        match b {
            b'"' => in_string = !in_string,
            b'#' if !in_string => return true,
            _ => {}
        }
    }
    false
}

/// The statement keywords, which choose the rule a line is parsed with.
pub const KEYWORDS: [&str; 10] =
    ["tvl", "frequency", "bands", "plugin", "track", "spread", "load", "compare", "sweep", "against"];

/// Parse a whole file.
pub fn parse(source: &str) -> (SyntaxTree, Vec<Diagnostic>) {
    let (lines, comments) = logical_lines(source);
    let mut diags = Vec::new();
    // Flat list of line events, then blocks.
    #[allow(clippy::large_enum_variant)]
    enum Event {
        Stmt(Stmt),
        Open(Option<Ident>, Span),
        Close(Span),
    }
    let mut events = Vec::new();
    for line in lines {
        let text = &source[line.start..line.end];
        let Some(first) = first_word(text) else {
            continue;
        };
        let rule = match first {
            "}" => Rule::close_line,
            "tvl" => Rule::version_line,
            "frequency" => Rule::frequency_line,
            "bands" => Rule::bands_line,
            "plugin" => Rule::plugin_line,
            "track" => Rule::track_line,
            "spread" => Rule::spread_line,
            "load" => Rule::load_line,
            "compare" => Rule::compare_line,
            "sweep" => Rule::sweep_line,
            _ => Rule::component_line,
        };
        match LineParser::parse(rule, text) {
            Ok(mut pairs) => {
                let line_pair = pairs.next().expect("a line rule always yields its pair");
                let Some(stmt) = line_pair.into_inner().find(|p| p.as_rule() != Rule::EOI) else {
                    continue;
                };
                let b = line.start;
                match stmt.as_rule() {
                    Rule::close => events.push(Event::Close(span_of(&stmt, b))),
                    Rule::track => {
                        let name = stmt.clone().into_inner().find(|p| p.as_rule() == Rule::ident).map(|p| ident(&p, b));
                        events.push(Event::Open(name, span_of(&stmt, b)));
                    }
                    _ => events.push(Event::Stmt(build_stmt(stmt, b))),
                }
            }
            Err(e) => {
                diags.push(syntax_error(source, line, text, &e, rule));
                if first == "track" {
                    let name = text.split_whitespace().nth(1).and_then(|w| {
                        let w = w.trim_end_matches('{');
                        let ok = w.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                            && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                        let off = line.start + text.find(w)?;
                        ok.then(|| Ident { text: w.to_string(), span: Span::new(off, off + w.len()) })
                    });
                    let trimmed = text.trim_end();
                    events.push(Event::Open(name, Span::new(line.start, line.start + trimmed.len())));
                }
            }
        }
    }

    // Assemble blocks with an explicit stack.
    let mut top: Vec<Item> = Vec::new();
    let mut stack: Vec<TrackBlock> = Vec::new();
    for ev in events {
        match ev {
            Event::Stmt(s) => match stack.last_mut() {
                Some(block) => block.body.push(Item::Stmt(s)),
                None => top.push(Item::Stmt(s)),
            },
            Event::Open(name, header) => {
                stack.push(TrackBlock { name, header, body: Vec::new(), close: None });
            }
            Event::Close(span) => match stack.pop() {
                Some(mut block) => {
                    block.close = Some(span);
                    match stack.last_mut() {
                        Some(outer) => outer.body.push(Item::Track(block)),
                        None => top.push(Item::Track(block)),
                    }
                }
                None => diags.push(
                    Diagnostic::new(Code::Syntax, span, "`}` without a matching `track … {`")
                        .with_label("nothing to close")
                        .with_help("remove this `}` or open a block with `track NAME {`"),
                ),
            },
        }
    }
    while let Some(block) = stack.pop() {
        let what = block.name.as_ref().map_or_else(|| "track".to_string(), |n| format!("track `{}`", n.text));
        diags.push(
            Diagnostic::new(Code::Syntax, block.header, format!("{what} is never closed"))
                .with_label("opened here")
                .with_help("add a line with `}` after the track's last statement"),
        );
        match stack.last_mut() {
            Some(outer) => outer.body.push(Item::Track(block)),
            None => top.push(Item::Track(block)),
        }
    }
    (SyntaxTree { items: top, comments }, diags)
}

/// The first word of a line (an identifier, or `}`), skipping white space and
/// line continuations; `None` for a blank or comment-only line.
fn first_word(text: &str) -> Option<&str> {
    let t = text.trim_start_matches([' ', '\t', '\\', '\r', '\n']);
    if t.is_empty() || t.starts_with('#') {
        return None;
    }
    if t.starts_with('}') {
        return Some("}");
    }
    let end = t.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(t.len());
    Some(if end == 0 { "" } else { &t[..end] })
}

fn span_of(p: &Pair<Rule>, base: usize) -> Span {
    let s = p.as_span();
    Span::new(base + s.start(), base + s.end())
}

fn ident(p: &Pair<Rule>, base: usize) -> Ident {
    Ident { text: p.as_str().to_string(), span: span_of(p, base) }
}

fn quantity(p: Pair<Rule>, base: usize) -> Quantity {
    let span = span_of(&p, base);
    let mut number = String::new();
    let mut number_span = span;
    let mut unit = None;
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::number => {
                number = q.as_str().to_string();
                number_span = span_of(&q, base);
            }
            Rule::unit => unit = Some(ident(&q, base)),
            _ => {}
        }
    }
    Quantity { number, number_span, unit, span }
}

fn range(p: Pair<Rule>, base: usize) -> RangeAst {
    let span = span_of(&p, base);
    let mut qs = p.into_inner().filter(|q| q.as_rule() == Rule::quantity).map(|q| quantity(q, base));
    let from = qs.next().expect("grammar: range has two quantities");
    let to = qs.next().expect("grammar: range has two quantities");
    RangeAst { from, to, span }
}

fn value(p: Pair<Rule>, base: usize) -> Value {
    match p.as_rule() {
        Rule::quantity => Value::Quantity(quantity(p, base)),
        Rule::string => {
            let inner = p.into_inner().next().expect("grammar: string has an inner part");
            Value::Str(ident(&inner, base))
        }
        _ => Value::Name(ident(&p, base)),
    }
}

fn option(p: Pair<Rule>, base: usize) -> Opt {
    let span = span_of(&p, base);
    match p.as_rule() {
        Rule::param => {
            let mut it = p.into_inner().filter(|q| q.as_rule() != Rule::eq);
            let key = ident(&it.next().expect("grammar: param has a key"), base);
            let v = it.next().map(|v| value(v, base));
            Opt { key, value: v, span }
        }
        _ => {
            let key = ident(&p.into_inner().next().expect("grammar: flag has a name"), base);
            Opt { key, value: None, span }
        }
    }
}

fn options<'a>(it: impl Iterator<Item = Pair<'a, Rule>>, base: usize) -> Vec<Opt> {
    it.filter(|p| matches!(p.as_rule(), Rule::param | Rule::flag)).map(|p| option(p, base)).collect()
}

fn build_stmt(p: Pair<Rule>, base: usize) -> Stmt {
    let span = span_of(&p, base);
    let rule = p.as_rule();
    let inner: Vec<Pair<Rule>> = p.into_inner().collect();
    let find = |r: Rule| inner.iter().find(|q| q.as_rule() == r).cloned();
    let idents: Vec<Ident> = inner.iter().filter(|q| q.as_rule() == Rule::ident).map(|q| ident(q, base)).collect();
    let kind = match rule {
        Rule::version => StmtKind::Version { number: ident(&find(Rule::number).expect("grammar"), base) },
        Rule::frequency => StmtKind::Frequency {
            range: range(find(Rule::range).expect("grammar"), base),
            options: options(inner.iter().cloned(), base),
        },
        Rule::bands => StmtKind::Bands {
            kind: ident(&find(Rule::band_kind).expect("grammar"), base),
            range: range(find(Rule::range).expect("grammar"), base),
        },
        Rule::plugin => {
            let s = find(Rule::string).expect("grammar");
            let inner = s.into_inner().next().expect("grammar");
            StmtKind::Plugin { path: ident(&inner, base) }
        }
        Rule::spread => StmtKind::Spread { options: options(inner.iter().cloned(), base) },
        Rule::load => StmtKind::Load {
            target: idents[0].clone(),
            amplitude: quantity(find(Rule::quantity).expect("grammar"), base),
            options: options(inner.iter().cloned(), base),
        },
        Rule::compare => {
            let mut tracks = idents;
            let reference = tracks.pop().expect("grammar: compare has a reference");
            StmtKind::Compare { tracks, reference }
        }
        Rule::sweep => StmtKind::Sweep {
            component: idents[0].clone(),
            param: idents[1].clone(),
            range: range(find(Rule::range).expect("grammar"), base),
            options: options(inner.iter().cloned(), base),
        },
        _ => StmtKind::Component {
            kind: idents[0].clone(),
            name: idents[1].clone(),
            params: options(inner.iter().cloned(), base),
        },
    };
    Stmt { kind, span }
}

/// A friendly name for what the parser expected.
fn describe_rule(r: Rule) -> Option<&'static str> {
    Some(match r {
        Rule::ident => "a name",
        Rule::band_kind => "a band kind (`third-octave`)",
        Rule::number => "a number",
        Rule::quantity => "a number (with an optional unit, e.g. `1kN`)",
        Rule::unit => "a unit",
        Rule::string => "a quoted path (e.g. \"plugins/libmine.so\")",
        Rule::eq => "`=`",
        Rule::dotdot => "`..` (a range is written FROM..TO, e.g. 10Hz..500Hz)",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::dot => "`.` (sweep COMPONENT.PARAM)",
        Rule::range => "a range FROM..TO (e.g. 10Hz..500Hz)",
        Rule::param | Rule::flag => "a parameter `key=value`",
        Rule::kw_against => "`against`",
        Rule::EOI => "the end of the statement",
        Rule::kw_tvl => "`tvl`",
        Rule::kw_track => "`track`",
        _ => return None,
    })
}

fn syntax_error(source: &str, line: LogicalLine, text: &str, e: &pest::error::Error<Rule>, rule: Rule) -> Diagnostic {
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let pos = pos.min(text.len());
    // The offending token: from pos to the next white space (at least one char).
    let rest = &text[pos..];
    let tok_len = if rest.is_empty() || rest.starts_with(['\n', '\r']) {
        0
    } else {
        let l = rest.find([' ', '\t', '\r', '\n', '#']).unwrap_or(rest.len());
        if l == 0 {
            rest.chars().next().map_or(0, char::len_utf8)
        } else {
            l
        }
    };
    let found = if tok_len == 0 { "the end of the line".to_string() } else { format!("`{}`", &rest[..tok_len]) };
    let mut expected: Vec<&str> = Vec::new();
    if let pest::error::ErrorVariant::ParsingError { positives, .. } = &e.variant {
        for r in positives {
            if let Some(d) = describe_rule(*r) {
                if !expected.contains(&d) {
                    expected.push(d);
                }
            }
        }
    }
    let expected = match expected.len() {
        0 => None,
        1 => Some(expected[0].to_string()),
        _ => {
            let last = expected.pop().unwrap_or_default();
            Some(format!("{} or {}", expected.join(", "), last))
        }
    };
    let start = line.start + pos;
    let span = Span::new(start, start + tok_len);
    let message = match &expected {
        Some(x) => format!("expected {x}, found {found}"),
        None => format!("unexpected {found}"),
    };
    let _ = source;
    let help = syntax_help(rule, &rest[..tok_len], expected.as_deref());
    Diagnostic::new(Code::Syntax, span, message).with_label("here").with_help_opt(help)
}

fn syntax_help(rule: Rule, token: &str, expected: Option<&str>) -> Option<String> {
    let usage = match rule {
        Rule::version_line => "write the language version as `tvl 1`",
        Rule::frequency_line => "write `frequency 10Hz..500Hz step=1Hz` or `frequency 10Hz..500Hz points=300 log`",
        Rule::bands_line => "write `bands third-octave 20Hz..315Hz`",
        Rule::plugin_line => "write `plugin \"path/to/libplugin.so\"`",
        Rule::track_line => "write `track NAME {` and close the block with `}` on its own line",
        Rule::close_line => "`}` stands alone on its line",
        Rule::spread_line => "write `spread angle=26.6deg length=2.6m width=0.3m` (or `area=0.78m2`)",
        Rule::load_line => "write `load COMPONENT AMPLITUDE [phase=…]`, e.g. `load axle 1kN`",
        Rule::compare_line => "write `compare TRACK… against REFERENCE`",
        Rule::sweep_line => "write `sweep COMPONENT.PARAM FROM..TO steps=N [log]`",
        _ => "a component is written `KIND NAME key=value …`, e.g. `layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%`",
    };
    if token.contains(' ') {
        return Some(usage.to_string());
    }
    if expected.is_some_and(|e| e.starts_with("`=`")) || token.starts_with('=') {
        return Some("parameters are written `key=value` with no spaces around `=`, e.g. `thickness=0.3m`".into());
    }
    if token.contains(',') {
        return Some("numbers use a decimal point, not a comma (`0.3`, not `0,3`)".into());
    }
    if token.starts_with(|c: char| c.is_ascii_digit()) && expected.is_some_and(|e| e.starts_with("a name")) {
        return Some(format!("names start with a letter or `_`; {usage}"));
    }
    Some(usage.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn continuation_joins_lines() {
        let src = "layer a thickness=1 \\\n  rho=2\nmass b mass=1 # c \\\nmass c mass=2\n";
        let (lines, comments) = logical_lines(src);
        assert_eq!(lines.len(), 3);
        assert_eq!(&src[lines[0].start..lines[0].end], "layer a thickness=1 \\\n  rho=2");
        assert_eq!(comments.len(), 1);
        assert!(comments[0].trailing);
    }

    #[test]
    fn parses_a_small_file() {
        let src = "tvl 1\nfrequency 10Hz..500Hz step=1Hz\ntrack a {\n  layer b thickness=0.3m E=200MPa\n  load b 1kN phase=90deg\n}\ncompare a against a\n";
        let (tree, diags) = parse(src);
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(tree.items.len(), 4);
        let Item::Track(t) = &tree.items[2] else { panic!() };
        assert_eq!(t.name.as_ref().unwrap().text, "a");
        assert_eq!(t.body.len(), 2);
    }

    #[test]
    fn three_broken_lines_three_errors() {
        let src = "track a {\n layer b thickness 0.3\n mass = 3\n load\n rock r rho=1 cp=1\n}\n";
        let (_, diags) = parse(src);
        assert_eq!(diags.len(), 3, "{diags:#?}");
    }

    #[test]
    fn error_span_is_byte_exact_after_multibyte_text() {
        let src = "track a {\n  mass µµ mass=3\n}\n";
        let (_, diags) = parse(src);
        assert_eq!(diags.len(), 1);
        assert_eq!(&src[diags[0].span.start..diags[0].span.end], "µµ");
    }
}
