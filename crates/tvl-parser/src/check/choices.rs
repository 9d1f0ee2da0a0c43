//! `cost` and `choose`: what a design costs, and the values and alternatives
//! a design search may pick among (docs/language.md, "cost", "choose").

use super::kind::build_kind;
use super::track::{component_index, layer_thick_enough};
use super::{check_range, closest, eval_value, list, validate, Cx};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir;
use crate::registry::{cost_schema, KindSchema, ParamSchema, ParamType, Registry};
use crate::syntax::{Ident, Item, Opt, RangeAst, Stmt, StmtKind, TrackBlock, Value};
use tvl_solver::kinds::KindExt;

/// Lower every `cost` statement of the track blocks (names checked when every
/// track lowered).
pub(super) fn lower_costs(blocks: &[&TrackBlock], tracks: Option<&[ir::Track]>, cx: &mut Cx) -> Vec<ir::Cost> {
    let schema = cost_schema();
    let mut out = Vec::new();
    for (ti, block) in blocks.iter().enumerate() {
        let mut seen: Vec<(String, Span)> = Vec::new();
        for item in &block.body {
            let Item::Stmt(s) = item else { continue };
            let StmtKind::Cost { target, options } = &s.kind else { continue };
            let owner = format!("`cost {}`", target.text);
            let v = validate(&schema, options, &owner, s.span, &[], None, cx);
            if let Some((_, first)) = seen.iter().find(|(n, _)| *n == target.text) {
                cx.push(
                    Diagnostic::new(Code::DuplicateName, target.span, format!("`{}` has a cost already", target.text))
                        .with_label("second cost")
                        .with_related(*first, "first here")
                        .with_help("give one `cost` per component"),
                );
                continue;
            }
            seen.push((target.text.clone(), target.span));
            let Some(tracks) = tracks else { continue };
            let track = &tracks[ti];
            let Some(ci) = component_index(track, target, || "name a component of this track".to_string(), cx) else {
                continue;
            };
            if !v.complete {
                continue;
            }
            let per_metre = match v.get(&schema, "per_m") {
                Some(c) => c,
                None => {
                    let thickness = track.components[ci].kind.thickness();
                    if thickness <= 0.0 {
                        cx.push(
                            Diagnostic::new(
                                Code::Structure,
                                s.span,
                                format!("{owner}: `per_m3` needs a component with a thickness"),
                            )
                            .with_label("no thickness")
                            .with_help(format!("`{}` has no volume: give its cost `per_m=…`", target.text)),
                        );
                        continue;
                    }
                    v.get(&schema, "per_m3").unwrap_or(0.0) * thickness * v.get(&schema, "width").unwrap_or(0.0)
                }
            };
            let source = cx.source(s.span);
            out.push(ir::Cost { track: ti, component: ci, per_metre, source });
        }
    }
    out
}

