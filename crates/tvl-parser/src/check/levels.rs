//! `transfer`, `limit`, `spectrum`, `roughness`, `cost` and `choose`: the statements
//! of designing to a noise limit (docs/language.md, "transfer" … "choose").

use super::{
    band_of, check_range, closest, eval_quantity, eval_value, list, short, unknown_component, validate, Cx,
    SpanTextHint as _,
};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, Bands};
use crate::registry::{cost_schema, roughness_schema, transfer_schema, ParamType, Registry};
use crate::syntax::{BandValue, Ident, Item, Quantity, Stmt, StmtKind, TrackBlock, Value};
use crate::units::{self, Dimension};

/// Lower every `transfer` and the `limit` statement. `tracks` is given when all
/// tracks lowered: then the limit's transfer must cover every band of every track.
pub(super) fn lower_levels(
    stmts: &[&Stmt],
    broken: &[String],
    tracks: Option<&[ir::Track]>,
    cx: &mut Cx,
) -> (Vec<ir::Transfer>, Option<ir::Limit>) {
    let schema = transfer_schema();
    let mut transfers: Vec<ir::Transfer> = Vec::new();
    // Name → (index in `transfers` if it lowered, name span, statement span).
    let mut names: Vec<(String, Option<usize>, Span, Span)> = Vec::new();
    for s in stmts {
        let StmtKind::Transfer { name, values, options } = &s.kind else { continue };
        if let Some((_, _, first, _)) = names.iter().find(|(n, ..)| *n == name.text) {
            cx.push(
                Diagnostic::new(
                    Code::DuplicateName,
                    name.span,
                    format!("a transfer named `{}` is already defined", name.text),
                )
                .with_label("second definition")
                .with_related(*first, "first defined here")
                .with_help("transfer names are unique in a file: rename one of them"),
            );
            continue;
        }
        let owner = format!("`transfer {}`", name.text);
        let mut read = banded(values, options, &owner, cx);
        let mut pending = std::mem::take(&mut read.pending);
        let v = validate(&schema, &read.rest, &owner, s.span, &[], None, cx);
        let mut ok = v.complete && read.ok;
        let mut bands: Vec<(i32, f64, Span)> = Vec::new();
        for (bv, at) in &read.values {
            let mark = cx.diags.len();
            let n = band_of(&bv.band, "band centre", cx);
            let level = level_of(&bv.value, &["dB"], "a transfer", "20Hz=-40dB", cx);
            let dup = n.and_then(|n| bands.iter().find(|(b, ..)| *b == n)).map(|b| b.2);
            if let (Some(n), Some(first)) = (n, dup) {
                cx.push(
                    Diagnostic::new(
                        Code::DuplicateParam,
                        bv.span,
                        format!("the {} Hz band is given twice", short(Bands::nominal(n))),
                    )
                    .with_label("again here")
                    .with_related(first, "first given here")
                    .with_help("give each band once"),
                );
            }
            from_file(cx, mark, at, bv.span, &mut pending);
            if dup.is_some() {
                ok = false;
                continue;
            }
            let (Some(n), Some(level)) = (n, level) else {
                ok = false;
                continue;
            };
            bands.push((n, level, bv.span));
        }
        cx.diags.extend(pending.into_iter().map(|p| p.1));
        if read.values.is_empty() && read.ok {
            cx.push(
                Diagnostic::new(Code::MissingParam, s.span, format!("{owner} gives no band values"))
                    .with_label("no `BAND=LEVEL`")
                    .with_help("give the transfer of every reported band, e.g. `20Hz=-40dB 25Hz=-39dB …`"),
            );
            ok = false;
        }
        let index = ok.then_some(transfers.len());
        names.push((name.text.clone(), index, name.span, s.span));
        if ok {
            bands.sort_by_key(|b| b.0);
            let method = match v.get(&schema, "method").unwrap_or(0.0) as usize {
                0 => ir::TransferMethod::Measured,
                _ => ir::TransferMethod::Empirical,
            };
            let source = cx.source(s.span);
            transfers.push(ir::Transfer {
                name: name.text.clone(),
                method,
                bands: bands.iter().map(|&(n, l, _)| (n, l)).collect(),
                source,
            });
        }
    }

    let mut limit: Option<ir::Limit> = None;
    let mut first_limit: Option<Span> = None;
    for s in stmts {
        let StmtKind::Limit { level, options } = &s.kind else { continue };
        if let Some(first) = first_limit {
            cx.push(
                Diagnostic::new(Code::Structure, s.span, "a second `limit` statement")
                    .with_label("second")
                    .with_related(first, "first here")
                    .with_help("a file has one noise limit; every track is assessed against it"),
            );
            continue;
        }
        first_limit = Some(s.span);
        let level = level_of(level, &["dBA", "dB(A)"], "the limit", "limit 32dBA", cx);
        let transfer = limit_transfer(options, s.span, &names, broken, cx);
        let (Some(level_dba), Some((t, t_span))) = (level, transfer) else { continue };
        let Some(t) = t else { continue }; // the transfer itself has errors
        if let Some(tracks) = tracks {
            let tr = &transfers[t];
            for track in tracks {
                let missing: Vec<String> =
                    track.bands.numbers().filter(|&n| tr.at(n).is_none()).map(|n| short(Bands::nominal(n))).collect();
                if !missing.is_empty() {
                    cx.push(
                        Diagnostic::new(
                            Code::Frequency,
                            t_span,
                            format!(
                                "transfer `{}` has no value for the {} Hz band{} of track `{}`",
                                tr.name,
                                missing.join(", "),
                                if missing.len() == 1 { "" } else { "s" },
                                track.name
                            ),
                        )
                        .with_label("used by the limit")
                        .with_related(names.iter().find(|n| n.0 == tr.name).map_or(s.span, |n| n.3), "defined here")
                        .with_help(
                            "the room level sums every band a track reports: give the transfer of each \
                             (e.g. `20Hz=-40dB`), or narrow the `bands` statement",
                        ),
                    );
                }
            }
        }
        let source = cx.source(s.span);
        limit = Some(ir::Limit { level_dba, transfer: t, source });
    }
    (transfers, limit)
}

