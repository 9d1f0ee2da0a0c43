//! `require QUANTITY(NODE[, FROM..TO]) <= VALUE | >= VALUE | in LO..HI`:
//! engineering constraints on the track itself (docs/language.md,
//! "require"; the physics in docs/model.md, "Requirements").

use super::values::quantity_of;
use super::{closest, Cx};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, Dimension, Required, RequiredBound};
use crate::syntax::{BoundAst, Ident, Item, Quantity, RangeAst, StmtKind, TrackBlock};

/// The quantities a `require` may bound, with their dimension.
pub const QUANTITIES: [(&str, Dimension); 4] = [
    ("deflection", Dimension::LENGTH),
    ("stiffness", Dimension::STIFFNESS),
    ("resonance", Dimension::FREQUENCY),
    ("height", Dimension::LENGTH),
];

/// Lower every `require` statement of the track blocks (names checked when
/// every track lowered).
pub(super) fn lower_requirements(
    blocks: &[&TrackBlock],
    tracks: Option<&[ir::Track]>,
    cx: &mut Cx,
) -> Vec<ir::Requirement> {
    let mut out = Vec::new();
    for (ti, block) in blocks.iter().enumerate() {
        // One requirement per quantity and node: outputs name a requirement
        // by them (the CSV's `node` and `quantity`).
        let mut seen: Vec<(String, bool, String, Span)> = Vec::new();
        for item in &block.body {
            let Item::Stmt(s) = item else { continue };
            let StmtKind::Require { quantity, node, band, bound, options } = &s.kind else { continue };
            let key = (quantity.text.clone(), band.is_some(), node.text.clone());
            if let Some((.., first)) = seen.iter().find(|(q, b, n, _)| (q, b, n) == (&key.0, &key.1, &key.2)) {
                let what = if key.1 { format!("{} over a range", key.0) } else { key.0.clone() };
                cx.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        s.span,
                        format!("a second requirement on the {what} of `{}`", node.text),
                    )
                    .with_label("second")
                    .with_related(*first, "first here")
                    .with_help("give one requirement per quantity and node: both bounds as `in LO..HI`"),
                );
                continue;
            }
            seen.push((key.0, key.1, key.2, s.span));
            let track = tracks.map(|t| &t[ti]);
            if let Some(r) = lower_one(ti, track, s.span, quantity, node, band.as_deref(), bound, options, cx) {
                out.push(r);
            }
        }
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn lower_one(
    ti: usize,
    track: Option<&ir::Track>,
    span: Span,
    quantity: &Ident,
    node: &Ident,
    band: Option<&RangeAst>,
    bound: &BoundAst,
    options: &[crate::syntax::Opt],
    cx: &mut Cx,
) -> Option<ir::Requirement> {
    let Some(&(word, dim)) = QUANTITIES.iter().find(|(w, _)| *w == quantity.text) else {
        let names = QUANTITIES.iter().map(|(w, _)| *w);
        let help = match closest(&quantity.text, names.clone()) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!("a requirement bounds one of {}", super::list(names.collect())),
        };
        cx.push(
            Diagnostic::new(Code::UnknownName, quantity.span, format!("no required quantity `{}`", quantity.text))
                .with_label("unknown quantity")
                .with_help(help),
        );
        return None;
    };
    let mut ok = true;
    let written = match bound {
        BoundAst::AtMost { value, .. } => format!("<= {}", quantity_text(value)),
        BoundAst::AtLeast { value, .. } => format!(">= {}", quantity_text(value)),
        BoundAst::In { range, .. } => format!("in {}", range_text(range)),
    };
    // The bound, in the quantity's dimension.
    let what = format!("`{word}`");
    let non_negative = |v: f64, q: &Quantity, cx: &mut Cx| -> bool {
        if v < 0.0 {
            cx.push(
                Diagnostic::new(Code::Range, q.span, format!("a bound of {what} below zero"))
                    .with_label("negative")
                    .with_help(format!("{what} is never negative: give a bound of zero or more")),
            );
            return false;
        }
        true
    };
    let bound = match bound {
        BoundAst::AtMost { value, .. } | BoundAst::AtLeast { value, .. } => {
            let v = quantity_of(value, word, dim, cx)?;
            if !non_negative(v, value, cx) {
                return None;
            }
            if matches!(bound, BoundAst::AtMost { .. }) {
                RequiredBound::AtMost(v)
            } else {
                RequiredBound::AtLeast(v)
            }
        }
        BoundAst::In { range, .. } => {
            let lo = quantity_of(&range.from, word, dim, cx);
            let hi = quantity_of(&range.to, word, dim, cx);
            let (lo, hi) = (lo?, hi?);
            if !non_negative(lo, &range.from, cx) {
                return None;
            }
            if lo > hi {
                cx.push(
                    Diagnostic::new(Code::Range, range.span, format!("the range of {what} runs backwards"))
                        .with_label("lower end above the upper")
                        .with_help(format!(
                            "write the lower end first: `in {}..{}`",
                            quantity_text(&range.to),
                            quantity_text(&range.from)
                        )),
                );
                return None;
            }
            RequiredBound::Between(lo, hi)
        }
    };
    // The frequency range of a dynamic stiffness.
    let mut hz = None;
    if let Some(r) = band {
        if word != "stiffness" {
            cx.push(
                Diagnostic::new(Code::Structure, r.span, format!("{what} takes no frequency range"))
                    .with_label("not for this quantity")
                    .with_help(format!(
                        "only `stiffness(NODE, FROM..TO)` takes a range: write `{word}({})`",
                        node.text
                    )),
            );
            ok = false;
        } else {
            let lo = quantity_of(&r.from, "the range's start", Dimension::FREQUENCY, cx);
            let hi = quantity_of(&r.to, "the range's end", Dimension::FREQUENCY, cx);
            match (lo, hi) {
                (Some(lo), Some(hi)) if lo <= hi && lo >= 0.0 => hz = Some((lo, hi, r.span)),
                (Some(_), Some(_)) => {
                    cx.push(
                        Diagnostic::new(Code::Frequency, r.span, "the frequency range runs backwards or below 0 Hz")
                            .with_label("this range")
                            .with_help("write the lower frequency first, e.g. `stiffness(sleeper, 20Hz..80Hz)`"),
                    );
                    ok = false;
                }
                _ => ok = false,
            }
        }
    }
    // `load=` of a deflection.
    let mut load = None;
    let mut seen: Option<Span> = None;
    for o in options {
        if o.key.text != "load" {
            let help = if word == "deflection" {
                closest(&o.key.text, ["load"]).map_or_else(
                    || "`deflection` takes one option, `load=FORCE` (the static load)".to_string(),
                    |c| format!("did you mean `{c}`?"),
                )
            } else {
                format!("{what} takes no options")
            };
            cx.push(
                Diagnostic::new(
                    Code::UnknownParam,
                    o.key.span,
                    format!("`require {word}` has no option `{}`", o.key.text),
                )
                .with_label("unknown option")
                .with_help(help),
            );
            ok = false;
            continue;
        }
        if word != "deflection" {
            cx.push(
                Diagnostic::new(Code::UnknownParam, o.key.span, format!("`require {word}` takes no `load=`"))
                    .with_label("only for a deflection")
                    .with_help("`load=` is the static load of `require deflection(NODE) <= VALUE load=FORCE`"),
            );
            ok = false;
            continue;
        }
        if let Some(first) = seen {
            cx.push(
                Diagnostic::new(Code::DuplicateParam, o.key.span, "`load` is given twice")
                    .with_label("second")
                    .with_related(first, "first here")
                    .with_help("give the static load once"),
            );
            ok = false;
            continue;
        }
        seen = Some(o.key.span);
        let Some(crate::syntax::Value::Quantity(q)) = &o.value else {
            cx.push(
                Diagnostic::new(Code::Dimension, o.span, "`load=` takes a force")
                    .with_label("not a force")
                    .with_help("write the static load as a force, e.g. `load=112.5kN`"),
            );
            ok = false;
            continue;
        };
        match quantity_of(q, "load", Dimension::FORCE, cx) {
            Some(f) if f > 0.0 && f.is_finite() => load = Some(f),
            Some(_) => {
                cx.push(
                    Diagnostic::new(Code::Range, q.span, "the static load must be above zero")
                        .with_label("not a load")
                        .with_help("give the static wheel or axle load the node carries, e.g. `load=112.5kN`"),
                );
                ok = false;
            }
            None => ok = false,
        }
    }
    let track = track?;
    // The node, by name.
    let Some(ni) = track.nodes.iter().position(|n| *n == node.text) else {
        let names = track.nodes.iter().map(String::as_str);
        let help = match closest(&node.text, names) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!("name a node of track `{}`: a component or a slice of a sliced layer", track.name),
        };
        cx.push(
            Diagnostic::new(
                Code::UnknownName,
                node.span,
                format!("track `{}` has no node `{}`", track.name, node.text),
            )
            .with_label("unknown node")
            .with_help(help),
        );
        return None;
    };
    let floor = track.nodes.len() - 1;
    if ni == floor && word != "resonance" {
        cx.push(
            Diagnostic::new(
                Code::Structure,
                node.span,
                format!("`{}` is the rock: nothing stands below it", node.text),
            )
            .with_label("the rock's node")
            .with_help(format!("{what} is of the chain below a node: name a node above the rock")),
        );
        return None;
    }
    if let Some((ri, _)) = tvl_solver::rail_track::of(track) {
        let rail_node = track.components[ri].node;
        let (bad, what_rail) = match word {
            "deflection" => (ni < rail_node, "above the rail"),
            "stiffness" => (ni <= rail_node, "on or above the rail"),
            _ => (false, ""),
        };
        if bad {
            cx.push(
                Diagnostic::new(
                    Code::Structure,
                    node.span,
                    format!("`{}` is {what_rail}: {what} is of the support below the rail", node.text),
                )
                .with_label(what_rail)
                .with_help(format!(
                    "name the rail `{}` (a deflection: the rail's under the wheel) or a node below it",
                    track.components[ri].name
                )),
            );
            return None;
        }
    }
    if word == "deflection" && load.is_none() && ok && tvl_solver::requirements::static_load(track, ni) <= 0.0 {
        cx.push(
            Diagnostic::new(
                Code::MissingParam,
                span,
                format!("no lumped mass at or above `{}` gives a static load", node.text),
            )
            .with_label("no static load")
            .with_help("give the static wheel or axle load on the statement, e.g. `load=112.5kN`"),
        );
        return None;
    }
    if word == "resonance" {
        let mut loaded: Vec<usize> = track.loads.iter().map(|l| l.node).collect();
        loaded.sort_unstable();
        loaded.dedup();
        if loaded != [ni] {
            let at: Vec<&str> = loaded.iter().map(|&n| track.nodes[n].as_str()).collect();
            cx.push(
                Diagnostic::new(
                    Code::Structure,
                    node.span,
                    format!("`resonance({})`: the track's load does not act at `{}` alone", node.text, node.text),
                )
                .with_label("not the loaded node")
                .with_help(match at.as_slice() {
                    [one] => format!(
                        "the resonance is the peak of the force into the rock per unit load at the loaded node: \
                         write `resonance({one})`"
                    ),
                    _ => "the resonance is the peak of the force into the rock per unit load: load the track at one \
                          node and name it"
                        .to_string(),
                }),
            );
            ok = false;
        }
    }
    if let Some((lo, hi, span)) = hz {
        let inside = (0..track.grid.len()).map(|i| track.grid.frequency(i)).any(|f| f >= lo && f <= hi);
        if !inside {
            cx.push(
                Diagnostic::new(Code::Frequency, span, "no frequency of the track's grid lies in this range")
                    .with_label("outside the grid")
                    .with_help(format!(
                        "the grid runs from {} Hz to {} Hz: give a range inside it",
                        super::short(track.grid.frequency(0)),
                        super::short(track.grid.frequency(track.grid.len() - 1))
                    )),
            );
            ok = false;
        }
    }
    if !ok {
        return None;
    }
    let quantity = match word {
        "deflection" => Required::Deflection { load },
        "stiffness" => Required::Stiffness { band: hz.map(|(a, b, _)| (a, b)) },
        "resonance" => Required::Resonance,
        _ => Required::Height,
    };
    let inside = match band {
        Some(r) => format!("{}, {}", node.text, range_text(r)),
        None => node.text.clone(),
    };
    let text = format!("{word}({inside}) {written}");
    let source = cx.source(span);
    Some(ir::Requirement { track: ti, node: node.text.clone(), quantity, bound, text, source })
}

fn quantity_text(q: &Quantity) -> String {
    format!("{}{}", q.number, q.unit.as_ref().map_or("", |u| u.text.as_str()))
}

fn range_text(r: &RangeAst) -> String {
    format!("{}..{}", quantity_text(&r.from), quantity_text(&r.to))
}