/// Lower every `choose COMPONENT.PARAM V1 V2 …` of the track blocks.
pub(super) fn lower_choices(
    blocks: &[&TrackBlock],
    registry: &Registry,
    tracks: Option<&[ir::Track]>,
    cx: &mut Cx,
) -> Vec<ir::Choice> {
    let mut out = Vec::new();
    for (ti, block) in blocks.iter().enumerate() {
        let mut seen: Vec<(String, Span)> = Vec::new();
        let mut priced: Vec<(String, Span)> = Vec::new();
        let comps: Vec<(&Ident, &Ident, &[crate::syntax::Opt], Span)> = block
            .body
            .iter()
            .filter_map(|i| match i {
                Item::Stmt(Stmt { kind: StmtKind::Component { kind, name, params }, span }) => {
                    Some((kind, name, &params[..], *span))
                }
                _ => None,
            })
            .collect();
        for item in &block.body {
            let Item::Stmt(s) = item else { continue };
            let StmtKind::Choose { component, param, values, prices, stray, range } = &s.kind else { continue };
            let key = format!("{}.{}", component.text, param.text);
            let Some(&(kind, _, params, comp_span)) = comps.iter().find(|c| c.1.text == component.text) else {
                if block.broken_names.contains(&component.text) {
                    continue;
                }
                let help = closest(&component.text, comps.iter().map(|c| c.1.text.as_str()))
                    .map(|c| format!("did you mean `{c}`?"))
                    .unwrap_or_else(|| "name a component of this track".to_string());
                cx.push(
                    Diagnostic::new(
                        Code::UnknownName,
                        component.span,
                        format!("no component `{}` in this track", component.text),
                    )
                    .with_label("unknown component")
                    .with_help(help),
                );
                continue;
            };
            let Some(schema) = registry.get(&kind.text) else { continue };
            let Some(p) = schema.param(&param.text) else {
                let help = closest(&param.text, schema.params.iter().map(|p| p.name.as_str()))
                    .map(|c| format!("did you mean `{c}`?"))
                    .unwrap_or_else(|| {
                        format!(
                            "`{}` takes {}",
                            kind.text,
                            list(schema.params.iter().map(|p| p.name.as_str()).collect())
                        )
                    });
                cx.push(
                    Diagnostic::new(
                        Code::UnknownParam,
                        param.span,
                        format!("`{}` has no parameter `{}`", kind.text, param.text),
                    )
                    .with_label("unknown parameter")
                    .with_help(help),
                );
                continue;
            };
            if !matches!(p.ty, ParamType::Quantity(_)) {
                cx.push(
                    Diagnostic::new(Code::Structure, param.span, format!("`{}` cannot be chosen", param.text))
                        .with_label("not a quantity")
                        .with_help("only quantity parameters can be chosen: write each structure as its own track"),
                );
                continue;
            }
            if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
                cx.push(
                    Diagnostic::new(Code::DuplicateParam, s.span, format!("`{key}` is chosen twice"))
                        .with_label("again here")
                        .with_related(*first, "first here")
                        .with_help("list every alternative in one `choose`"),
                );
                continue;
            }
            seen.push((key.clone(), s.span));
            // A parameter whose alternative is written cannot be chosen.
            let written = params.iter().find(|o| o.key.text == param.text);
            if written.is_none() && !alternative_free(schema, params, kind, component, param, cx) {
                continue;
            }
            if let Some((r, opts)) = range {
                let Some((range, ends)) = range_of(r, opts, p, kind, component, param, params, cx) else {
                    continue;
                };
                if tracks.is_none() {
                    continue;
                }
                let (target, replace) = match written {
                    Some(o) => (cx.source(o.span), true),
                    None => (cx.source(Span::new(comp_span.end, comp_span.end)), false),
                };
                let price: Vec<Opt> = opts.iter().filter(|o| o.key.text != "tol").cloned().collect();
                // Priced as the range, not as one of its ends.
                let written_range = format!("{}..{}", quantity_text(&r.from), quantity_text(&r.to));
                let from = [Value::Name(Ident { text: written_range, span: r.span })];
                let Some(mut prices) =
                    value_prices(block, s, &key, component, schema, &from, &[price], &[], comp_span, cx)
                else {
                    continue;
                };
                if let Some(pr) = &mut prices {
                    // One price for the whole range: each end (and every value
                    // searched) writes it.
                    pr.costs = vec![pr.costs[0].clone(); 2];
                    if let Some((_, first)) = priced.iter().find(|(n, _)| *n == component.text) {
                        cx.push(
                            Diagnostic::new(
                                Code::ConflictingParams,
                                s.span,
                                format!("`{}` is priced by another `choose` already", component.text),
                            )
                            .with_label("a second priced choice")
                            .with_related(*first, "priced here")
                            .with_help("price one choice of a component"),
                        );
                        continue;
                    }
                    priced.push((component.text.clone(), s.span));
                }
                let source = cx.source(s.span);
                out.push(ir::Choice {
                    track: ti,
                    parameter: key,
                    values_text: ends.iter().map(|&x| range.text(x)).collect(),
                    values: ends.to_vec(),
                    target,
                    replace,
                    source,
                    alternatives: None,
                    prices,
                    range: Some(range),
                });
                continue;
            }
            if values.len() < 2 {
                cx.push(
                    Diagnostic::new(Code::MissingParam, s.span, format!("`choose {key}` needs at least two values"))
                        .with_label("one alternative")
                        .with_help(format!(
                            "list the alternatives, e.g. `choose {key} {} …`",
                            values.first().map_or("…".into(), value_text)
                        )),
                );
                continue;
            }
            let Some(si) = choice_values(values, p, kind, component, param, params, cx) else {
                continue;
            };
            if tracks.is_none() {
                continue;
            }
            let (target, replace) = match written {
                Some(o) => (cx.source(o.span), true),
                None => (cx.source(Span::new(comp_span.end, comp_span.end)), false),
            };
            let Some(prices) = value_prices(block, s, &key, component, schema, values, prices, stray, comp_span, cx)
            else {
                continue;
            };
            if prices.is_some() {
                if let Some((_, first)) = priced.iter().find(|(n, _)| *n == component.text) {
                    cx.push(
                        Diagnostic::new(
                            Code::ConflictingParams,
                            s.span,
                            format!("`{}` is priced by another `choose` already", component.text),
                        )
                        .with_label("a second priced choice")
                        .with_related(*first, "priced here")
                        .with_help(
                            "price one choice of a component, or write each combination as a whole alternative \
                             (`choose NAME as KIND … cost per_m=…`)",
                        ),
                    );
                    continue;
                }
                priced.push((component.text.clone(), s.span));
            }
            let source = cx.source(s.span);
            out.push(ir::Choice {
                track: ti,
                parameter: key,
                values_text: values.iter().map(value_text).collect(),
                values: si,
                target,
                replace,
                source,
                alternatives: None,
                prices,
                range: None,
            });
        }
    }
    out.extend(lower_alternatives(blocks, registry, tracks, cx));
    out
}

