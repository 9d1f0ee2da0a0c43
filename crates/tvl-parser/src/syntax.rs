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
    Version {
        number: Ident,
    },
    Frequency {
        range: RangeAst,
        options: Vec<Opt>,
    },
    Bands {
        kind: Ident,
        range: RangeAst,
    },
    Plugin {
        path: Ident,
    },
    Spread {
        options: Vec<Opt>,
    },
    Load {
        target: Ident,
        amplitude: Quantity,
        options: Vec<Opt>,
    },
    Compare {
        tracks: Vec<Ident>,
        reference: Ident,
    },
    Sweep {
        component: Ident,
        param: Ident,
        range: RangeAst,
        options: Vec<Opt>,
    },
    Component {
        kind: Ident,
        name: Ident,
        params: Vec<Opt>,
    },
    Transfer {
        name: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    Limit {
        level: Quantity,
        options: Vec<Opt>,
    },
    Spectrum {
        target: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    Roughness {
        target: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    Cost {
        target: Ident,
        options: Vec<Opt>,
    },
    Choose {
        component: Ident,
        param: Ident,
        values: Vec<Value>,
    },
    /// `choose COMPONENT as KIND key=value … [cost key=value …]`: a
    /// whole-component alternative (and its own cost, if given).
    ChooseAs {
        component: Ident,
        kind: Ident,
        params: Vec<Opt>,
        cost: Option<Vec<Opt>>,
    },
    /// `profile NAME table 0m=120MPa …` or `profile NAME law E_ref=… …`: Young's
    /// modulus against depth, for a layer's `E=NAME`.
    Profile {
        name: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
}

/// `20Hz=-5dB`: a value for the third-octave band of that nominal centre.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BandValue {
    pub band: Quantity,
    pub value: Quantity,
    pub span: Span,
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
    /// The lines of the block (its header included) that did not parse. Checks
    /// of what is missing (no component, no rock, no load, no `spread` before a
    /// component) are skipped where a broken line may hold the missing piece:
    /// its syntax error says enough.
    pub broken: Vec<Span>,
    /// The names broken component lines seem to give (their second word), so
    /// that a `load` on one is not also an unknown name.
    pub broken_names: Vec<String>,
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
    /// The names broken top-level `transfer` lines seem to give, so that a
    /// `limit` naming one is not also an unknown name.
    pub broken_transfers: Vec<String>,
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
pub const KEYWORDS: [&str; 17] = [
    "tvl",
    "frequency",
    "bands",
    "plugin",
    "track",
    "spread",
    "load",
    "compare",
    "sweep",
    "against",
    "transfer",
    "limit",
    "spectrum",
    "roughness",
    "cost",
    "choose",
    "profile",
];

/// Parse a whole file.
pub fn parse(source: &str) -> (SyntaxTree, Vec<Diagnostic>) {
    let (lines, comments) = logical_lines(source);
    let mut diags = Vec::new();
    // Flat list of line events, then blocks.
    #[allow(clippy::large_enum_variant)]
    enum Event {
        Stmt(Stmt),
        /// Name, header span, whether the header line parsed.
        Open(Option<Ident>, Span, bool),
        Close(Span),
        /// A line that did not parse, and the component name it seems to give.
        Broken(Span, Option<String>),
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
            "transfer" => Rule::transfer_line,
            "limit" => Rule::limit_line,
            "spectrum" => Rule::spectrum_line,
            "roughness" => Rule::roughness_line,
            "cost" => Rule::cost_line,
            "choose" => Rule::choose_line,
            "profile" => Rule::profile_line,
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
                        if let Some(n) = &name {
                            reserved_name(n, "a track", &mut diags);
                        }
                        events.push(Event::Open(name, span_of(&stmt, b), true));
                    }
                    _ => {
                        let stmt = build_stmt(stmt, b);
                        for (n, what) in names_in(&stmt) {
                            reserved_name(n, what, &mut diags);
                        }
                        events.push(Event::Stmt(stmt));
                    }
                }
            }
            Err(e) => {
                diags.push(syntax_error(line, text, &e, rule));
                if first == "track" {
                    // Keep the block, so its body is checked and its `}` matched.
                    // The name is the word after the keyword, if it is one.
                    let kw_end = text.find("track").map_or(0, |i| i + "track".len());
                    let after = &text[kw_end..];
                    let lead = after.len() - after.trim_start_matches([' ', '\t']).len();
                    let word: &str =
                        after[lead..].split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).next().unwrap_or("");
                    let name =
                        (lead > 0 && word.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')).then(|| {
                            let off = line.start + kw_end + lead;
                            Ident { text: word.to_string(), span: Span::new(off, off + word.len()) }
                        });
                    let code = text.find('#').map_or(text, |i| &text[..i]).trim_end();
                    events.push(Event::Open(name, Span::new(line.start, line.start + code.len()), false));
                    // `track a { … }` on one line: the `}` closes it (the syntax
                    // error above says to split the line), not the next `}`.
                    if code.ends_with('}') {
                        let at = line.start + code.len() - 1;
                        events.push(Event::Close(Span::new(at, at + 1)));
                    }
                } else {
                    let name = matches!(rule, Rule::component_line | Rule::transfer_line)
                        .then(|| text.split_whitespace().nth(1))
                        .flatten()
                        .map(|w| w.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).next().unwrap_or(""))
                        .filter(|w| !w.is_empty())
                        .map(str::to_string);
                    events.push(Event::Broken(Span::new(line.start, line.end), name));
                }
            }
        }
    }

    // Assemble blocks with an explicit stack.
    let mut top: Vec<Item> = Vec::new();
    let mut stack: Vec<TrackBlock> = Vec::new();
    let mut broken_transfers: Vec<String> = Vec::new();
    for ev in events {
        match ev {
            Event::Stmt(s) => match stack.last_mut() {
                Some(block) => block.body.push(Item::Stmt(s)),
                None => top.push(Item::Stmt(s)),
            },
            Event::Open(name, header, parsed) => {
                let broken = if parsed { Vec::new() } else { vec![header] };
                stack.push(TrackBlock {
                    name,
                    header,
                    body: Vec::new(),
                    close: None,
                    broken,
                    broken_names: Vec::new(),
                });
            }
            Event::Broken(span, name) => {
                if let Some(block) = stack.last_mut() {
                    block.broken.push(span);
                    block.broken_names.extend(name);
                } else if source[span.start..span.end].trim_start().starts_with("transfer") {
                    broken_transfers.extend(name);
                }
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
    while let Some(mut block) = stack.pop() {
        // The rest of the block may be missing: do not also report what it lacks.
        block.broken.push(block.header);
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
    (SyntaxTree { items: top, comments, broken_transfers }, diags)
}

/// The names a statement gives or refers to, with what each names.
fn names_in(stmt: &Stmt) -> Vec<(&Ident, &'static str)> {
    match &stmt.kind {
        StmtKind::Component { name, .. } => vec![(name, "a component")],
        StmtKind::Load { target, .. } => vec![(target, "a component")],
        StmtKind::Sweep { component, .. } => vec![(component, "a component")],
        StmtKind::Spectrum { target, .. } | StmtKind::Roughness { target, .. } | StmtKind::Cost { target, .. } => {
            vec![(target, "a component")]
        }
        StmtKind::Choose { component, .. } | StmtKind::ChooseAs { component, .. } => {
            vec![(component, "a component")]
        }
        StmtKind::Compare { tracks, reference } => {
            tracks.iter().chain(std::iter::once(reference)).map(|t| (t, "a track")).collect()
        }
        _ => Vec::new(),
    }
}

/// `track` is the one reserved word (docs/language.md): it cannot be a name.
fn reserved_name(name: &Ident, what: &str, diags: &mut Vec<Diagnostic>) {
    if name.text == "track" {
        diags.push(
            Diagnostic::new(Code::Syntax, name.span, format!("`track` is a keyword and cannot be the name of {what}"))
                .with_label("reserved")
                .with_help("choose another name, e.g. `track_bed`"),
        );
    }
}

/// The text with a leading byte-order mark (some Windows editors write one)
/// read as three spaces: the same bytes, so every span still points into the
/// original text.
pub(crate) fn without_bom(source: &str) -> std::borrow::Cow<'_, str> {
    match source.strip_prefix('\u{feff}') {
        Some(rest) => std::borrow::Cow::Owned(format!("   {rest}")),
        None => std::borrow::Cow::Borrowed(source),
    }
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

fn band_values(inner: &[Pair<Rule>], base: usize) -> Vec<BandValue> {
    inner
        .iter()
        .filter(|p| p.as_rule() == Rule::band_value)
        .map(|p| {
            let mut qs = p.clone().into_inner().filter(|q| q.as_rule() == Rule::quantity).map(|q| quantity(q, base));
            let band = qs.next().expect("grammar: a band value has a band");
            let value = qs.next().expect("grammar: a band value has a value");
            BandValue { band, value, span: span_of(p, base) }
        })
        .collect()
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
        Rule::transfer => StmtKind::Transfer {
            name: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Rule::spectrum => StmtKind::Spectrum {
            target: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Rule::roughness => StmtKind::Roughness {
            target: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Rule::profile => StmtKind::Profile {
            name: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Rule::cost => StmtKind::Cost { target: idents[0].clone(), options: options(inner.iter().cloned(), base) },
        Rule::choose if find(Rule::choose_as).is_some() => {
            let alt: Vec<Pair<Rule>> = find(Rule::choose_as).expect("checked").into_inner().collect();
            let at_cost = alt.iter().position(|q| q.as_rule() == Rule::kw_cost);
            let (params, cost) = match at_cost {
                Some(i) => (&alt[..i], Some(options(alt[i..].iter().cloned(), base))),
                None => (&alt[..], None),
            };
            StmtKind::ChooseAs {
                component: idents[0].clone(),
                kind: ident(alt.iter().find(|q| q.as_rule() == Rule::ident).expect("grammar"), base),
                params: options(params.iter().cloned(), base),
                cost,
            }
        }
        Rule::choose => StmtKind::Choose {
            component: idents[0].clone(),
            param: idents[1].clone(),
            values: inner
                .iter()
                .filter(|q| matches!(q.as_rule(), Rule::quantity | Rule::ident))
                .skip(2)
                .map(|q| value(q.clone(), base))
                .collect(),
        },
        Rule::limit => StmtKind::Limit {
            level: quantity(find(Rule::quantity).expect("grammar"), base),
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
        Rule::band_value => "a band value `BAND=LEVEL` (e.g. `20Hz=-40dB`)",
        _ => return None,
    })
}

fn syntax_error(line: LogicalLine, text: &str, e: &pest::error::Error<Rule>, rule: Rule) -> Diagnostic {
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let pos = pos.min(text.len());
    let at = |from: usize, len: usize| Span::new(line.start + from, line.start + from + len);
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
    let token = &rest[..tok_len];
    let found = match token {
        "" => "the end of the line".to_string(),
        " " | "\t" => "a space".to_string(),
        t => format!("`{t}`"),
    };
    let mut positives: &[Rule] = &[];
    if let pest::error::ErrorVariant::ParsingError { positives: p, .. } = &e.variant {
        positives = p;
    }
    // Where a parameter's value was expected, say "a value": the alternatives
    // (quantity, quoted string, word) read badly one by one.
    let value_expected = rule != Rule::plugin_line
        && positives.contains(&Rule::string)
        && (positives.contains(&Rule::quantity) || positives.contains(&Rule::number));
    let mut expected: Vec<&str> = Vec::new();
    if value_expected {
        expected.push("a value (a number with its unit, e.g. `0.3m`, or a word)");
    }
    for r in positives {
        if value_expected && matches!(r, Rule::quantity | Rule::string | Rule::ident | Rule::number) {
            continue;
        }
        if let Some(d) = describe_rule(*r) {
            if !expected.contains(&d) {
                expected.push(d);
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
    let generic = match &expected {
        Some(x) => format!("expected {x}, found {found}"),
        None => format!("unexpected {found}"),
    };

    // The word before the error, and whether white space separates it.
    let before = &text[..pos];
    let trimmed = before.trim_end_matches([' ', '\t', '\\', '\r', '\n']);
    let spaced = trimmed.len() < before.len();
    let prev_start = trimmed.rfind([' ', '\t', '\r', '\n']).map_or(0, |i| i + 1);
    let prev = &trimmed[prev_start..];
    let is_name = |w: &str| {
        w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    let next_word = |from: &str| from.split_whitespace().next().unwrap_or("").to_string();

    // `key=` followed at once by something that is not a value (`mass=-inf`).
    let glued = rest.split(|c: char| c.is_whitespace()).next().unwrap_or("");
    if !spaced && prev.ends_with('=') && value_expected && !glued.is_empty() && !glued.contains('=') {
        let key = prev.trim_end_matches('=');
        let key = key.rsplit(['=', ' ']).next().unwrap_or(key);
        let span = at(pos, glued.len());
        return Diagnostic::new(Code::Syntax, span, format!("`{glued}` is not a value for `{key}=`"))
            .with_label("not a value")
            .with_help(
                "a value is a finite number with its unit (`300kg`, `1.5e6N/m`), a word (`rigid`) \
                 or a quoted string (`\"values.csv\"`)",
            );
    }
    // `key=` with nothing (or a space) after it.
    if !spaced && prev.ends_with('=') && value_expected {
        let key = prev.trim_end_matches('=');
        let key = key.rsplit(['=', ' ']).next().unwrap_or(key);
        let span = at(pos - key.len() - 1, key.len() + 1);
        let help = match next_word(rest) {
            w if !w.is_empty() && !w.contains('=') => format!("write `{key}={w}`, with no space after `=`"),
            _ => match crate::registry::choice_words(key) {
                Some(words) => format!(
                    "`{key}` takes a word, one of {}: write e.g. `{key}={}`",
                    words.iter().map(|w| format!("`{w}`")).collect::<Vec<_>>().join(", "),
                    words[0]
                ),
                None => format!("write the value right after `=`, e.g. `{key}=…` with a number and its unit"),
            },
        };
        return Diagnostic::new(Code::Syntax, span, format!("`{key}=` has no value"))
            .with_label("value missing")
            .with_help(help);
    }
    // A stray `=`: `key = value`, or `=` with no key.
    if let Some(after) = token.strip_prefix('=') {
        let value = if after.is_empty() { next_word(&rest[1..]) } else { after.to_string() };
        let help = if spaced && is_name(prev) && !value.is_empty() {
            format!("write `{prev}={value}`: a parameter is one word `key=value`, with no spaces around `=`")
        } else {
            "a parameter is one word `key=value`, with no spaces around `=`, e.g. `thickness=0.3m`".to_string()
        };
        return Diagnostic::new(Code::Syntax, at(pos, 1), format!("unexpected `=`: {}", generic_tail(&expected)))
            .with_label("here")
            .with_help(help);
    }
    // A decimal comma: `0,3m`.
    if let Some(c) = token.find(',') {
        let word = format!("{}{}", if spaced { "" } else { prev }, token);
        let fixed = word.replacen(',', ".", 1);
        let number_before = word[..word.find(',').unwrap_or(0)].ends_with(|c: char| c.is_ascii_digit());
        let (message, help) = if number_before {
            ("numbers are written with a decimal point, found `,`", format!("write `{fixed}`"))
        } else {
            ("unexpected `,`", "parameters are separated by spaces, not commas".to_string())
        };
        return Diagnostic::new(Code::Syntax, at(pos + c, 1), message).with_label("here").with_help(help);
    }
    // `10Hz-500Hz`: the unit swallowed a `-` meant as the range operator.
    if expected.as_deref().is_some_and(|x| x.starts_with("`..`")) && !prev.is_empty() {
        let dash = prev.char_indices().skip(1).find(|&(i, c)| {
            c == '-'
                && !prev[..i].ends_with(['^', 'e', 'E'])
                && prev[i + 1..].starts_with(|d: char| d.is_ascii_digit() || d == '.')
        });
        if let Some((i, _)) = dash {
            let fixed = format!("{}..{}", &prev[..i], &prev[i + 1..]);
            return Diagnostic::new(
                Code::Syntax,
                at(prev_start + i, 1),
                "a range is written FROM..TO with `..`, found `-`",
            )
            .with_label("not a range operator")
            .with_help(format!("write `{fixed}`"));
        }
    }
    // An unclosed string.
    if token.starts_with('"') && !rest[1..].contains('"') {
        let end = rest.trim_end_matches(['\r', '\n']).len();
        return Diagnostic::new(Code::Syntax, at(pos, end), "the quoted path has no closing `\"`")
            .with_label("unclosed")
            .with_help("end the path with `\"`, e.g. `plugin \"plugins/libmine.so\"`");
    }
    let help = syntax_help(rule, token, prev, spaced, before, expected.as_deref());
    Diagnostic::new(Code::Syntax, at(pos, tok_len), generic).with_label("here").with_help_opt(help)
}

/// "expected X" (or nothing) for a message that names the found token first.
fn generic_tail(expected: &Option<String>) -> String {
    match expected {
        Some(x) => format!("expected {x}"),
        None => "not allowed here".to_string(),
    }
}

fn syntax_help(
    rule: Rule,
    token: &str,
    prev: &str,
    spaced: bool,
    before: &str,
    expected: Option<&str>,
) -> Option<String> {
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
        Rule::transfer_line => "write `transfer NAME method=empirical 20Hz=-40dB 25Hz=-39dB …` (one BAND=LEVEL per band)",
        Rule::limit_line => "write `limit 32dBA transfer=NAME`",
        Rule::profile_line => {
            "write `profile NAME table 0m=120MPa 0.5m=160MPa …` or `profile NAME law E_ref=100MPa p_ref=100kPa n=0.5`"
        }
        Rule::cost_line => "write `cost COMPONENT per_m=450` or `cost COMPONENT per_m3=35 width=4.5m`",
        Rule::choose_line => "write `choose COMPONENT.PARAM VALUE VALUE …`, e.g. `choose fill.thickness 0.8m 1.2m 1.6m`",
        Rule::spectrum_line => "write `spectrum COMPONENT 20Hz=1.2kN 25Hz=1.1kN …` (one BAND=FORCE per band)",
        Rule::roughness_line => {
            "write `roughness COMPONENT wheel_mass=600kg contact=1.4GN/m 20Hz=10dB …` (dB re 1 µm per band)"
        }
        _ => "a component is written `KIND NAME key=value …`, e.g. `layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%`",
    };
    let is_name = |w: &str| {
        w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    let numberish = |t: &str| t.trim_start_matches(['+', '-']).starts_with(|c: char| c.is_ascii_digit() || c == '.');
    // `track a { mass b mass=1 }`: statements on the header line.
    if rule == Rule::track_line && before.contains('{') {
        return Some(
            "a track's statements go on the lines after `track NAME {`, one per line, and `}` alone on the last line"
                .into(),
        );
    }
    if token.starts_with('}') && rule != Rule::close_line {
        return Some("`}` closes a track and stands alone on its own line".into());
    }
    // `sublayers 4`: a key and its value apart.
    let in_options = matches!(rule, Rule::component_line | Rule::spread_line | Rule::frequency_line | Rule::load_line);
    if in_options && spaced && is_name(prev) && numberish(token) && expected.is_some_and(|e| e.contains("a name")) {
        return Some(format!("did you mean `{prev}={token}`? a parameter is written `key=value`, with no spaces"));
    }
    if numberish(token) && expected.is_some_and(|e| e.starts_with("a name")) {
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
    fn parameters_are_one_word() {
        let (_, diags) = parse("track a {\n  layer b thickness = 0.3m\n}\n");
        assert_eq!(diags.len(), 1, "{diags:#?}");
        assert_eq!(diags[0].span, Span::new(30, 31), "the stray `=`");
        let (_, diags) = parse("track a {\n  layer b thickness= rho=1\n}\n");
        assert_eq!(diags.len(), 1, "{diags:#?}");
        assert_eq!(diags[0].message, "`thickness=` has no value");
    }

    #[test]
    fn track_is_reserved() {
        let (_, diags) = parse("track a {\n  mass track mass=1\n  load track 1kN\n}\ncompare track against a\n");
        assert_eq!(diags.len(), 3, "{diags:#?}");
        assert!(diags.iter().all(|d| d.code == Code::Syntax && d.span.len() == "track".len()));
    }

    #[test]
    fn broken_lines_are_recorded_on_their_block() {
        // A header with statements on its line is closed by its own `}`.
        let (tree, diags) = parse("track a { mass b mass=1 }\ntrack c {\n  mass d mass 1\n");
        assert_eq!(diags.len(), 3, "header, broken line, unclosed: {diags:#?}");
        let Item::Track(a) = &tree.items[0] else { panic!() };
        assert!(a.close.is_some() && !a.broken.is_empty());
        assert_eq!(a.name.as_ref().unwrap().span, Span::new(6, 7));
        let Item::Track(c) = &tree.items[1] else { panic!() };
        assert_eq!(c.broken.len(), 2, "the broken line and the unclosed header");
        assert_eq!(c.broken_names, ["d"]);
    }

    #[test]
    fn error_span_is_byte_exact_after_multibyte_text() {
        let src = "track a {\n  mass µµ mass=3\n}\n";
        let (_, diags) = parse(src);
        assert_eq!(diags.len(), 1);
        assert_eq!(&src[diags[0].span.start..diags[0].span.end], "µµ");
    }
}
