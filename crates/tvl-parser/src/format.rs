//! The canonical layout of a .tvl file: what `tvl fmt` writes and what the
//! language server's formatting returns.
//!
//! The formatter works on the syntax tree alone (plus the registry, for the
//! order of parameters) and never changes what a file means:
//!
//! - the `tvl` version line comes first, when there is one (a version line
//!   further down is moved to the top, which is all its `tvl::structure` error
//!   asked for; its own comments move with it);
//! - statements keep their order; tokens are separated by single spaces, and
//!   a statement continued over several lines with `\` is joined into one line;
//! - parameters follow the order of the kind's schema; parameters the schema
//!   does not know (and bare flags such as `log`) follow in their original order;
//! - inside a track, two spaces of indent per level, and consecutive component
//!   lines (no blank line between them) form a table: kind, name and each
//!   parameter position are padded to a common width;
//! - one blank line between blocks (the top statements, each track, the
//!   compares); elsewhere a blank line the user left is kept, runs of blank
//!   lines become one, and there is none just inside `{` or before `}`;
//! - comments stay where they stand: a comment on its own line stays before the
//!   statement it precedes, a trailing comment stays after its statement
//!   (aligned within a table of components);
//! - quantities are written as the user wrote them: no unit is converted;
//! - the line break of the file's first line (`\n` or `\r\n`) is used throughout.
//!
//! A file with syntax errors is not formatted: [`format()`] returns the errors.
//! Formatting is idempotent, and the checked model of the formatted text equals
//! the original's (tested over every example and fixture).

use std::collections::HashMap;

use crate::diagnostic::{Code, Diagnostic, Span};
use crate::registry::{KindSchema, Registry};
use crate::syntax::{self, Item, Opt, Quantity, RangeAst, Stmt, StmtKind, SyntaxTree, TrackBlock, Value};
use crate::units;

/// How deeply tracks may be nested for the formatter to lay them out (nested
/// tracks are always a `tvl::structure` error; this only bounds recursion).
const MAX_NESTING: usize = 64;

/// Format a whole file. `Err` holds the syntax errors that prevent it.
pub fn format(source: &str, registry: &Registry) -> Result<String, Vec<Diagnostic>> {
    let source = syntax::without_bom(source);
    let source = source.as_ref();
    let (tree, diags) = syntax::parse(source);
    if !diags.is_empty() {
        return Err(diags);
    }
    if let Some(span) = too_deep(&tree.items, 0) {
        return Err(vec![Diagnostic::new(
            Code::Structure,
            span,
            format!("tracks are nested more than {MAX_NESTING} levels deep; the formatter leaves this file alone"),
        )
        .with_label("nested too deeply")
        .with_help("tracks cannot be nested: close each track with `}` before opening the next")]);
    }
    let mut f = Formatter::new(source, registry, &tree);
    let mut top: Vec<Elem<'_>> = f.elements(&tree.items, Span::new(0, source.len()));
    let mut blank = f.blanks(&top);
    hoist_version(&mut top, &mut blank);
    f.block(&top, blank, 0, true);
    Ok(f.finish())
}

fn too_deep(items: &[Item], depth: usize) -> Option<Span> {
    for item in items {
        if let Item::Track(t) = item {
            if depth >= MAX_NESTING {
                return Some(t.header);
            }
            if let Some(s) = too_deep(&t.body, depth + 1) {
                return Some(s);
            }
        }
    }
    None
}

/// One thing in a block, in source order.
#[derive(Clone, Copy)]
enum Elem<'t> {
    /// A comment on a line of its own.
    Comment(Span),
    Stmt(&'t Stmt),
    Track(&'t TrackBlock),
}

/// One output line before trailing comments are aligned.
struct Line {
    indent: usize,
    code: String,
    comment: Option<String>,
    blank_before: bool,
    /// Lines of one component table share a group id (trailing comments align).
    group: Option<usize>,
}

struct Formatter<'s> {
    source: &'s str,
    registry: &'s Registry,
    /// Own-line comments, in order.
    own_line: Vec<Span>,
    /// Trailing comment of the line whose statement (or track header, or `}`)
    /// starts at this byte.
    trailing: HashMap<usize, Span>,
    lines: Vec<Line>,
    groups: usize,
    newline: &'static str,
}