/// The `transfer=NAME` of a limit: `Some((index if it lowered, span))`.
fn limit_transfer(
    options: &[crate::syntax::Opt],
    at: Span,
    names: &[(String, Option<usize>, Span, Span)],
    broken: &[String],
    cx: &mut Cx,
) -> Option<(Option<usize>, Span)> {
    let mut found: Option<(Option<usize>, Span)> = None;
    let mut given: Option<Span> = None;
    let mut ok = true;
    for o in options {
        if o.key.text != "transfer" {
            let help = match closest(&o.key.text, ["transfer"]) {
                Some(c) => format!("did you mean `{c}`?"),
                None => "`limit` takes `transfer=NAME`".to_string(),
            };
            cx.push(
                Diagnostic::new(Code::UnknownParam, o.key.span, format!("`limit` has no parameter `{}`", o.key.text))
                    .with_label("unknown parameter")
                    .with_help(help),
            );
            ok = false;
            continue;
        }
        if let Some(first) = given {
            cx.push(
                Diagnostic::new(Code::DuplicateParam, o.key.span, "`transfer` is given twice")
                    .with_label("again here")
                    .with_related(first, "first given here")
                    .with_help("remove one of the two `transfer=…`"),
            );
            ok = false;
            continue;
        }
        given = Some(o.span);
        let name: &Ident = match &o.value {
            Some(Value::Name(n)) => n,
            other => {
                let span = other.as_ref().map_or(o.span, Value::span);
                cx.push(
                    Diagnostic::new(Code::Syntax, span, "`transfer` takes the name of a `transfer` statement")
                        .with_label("expected a name")
                        .with_help("write e.g. `limit 32dBA transfer=building`"),
                );
                ok = false;
                continue;
            }
        };
        match names.iter().find(|n| n.0 == name.text) {
            Some(n) => found = Some((n.1, name.span)),
            // A `transfer` line with a syntax error: its error says enough.
            None if broken.contains(&name.text) => ok = false,
            None => {
                let help = closest(&name.text, names.iter().map(|n| n.0.as_str()))
                    .map(|c| format!("did you mean `{c}`?"))
                    .unwrap_or_else(|| {
                        if names.is_empty() {
                            "define it with `transfer NAME method=… 20Hz=…dB …`".to_string()
                        } else {
                            format!("defined transfers: {}", list(names.iter().map(|n| n.0.as_str()).collect()))
                        }
                    });
                cx.push(
                    Diagnostic::new(Code::UnknownName, name.span, format!("no transfer named `{}`", name.text))
                        .with_label("unknown transfer")
                        .with_help(help),
                );
                ok = false;
            }
        }
    }
    if given.is_none() && ok {
        cx.push(
            Diagnostic::new(Code::MissingParam, at, "`limit` needs `transfer`")
                .with_label("`transfer` missing")
                .with_help("name the transfer from floor velocity to room level, e.g. `limit 32dBA transfer=building`"),
        );
    }
    found
}

