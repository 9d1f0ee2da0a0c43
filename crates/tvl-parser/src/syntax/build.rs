//! A parsed line (pest pairs) → its statement in the syntax tree.

use pest::iterators::Pair;

use super::{BandValue, BoundAst, Ident, LineKind, Opt, Quantity, RangeAst, Rule, Stmt, StmtKind, Value};
use crate::diagnostic::Span;
use crate::statements::Statement;

/// What a line that parsed gives the block assembly of [`super::parse`].
#[allow(clippy::large_enum_variant)] // a statement is the common case
pub(super) enum Line {
    Stmt(Stmt),
    /// `track NAME {`: the name and the header's span.
    Open(Option<Ident>, Span),
    /// `}`.
    Close(Span),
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
            Rule::unit | Rule::req_unit => unit = Some(ident(&q, base)),
            _ => {}
        }
    }
    Quantity { number, number_span, unit, span }
}

fn range(p: Pair<Rule>, base: usize) -> RangeAst {
    let span = span_of(&p, base);
    let mut qs = p
        .into_inner()
        .filter(|q| matches!(q.as_rule(), Rule::quantity | Rule::req_quantity))
        .map(|q| quantity(q, base));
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

/// The line `p` (the statement pair of a line of `kind`, which parsed) at
/// byte `base`. One exhaustive `match` on the statement: a statement of the
/// table without its arm here does not compile.
pub(super) fn line(kind: LineKind, p: Pair<Rule>, base: usize) -> Line {
    let span = span_of(&p, base);
    let inner: Vec<Pair<Rule>> = p.into_inner().collect();
    let find = |r: Rule| inner.iter().find(|q| q.as_rule() == r).cloned();
    let idents: Vec<Ident> = inner.iter().filter(|q| q.as_rule() == Rule::ident).map(|q| ident(q, base)).collect();
    let statement = match kind {
        LineKind::Close => return Line::Close(span),
        LineKind::Component => {
            let kind = StmtKind::Component {
                kind: idents[0].clone(),
                name: idents[1].clone(),
                params: options(inner.iter().cloned(), base),
            };
            return Line::Stmt(Stmt { kind, span });
        }
        LineKind::Statement(s) => s,
    };
    let kind = match statement {
        Statement::Track => return Line::Open(idents.into_iter().next(), span),
        Statement::Version => StmtKind::Version { number: ident(&find(Rule::number).expect("grammar"), base) },
        Statement::Frequency => StmtKind::Frequency {
            range: range(find(Rule::range).expect("grammar"), base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Bands => StmtKind::Bands {
            kind: ident(&find(Rule::band_kind).expect("grammar"), base),
            range: range(find(Rule::range).expect("grammar"), base),
        },
        Statement::Plugin => {
            let s = find(Rule::string).expect("grammar");
            let inner = s.into_inner().next().expect("grammar");
            StmtKind::Plugin { path: ident(&inner, base) }
        }
        Statement::Spread => StmtKind::Spread { options: options(inner.iter().cloned(), base) },
        Statement::Load => StmtKind::Load {
            target: idents[0].clone(),
            amplitude: quantity(find(Rule::quantity).expect("grammar"), base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Compare => {
            let mut tracks = idents;
            let reference = tracks.pop().expect("grammar: compare has a reference");
            StmtKind::Compare { tracks, reference }
        }
        Statement::Sweep => StmtKind::Sweep {
            component: idents[0].clone(),
            param: idents[1].clone(),
            range: range(find(Rule::range).expect("grammar"), base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Transfer => StmtKind::Transfer {
            name: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Spectrum => StmtKind::Spectrum {
            target: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Roughness => StmtKind::Roughness {
            target: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Profile => StmtKind::Profile {
            name: idents[0].clone(),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
        Statement::Cost => StmtKind::Cost { target: idents[0].clone(), options: options(inner.iter().cloned(), base) },
        Statement::Choose if find(Rule::choose_as).is_some() => {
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
        Statement::Choose if find(Rule::choose_range).is_some() => {
            let inner: Vec<Pair<Rule>> = find(Rule::choose_range).expect("checked").into_inner().collect();
            let r = range(inner.iter().find(|q| q.as_rule() == Rule::range).expect("grammar").clone(), base);
            let opts = inner.iter().filter(|q| q.as_rule() == Rule::param).map(|q| option(q.clone(), base)).collect();
            StmtKind::Choose {
                component: idents[0].clone(),
                param: idents[1].clone(),
                values: Vec::new(),
                prices: Vec::new(),
                stray: Vec::new(),
                range: Some((r, opts)),
            }
        }
        Statement::Choose => {
            let (mut values, mut prices, mut stray) = (Vec::new(), Vec::<Vec<Opt>>::new(), Vec::new());
            let mut names = 0;
            for q in &inner {
                match q.as_rule() {
                    Rule::quantity | Rule::ident if names >= 2 || q.as_rule() == Rule::quantity => {
                        values.push(value(q.clone(), base));
                        prices.push(Vec::new());
                    }
                    Rule::ident => names += 1,
                    Rule::param => match prices.last_mut() {
                        Some(p) => p.push(option(q.clone(), base)),
                        None => stray.push(option(q.clone(), base)),
                    },
                    _ => {}
                }
            }
            StmtKind::Choose {
                component: idents[0].clone(),
                param: idents[1].clone(),
                values,
                prices,
                stray,
                range: None,
            }
        }
        Statement::Require => {
            let bound = match find(Rule::req_op) {
                Some(op) => {
                    let value = quantity(find(Rule::quantity).expect("grammar: an operator has a value"), base);
                    let op_span = span_of(&op, base);
                    if op.as_str() == "<=" {
                        BoundAst::AtMost { op: op_span, value }
                    } else {
                        BoundAst::AtLeast { op: op_span, value }
                    }
                }
                None => BoundAst::In {
                    op: span_of(&find(Rule::kw_in).expect("grammar: `in` without an operator"), base),
                    range: range(find(Rule::range).expect("grammar: `in` has a range"), base),
                },
            };
            StmtKind::Require {
                quantity: idents[0].clone(),
                node: idents[1].clone(),
                band: find(Rule::req_range).map(|r| Box::new(range(r, base))),
                bound: Box::new(bound),
                options: options(inner.iter().cloned(), base),
            }
        }
        Statement::Limit => StmtKind::Limit {
            name: idents.first().cloned(),
            level: find(Rule::quantity).map(|q| quantity(q, base)),
            values: band_values(&inner, base),
            options: options(inner.iter().cloned(), base),
        },
    };
    Line::Stmt(Stmt { kind, span })
}