impl<'s> Formatter<'s> {
    fn new(source: &'s str, registry: &'s Registry, tree: &SyntaxTree) -> Self {
        let (logical, _) = syntax::logical_lines(source);
        let mut owners = Vec::new();
        collect_owners(&tree.items, &mut owners);
        owners.sort_unstable();
        let mut own_line = Vec::new();
        let mut trailing: HashMap<usize, Span> = HashMap::new();
        for c in &tree.comments {
            // The logical line holding the comment, and the statement on it.
            let li = logical.partition_point(|l| l.start <= c.span.start);
            let owner = li.checked_sub(1).map(|i| logical[i]).and_then(|line| {
                let o = owners.partition_point(|&s| s < line.start);
                owners.get(o).copied().filter(|&s| s < c.span.start && s < line.end)
            });
            match owner {
                Some(o) => {
                    // Two comments on one logical line cannot happen (a `\` in a
                    // comment continues nothing), but keep both if they do.
                    trailing.entry(o).and_modify(|s| *s = s.join(c.span)).or_insert(c.span);
                }
                None => own_line.push(c.span),
            }
        }
        let newline = match source.find(['\n', '\r']) {
            Some(i) if source[i..].starts_with("\r\n") => "\r\n",
            _ => "\n",
        };
        Formatter { source, registry, own_line, trailing, lines: Vec::new(), groups: 0, newline }
    }