/// The prices written after the values of `choose KEY V1 [price…] …` (`s`):
/// `Some(None)` when no value has one, `Some(Some(..))` the `cost` statement
/// each value writes, `None` when a price is wrong (reported). A price is the
/// options of a `cost` statement (`per_m=…`, or `per_m3=… width=…` for a
/// component with a thickness); a value without one keeps the component's
/// `cost` as written.
#[allow(clippy::too_many_arguments)]
fn value_prices(
    block: &TrackBlock,
    s: &Stmt,
    key: &str,
    component: &Ident,
    schema: &KindSchema,
    values: &[Value],
    prices: &[Vec<Opt>],
    stray: &[Opt],
    comp_span: Span,
    cx: &mut Cx,
) -> Option<Option<ir::Prices>> {
    if let Some(o) = stray.first() {
        cx.push(
            Diagnostic::new(
                Code::Structure,
                o.span,
                format!("`{}` stands before the first value of `choose {key}`", o.key.text),
            )
            .with_label("no value to price")
            .with_help(format!("a price follows the value it prices: `choose {key} VALUE {} …`", o.key.text)),
        );
        return None;
    }
    if prices.iter().all(|p| p.is_empty()) {
        return Some(None);
    }
    let cost_schema = crate::registry::cost_schema();
    let mut costs = Vec::with_capacity(values.len());
    let mut ok = true;
    for (x, opts) in values.iter().zip(prices) {
        if opts.is_empty() {
            costs.push(None);
            continue;
        }
        let owner = format!("the price of `{key}` = {}", value_text(x));
        let cv = validate(&cost_schema, opts, &owner, s.span, &[], None, cx);
        if !cv.complete {
            ok = false;
            continue;
        }
        if cv.get(&cost_schema, "per_m").is_none() && schema.param("thickness").is_none() {
            let span = opts.iter().find(|o| o.key.text == "per_m3").map_or(s.span, |o| o.span);
            cx.push(
                Diagnostic::new(Code::Structure, span, format!("{owner}: `per_m3` needs a component with a thickness"))
                    .with_label("no thickness")
                    .with_help(format!("`{}` has no volume: price it `per_m=…`", component.text)),
            );
            ok = false;
            continue;
        }
        costs.push(Some(format!("cost {} {}", component.text, opts_text(opts))));
    }
    if !ok {
        return None;
    }
    let written_cost = block.body.iter().find_map(|i| match i {
        Item::Stmt(c) if matches!(&c.kind, StmtKind::Cost { target, .. } if target.text == component.text) => {
            Some(c.span)
        }
        _ => None,
    });
    let (cost_span, cost_replace) = match written_cost {
        Some(sp) => (sp, true),
        None => (Span::new(comp_span.end, comp_span.end), false),
    };
    Some(Some(ir::Prices { costs, cost_target: cx.source(cost_span), cost_replace }))
}