/// A level in dB: a number with one of `units` (or none). `what` names the
/// value in messages; `example` is how to write it.
fn level_of(q: &Quantity, units_ok: &[&str], what: &str, example: &str, cx: &mut Cx) -> Option<f64> {
    let n: f64 = match q.number.parse::<f64>() {
        Ok(n) if n.is_finite() => n,
        _ => {
            cx.push(
                Diagnostic::new(Code::Range, q.number_span, format!("`{}` is not a finite number", q.number))
                    .with_label("not finite")
                    .with_help(format!("write e.g. `{example}`")),
            );
            return None;
        }
    };
    let Some(u) = &q.unit else { return Some(n) };
    if units_ok.contains(&u.text.as_str()) {
        return Some(n);
    }
    let want = units_ok.iter().map(|u| format!("`{u}`")).collect::<Vec<_>>().join(" or ");
    let d = match units::parse_unit(&u.text) {
        Ok(unit) => Diagnostic::new(
            Code::Dimension,
            q.span,
            format!("expected a level in {want}, found {} ({})", unit.dim.describe(), u.text),
        )
        .with_label(format!("{} here", unit.dim.describe())),
        Err(_) => Diagnostic::new(Code::Unit, u.span, format!("`{}` is not a level unit for {what}", u.text))
            .with_label("not a level unit"),
    };
    let help = if u.text == "dB" && units_ok.contains(&"dBA") {
        format!("the limit is an A-weighted level: write `{example}`")
    } else if u.text.starts_with("dB") {
        format!("{what} is a plain level difference in dB: write e.g. `{example}`")
    } else {
        format!("{what} is a level: write e.g. `{example}`")
    };
    cx.push(d.with_help(help));
    None
}

