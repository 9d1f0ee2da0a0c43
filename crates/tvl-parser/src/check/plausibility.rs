//! Values that are legal but cannot be what was meant: `tvl::warning::implausible`.
//!
//! Two kinds of check. A value outside its parameter's typical range (the
//! schema's [`Typical`]) is reported at the value, with the range in the
//! parameter's usual unit and, when another unit of the same dimension brings
//! the number into the range, that unit (`s=0.02` → `did you mean
//! 0.02N/mm3?`). And a model whose values are each fine may still be no track:
//! a chain deeper than [`MAX_DEPTH`], a footprint wider than a tunnel floor
//! ([`MAX_FOOTPRINT`]), a wagon lighter than the axle it rides on. Those are
//! checked on the lowered model, only for tracks where no single value was
//! already reported (one warning says enough).

use super::{format_value, Cx};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, SpreadShape};
use crate::registry::{unit_factor, ParamSchema, Typical};
use crate::syntax::{Item, StmtKind, SyntaxTree, Value};
use crate::units::Dimension;
use tvl_solver::kinds::mass_spring::MassSpring;
use tvl_solver::kinds::KindExt;

/// The deepest plausible chain from the top node to the rock, metres: a track
/// bed with its fills is a few metres; 20 m is a building's height of ballast.
pub const MAX_DEPTH: f64 = 20.0;

/// The widest plausible footprint on the rock, metres (either side of the
/// prism, the diameter of the cone): the floor of a double-track rail tunnel
/// is about 10–13 m wide (Esveld, Modern Railway Track).
pub const MAX_FOOTPRINT: f64 = 15.0;

/// At most this many values per file are reported outside their typical
/// range; one more warning says that the rest are not (100 000 slices of 1 mm
/// would otherwise be 100 000 warnings).
pub const MAX_REPORTED: usize = 20;

/// A `mass_spring` at the top of a chain whose own natural frequency is below
/// this is a vehicle on its suspension (the paper's wagon: 3 Hz).
const SUSPENSION_HZ: f64 = 20.0;

/// The units tried, per dimension, when a number falls outside its typical
/// range; the first that brings it in is suggested. Units of equal factor are
/// tried once (`kN/mm` is `MN/m`). `""` is a bare number.
fn candidates(dim: Option<Dimension>) -> &'static [&'static str] {
    let Some(d) = dim else {
        return &[];
    };
    match d {
        Dimension::LENGTH => &["m", "mm", "cm", "km"],
        Dimension::MASS => &["kg", "t", "g"],
        Dimension::PRESSURE => &["MPa", "GPa", "kPa", "Pa"],
        Dimension::BED_MODULUS => &["MN/m3", "N/mm3", "kN/m3", "N/cm3", "N/m3"],
        Dimension::STIFFNESS => &["MN/m", "kN/mm", "GN/m", "kN/m", "N/mm", "N/m"],
        Dimension::DENSITY => &["kg/m3", "t/m3", "g/cm3"],
        Dimension::VELOCITY => &["m/s", "km/s"],
        Dimension::FREQUENCY => &["Hz"],
        Dimension::AREA => &["m2", "cm2", "mm2"],
        Dimension::ANGLE => &["deg", "rad"],
        Dimension::RATIO => &["%", ""],
        _ => &[],
    }
}

/// The units (text, SI value) that would bring `number` into `t`, other than
/// the one written (`written`: its SI factor; 1 for a bare number).
pub fn units_that_fit(number: f64, written: f64, dim: Option<Dimension>, t: &Typical) -> Vec<(&'static str, f64)> {
    let mut seen = vec![written];
    let mut out = Vec::new();
    for &u in candidates(dim) {
        let Some(f) = unit_factor(u) else {
            continue;
        };
        if seen.iter().any(|&s| (s - f).abs() <= 1e-12 * s.abs().max(f.abs())) {
            continue;
        }
        seen.push(f);
        let v = number * f;
        if t.contains(v) {
            out.push((u, v));
        }
    }
    out
}