/// The range of `choose KEY FROM..TO [tol=…] …` (`r`, its options `opts`):
/// each end checked as a value of the parameter `p` (unit, bounds, what a
/// design with it would fail on), the ends rising, the tolerance of the
/// parameter's dimension, above zero and below the range's width. With it,
/// the two ends in SI. `None` when one does not check (reported).
#[allow(clippy::too_many_arguments)]
fn range_of(
    r: &RangeAst,
    opts: &[Opt],
    p: &ParamSchema,
    kind: &Ident,
    component: &Ident,
    param: &Ident,
    params: &[Opt],
    cx: &mut Cx,
) -> Option<(ir::ChoiceRange, [f64; 2])> {
    let key = format!("{}.{}", component.text, param.text);
    let (from, to) = (Value::Quantity(r.from.clone()), Value::Quantity(r.to.clone()));
    // Each end on its own: equal ends are an empty range, not a duplicate.
    let lo = choice_values(std::slice::from_ref(&from), p, kind, component, param, params, cx);
    let hi = choice_values(std::slice::from_ref(&to), p, kind, component, param, params, cx);
    let (lo, hi) = (lo?[0], hi?[0]);
    if lo >= hi {
        let (message, help) = if lo == hi {
            (
                format!("the range of `choose {key}` holds one value"),
                format!(
                    "a continuous choice needs a range: widen it, or write the value in the component \
                     (or list values: `choose {key} {} …`)",
                    value_text(&from)
                ),
            )
        } else {
            (
                format!("the range of `choose {key}` runs downwards"),
                format!("write the smaller end first: `choose {key} {}..{}`", value_text(&to), value_text(&from)),
            )
        };
        cx.push(Diagnostic::new(Code::Range, r.span, message).with_label("not a rising range").with_help(help));
        return None;
    }
    let tols: Vec<&Opt> = opts.iter().filter(|o| o.key.text == "tol").collect();
    if let Some(second) = tols.get(1) {
        cx.push(
            Diagnostic::new(Code::DuplicateParam, second.span, format!("`tol` is given twice in `choose {key}`"))
                .with_label("again here")
                .with_related(tols[0].span, "first here")
                .with_help("give one tolerance"),
        );
        return None;
    }
    let width = hi - lo;
    let written_tol = tols.first().and_then(|o| o.value.as_ref()).map(value_text);
    let tol = match tols.first() {
        None => width / 1000.0,
        Some(o) => {
            let v = o.value.as_ref()?;
            let mut as_tol = p.clone();
            as_tol.name = "tol".into();
            as_tol.min = None;
            as_tol.max = None;
            let t = eval_value(v, &as_tol, cx)?;
            if !(t > 0.0 && t < width) {
                let dim = p.dimension();
                cx.push(
                    Diagnostic::new(
                        Code::Range,
                        v.span(),
                        format!(
                            "the tolerance of `choose {key}` must be above zero and below the range's width of {}, \
                             found {}",
                            super::values::format_value(width, dim),
                            super::values::format_value(t, dim)
                        ),
                    )
                    .with_label("out of range")
                    .with_help(format!(
                        "the search brackets the cheapest value this closely: e.g. `tol={}` (the default is a \
                         thousandth of the range)",
                        super::values::format_value(width / 100.0, dim).replace(' ', "")
                    )),
                );
                return None;
            }
            t
        }
    };
    let unit = r.from.unit.as_ref().or(r.to.unit.as_ref()).map_or(String::new(), |u| u.text.clone());
    let unit_si = crate::units::parse_unit(&unit).map_or(1.0, |u| u.factor);
    // One decimal more than the tolerance needs, and as many as the ends are written with.
    let mut decimals = ((-(tol / unit_si).log10()).ceil().max(0.0) as usize + 1).min(15);
    let exact = |x: f64, d: usize| {
        let s = 10f64.powi(d as i32);
        let u = x / unit_si;
        ((u * s).round() / s - u).abs() <= 1e-12 * u.abs().max(1e-300)
    };
    while decimals < 15 && !(exact(lo, decimals) && exact(hi, decimals)) {
        decimals += 1;
    }
    let tol_text = written_tol.unwrap_or_else(|| {
        let t = format!("{:.3e}", tol / unit_si);
        format!("{}{unit}", t.parse::<f64>().map_or(t.clone(), |x| x.to_string()))
    });
    Some((ir::ChoiceRange { lo, hi, tol, tol_text, unit, unit_si, decimals }, [lo, hi]))
}

