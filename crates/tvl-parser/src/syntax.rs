//! Text → syntax tree with byte spans.
//!
//! Parsing never fails outright: every logical line is parsed on its own, a line
//! that does not parse becomes a `tvl::syntax` diagnostic and parsing goes on at
//! the next statement. Track blocks are assembled afterwards from `track … {`
//! and `}` lines with an explicit stack, so deep nesting cannot overflow the
//! call stack.

use pest::Parser as _;

use crate::diagnostic::{Code, Diagnostic, Span};
use crate::statements::Statement;

mod build;
mod errors;
mod lines;
mod tree;

pub(crate) use lines::without_bom;
pub use lines::{logical_lines, LogicalLine};
pub use tree::*;

/// The reserved words (the statement table's, [`crate::statements::KEYWORDS`]).
pub use crate::statements::KEYWORDS;

#[derive(pest_derive::Parser)]
#[grammar = "grammar.pest"]
struct LineParser;

/// What a line is, by its first word: the rule it is parsed with and the
/// statement it makes follow from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LineKind {
    /// `}`, closing a track.
    Close,
    /// A line that a statement keyword starts.
    Statement(Statement),
    /// Any other first word: the kind of a component.
    Component,
}

impl LineKind {
    fn of(first: &str) -> LineKind {
        match first {
            "}" => LineKind::Close,
            word => Statement::from_keyword(word).map_or(LineKind::Component, LineKind::Statement),
        }
    }

    /// The grammar rule of the whole line.
    fn rule(self) -> Rule {
        match self {
            LineKind::Close => Rule::close_line,
            LineKind::Component => Rule::component_line,
            LineKind::Statement(s) => match s {
                Statement::Version => Rule::version_line,
                Statement::Frequency => Rule::frequency_line,
                Statement::Bands => Rule::bands_line,
                Statement::Plugin => Rule::plugin_line,
                Statement::Track => Rule::track_line,
                Statement::Spread => Rule::spread_line,
                Statement::Load => Rule::load_line,
                Statement::Compare => Rule::compare_line,
                Statement::Sweep => Rule::sweep_line,
                Statement::Transfer => Rule::transfer_line,
                Statement::Limit => Rule::limit_line,
                Statement::Spectrum => Rule::spectrum_line,
                Statement::Roughness => Rule::roughness_line,
                Statement::Cost => Rule::cost_line,
                Statement::Choose => Rule::choose_line,
                Statement::Profile => Rule::profile_line,
                Statement::Require => Rule::require_line,
            },
        }
    }
}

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
        let Some(first) = lines::first_word(text) else {
            continue;
        };
        let kind = LineKind::of(first);
        let rule = kind.rule();
        match LineParser::parse(rule, text) {
            Ok(mut pairs) => {
                let line_pair = pairs.next().expect("a line rule always yields its pair");
                let Some(stmt) = line_pair.into_inner().find(|p| p.as_rule() != Rule::EOI) else {
                    continue;
                };
                match build::line(kind, stmt, line.start) {
                    build::Line::Close(span) => events.push(Event::Close(span)),
                    build::Line::Open(name, span) => {
                        if let Some(n) = &name {
                            reserved_name(n, "a track", &mut diags);
                        }
                        events.push(Event::Open(name, span, true));
                    }
                    build::Line::Stmt(stmt) => {
                        for (n, what) in names_in(&stmt) {
                            reserved_name(n, what, &mut diags);
                        }
                        events.push(Event::Stmt(stmt));
                    }
                }
            }
            Err(e) => {
                diags.push(errors::syntax_error(line, text, &e, kind));
                if kind == LineKind::Statement(Statement::Track) {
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
                    let name = matches!(kind, LineKind::Component | LineKind::Statement(Statement::Transfer))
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
        StmtKind::Require { node, .. } => vec![(node, "a node")],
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