/// Warn when `v` (SI, already within the allowed range) lies outside the
/// parameter's typical range. Values that are not written quantities (a word)
/// have no typical range.
pub(super) fn typical_value(p: &ParamSchema, v: f64, value: &Value, cx: &mut Cx) {
    let (Some(t), Value::Quantity(q)) = (&p.typical, value) else {
        return;
    };
    // A stand-in (a layer's `E=PROFILE` before its depth is known) has every
    // span on the name it stands for: it is no written number.
    if t.contains(v) || q.unit.as_ref().is_some_and(|u| u.span == q.number_span) {
        return;
    }
    let Ok(number) = q.number.parse::<f64>() else {
        return;
    };
    cx.implausible += 1;
    if cx.implausible > MAX_REPORTED {
        if cx.implausible == MAX_REPORTED + 1 {
            cx.push(
                Diagnostic::new(
                    Code::WarnImplausible,
                    q.span,
                    format!(
                        "`{}={}{}` and further values are outside their typical ranges; only the first {MAX_REPORTED} \
                         are reported",
                        p.name,
                        q.number,
                        q.unit.as_ref().map_or("", |u| u.text.as_str())
                    ),
                )
                .with_label("and more")
                .with_help("fix the values above, then check again to see the rest"),
            );
        }
        return;
    }
    let dim = p.dimension();
    let unit = q.unit.as_ref().map(|u| u.text.as_str());
    let written_factor = match unit {
        Some(u) => unit_factor(u).unwrap_or(1.0),
        None => 1.0,
    };
    let text = format!("{}{}", q.number, unit.unwrap_or(""));
    let reads = match (unit, dim) {
        (None, Some(d)) if !d.si_unit().is_empty() && t.unit != d.si_unit() => {
            format!(" reads as {} (a bare number is in SI, {}) and", t.in_unit(v), d.si_unit())
        }
        (None, Some(d)) if !d.si_unit().is_empty() => format!(" (a bare number is in SI, {})", d.si_unit()),
        (Some(_), _) if t.unit != unit.unwrap_or("") => format!(" ({})", t.in_unit(v)),
        _ => String::new(),
    };
    let message = format!(
        "`{}={text}`{reads} is outside the typical range of the {}, {}",
        p.name,
        short_doc(&p.doc),
        t.range_text()
    );
    let fits = units_that_fit(number, written_factor, dim, t);
    let has_unit = dim.is_some_and(|d| !d.si_unit().is_empty());
    let mut help = match fits.as_slice() {
        [] => format!(
            "the {} is usually {}: check the number{}",
            short_doc(&p.doc),
            t.range_text(),
            match (unit.is_some(), has_unit) {
                (true, _) => " and its unit",
                (false, true) => " and write its unit",
                (false, false) => "",
            }
        ),
        [(u, si)] => format!("did you mean `{}={}{u}` ({})?", p.name, q.number, t.in_unit(*si)),
        [(u1, s1), (u2, s2), ..] => format!(
            "did you mean `{}={}{u1}` ({}) or `{}={}{u2}` ({})?",
            p.name,
            q.number,
            t.in_unit(*s1),
            p.name,
            q.number,
            t.in_unit(*s2)
        ),
    };
    help.push_str(&format!(" (typical range from {})", t.source));
    cx.push(
        Diagnostic::new(Code::WarnImplausible, q.span, message)
            .with_label(format!("typical {}", t.range_text()))
            .with_help(help),
    );
}

/// "bed modulus" from "bed modulus (static stiffness per area)": the doc
/// without its parenthesis or colon clause, for a message.
fn short_doc(doc: &str) -> &str {
    let end = doc.find([':', '(', ',']).unwrap_or(doc.len());
    doc[..end].trim_end()
}

/// The checks of whole tracks, on the lowered model.
pub(super) fn derived(model: &ir::Model, tree: &SyntaxTree, cx: &mut Cx) {
    for track in &model.tracks {
        let header = cx.sources.get(track.source.0 as usize).copied().unwrap_or_default();
        let Some(block) = tree.items.iter().find_map(|i| match i {
            Item::Track(b) if b.header == header => Some(b),
            _ => None,
        }) else {
            continue;
        };
        let end = block.close.map_or_else(
            || block.body.last().map_or(header.end, |i| if let Item::Stmt(s) = i { s.span.end } else { header.end }),
            |c| c.end,
        );
        let inside = Span::new(header.start, end);
        let reported = cx
            .diags
            .iter()
            .any(|d| d.code == Code::WarnImplausible && d.span.start >= inside.start && d.span.end <= inside.end);
        if reported {
            continue;
        }
        let mut warnings = Vec::new();
        depth_and_footprint(track, block, cx, &mut warnings);
        wagon_on_axle(track, block, cx, &mut warnings);
        for d in warnings {
            cx.push(d);
        }
    }
}

/// The span of `key=`'s value in the component statement at `stmt`, or the
/// statement itself.
fn value_span(block: &crate::syntax::TrackBlock, stmt: Span, key: &str) -> Span {
    for item in &block.body {
        if let Item::Stmt(s) = item {
            if s.span == stmt {
                let opts = match &s.kind {
                    StmtKind::Component { params, .. } => params,
                    StmtKind::Spread { options } => options,
                    _ => return stmt,
                };
                return opts
                    .iter()
                    .find(|o| o.key.text == key)
                    .map_or(stmt, |o| o.value.as_ref().map_or(o.span, Value::span));
            }
        }
    }
    stmt
}