/// Lower every `spectrum` and `roughness` statement of the track blocks.
/// `tracks` (aligned with `blocks`) is given when every track lowered: then
/// names, the load and the bands are checked against the track.
pub(super) fn lower_excitations(
    blocks: &[&TrackBlock],
    _registry: &Registry,
    tracks: Option<&[ir::Track]>,
    cx: &mut Cx,
) -> Vec<ir::Excitation> {
    let schema = roughness_schema();
    let mut out = Vec::new();
    for (ti, block) in blocks.iter().enumerate() {
        let mut first: Option<Span> = None;
        for item in &block.body {
            let Item::Stmt(s) = item else { continue };
            let (target, values, options, is_force) = match &s.kind {
                StmtKind::Spectrum { target, values, options } => (target, values, options, true),
                StmtKind::Roughness { target, values, options } => (target, values, options, false),
                _ => continue,
            };
            let kw = if is_force { "spectrum" } else { "roughness" };
            if let Some(f) = first {
                cx.push(
                    Diagnostic::new(Code::Structure, s.span, "a track has one excitation (`spectrum` or `roughness`)")
                        .with_label("second excitation")
                        .with_related(f, "first here")
                        .with_help("give either a force spectrum or a roughness spectrum, once per track"),
                );
                continue;
            }
            first = Some(s.span);
            let owner = format!("`{kw} {}`", target.text);
            let mut read = banded(values, options, &owner, cx);
            let mut pending = std::mem::take(&mut read.pending);
            let mut ok = read.ok;
            let (mut wheel_mass, mut contact) = (0.0, 0.0);
            if is_force {
                for o in &read.rest {
                    cx.push(
                        Diagnostic::new(
                            Code::UnknownParam,
                            o.key.span,
                            format!("{owner} has no parameter `{}`", o.key.text),
                        )
                        .with_label("unknown parameter")
                        .with_help("`spectrum` takes only BAND=FORCE pairs, e.g. `20Hz=1.2kN`, and `file=\"….csv\"`"),
                    );
                    ok = false;
                }
            } else {
                let v = validate(&schema, &read.rest, &owner, s.span, &[], None, cx);
                ok &= v.complete;
                wheel_mass = v.get(&schema, "wheel_mass").unwrap_or(0.0);
                contact = v.get(&schema, "contact").unwrap_or(0.0);
            }
            let mut bands: Vec<(i32, f64, Span)> = Vec::new();
            for (bv, at) in &read.values {
                let mark = cx.diags.len();
                let n = band_of(&bv.band, "band centre", cx);
                let value = if is_force {
                    force_of(&bv.value, cx)
                } else {
                    // dB re 1 µm → RMS amplitude in metres.
                    level_of(&bv.value, &["dB"], "the roughness (dB re 1 µm)", "20Hz=10dB", cx)
                        .map(|l| 1e-6 * 10f64.powf(l / 20.0))
                };
                let dup = n.and_then(|n| bands.iter().find(|(b, ..)| *b == n)).map(|b| b.2);
                if let (Some(n), Some(f)) = (n, dup) {
                    cx.push(
                        Diagnostic::new(
                            Code::DuplicateParam,
                            bv.span,
                            format!("the {} Hz band is given twice", short(Bands::nominal(n))),
                        )
                        .with_label("again here")
                        .with_related(f, "first given here")
                        .with_help("give each band once"),
                    );
                }
                from_file(cx, mark, at, bv.span, &mut pending);
                let (Some(n), Some(value), None) = (n, value, dup) else {
                    ok = false;
                    continue;
                };
                bands.push((n, value, bv.span));
            }
            cx.diags.extend(pending.into_iter().map(|p| p.1));
            let Some(tracks) = tracks else { continue };
            let track = &tracks[ti];
            let Some(ci) = track.components.iter().position(|c| c.name == target.text) else {
                cx.push(unknown_component(
                    &track.name,
                    target,
                    track.components.iter().map(|c| c.name.as_str()),
                    || "name the component the track's `load` acts on".to_string(),
                ));
                continue;
            };
            let loads: Vec<usize> =
                track.loads.iter().enumerate().filter(|(_, l)| l.component == ci).map(|(i, _)| i).collect();
            if track.loads.len() != 1 || loads.len() != 1 {
                cx.push(
                    Diagnostic::new(
                        Code::Structure,
                        target.span,
                        format!("{owner} needs the track's one `load` on `{}`", target.text),
                    )
                    .with_label(if loads.is_empty() { "no load here" } else { "the track has other loads" })
                    .with_help(format!(
                        "the excitation scales the response to a single load: give exactly one `load {} 1kN`",
                        target.text
                    )),
                );
                continue;
            }
            let missing: Vec<String> = track
                .bands
                .numbers()
                .filter(|n| !bands.iter().any(|b| b.0 == *n))
                .map(|n| short(Bands::nominal(n)))
                .collect();
            if !missing.is_empty() && ok {
                cx.push(
                    Diagnostic::new(
                        Code::Frequency,
                        s.span,
                        format!(
                            "{owner} has no value for the {} Hz band{} of track `{}`",
                            missing.join(", "),
                            if missing.len() == 1 { "" } else { "s" },
                            track.name
                        ),
                    )
                    .with_label("incomplete")
                    .with_help("give a value for every band the track reports, or narrow its `bands` statement"),
                );
                continue;
            }
            if !ok {
                continue;
            }
            bands.sort_by_key(|b| b.0);
            let bands: Vec<(i32, f64)> = bands.iter().map(|&(n, v, _)| (n, v)).collect();
            let kind = if is_force {
                ir::ExcitationKind::Force(bands)
            } else {
                ir::ExcitationKind::Roughness { bands, wheel_mass, contact }
            };
            let source = cx.source(s.span);
            out.push(ir::Excitation { track: ti, load: loads[0], kind, source });
        }
    }
    out
}

