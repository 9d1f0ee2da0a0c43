//! `transfer`, `limit`, `spectrum` and `roughness`: the statements of
//! designing to a noise limit — the band forces or roughness that excite a
//! track, the transfer from floor to receiver, and the limit to meet
//! (docs/language.md, "transfer" … "roughness").

use super::data_files::{banded, from_file};
use super::grid::band_of;
use super::track::component_index;
use super::{closest, eval_quantity, list, short, validate, Cx, SpanTextHint as _};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, Bands};
use crate::registry::{roughness_schema, transfer_schema, ParamType, Registry};
use crate::syntax::{Ident, Item, Quantity, Stmt, StmtKind, TrackBlock, Value};
use crate::units::{self, Dimension};

/// Lower every `transfer` and `limit` statement (one per receiver). `tracks`
/// is given when all tracks lowered: then each limit's transfer, and its
/// per-band limit if it has one, must cover every band of every track.
pub(super) fn lower_levels(
    stmts: &[&Stmt],
    broken: &[String],
    tracks: Option<&[ir::Track]>,
    cx: &mut Cx,
) -> (Vec<ir::Transfer>, Vec<ir::Limit>) {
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
            let dup = duplicate_band(n, &bands, bv.span, cx);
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

    let mut limits: Vec<ir::Limit> = Vec::new();
    // Receiver name → the span that named it (the name, else the statement).
    let mut receivers: Vec<(String, Span)> = Vec::new();
    for s in stmts {
        let StmtKind::Limit { name, level, values, options } = &s.kind else { continue };
        let level_dba = match level {
            Some(q) => level_of(q, &["dBA", "dB(A)"], "the limit", "limit 32dBA", cx).map(Some),
            None => Some(None),
        };
        let owner = "`limit`".to_string();
        let mut read = banded(values, options, &owner, cx);
        let mut pending = std::mem::take(&mut read.pending);
        let mut ok = read.ok && level_dba.is_some();
        let mut margin: Option<(f64, Span)> = None;
        let mut rest = Vec::new();
        for o in std::mem::take(&mut read.rest) {
            if o.key.text != "margin" {
                rest.push(o);
                continue;
            }
            if let Some((_, first)) = margin {
                cx.push(
                    Diagnostic::new(Code::DuplicateParam, o.key.span, "`margin` is given twice")
                        .with_label("again here")
                        .with_related(first, "first given here")
                        .with_help("give the safety margin once"),
                );
                ok = false;
                continue;
            }
            match &o.value {
                Some(Value::Quantity(q)) => match level_of(q, &["dB"], "the safety margin", "margin=3dB", cx) {
                    Some(m) if m >= 0.0 => margin = Some((m, o.span)),
                    Some(_) => {
                        cx.push(
                            Diagnostic::new(
                                Code::Range,
                                q.span,
                                format!("a safety margin must not be below zero, found {}", q.span_text_hint()),
                            )
                            .with_label("below zero")
                            .with_help("the margin is subtracted from the limit: write e.g. `margin=3dB` (or none)"),
                        );
                        ok = false;
                    }
                    None => ok = false,
                },
                other => {
                    let span = other.as_ref().map_or(o.span, Value::span);
                    cx.push(
                        Diagnostic::new(Code::Syntax, span, "`margin` takes a level difference in dB")
                            .with_label("expected a level")
                            .with_help("write e.g. `limit 32dBA transfer=building margin=3dB`"),
                    );
                    ok = false;
                }
            }
        }
        let transfer = limit_transfer(&rest, s.span, &names, broken, cx);
        let mut bands: Vec<(i32, f64, Span)> = Vec::new();
        for (bv, at) in &read.values {
            let mark = cx.diags.len();
            let n = band_of(&bv.band, "band centre", cx);
            let value = band_limit_of(&bv.value, cx);
            let dup = duplicate_band(n, &bands, bv.span, cx);
            from_file(cx, mark, at, bv.span, &mut pending);
            match (n, value, dup) {
                (Some(n), Some(v), None) => bands.push((n, v, bv.span)),
                _ => ok = false,
            }
        }
        cx.diags.extend(pending.into_iter().map(|p| p.1));
        if level.is_none() && read.values.is_empty() && read.ok {
            cx.push(
                Diagnostic::new(Code::MissingParam, s.span, "`limit` gives no level")
                    .with_label("no dB(A) level and no `BAND=LEVEL`")
                    .with_help(
                        "give the A-weighted limit (`limit 32dBA transfer=…`), per-band limits \
                         (`limit transfer=… 20Hz=45dB 25Hz=42dB …`), or both",
                    ),
            );
            ok = false;
        }
        let Some((t, t_span, t_name)) = transfer else { continue };
        let receiver = name.as_ref().map_or((t_name, s.span), |n| (n.text.clone(), n.span));
        if let Some((_, first)) = receivers.iter().find(|r| r.0 == receiver.0) {
            let help = if name.is_some() {
                "receiver names are unique in a file: rename one of them".to_string()
            } else {
                format!(
                    "a limit without a name is named after its transfer: name each receiver, \
                     e.g. `limit bedroom 32dBA transfer={}`",
                    receiver.0
                )
            };
            cx.push(
                Diagnostic::new(
                    Code::DuplicateName,
                    receiver.1,
                    format!("a receiver named `{}` is already limited", receiver.0),
                )
                .with_label("second limit")
                .with_related(*first, "first here")
                .with_help(help),
            );
            continue;
        }
        receivers.push(receiver.clone());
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
                let missing: Vec<String> = track
                    .bands
                    .numbers()
                    .filter(|&n| !bands.iter().any(|b| b.0 == n))
                    .map(|n| short(Bands::nominal(n)))
                    .collect();
                if ok && !bands.is_empty() && !missing.is_empty() {
                    cx.push(
                        Diagnostic::new(
                            Code::Frequency,
                            s.span,
                            format!(
                                "the per-band limit of receiver `{}` has no value for the {} Hz band{} of track `{}`",
                                receiver.0,
                                missing.join(", "),
                                if missing.len() == 1 { "" } else { "s" },
                                track.name
                            ),
                        )
                        .with_label("incomplete")
                        .with_help(
                            "a per-band limit bounds every band a track reports: give each (a band without a \
                             criterion takes a value no design reaches, e.g. `250Hz=120dB`), or narrow the \
                             `bands` statement",
                        ),
                    );
                    ok = false;
                }
            }
        }
        if !ok {
            continue;
        }
        bands.sort_by_key(|b| b.0);
        let source = cx.source(s.span);
        limits.push(ir::Limit {
            name: receiver.0,
            level_dba: level_dba.flatten(),
            bands: bands.iter().map(|&(n, l, _)| (n, l)).collect(),
            margin_db: margin.map_or(0.0, |m| m.0),
            transfer: t,
            source,
        });
    }
    (transfers, limits)
}