fn depth_and_footprint(track: &ir::Track, block: &crate::syntax::TrackBlock, cx: &Cx, out: &mut Vec<Diagnostic>) {
    let span_of = |id: ir::SourceId| cx.sources.get(id.0 as usize).copied().unwrap_or_default();
    let depth: f64 = track.components.iter().map(|c| c.kind.thickness()).sum();
    let thickest = track
        .components
        .iter()
        .filter(|c| c.kind.thickness() > 0.0)
        .max_by(|a, b| a.kind.thickness().total_cmp(&b.kind.thickness()));
    if depth > MAX_DEPTH {
        if let Some(c) = thickest {
            let at = value_span(block, span_of(c.source), "thickness");
            out.push(
                Diagnostic::new(
                    Code::WarnImplausible,
                    at,
                    format!(
                        "track `{}` reaches the rock {} below its top: deeper than the {} m a track bed plausibly is",
                        track.name,
                        format_value(depth, Some(Dimension::LENGTH)),
                        MAX_DEPTH
                    ),
                )
                .with_label("the thickest component")
                .with_help(format!(
                    "a chain from the rails to the tunnel floor is a few metres: check the thicknesses and their \
                     units (the thickest, `{}`, is {})",
                    c.name,
                    format_value(c.kind.thickness(), Some(Dimension::LENGTH))
                )),
            );
        }
        return;
    }
    let Some(spread) = &track.spread else {
        return;
    };
    let below: f64 = track.components.iter().skip(spread.before_component).map(|c| c.kind.thickness()).sum();
    let side = match spread.shape {
        SpreadShape::Prism => {
            let g = 2.0 * below * spread.angle.tan();
            (spread.length + g).max(spread.width + g)
        }
        SpreadShape::Cone => 2.0 * spread.radius_at(below),
    };
    if side > MAX_FOOTPRINT && side.is_finite() {
        let mut d = Diagnostic::new(
            Code::WarnImplausible,
            span_of(spread.source),
            format!(
                "the footprint of track `{}` is {:.1} m wide on the rock ({} of spreading below this `spread`): \
                 wider than the floor of a rail tunnel (the bound is {} m)",
                track.name,
                side,
                format_value(below, Some(Dimension::LENGTH)),
                MAX_FOOTPRINT
            ),
        )
        .with_label("footprint wider than a tunnel floor")
        .with_help(format!(
            "the area grows as (L + 2z tanθ)(B + 2z tanθ) down to the rock: check `angle` ({}), `length`, `width` \
             and the thicknesses",
            format_value(spread.angle, Some(Dimension::ANGLE))
        ));
        if let Some(c) = thickest {
            d = d.with_related(span_of(c.source), format!("the thickest component, `{}`", c.name));
        }
        out.push(d);
    }
}

/// The top two `mass_spring`s of a chain are a vehicle on its suspension and
/// the axle (or rail) it rides on: the upper cannot be the lighter.
fn wagon_on_axle(track: &ir::Track, block: &crate::syntax::TrackBlock, cx: &Cx, out: &mut Vec<Diagnostic>) {
    let [upper, lower, ..] = track.components.as_slice() else {
        return;
    };
    let (Some(MassSpring { mass: m1, k, .. }), Some(MassSpring { mass: m2, .. })) =
        (upper.kind.get::<MassSpring>(), lower.kind.get::<MassSpring>())
    else {
        return;
    };
    if !(*m1 > 0.0 && m1 < m2) {
        return;
    }
    let f0 = (k / m1).sqrt() / (2.0 * std::f64::consts::PI);
    let span_of = |id: ir::SourceId| cx.sources.get(id.0 as usize).copied().unwrap_or_default();
    let at = value_span(block, span_of(upper.source), "mass");
    let suspension = if f0 < SUSPENSION_HZ {
        format!(" (its suspension resonates at {f0:.1} Hz, a vehicle's)")
    } else {
        String::new()
    };
    out.push(
        Diagnostic::new(
            Code::WarnImplausible,
            at,
            format!(
                "`{}` ({}) at the top of track `{}` is lighter than `{}` ({}) below it{suspension}",
                upper.name,
                format_value(*m1, Some(Dimension::MASS)),
                track.name,
                lower.name,
                format_value(*m2, Some(Dimension::MASS))
            ),
        )
        .with_label("lighter than the mass it rides on")
        .with_related(value_span(block, span_of(lower.source), "mass"), "the heavier mass below")
        .with_help(
            "a wagon (the paper's 22 500 kg) rides on its axle (1 500 kg): was the mass meant in t, or are the two \
             swapped? A rail on a pad above a sleeper is a `mass_spring` over a `mass`",
        ),
    );
}