/// A band force: a positive force (N).
fn force_of(q: &Quantity, cx: &mut Cx) -> Option<f64> {
    let f = eval_quantity(q, "band force", None, &ParamType::Quantity(Dimension::FORCE), cx)?;
    if f > 0.0 {
        return Some(f);
    }
    cx.push(
        Diagnostic::new(Code::Range, q.span, format!("a band force must be above zero, found {}", q.span_text_hint()))
            .with_label("not above zero")
            .with_help("give the RMS force in the band, e.g. `20Hz=1.2kN`"),
    );
    None
}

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
            let Some(ci) = track.components.iter().position(|c| c.name == target.text) else {
                cx.push(unknown_component(
                    &track.name,
                    target,
                    track.components.iter().map(|c| c.name.as_str()),
                    || "name a component of this track".to_string(),
                ));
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
            let StmtKind::Choose { component, param, values } = &s.kind else { continue };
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
            if written.is_none() {
                if let Some(alt) = schema.alternative_of(&param.text) {
                    let other = params.iter().find(|o| {
                        o.key.text != param.text
                            && alt.sets.iter().flatten().any(|n| *n == o.key.text)
                            && !alt.sets.iter().any(|set| set.contains(&param.text) && set.contains(&o.key.text))
                    });
                    if let Some(o) = other {
                        cx.push(
                            Diagnostic::new(
                                Code::ConflictingParams,
                                param.span,
                                format!(
                                    "`{} {}` gives `{}`, so `{}` cannot be chosen",
                                    kind.text, component.text, o.key.text, param.text
                                ),
                            )
                            .with_label("conflicts")
                            .with_related(o.span, "given here")
                            .with_help(format!(
                                "choose `{}` instead, or write `{}` in the component",
                                o.key.text, param.text
                            )),
                        );
                        continue;
                    }
                }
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
            let mut ok = true;
            let mut si = Vec::new();
            for v in values {
                match eval_value(v, p, cx) {
                    Some(x) if check_range(p, x, v, cx) => si.push(x),
                    _ => ok = false,
                }
            }
            if !ok {
                continue;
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
                                .with_help(format!(
                                    "`{} {}` gives `f0`: choose masses above zero",
                                    kind.text, component.text
                                )),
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
            if !ok || tracks.is_none() {
                continue;
            }
            let (target, replace) = match written {
                Some(o) => (cx.source(o.span), true),
                None => (cx.source(Span::new(comp_span.end, comp_span.end)), false),
            };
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
            });
        }
    }
    out.extend(lower_alternatives(blocks, registry, tracks, cx));
    out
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
            let StmtKind::ChooseAs { component, kind, params, cost } = &s.kind else { continue };
            let Some(comp) = stmts.iter().find_map(|c| match &c.kind {
                StmtKind::Component { kind, name, params } if name.text == component.text => {
                    Some((kind, params, c.span))
                }
                _ => None,
            }) else {
                if block.broken_names.contains(&component.text) {
                    ok = false;
                    continue;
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
                ok = false;
                continue;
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
                ok = false;
                continue;
            }
            let Some(schema) = registry.get(&kind.text) else {
                if cx.skip_plugins.is_some() {
                    ok = false;
                    continue;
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
                ok = false;
                continue;
            };
            let owner = format!("`choose {} as {}`", component.text, kind.text);
            let at = kind.span.join(component.span);
            let v = validate(schema, params, &owner, at, &[], None, cx);
            if !v.complete {
                ok = false;
                continue;
            }
            let Some(ck) = super::build_kind(schema, &v, cx, at) else {
                ok = false;
                continue;
            };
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
                ok = false;
                continue;
            }
            let needs_spread = match &schema.needs_spread {
                crate::registry::NeedsSpread::Never => false,
                crate::registry::NeedsSpread::Always => true,
                crate::registry::NeedsSpread::When(ps) => ps.iter().any(|p| v.given(schema, p)),
            };
            let spread_above =
                stmts.iter().any(|c| matches!(c.kind, StmtKind::Spread { .. }) && c.span.start < comp.2.start);
            if needs_spread && !spread_above {
                cx.push(
                    Diagnostic::new(
                        Code::Structure,
                        at,
                        format!("{owner} needs the load spreading, but `{}` stands above the `spread`", component.text),
                    )
                    .with_label("area unknown here")
                    .with_related(comp.2, "the component stands here")
                    .with_help(
                        "choose an alternative that does not depend on area, or move the `spread` above the component",
                    ),
                );
                ok = false;
                continue;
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
                ok = false;
                continue;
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
                    ok = false;
                    continue;
                }
            }
            let cost_text = match cost {
                None => None,
                Some(opts) => {
                    let cv = validate(&cost_schema, opts, &format!("the cost of {owner}"), s.span, &[], None, cx);
                    if !cv.complete {
                        ok = false;
                        continue;
                    }
                    if cv.get(&cost_schema, "per_m").is_none() && ck.thickness() <= 0.0 {
                        cx.push(
                            Diagnostic::new(
                                Code::Structure,
                                s.span,
                                format!("{owner}: `per_m3` needs a component with a thickness"),
                            )
                            .with_label("no thickness")
                            .with_help("this alternative has no volume: give its cost `per_m=…`"),
                        );
                        ok = false;
                        continue;
                    }
                    Some(format!("cost {} {}", component.text, opts_text(opts)))
                }
            };
            let text = format!("{} {} {}", kind.text, component.text, opts_text(params)).trim_end().to_string();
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