/// Whether `param` may be chosen although the component does not write it:
/// not when it gives an alternative of it instead (`k` for a chosen `s`).
fn alternative_free(
    schema: &KindSchema,
    params: &[Opt],
    kind: &Ident,
    component: &Ident,
    param: &Ident,
    cx: &mut Cx,
) -> bool {
    let Some(alt) = schema.alternative_of(&param.text) else {
        return true;
    };
    let other = params.iter().find(|o| {
        o.key.text != param.text
            && alt.sets.iter().flatten().any(|n| *n == o.key.text)
            && !alt.sets.iter().any(|set| set.contains(&param.text) && set.contains(&o.key.text))
    });
    let Some(o) = other else {
        return true;
    };
    cx.push(
        Diagnostic::new(
            Code::ConflictingParams,
            param.span,
            format!("`{} {}` gives `{}`, so `{}` cannot be chosen", kind.text, component.text, o.key.text, param.text),
        )
        .with_label("conflicts")
        .with_related(o.span, "given here")
        .with_help(format!("choose `{}` instead, or write `{}` in the component", o.key.text, param.text)),
    );
    false
}

/// The values of `choose KEY V1 V2 …` in SI, each checked as the parameter
/// `p` and for what a design with it would fail on (said here, so that
/// `tvl check` passes only files `tvl optimize` can search); a value listed
/// twice is a warning. `None` when one does not check.
fn choice_values(
    values: &[Value],
    p: &ParamSchema,
    kind: &Ident,
    component: &Ident,
    param: &Ident,
    params: &[Opt],
    cx: &mut Cx,
) -> Option<Vec<f64>> {
    let key = format!("{}.{}", component.text, param.text);
    let mut ok = true;
    let mut si = Vec::new();
    for v in values {
        match eval_value(v, p, cx) {
            Some(x) if check_range(p, x, v, cx) => si.push(x),
            _ => ok = false,
        }
    }
    if !ok {
        return None;
    }
    // What a design with one of these values would fail on, said here,
    // so that `tvl check` passes only files `tvl optimize` can search.
    for (v, &x) in values.iter().zip(&si) {
        let fails = match (kind.text.as_str(), param.text.as_str()) {
            ("layer", "thickness") => !layer_thick_enough(x, v.span(), cx),
            ("mass_spring", "mass") if x <= 0.0 && given(params, "f0") && !given(params, "k") => {
                cx.push(
                    Diagnostic::new(Code::Range, v.span(), "`f0` with a zero mass gives no stiffness")
                        .with_label("k = m(2πf0)² = 0 in this design")
                        .with_help(format!("`{} {}` gives `f0`: choose masses above zero", kind.text, component.text)),
                );
                true
            }
            _ => false,
        };
        ok &= !fails;
    }
    for (j, (v, x)) in values.iter().zip(&si).enumerate() {
        if let Some(i) = si[..j].iter().position(|y| y == x) {
            cx.push(
                Diagnostic::new(
                    Code::WarnDuplicateChoice,
                    v.span(),
                    format!("`choose {key}` lists {} twice", value_text(&values[i])),
                )
                .with_label("the same value again")
                .with_related(values[i].span(), "first here")
                .with_help("each value is one more design to solve: list it once"),
            );
        }
    }
    ok.then_some(si)
}