/// A per-band limit: the unweighted room level L_p in `dB` re 20 µPa.
fn band_limit_of(q: &Quantity, cx: &mut Cx) -> Option<f64> {
    if let Some(u) = q.unit.as_ref().filter(|u| u.text == "dBA" || u.text == "dB(A)") {
        cx.push(
            Diagnostic::new(Code::Unit, u.span, "a per-band limit is an unweighted level in dB, not dB(A)")
                .with_label("A-weighted")
                .with_help(
                    "per-band criteria bound the room's unweighted third-octave level L_p (dB re 20 µPa): \
                     write e.g. `31.5Hz=56dB`",
                ),
        );
        return None;
    }
    level_of(q, &["dB"], "a per-band limit (dB re 20 µPa)", "31.5Hz=56dB", cx)
}

/// The `transfer=NAME` of a limit: `Some((index if it lowered, span, name))`.
fn limit_transfer(
    options: &[crate::syntax::Opt],
    at: Span,
    names: &[(String, Option<usize>, Span, Span)],
    broken: &[String],
    cx: &mut Cx,
) -> Option<(Option<usize>, Span, String)> {
    let mut found: Option<(Option<usize>, Span, String)> = None;
    let mut given: Option<Span> = None;
    let mut ok = true;
    for o in options {
        if o.key.text != "transfer" {
            let help = match closest(&o.key.text, ["transfer", "margin", "file"]) {
                Some(c) => format!("did you mean `{c}`?"),
                None => "`limit` takes `transfer=NAME`, `margin=…dB` and `file=\"….csv\"`".to_string(),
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
            Some(n) => found = Some((n.1, name.span, name.text.clone())),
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
        // Excitation name → where it was named (the `name=` value, else the statement).
        let mut seen: Vec<(String, Span)> = Vec::new();
        for item in &block.body {
            let Item::Stmt(s) = item else { continue };
            let (target, values, options, is_force) = match &s.kind {
                StmtKind::Spectrum { target, values, options } => (target, values, options, true),
                StmtKind::Roughness { target, values, options } => (target, values, options, false),
                _ => continue,
            };
            let kw = if is_force { "spectrum" } else { "roughness" };
            let owner = format!("`{kw} {}`", target.text);
            let mut read = banded(values, options, &owner, cx);
            let mut pending = std::mem::take(&mut read.pending);
            let mut ok = read.ok;
            let mut name: Option<(String, Span)> = None;
            let mut rest = Vec::new();
            for o in std::mem::take(&mut read.rest) {
                if o.key.text != "name" {
                    rest.push(o);
                    continue;
                }
                match (&o.value, &name) {
                    (_, Some((_, first))) => {
                        cx.push(
                            Diagnostic::new(Code::DuplicateParam, o.key.span, "`name` is given twice")
                                .with_label("again here")
                                .with_related(*first, "first given here")
                                .with_help("name the excitation once"),
                        );
                        ok = false;
                    }
                    (Some(Value::Name(n)), None) => name = Some((n.text.clone(), n.span)),
                    (other, None) => {
                        let span = other.as_ref().map_or(o.span, Value::span);
                        cx.push(
                            Diagnostic::new(Code::Syntax, span, "`name` takes a name, e.g. `name=freight`")
                                .with_label("expected a name")
                                .with_help(format!("write e.g. `{kw} {} name=freight …`", target.text)),
                        );
                        ok = false;
                    }
                }
            }
            read.rest = rest;
            let (ename, at) = name.clone().unwrap_or_else(|| (kw.to_string(), s.span));
            if let Some((_, first)) = seen.iter().find(|e| e.0 == ename) {
                cx.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        at,
                        format!(
                            "track `{}` has a second excitation named `{ename}`",
                            block.name.as_ref().map_or("?", |n| n.text.as_str())
                        ),
                    )
                    .with_label("second")
                    .with_related(*first, "first here")
                    .with_help(if name.is_some() {
                        "the excitations of a track (train types, speeds) have unique names: rename one".to_string()
                    } else {
                        format!(
                            "several excitations of a track are each assessed and the worst governs: name them, \
                             e.g. `{kw} {} name=freight …`",
                            target.text
                        )
                    }),
                );
                continue;
            }
            seen.push((ename.clone(), at));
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
                        .with_help(
                            "`spectrum` takes only BAND=FORCE pairs, e.g. `20Hz=1.2kN`, `name=…` and `file=\"….csv\"`",
                        ),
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
                let dup = duplicate_band(n, &bands, bv.span, cx);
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
            let Some(ci) =
                component_index(track, target, || "name the component the track's `load` acts on".to_string(), cx)
            else {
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
            if !is_force {
                if let Some((ri, _)) = tvl_solver::rail_track::of(track) {
                    let rail = &track.components[ri].name;
                    let (bad, help) = if ci != ri {
                        (
                            format!("a `roughness` on a track with a rail acts at the rail, not on `{}`", target.text),
                            format!("name the rail: `roughness {rail} …` with one `load {rail} 1kN`"),
                        )
                    } else if ri > 0 {
                        (
                            format!(
                                "a `roughness` brings its own wheel and contact, but `{}` stands above the rail",
                                track.components[0].name
                            ),
                            "remove the vehicle above the rail (its wheel and contact are the roughness's `wheel_mass` and `contact`), or drive it with a `load` instead".to_string(),
                        )
                    } else {
                        (String::new(), String::new())
                    };
                    if !bad.is_empty() {
                        cx.push(
                            Diagnostic::new(Code::Structure, target.span, bad)
                                .with_label("the roughness acts at the rail")
                                .with_help(help),
                        );
                        continue;
                    }
                }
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
            out.push(ir::Excitation { track: ti, name: ename, load: loads[0], kind, source });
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

/// The span of an earlier value of band `n` among `bands` (band, value, span),
/// reported at `span` as a duplicate (`tvl::duplicate_param`); `None` when the
/// band is new (or not known).
fn duplicate_band<T>(n: Option<i32>, bands: &[(i32, T, Span)], span: Span, cx: &mut Cx) -> Option<Span> {
    let n = n?;
    let first = bands.iter().find(|(b, ..)| *b == n)?.2;
    cx.push(
        Diagnostic::new(Code::DuplicateParam, span, format!("the {} Hz band is given twice", short(Bands::nominal(n))))
            .with_label("again here")
            .with_related(first, "first given here")
            .with_help("give each band once"),
    );
    Some(first)
}