/// Whether a component statement's options give `key`.
fn given(params: &[crate::syntax::Opt], key: &str) -> bool {
    params.iter().any(|o| o.key.text == key)
}

/// The thinnest `layer` tvl accepts, m. Below a micrometre a layer's
/// stiffness E·A/h is at least about 1e12 times that of the rest of any
/// track (or beyond 1e308), so that its system can only end singular, or as an
/// overflow, in 64-bit arithmetic (docs/language.md, `layer`).
pub(super) const MIN_LAYER_THICKNESS: f64 = 1e-6;

/// Whether a layer thickness `h` (m, written at `at`) can be solved; if not,
/// says so.
pub(super) fn layer_thick_enough(h: f64, at: Span, cx: &mut Cx) -> bool {
    if h >= MIN_LAYER_THICKNESS {
        return true;
    }
    cx.push(
        Diagnostic::new(
            Code::Range,
            at,
            format!(
                "a layer thinner than 1 µm cannot be solved, found {}",
                super::format_value(h, Some(Dimension::LENGTH))
            ),
        )
        .with_label("too thin")
        .with_help(
            "its stiffness E·A/h would swamp the rest of the track beyond 64-bit precision: write the thickness \
             with its unit (e.g. `thickness=25mm`), or leave the layer out",
        ),
    );
    false
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Quantity(q) => format!("{}{}", q.number, q.unit.as_ref().map_or("", |u| u.text.as_str())),
        Value::Name(i) | Value::Str(i) => i.text.clone(),
    }
}

/// The band values of a statement that may read them from `file="…"`: the
/// inline `BAND=VALUE` pairs, then those of the CSV file, each with the file's
/// name and the line it came from.
struct Banded {
    values: Vec<(BandValue, Option<(String, usize)>)>,
    /// The options other than `file`.
    rest: Vec<crate::syntax::Opt>,
    /// False when the `file=` option or the file itself had an error.
    ok: bool,
    /// Errors of rows that are not values, by line: pushed in line order
    /// among those of the values (see [`from_file`]).
    pending: Vec<(usize, Diagnostic)>,
}