    /// The elements of a block: its items and the own-line comments inside
    /// `range` that no inner track holds.
    fn elements<'t>(&self, items: &'t [Item], range: Span) -> Vec<Elem<'t>> {
        let inner: Vec<Span> = items
            .iter()
            .filter_map(|i| match i {
                Item::Track(t) => Some(Span::new(t.header.start, t.close.map_or(range.end, |c| c.end))),
                Item::Stmt(_) => None,
            })
            .collect();
        let mut elems: Vec<Elem<'t>> = items
            .iter()
            .map(|i| match i {
                Item::Stmt(s) => Elem::Stmt(s),
                Item::Track(t) => Elem::Track(t),
            })
            .collect();
        for &c in &self.own_line {
            if c.start >= range.start
                && c.end <= range.end
                && !inner.iter().any(|t| t.start <= c.start && c.end <= t.end)
            {
                elems.push(Elem::Comment(c));
            }
        }
        elems.sort_by_key(|e| self.start(e));
        elems
    }

    fn start(&self, e: &Elem<'_>) -> usize {
        match e {
            Elem::Comment(c) => c.start,
            Elem::Stmt(s) => s.span.start,
            Elem::Track(t) => t.header.start,
        }
    }

    /// Where the element's last line ends (after its trailing comment).
    fn end(&self, e: &Elem<'_>) -> usize {
        let with_trailing = |start: usize, end: usize| self.trailing.get(&start).map_or(end, |c| c.end.max(end));
        match e {
            Elem::Comment(c) => c.end,
            Elem::Stmt(s) => with_trailing(s.span.start, s.span.end),
            Elem::Track(t) => match t.close {
                Some(c) => with_trailing(c.start, c.end),
                None => with_trailing(t.header.start, t.header.end),
            },
        }
    }

    /// Whether the source has a blank line between two byte offsets.
    fn blank_between(&self, from: usize, to: usize) -> bool {
        let gap = &self.source.as_bytes()[from.min(to)..to];
        let mut breaks = 0;
        let mut i = 0;
        while i < gap.len() {
            match gap[i] {
                b'\n' => breaks += 1,
                b'\r' if gap.get(i + 1) != Some(&b'\n') => breaks += 1,
                _ => {}
            }
            i += 1;
        }
        breaks >= 2
    }

    fn text(&self, s: Span) -> &'s str {
        &self.source[s.start..s.end]
    }

    fn comment_text(&self, s: Span) -> String {
        self.text(s).trim_end().to_string()
    }

    fn trailing_of(&self, start: usize) -> Option<String> {
        self.trailing.get(&start).map(|c| self.comment_text(*c))
    }

    /// Whether the user left a blank line before each element (never before the first).
    fn blanks(&self, elems: &[Elem<'_>]) -> Vec<bool> {
        elems
            .iter()
            .enumerate()
            .map(|(i, e)| i > 0 && self.blank_between(self.end(&elems[i - 1]), self.start(e)))
            .collect()
    }

    /// Lay out one block's elements at `depth`. `blank` says where the user
    /// left a blank line; at the top, one is forced between blocks.
    fn block(&mut self, elems: &[Elem<'_>], mut blank: Vec<bool>, depth: usize, top: bool) {
        if top {
            let mut prev_item: Option<(usize, Class)> = None;
            for (i, e) in elems.iter().enumerate() {
                let class = match e {
                    Elem::Comment(_) => continue,
                    Elem::Stmt(s) => class_of(s),
                    Elem::Track(_) => Class::Track,
                };
                if let Some((pi, pc)) = prev_item {
                    // Unless the user already left a blank line somewhere
                    // between the two (among the comments), one goes before
                    // this item's leading comments.
                    if (pc != class || class == Class::Track) && !blank[pi + 1..=i].iter().any(|&b| b) {
                        blank[pi + 1] = true;
                    }
                }
                prev_item = Some((i, class));
            }
        }

        let mut i = 0;
        while i < elems.len() {
            match elems[i] {
                Elem::Stmt(s) if matches!(s.kind, StmtKind::Component { .. }) => {
                    // A table: components and comments with no blank line between.
                    let mut j = i + 1;
                    while j < elems.len()
                        && !blank[j]
                        && match elems[j] {
                            Elem::Comment(_) => true,
                            Elem::Stmt(s) => matches!(s.kind, StmtKind::Component { .. }),
                            Elem::Track(_) => false,
                        }
                    {
                        j += 1;
                    }
                    // Trailing comments after the table are not part of it.
                    while j > i + 1 && matches!(elems[j - 1], Elem::Comment(_)) {
                        j -= 1;
                    }
                    self.table(&elems[i..j], &blank[i..j], depth);
                    i = j;
                }
                e => {
                    self.element(e, blank[i], depth);
                    i += 1;
                }
            }
        }
    }

    fn push(&mut self, indent: usize, code: String, comment: Option<String>, blank_before: bool, group: Option<usize>) {
        self.lines.push(Line { indent, code, comment, blank_before, group });
    }

    fn element(&mut self, e: Elem<'_>, blank: bool, depth: usize) {
        match e {
            Elem::Comment(c) => {
                let text = self.comment_text(c);
                self.push(depth, String::new(), Some(text), blank, None);
            }
            Elem::Stmt(s) => {
                let code = self.cells(s).join(" ");
                let comment = self.trailing_of(s.span.start);
                self.push(depth, code, comment, blank, None);
            }
            Elem::Track(t) => {
                let name = t.name.as_ref().map_or("", |n| n.text.as_str());
                let comment = self.trailing_of(t.header.start);
                self.push(depth, format!("track {name} {{"), comment, blank, None);
                let range = Span::new(t.header.end, t.close.map_or(self.source.len(), |c| c.start));
                let body = self.elements(&t.body, range);
                let blank = self.blanks(&body);
                self.block(&body, blank, depth + 1, false);
                let comment = t.close.and_then(|c| self.trailing_of(c.start));
                self.push(depth, "}".to_string(), comment, false, None);
            }
        }
    }

    /// Consecutive component lines, padded into columns.
    fn table(&mut self, elems: &[Elem<'_>], blank: &[bool], depth: usize) {
        let rows: Vec<Vec<String>> = elems
            .iter()
            .map(|e| match e {
                Elem::Stmt(s) => self.cells(s),
                _ => Vec::new(),
            })
            .collect();
        let mut widths: Vec<usize> = Vec::new();
        for row in &rows {
            // The last cell of a row is never padded, so it does not widen its column.
            for (c, cell) in row.iter().enumerate().take(row.len().saturating_sub(1)) {
                if widths.len() <= c {
                    widths.resize(c + 1, 0);
                }
                widths[c] = widths[c].max(cell.chars().count());
            }
        }
        let group = self.groups;
        self.groups += 1;
        for ((e, row), &b) in elems.iter().zip(&rows).zip(blank) {
            match e {
                Elem::Stmt(s) => {
                    let mut code = String::new();
                    for (c, cell) in row.iter().enumerate() {
                        if c > 0 {
                            code.push(' ');
                        }
                        code.push_str(cell);
                        if c + 1 < row.len() {
                            let pad = widths[c].saturating_sub(cell.chars().count());
                            code.extend(std::iter::repeat_n(' ', pad));
                        }
                    }
                    let comment = self.trailing_of(s.span.start);
                    self.push(depth, code, comment, b, Some(group));
                }
                other => self.element(*other, b, depth),
            }
        }
    }

    /// A statement as space-separated cells (for components: kind, name, then
    /// one cell per parameter).
    fn cells(&self, s: &Stmt) -> Vec<String> {
        let reg = self.registry;
        // The keyword as the statement table spells it (empty for a component).
        let kw = s.kind.statement().map_or("", |st| st.keyword()).to_string();
        match &s.kind {
            StmtKind::Version { number } => vec![kw.clone(), number.text.clone()],
            StmtKind::Frequency { range, options } => {
                let mut v = vec![kw.clone(), range_text(range)];
                v.extend(ordered(options, Some(reg.frequency_schema())));
                v
            }
            StmtKind::Bands { kind, range } => vec![kw.clone(), kind.text.clone(), range_text(range)],
            StmtKind::Plugin { path } => vec![kw.clone(), format!("\"{}\"", path.text)],
            StmtKind::Spread { options } => {
                let mut v = vec![kw.clone()];
                v.extend(ordered(options, Some(reg.spread_schema())));
                v
            }
            StmtKind::Load { target, amplitude, options } => {
                let mut v = vec![kw.clone(), target.text.clone(), quantity_text(amplitude)];
                v.extend(ordered(options, Some(reg.load_schema())));
                v
            }
            StmtKind::Compare { tracks, reference } => {
                let mut v = vec![kw.clone()];
                v.extend(tracks.iter().map(|t| t.text.clone()));
                v.push("against".into());
                v.push(reference.text.clone());
                v
            }
            StmtKind::Sweep { component, param, range, options } => {
                let mut v = vec![kw.clone(), format!("{}.{}", component.text, param.text), range_text(range)];
                v.extend(ordered(options, None));
                v
            }
            StmtKind::Component { kind, name, params } => {
                let mut v = vec![kind.text.clone(), name.text.clone()];
                v.extend(ordered(params, reg.get(&kind.text)));
                v
            }
            StmtKind::Transfer { name, values, options } => {
                let mut v = vec![kw.clone(), name.text.clone()];
                v.extend(ordered(options, None));
                v.extend(values.iter().map(|b| format!("{}={}", quantity_text(&b.band), quantity_text(&b.value))));
                v
            }
            StmtKind::Profile { name, values, options } => {
                let mut v = vec![kw.clone(), name.text.clone()];
                v.extend(ordered(options, None));
                v.extend(values.iter().map(|b| format!("{}={}", quantity_text(&b.band), quantity_text(&b.value))));
                v
            }
            StmtKind::Spectrum { target, values, options } | StmtKind::Roughness { target, values, options } => {
                let mut v = vec![kw.clone(), target.text.clone()];
                v.extend(ordered(options, None));
                v.extend(values.iter().map(|b| format!("{}={}", quantity_text(&b.band), quantity_text(&b.value))));
                v
            }
            StmtKind::Choose { component, param, values, prices, stray, range } => {
                let mut v = vec![kw.clone(), format!("{}.{}", component.text, param.text)];
                if let Some((r, opts)) = range {
                    v.push(range_text(r));
                    v.extend(opts.iter().filter(|o| o.key.text == "tol").map(opt_text));
                    v.extend(ordered(
                        &opts.iter().filter(|o| o.key.text != "tol").cloned().collect::<Vec<_>>(),
                        Some(&crate::registry::cost_schema()),
                    ));
                }
                v.extend(ordered(stray, Some(&crate::registry::cost_schema())));
                for (x, price) in values.iter().zip(prices) {
                    v.push(match x {
                        Value::Quantity(q) => quantity_text(q),
                        Value::Name(i) | Value::Str(i) => i.text.clone(),
                    });
                    v.extend(ordered(price, Some(&crate::registry::cost_schema())));
                }
                v
            }
            StmtKind::ChooseAs { component, kind, params, cost } => {
                let mut v = vec![kw.clone(), component.text.clone(), "as".into(), kind.text.clone()];
                v.extend(ordered(params, reg.get(&kind.text)));
                if let Some(cost) = cost {
                    v.push("cost".into());
                    v.extend(ordered(cost, Some(&crate::registry::cost_schema())));
                }
                v
            }
            StmtKind::Cost { target, options } => {
                let mut v = vec![kw.clone(), target.text.clone()];
                v.extend(ordered(options, Some(&crate::registry::cost_schema())));
                v
            }
            StmtKind::Require { quantity, node, band, bound, options } => {
                let inside = match band {
                    Some(r) => format!("{}, {}", node.text, range_text(r)),
                    None => node.text.clone(),
                };
                let mut v = vec![kw.clone(), format!("{}({inside})", quantity.text)];
                match bound.as_ref() {
                    crate::syntax::BoundAst::AtMost { value, .. } => v.extend(["<=".into(), quantity_text(value)]),
                    crate::syntax::BoundAst::AtLeast { value, .. } => v.extend([">=".into(), quantity_text(value)]),
                    crate::syntax::BoundAst::In { range, .. } => v.extend(["in".into(), range_text(range)]),
                }
                v.extend(ordered(options, None));
                v
            }
            StmtKind::Limit { name, level, values, options } => {
                let mut v = vec![kw.clone()];
                v.extend(name.iter().map(|n| n.text.clone()));
                v.extend(level.iter().map(quantity_text));
                v.extend(ordered(options, None));
                v.extend(values.iter().map(|b| format!("{}={}", quantity_text(&b.band), quantity_text(&b.value))));
                v
            }
        }
    }

    fn finish(self) -> String {
        // Trailing comments of a table align one space after its longest line
        // that carries one.
        let mut column: HashMap<usize, usize> = HashMap::new();
        for l in &self.lines {
            if let (Some(g), Some(_), false) = (l.group, &l.comment, l.code.is_empty()) {
                let w = l.code.chars().count();
                column.entry(g).and_modify(|c| *c = (*c).max(w)).or_insert(w);
            }
        }
        let mut out = String::new();
        for (i, l) in self.lines.iter().enumerate() {
            if l.blank_before && i > 0 {
                out.push_str(self.newline);
            }
            for _ in 0..l.indent {
                out.push_str("  ");
            }
            out.push_str(&l.code);
            if let Some(c) = &l.comment {
                if !l.code.is_empty() {
                    let w = l.code.chars().count();
                    let col = l.group.and_then(|g| column.get(&g).copied()).unwrap_or(w);
                    out.extend(std::iter::repeat_n(' ', col.saturating_sub(w) + 1));
                }
                out.push_str(c);
            }
            out.push_str(self.newline);
        }
        out
    }
}

/// Blocks at the top of a file, between which one blank line stands.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Class {
    /// `tvl`, `frequency`, `bands`, `plugin`.
    Header,
    Track,
    Compare,
    /// Statements that belong in a track (an error at the top, laid out all the same).
    Other,
}

fn class_of(s: &Stmt) -> Class {
    match s.kind {
        StmtKind::Version { .. }
        | StmtKind::Frequency { .. }
        | StmtKind::Bands { .. }
        | StmtKind::Plugin { .. }
        | StmtKind::Transfer { .. }
        | StmtKind::Limit { .. } => Class::Header,
        StmtKind::Compare { .. } => Class::Compare,
        _ => Class::Other,
    }
}

/// Byte offsets where a statement, a track header or a `}` starts: the
/// owners of trailing comments.
fn collect_owners(items: &[Item], out: &mut Vec<usize>) {
    for item in items {
        match item {
            Item::Stmt(s) => out.push(s.span.start),
            Item::Track(t) => {
                out.push(t.header.start);
                collect_owners(&t.body, out);
                if let Some(c) = t.close {
                    out.push(c.start);
                }
            }
        }
    }
}

/// Move the first top-level `tvl` line (with the comments right above it) to
/// the top of the file, below a leading comment block that a blank line sets
/// apart (a file header).
fn hoist_version(elems: &mut Vec<Elem<'_>>, blank: &mut Vec<bool>) {
    let is_version = |e: &Elem<'_>| matches!(e, Elem::Stmt(Stmt { kind: StmtKind::Version { .. }, .. }));
    let Some(v) = elems.iter().position(is_version) else {
        return;
    };
    let first_item = elems.iter().position(|e| !matches!(e, Elem::Comment(_))).unwrap_or(0);
    if v == first_item {
        return;
    }
    // The version's own leading comments: the comments right above it with no
    // blank line between.
    let mut from = v;
    while from > 0 && matches!(elems[from - 1], Elem::Comment(_)) && !blank[from] {
        from -= 1;
    }
    let moved: Vec<Elem<'_>> = elems.drain(from..=v).collect();
    let mut moved_blank: Vec<bool> = blank.drain(from..=v).collect();
    if let Some(b) = blank.get_mut(from) {
        *b |= moved_blank[0];
    }
    // Keep a file header (leading comments followed by a blank line) on top.
    let at = (1..=first_item).filter(|&i| blank[i]).max().unwrap_or(0);
    moved_blank[0] = at > 0;
    if let Some(b) = blank.get_mut(at) {
        *b = false;
    }
    for (k, (e, b)) in moved.into_iter().zip(moved_blank).enumerate() {
        elems.insert(at + k, e);
        blank.insert(at + k, b);
    }
}

fn quantity_text(q: &Quantity) -> String {
    match &q.unit {
        Some(u) => format!("{}{}", q.number, u.text),
        None => q.number.clone(),
    }
}

fn range_text(r: &RangeAst) -> String {
    let from = quantity_text(&r.from);
    // `10. ..20` must not become `10...20` (read as 10..0.20).
    let sep = if from.ends_with('.') { " .." } else { ".." };
    format!("{from}{sep}{}", quantity_text(&r.to))
}

fn opt_text(o: &Opt) -> String {
    match &o.value {
        None => o.key.text.clone(),
        Some(Value::Quantity(q)) => format!("{}={}", o.key.text, quantity_text(q)),
        Some(Value::Name(n)) => format!("{}={}", o.key.text, n.text),
        Some(Value::Str(s)) => format!("{}=\"{}\"", o.key.text, s.text),
    }
}

/// Options in schema order; unknown ones after, in their original order. A
/// bare unit set apart from a bare number (`mass=150 kg`, `load a 1 kN`) stays
/// right after it, so the check still reads it as the misplaced unit it is.
fn ordered(opts: &[Opt], schema: Option<&KindSchema>) -> Vec<String> {
    let rank = |o: &Opt| schema.and_then(|s| s.param_index(&o.key.text));
    // Groups of (sort key, options): a stray unit joins the option before it.
    let mut groups: Vec<((usize, usize), Vec<&Opt>)> = Vec::new();
    for (i, o) in opts.iter().enumerate() {
        // Any bare word that reads as a unit stays glued to the option before
        // it, whether or not that option's number has a unit: moving it next to
        // another (unit-less) number would change what `tvl check` says of it.
        let stray_unit = o.value.is_none() && rank(o).is_none() && units::parse_unit(&o.key.text).is_ok();
        match groups.last_mut() {
            Some((_, g)) if stray_unit => g.push(o),
            // Right after the lead: it stays first.
            None if stray_unit => groups.push(((0, i), vec![o])),
            _ => groups.push(((rank(o).map_or(usize::MAX, |r| r + 1), i), vec![o])),
        }
    }
    groups.sort_by_key(|(k, _)| *k);
    // One cell per group: a table keeps a stray unit next to its number.
    groups.into_iter().map(|(_, g)| g.into_iter().map(opt_text).collect::<Vec<_>>().join(" ")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(s: &str) -> String {
        let out = format(s, &Registry::builtin()).unwrap_or_else(|d| panic!("{d:#?}"));
        let again = format(&out, &Registry::builtin()).unwrap();
        assert_eq!(again, out, "not idempotent");
        out
    }

    #[test]
    fn aligns_a_table_and_orders_parameters() {
        let src = "track t {\n mass_spring   wagon damp=10% mass=22500kg k=8MN/m\n  mass_spring unsprung  k=395GN/m mass=1500kg damp=10%\n  spread width=0.3m angle=26.6deg length=2.6m\n  rock floor  cp=5000m/s rho=2700kg/m3\nload unsprung 1kN\n}\n";
        assert_eq!(
            fmt(src),
            "track t {\n  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%\n  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%\n  spread angle=26.6deg length=2.6m width=0.3m\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load unsprung 1kN\n}\n"
        );
    }

    #[test]
    fn unknown_parameters_and_flags_go_last_in_their_order() {
        assert_eq!(
            fmt("frequency 10Hz..500Hz log points=30\ntrack t {\n  layer b zeta=1 damp=1% E=1Pa yy=2 thickness=1\n}\n"),
            "frequency 10Hz..500Hz points=30 log\n\ntrack t {\n  layer b thickness=1 E=1Pa damp=1% zeta=1 yy=2\n}\n"
        );
    }

    #[test]
    fn a_unit_set_apart_stays_with_its_number() {
        assert_eq!(
            fmt("track t {\n  mass_spring a damp=1% mass=150 kg k=1N/m\n  load a 1 kN phase=1deg\n}\n"),
            "track t {\n  mass_spring a mass=150 kg k=1N/m damp=1%\n  load a 1 kN phase=1deg\n}\n"
        );
    }

    #[test]
    fn keeps_comments_where_they_stand() {
        let src = "# header\n\n# about t\ntrack t {   # the track\n  # the sleeper\n  mass s mass=1kg # heavy\n  mass_spring axle mass=2kg k=1N/m  # pad\n\n\n  # last words\n}  # closed\n# end\n";
        assert_eq!(
            fmt(src),
            "# header\n\n# about t\ntrack t { # the track\n  # the sleeper\n  mass        s    mass=1kg        # heavy\n  mass_spring axle mass=2kg k=1N/m # pad\n\n  # last words\n} # closed\n# end\n"
        );
    }

    #[test]
    fn joins_continuations() {
        assert_eq!(
            fmt("track t {\n  layer b thickness=1m \\\n     rho=2kg/m3 \\\n  E=3Pa # c\n}\n"),
            "track t {\n  layer b thickness=1m rho=2kg/m3 E=3Pa # c\n}\n"
        );
    }

    #[test]
    fn blank_lines_between_blocks() {
        let src =
            "tvl 1\nfrequency 1Hz..2Hz\ntrack a {\n}\ntrack b {\n}\ncompare a against b\n\n\ncompare b against a\n";
        assert_eq!(
            fmt(src),
            "tvl 1\nfrequency 1Hz..2Hz\n\ntrack a {\n}\n\ntrack b {\n}\n\ncompare a against b\n\ncompare b against a\n"
        );
    }

    #[test]
    fn a_comment_after_a_block_stays_with_it() {
        let src = "track a {\n}\n# about a\n\ntrack b {\n}\n# about b\ntrack c {\n}\n";
        assert_eq!(fmt(src), "track a {\n}\n# about a\n\ntrack b {\n}\n\n# about b\ntrack c {\n}\n");
    }

    #[test]
    fn moves_the_version_to_the_top_below_a_header() {
        assert_eq!(
            fmt("# header\n\nfrequency 1Hz..2Hz\n# version\ntvl 1\n"),
            "# header\n\n# version\ntvl 1\nfrequency 1Hz..2Hz\n"
        );
    }

    #[test]
    fn keeps_crlf_and_quantities_as_written() {
        assert_eq!(fmt("track t {\r\n  mass s   mass=0.3t\r\n}\r\n"), "track t {\r\n  mass s mass=0.3t\r\n}\r\n");
    }

    #[test]
    fn a_range_ending_in_a_dot_keeps_its_meaning() {
        assert_eq!(fmt("frequency 10. .. .5\n"), "frequency 10. ...5\n");
    }

    #[test]
    fn refuses_syntax_errors() {
        let errs = format("track t {\n  mass = 3\n}\n", &Registry::builtin()).unwrap_err();
        assert_eq!(errs[0].code, Code::Syntax);
    }

    #[test]
    fn empty_and_comment_only_files() {
        assert_eq!(fmt(""), "");
        assert_eq!(fmt("\n\n# only\n\n"), "# only\n");
    }
}