/// The text of `key=value` options, as a statement would write them.
fn opts_text(opts: &[crate::syntax::Opt]) -> String {
    opts.iter()
        .map(|o| match &o.value {
            None => o.key.text.clone(),
            Some(Value::Str(v)) => format!("{}=\"{}\"", o.key.text, v.text),
            Some(v) => format!("{}={}", o.key.text, value_text(v)),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// A component's alternatives: its name, each alternative's statement text and
/// own `cost` statement, and the statements (the component's, then each
/// `choose … as`).
type AltGroup = (String, Vec<(String, Option<String>)>, Vec<Span>);

/// Lower every `choose COMPONENT as KIND key=value … [cost …]` of the track
/// blocks: per component, one choice among the component as written and its
/// alternatives (in file order).
fn lower_alternatives(
    blocks: &[&TrackBlock],
    registry: &Registry,
    tracks: Option<&[ir::Track]>,
    cx: &mut Cx,
) -> Vec<ir::Choice> {
    let cost_schema = cost_schema();
    let mut out = Vec::new();
    for (ti, block) in blocks.iter().enumerate() {
        let stmts: Vec<&Stmt> = block
            .body
            .iter()
            .filter_map(|i| match i {
                Item::Stmt(s) => Some(s),
                _ => None,
            })
            .collect();
        // Component name → (the alternatives' texts and costs, their statements).
        let mut groups: Vec<AltGroup> = Vec::new();
        let mut ok = true;
        for s in &stmts {
            let StmtKind::ChooseAs { component, .. } = &s.kind else { continue };
            let Some((comp, text, cost_text)) = alternative(s, &stmts, block, registry, &cost_schema, cx) else {
                ok = false;
                continue;
            };
            match groups.iter_mut().find(|g| g.0 == component.text) {
                Some(g) => {
                    if let Some(i) = g.1.iter().position(|a| a.0 == text && a.1 == cost_text) {
                        cx.push(
                            Diagnostic::new(
                                Code::WarnDuplicateChoice,
                                s.span,
                                format!("this alternative of `{}` is listed already", component.text),
                            )
                            .with_label("the same alternative again")
                            .with_related(g.2[i], "first here")
                            .with_help("each alternative is one more design to solve: list it once"),
                        );
                    }
                    g.1.push((text, cost_text));
                    g.2.push(s.span);
                }
                None => {
                    let written =
                        format!("{} {} {}", comp.0.text, component.text, opts_text(comp.1)).trim_end().to_string();
                    if written == text && cost_text.is_none() {
                        cx.push(
                            Diagnostic::new(
                                Code::WarnDuplicateChoice,
                                s.span,
                                format!("this alternative of `{}` is the component as written", component.text),
                            )
                            .with_label("the same alternative again")
                            .with_related(comp.2, "written here")
                            .with_help("the written component is the first alternative already: list it once"),
                        );
                    }
                    groups.push((
                        component.text.clone(),
                        vec![(written, None), (text, cost_text)],
                        vec![comp.2, s.span],
                    ));
                }
            }
        }
        if !ok || tracks.is_none() {
            continue;
        }
        for (name, alts, spans) in groups {
            let (cost_span, cost_replace) =
                match stmts.iter().find(|c| matches!(&c.kind, StmtKind::Cost { target, .. } if target.text == name)) {
                    Some(c) => (c.span, true),
                    None => (Span::new(spans[0].end, spans[0].end), false),
                };
            let target = cx.source(spans[0]);
            let source = cx.source(spans[1]);
            let also = spans[2..].iter().map(|&sp| cx.source(sp)).collect();
            let cost_target = cx.source(cost_span);
            out.push(ir::Choice {
                track: ti,
                parameter: name,
                values: (0..alts.len()).map(|i| i as f64).collect(),
                values_text: alts.iter().map(|a| a.0.clone()).collect(),
                target,
                replace: true,
                source,
                prices: None,
                range: None,
                alternatives: Some(ir::Alternatives {
                    also,
                    costs: alts.into_iter().map(|a| a.1).collect(),
                    cost_target,
                    cost_replace,
                }),
            });
        }
    }
    out
}

/// The parts of a component as written: its kind, its options, its statement.
type Written<'a> = (&'a Ident, &'a [Opt], Span);

/// One `choose NAME as KIND key=value … [cost …]`: an alternative of a
/// component of the track that checks as a component of its kind and fits
/// where the component stands (a rock for the rock, a `spread` above when it
/// needs one, the track's sweeps, its price). The component as written, the
/// alternative's text and its own cost's text; `None` when it does not fit
/// (reported, unless the component itself has an error).
fn alternative<'a>(
    s: &Stmt,
    stmts: &[&'a Stmt],
    block: &TrackBlock,
    registry: &Registry,
    cost_schema: &KindSchema,
    cx: &mut Cx,
) -> Option<(Written<'a>, String, Option<String>)> {
    let StmtKind::ChooseAs { component, kind, params, cost } = &s.kind else {
        return None;
    };
    let Some(comp): Option<Written<'a>> = stmts.iter().find_map(|c| match &c.kind {
        StmtKind::Component { kind, name, params } if name.text == component.text => Some((kind, &params[..], c.span)),
        _ => None,
    }) else {
        if block.broken_names.contains(&component.text) {
            return None;
        }
        let names = stmts.iter().filter_map(|c| match &c.kind {
            StmtKind::Component { name, .. } => Some(name.text.as_str()),
            _ => None,
        });
        let help = closest(&component.text, names)
            .map(|c| format!("did you mean `{c}`?"))
            .unwrap_or_else(|| "name a component of this track: its statement is the first alternative".into());
        cx.push(
            Diagnostic::new(
                Code::UnknownName,
                component.span,
                format!("no component `{}` in this track", component.text),
            )
            .with_label("unknown component")
            .with_help(help),
        );
        return None;
    };
    if let Some(p) = stmts.iter().find_map(|c| match &c.kind {
        StmtKind::Choose { component: pc, param, .. } if pc.text == component.text => Some((param, c.span)),
        _ => None,
    }) {
        cx.push(
            Diagnostic::new(
                Code::ConflictingParams,
                s.span,
                format!(
                    "`{}` has `choose {}.{}`: choose its parameters or whole alternatives, not both",
                    component.text, component.text, p.0.text
                ),
            )
            .with_label("whole alternative")
            .with_related(p.1, "a parameter choice here")
            .with_help("write each value of the parameter as its own alternative, `choose NAME as KIND …`"),
        );
        return None;
    }
    let Some(schema) = registry.get(&kind.text) else {
        if cx.skip_plugins.is_some() {
            return None;
        }
        let help = match closest(&kind.text, registry.kind_names()) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!("the kinds are {}", list(registry.kind_names().collect())),
        };
        cx.push(
            Diagnostic::new(Code::UnknownKind, kind.span, format!("unknown component kind `{}`", kind.text))
                .with_label("unknown kind")
                .with_help(help),
        );
        return None;
    };
    let owner = format!("`choose {} as {}`", component.text, kind.text);
    let at = kind.span.join(component.span);
    let v = validate(schema, params, &owner, at, &[], None, cx);
    if !v.complete {
        return None;
    }
    let ck = build_kind(schema, &v, cx, at)?;
    // What the designs with this alternative would fail on.
    let is_rock = kind.text == "rock";
    if is_rock != (comp.0.text == "rock") {
        let (message, help) = if is_rock {
            (
                format!("`{}` is no rock: it cannot be chosen as one", component.text),
                "a track has one `rock`, its last component: choose alternatives of that rock (`choose FLOOR \
                 as rock …`)"
                    .to_string(),
            )
        } else {
            (
                format!("`{}` is the track's rock: its alternatives are rocks", component.text),
                format!(
                    "a track ends in one `rock`: write `choose {} as rock …`, or add the {} as a component \
                     above the rock",
                    component.text, kind.text
                ),
            )
        };
        cx.push(
            Diagnostic::new(Code::Structure, at, message)
                .with_label(format!("as {}", kind.text))
                .with_related(comp.2, "written here")
                .with_help(help),
        );
        return None;
    }
    let needs_spread = match &schema.needs_spread {
        crate::registry::NeedsSpread::Never => false,
        crate::registry::NeedsSpread::Always => true,
        crate::registry::NeedsSpread::When(ps) => ps.iter().any(|p| v.given(schema, p)),
    };
    let spread_above = stmts.iter().any(|c| matches!(c.kind, StmtKind::Spread { .. }) && c.span.start < comp.2.start);
    if needs_spread && !spread_above {
        cx.push(
            Diagnostic::new(
                Code::Structure,
                at,
                format!("{owner} needs the load spreading, but `{}` stands above the `spread`", component.text),
            )
            .with_label("area unknown here")
            .with_related(comp.2, "the component stands here")
            .with_help("choose an alternative that does not depend on area, or move the `spread` above the component"),
        );
        return None;
    }
    // The track's sweeps stay in every design: each must fit this kind.
    let unswept = stmts.iter().find_map(|c| match &c.kind {
        StmtKind::Sweep { component: sc, param, .. }
            if sc.text == component.text && schema.param(&param.text).is_none() =>
        {
            Some((param, c.span))
        }
        _ => None,
    });
    if let Some((param, sweep_span)) = unswept {
        cx.push(
            Diagnostic::new(
                Code::Structure,
                at,
                format!(
                    "`sweep {}.{}` cannot apply to this alternative: `{}` has no parameter `{}`",
                    component.text, param.text, kind.text, param.text
                ),
            )
            .with_label("no such parameter")
            .with_related(sweep_span, "swept here")
            .with_help("sweep a parameter every alternative has, or drop the sweep while you search"),
        );
        return None;
    }
    if cost.is_none() && ck.thickness() <= 0.0 {
        // Priced by the component's own `cost`: a `per_m3` one needs a thickness.
        let per_m3 = stmts.iter().find_map(|c| match &c.kind {
            StmtKind::Cost { target, options } if target.text == component.text => {
                options.iter().any(|o| o.key.text == "per_m3").then_some(c.span)
            }
            _ => None,
        });
        if let Some(cost_span) = per_m3 {
            cx.push(
                Diagnostic::new(
                    Code::Structure,
                    at,
                    format!("{owner} has no thickness, but `cost {}` is `per_m3`", component.text),
                )
                .with_label("no thickness")
                .with_related(cost_span, "priced per m3 here")
                .with_help("give this alternative its own price: `… cost per_m=…` at the end of the line"),
            );
            return None;
        }
    }
    let cost_text = match cost {
        None => None,
        Some(opts) => {
            let cv = validate(cost_schema, opts, &format!("the cost of {owner}"), s.span, &[], None, cx);
            if !cv.complete {
                return None;
            }
            if cv.get(cost_schema, "per_m").is_none() && ck.thickness() <= 0.0 {
                cx.push(
                    Diagnostic::new(
                        Code::Structure,
                        s.span,
                        format!("{owner}: `per_m3` needs a component with a thickness"),
                    )
                    .with_label("no thickness")
                    .with_help("this alternative has no volume: give its cost `per_m=…`"),
                );
                return None;
            }
            Some(format!("cost {} {}", component.text, opts_text(opts)))
        }
    };
    let text = format!("{} {} {}", kind.text, component.text, opts_text(params)).trim_end().to_string();
    Some((comp, text, cost_text))
}

/// Whether a component statement's options give `key`.
fn given(params: &[crate::syntax::Opt], key: &str) -> bool {
    params.iter().any(|o| o.key.text == key)
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Quantity(q) => format!("{}{}", q.number, q.unit.as_ref().map_or("", |u| u.text.as_str())),
        Value::Name(i) | Value::Str(i) => i.text.clone(),
    }
}

fn quantity_text(q: &crate::syntax::Quantity) -> String {
    format!("{}{}", q.number, q.unit.as_ref().map_or("", |u| u.text.as_str()))
}