/// Split off the `file="…"` option of `options` and read its CSV rows
/// (`band,value`, `#` comments, an optional header line) relative to the
/// folder of the .tvl file. Every problem of the file is a diagnostic at the
/// `file=` value.
fn banded(inline: &[BandValue], options: &[crate::syntax::Opt], owner: &str, cx: &mut Cx) -> Banded {
    let mut out = Banded {
        values: inline.iter().map(|b| (b.clone(), None)).collect(),
        rest: Vec::new(),
        ok: true,
        pending: Vec::new(),
    };
    let mut given: Option<Span> = None;
    for o in options {
        if o.key.text != "file" {
            out.rest.push(o.clone());
            continue;
        }
        if let Some(first) = given {
            cx.push(
                Diagnostic::new(Code::DuplicateParam, o.key.span, "`file` is given twice")
                    .with_label("again here")
                    .with_related(first, "first given here")
                    .with_help("read the band values from one file"),
            );
            out.ok = false;
            continue;
        }
        given = Some(o.span);
        let Some(Value::Str(path)) = &o.value else {
            let span = o.value.as_ref().map_or(o.span, Value::span);
            cx.push(
                Diagnostic::new(Code::Syntax, span, "`file` takes a quoted path")
                    .with_label("expected a string")
                    .with_help("write e.g. `file=\"values.csv\"` (relative to the .tvl file's folder)"),
            );
            out.ok = false;
            continue;
        };
        let span = path.span;
        let Some(dir) = cx.dir.clone() else {
            cx.push(
                Diagnostic::new(Code::Structure, span, format!("{owner}: `file` cannot be read here"))
                    .with_label("not read")
                    .with_help("the folder of this text is not known (it is not a saved file): write the bands inline"),
            );
            out.ok = false;
            continue;
        };
        let full = match data_path(&dir, &path.text, &cx.allowed) {
            Ok(full) => full,
            Err(why) => {
                cx.push(
                    Diagnostic::new(Code::UnknownName, span, format!("cannot read `{}`: {why}", path.text))
                        .with_label("outside the file's folder")
                        .with_help(
                            "data files are read from the folder of the .tvl file and below; to read another \
                             folder, give `--allow-path DIR` (e.g. `tvl solve --allow-path ../data model.tvl`)",
                        ),
                );
                out.ok = false;
                continue;
            }
        };
        let text = match read_data_file(&full) {
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(t) => t,
                Err(_) => {
                    cx.push(
                        Diagnostic::new(Code::Syntax, span, format!("`{}` is not valid UTF-8", path.text))
                            .with_label("not text")
                            .with_help("save the CSV file as UTF-8 text"),
                    );
                    out.ok = false;
                    continue;
                }
            },
            Err(e) => {
                let reason = match e.kind() {
                    std::io::ErrorKind::InvalidInput | std::io::ErrorKind::FileTooLarge => e.to_string(),
                    std::io::ErrorKind::NotFound => "no such file".to_string(),
                    std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
                    _ => e.to_string(),
                };
                cx.push(
                    Diagnostic::new(Code::UnknownName, span, format!("cannot read `{}`: {reason}", path.text))
                        .with_label("cannot read")
                        .with_help("the path is relative to the folder of the .tvl file: check its name and place"),
                );
                out.ok = false;
                continue;
            }
        };
        let mut data_lines = 0usize;
        let mut rows = 0usize;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            data_lines += 1;
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parsed = match fields[..] {
                // A field longer than any band or value is a bad row, shown
                // only by a short excerpt (not echoed whole in messages).
                [b, v] if b.len().max(v.len()) <= MAX_FIELD => split_quantity(b, span).zip(split_quantity(v, span)),
                _ => None,
            };
            let Some((mut band, value)) = parsed else {
                // The first line may be a header such as `band,value`.
                let header = data_lines == 1 && !line.starts_with(|c: char| c.is_ascii_digit() || ".+-".contains(c));
                if !header {
                    out.pending.push((
                        i + 1,
                        Diagnostic::new(
                            Code::Syntax,
                            span,
                            format!(
                                "`{}` line {}: expected `band,value`, found `{}`",
                                path.text,
                                i + 1,
                                short_text(line)
                            ),
                        )
                        .with_label(format!("bad row in line {}", i + 1))
                        .with_help("each row is a nominal band centre and its value, e.g. `31.5,-38.2dB`"),
                    ));
                    out.ok = false;
                }
                continue;
            };
            if band.unit.is_none() {
                band.unit = Some(Ident { text: "Hz".into(), span });
            }
            rows += 1;
            out.values.push((BandValue { band, value, span }, Some((path.text.clone(), i + 1))));
        }
        if rows == 0 && out.ok {
            cx.push(
                Diagnostic::new(Code::MissingParam, span, format!("`{}` has no `band,value` rows", path.text))
                    .with_label("empty")
                    .with_help("give one row per band, e.g. `31.5,-38.2dB`"),
            );
            out.ok = false;
        }
    }
    out
}

/// `31.5`, `-38.2dB`, `1.2 kN` → a quantity whose spans are all `span`.
fn split_quantity(text: &str, span: Span) -> Option<Quantity> {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits_from = i;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i == digits_from || !b[digits_from..i].iter().any(u8::is_ascii_digit) {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let number = text[..i].to_string();
    let unit = text[i..].trim();
    if unit.contains(char::is_whitespace) {
        return None;
    }
    let unit = (!unit.is_empty()).then(|| Ident { text: unit.to_string(), span });
    Some(Quantity { number, number_span: span, unit, span })
}

/// Longest field of a `file="…"` row read, bytes (`31.5`, `-38.2dB`).
const MAX_FIELD: usize = 40;

/// A short excerpt of a data file's line for a message: at most 40
/// characters, control characters escaped (`\u{1b}`), so a file cannot write
/// to the terminal through a diagnostic.
fn short_text(s: &str) -> String {
    let cut: String = s.chars().take(40).collect();
    let mut shown: String = cut
        .chars()
        .flat_map(|c| if c.is_control() { c.escape_unicode().collect::<Vec<_>>() } else { vec![c] })
        .collect();
    if s.chars().count() > 40 {
        shown.push('…');
    }
    shown
}

/// Where the data file written `written` in a .tvl file of folder `dir` is,
/// if it may be read: inside `dir` (or one of the `allowed` folders), after
/// following `..` and symbolic links. An absolute path, or one that leads out,
/// is refused with the reason. A file that does not exist is left for the
/// read to report, unless its very path leads out.
fn data_path(
    dir: &std::path::Path,
    written: &str,
    allowed: &[std::path::PathBuf],
) -> Result<std::path::PathBuf, String> {
    use std::path::{Component, Path};
    let p = Path::new(written);
    let full = dir.join(p);
    // An absolute path is read only from an allowed folder, even one that
    // names the file's own folder (a model that moves keeps its data).
    let absolute = p.is_absolute() || p.has_root();
    let inside = |c: &Path| {
        (!absolute)
            .then_some(dir)
            .into_iter()
            .chain(allowed.iter().map(|a| a.as_path()))
            .filter_map(|d| std::fs::canonicalize(d).ok())
            .any(|d| c.starts_with(d))
    };
    // The file after links, or, when it is not there, its folder after links.
    let resolved = std::fs::canonicalize(&full).ok().or_else(|| {
        let name = full.file_name()?;
        std::fs::canonicalize(full.parent()?).ok().map(|d| d.join(name))
    });
    let refused = || {
        if absolute {
            "an absolute path is refused".to_string()
        } else {
            "the path leads out of the folder of the .tvl file".to_string()
        }
    };
    match resolved {
        Some(c) if inside(&c) => Ok(full),
        Some(_) => Err(refused()),
        // Not even its folder is there: a path that stays inside by its very
        // words is read (and reported missing); one that does not is refused.
        None => {
            let lexical_inside =
                !absolute && !p.components().any(|c| matches!(c, Component::ParentDir | Component::Prefix(_)));
            if lexical_inside {
                Ok(full)
            } else {
                Err(refused())
            }
        }
    }
}

/// Name the file and line in the diagnostics pushed since `mark` by a value
/// read from a file, and keep them at the `file=` value. The errors of the
/// file's rows before that line go first, so all are in line order.
fn from_file(
    cx: &mut Cx,
    mark: usize,
    at: &Option<(String, usize)>,
    span: Span,
    pending: &mut Vec<(usize, Diagnostic)>,
) {
    let Some((file, line)) = at else { return };
    for d in &mut cx.diags[mark..] {
        d.message = format!("`{file}` line {line}: {}", d.message);
        d.span = span;
        d.related.retain(|r| r.0 != span);
    }
    let before: Vec<Diagnostic> = pending.iter().filter(|p| p.0 < *line).map(|p| p.1.clone()).collect();
    pending.retain(|p| p.0 >= *line);
    cx.diags.splice(mark..mark, before);
}

/// Largest CSV data file read for `file="…"`, bytes (a band table is a few
/// hundred bytes; this bounds what a wrong path, `/dev/zero` say, can cost).
pub(crate) const MAX_DATA_FILE: u64 = 16 << 20;

/// Reads a `file="…"` value: a regular file of at most [`MAX_DATA_FILE`] bytes
/// (a fifo or device is refused rather than waited on or read forever).
fn read_data_file(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    crate::read_limited(path, MAX_DATA_FILE, false)
}
