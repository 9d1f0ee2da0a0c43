//! One `track NAME { … }` block: its statements, its components (kind,
//! name, parameters, the `spread` they need), its structure (not empty, one
//! `rock`, last), its nodes, its loads, and its size against the file's
//! limits.

use std::collections::HashMap;

use super::grid::check_bands_cover;
use super::kind::build_kind;
use super::sweeps::lower_sweeps;
use super::{budget, eval_quantity, list, lower_bands, lower_grid, profile, set_once, validate, Cx, Values};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, Bands, ComponentKind, Coupling, Grid};
use crate::registry::{KindSchema, NeedsSpread, ParamType, Registry};
use crate::suggest::closest;
use crate::syntax::{self, Ident, Item, Stmt, StmtKind, TrackBlock};
use crate::units::Dimension;

/// Names a node may not take: its CSV columns would be the floor's.
const FLOOR_COLUMNS: [&str; 2] = ["floor_force", "floor_velocity"];

/// `track T has no component NAME`, with the closest name as help, else `fallback`.
pub(super) fn unknown_component<'a>(
    track: &str,
    target: &Ident,
    names: impl IntoIterator<Item = &'a str>,
    fallback: impl FnOnce() -> String,
) -> Diagnostic {
    let help = closest(&target.text, names).map(|c| format!("did you mean `{c}`?")).unwrap_or_else(fallback);
    Diagnostic::new(Code::UnknownName, target.span, format!("track `{track}` has no component `{}`", target.text))
        .with_label("unknown component")
        .with_help(help)
}

pub(super) fn lower_track(
    block: &TrackBlock,
    registry: &Registry,
    default_grid: Grid,
    grid_span: Option<Span>,
    default_bands: (Bands, Option<Span>),
    cx: &mut Cx,
) -> Option<(ir::Track, Option<ir::Sweep>)> {
    let track_name = block.name.as_ref().map_or("?", |n| n.text.as_str());
    let header_span = block.name.as_ref().map_or(block.header, |n| n.span);
    let source = cx.source(block.header);
    let mut ok = block.name.is_some();
    let mut grid: Option<(Grid, Span)> = None;
    let mut bands: Option<(Bands, Span)> = None;
    let mut spread: Option<ir::Spread> = None;
    let mut spread_span: Option<Span> = None;
    let mut components: Vec<(ir::Component, Span, Span)> = Vec::new(); // (component, name span, stmt span)
    let mut load_stmts: Vec<&Stmt> = Vec::new();
    let mut comp_names: HashMap<String, Span> = HashMap::new();
    // The validated values and schema of each lowered component, for sweeps.
    let mut comp_values: Vec<(Values, &KindSchema, Span)> = Vec::new();
    let mut sweep_stmts: Vec<&Stmt> = Vec::new();
    // The missing-`spread` error is given once, at the first component needing it.
    let mut spread_reported = false;
    // Components that were written but could not be lowered (unknown kind, bad
    // parameters): loads on them, and checks of where the nodes fall, would
    // only repeat their errors.
    let mut failed: Vec<&str> = block.broken_names.iter().map(String::as_str).collect();
    // Whether a broken line (a syntax error) stands before `span`: the missing
    // `spread` may be on it.
    let broken_before = |span: Span| block.broken.iter().any(|b| b.start < span.start);
    // Elements of this track, the component with the most, and whether the
    // file's element limit was passed in it.
    let mut track_elements = 0usize;
    let mut heaviest: (Span, usize) = (header_span, 0);
    let mut elements_refused = false;

    for item in &block.body {
        let s = match item {
            Item::Track(inner) => {
                cx.push(
                    Diagnostic::new(Code::Structure, inner.header, "tracks cannot be nested")
                        .with_label("a track inside a track")
                        .with_related(block.header, "inside this track")
                        .with_help("close the outer track with `}` before opening the next"),
                );
                ok = false;
                continue;
            }
            Item::Stmt(s) => s,
        };
        match &s.kind {
            StmtKind::Frequency { range, options } => {
                let g = lower_grid(range, options, registry, cx);
                ok &= g.is_some();
                set_once(&mut grid, g, s.span, "frequency", cx);
            }
            StmtKind::Bands { kind, range } => {
                let b = lower_bands(kind, range, cx);
                ok &= b.is_some();
                set_once(&mut bands, b, s.span, "bands", cx);
            }
            StmtKind::Spread { options } => {
                if let Some(first) = spread_span {
                    cx.push(
                        Diagnostic::new(Code::Structure, s.span, "a track has one `spread` statement")
                            .with_label("second spread")
                            .with_related(first, "first here")
                            .with_help("the spreading angle is constant through the substructure: keep one `spread`"),
                    );
                    ok = false;
                    continue;
                }
                spread_span = Some(s.span);
                let schema = registry.spread_schema();
                let v = validate(schema, options, "`spread`", s.span, &[], None, cx);
                if !v.complete {
                    ok = false;
                    continue;
                }
                let angle = v.get(schema, "angle").unwrap_or(0.0);
                let (length, width) = match v.get(schema, "area") {
                    Some(a) => (a.sqrt(), a.sqrt()),
                    None => (v.get(schema, "length").unwrap_or(1.0), v.get(schema, "width").unwrap_or(1.0)),
                };
                let shape = if v.get(schema, "shape").unwrap_or(0.0) as usize == 1 {
                    ir::SpreadShape::Cone
                } else {
                    ir::SpreadShape::Prism
                };
                let src = cx.source(s.span);
                spread =
                    Some(ir::Spread { angle, length, width, before_component: components.len(), shape, source: src });
            }
            StmtKind::Component { kind, name, params } => {
                let Some(schema) = registry.get(&kind.text) else {
                    if cx.skip_plugins.is_some() {
                        cx.push(
                            Diagnostic::new(
                                Code::WarnPluginNotLoaded,
                                kind.span,
                                format!(
                                    "kind `{}` is not built in; it may come from a plugin that was not loaded",
                                    kind.text
                                ),
                            )
                            .with_label("not checked"),
                        );
                        cx.unloaded_kinds = true;
                        failed.push(&name.text);
                        continue;
                    }
                    let cands: Vec<&str> = registry.kind_names().chain(syntax::KEYWORDS.iter().copied()).collect();
                    let help = match closest(&kind.text, cands.iter().copied()) {
                        Some(c) => format!("did you mean `{c}`?"),
                        None => format!("the kinds are {}", list(registry.kind_names().collect())),
                    };
                    cx.push(
                        Diagnostic::new(
                            Code::UnknownKind,
                            kind.span,
                            format!("unknown component kind `{}`", kind.text),
                        )
                        .with_label("unknown kind")
                        .with_help(help),
                    );
                    failed.push(&name.text);
                    ok = false;
                    continue;
                };
                if let Some(first) = comp_names.get(&name.text) {
                    cx.push(
                        Diagnostic::new(
                            Code::DuplicateName,
                            name.span,
                            format!("`{}` is already a component of track `{track_name}`", name.text),
                        )
                        .with_label("second definition")
                        .with_related(*first, "first defined here")
                        .with_help("component names are unique in a track (loads and outputs refer to them)"),
                    );
                    ok = false;
                } else {
                    comp_names.insert(name.text.clone(), name.span);
                }
                if let Some(column) = FLOOR_COLUMNS.iter().find(|c| **c == name.text) {
                    // docs/language.md: the CSV has `<node>_re` per node and `floor_force_re`,
                    // `floor_velocity_re` for the floor; this node's would repeat them.
                    cx.push(
                        Diagnostic::new(
                            Code::DuplicateName,
                            name.span,
                            format!("a component named `{column}` would repeat the CSV columns `{column}_re`, `{column}_im` of the floor"),
                        )
                        .with_label("name of the floor's columns")
                        .with_help(format!("rename it, e.g. `{column}_node`")),
                    );
                    ok = false;
                }
                let owner = format!("`{} {}`", kind.text, name.text);
                let at = kind.span.join(name.span);
                let (params, pending) = profile::layer_params(&kind.text, params, cx);
                let v = validate(schema, &params, &owner, at, &[], None, cx);
                // Spread needed?
                let needs = match &schema.needs_spread {
                    NeedsSpread::Never => false,
                    NeedsSpread::Always => true,
                    NeedsSpread::When(ps) => ps.iter().any(|p| v.given(schema, p)),
                };
                // A `spread` that stands but did not check has its own error.
                if needs && spread_span.is_none() && !broken_before(s.span) && !spread_reported {
                    spread_reported = true;
                    let d = Diagnostic::new(
                        Code::Structure,
                        at,
                        format!("{owner} needs the load spreading, but no `spread` stands before it"),
                    )
                    .with_label("area unknown here");
                    // A `spread` further down acts only on what follows it.
                    let later = block.body.iter().find_map(|i| match i {
                        Item::Stmt(Stmt { kind: StmtKind::Spread { .. }, span }) if span.start > s.span.start => {
                            Some(*span)
                        }
                        _ => None,
                    });
                    cx.push(match later {
                        Some(sp) => d.with_related(sp, "the `spread`, below the component").with_help(format!(
                            "move the existing `spread` up, above {owner}: a `spread` applies to the components after it"
                        )),
                        None => d.with_help("add `spread angle=26.6deg length=2.6m width=0.3m` (or `area=…`) above the first area-dependent component"),
                    });
                    ok = false;
                }
                if !v.complete {
                    failed.push(&name.text);
                    ok = false;
                    continue;
                }
                let Some(ck) = build_kind(schema, &v, cx, at) else {
                    failed.push(&name.text);
                    ok = false;
                    continue;
                };
                let src = cx.source(s.span);
                if let Some(p) = pending {
                    cx.profile_layers.push((src, p));
                }
                // The elements of every track so far: refused before its nodes are built.
                let add = ck.added_nodes();
                track_elements = track_elements.saturating_add(add);
                if add > heaviest.1 {
                    heaviest = (at, add);
                }
                if !elements_refused && cx.elements.saturating_add(track_elements) > cx.limits.elements {
                    elements_refused = true;
                    ok = false;
                }
                if elements_refused && !cx.refused {
                    cx.refused = true;
                    let have = cx.elements.saturating_add(track_elements);
                    cx.push(
                        Diagnostic::new(
                            Code::TooLarge,
                            at,
                            format!(
                                "the file reaches {have} elements (nodes − 1) here, more than the limit of {}: \
                                 about {} to check",
                                cx.limits.elements,
                                budget::bytes(have as f64 * budget::BYTES_PER_NODE)
                            ),
                        )
                        .with_label("the limit is passed here")
                        .with_help("use fewer `sublayers` or components (a few hundred slices resolve a layer), or split the file"),
                    );
                }
                comp_values.push((v, schema, at));
                components.push((
                    ir::Component { name: name.text.clone(), source: src, node: 0, kind: ck },
                    name.span,
                    s.span,
                ));
            }
            StmtKind::Load { .. } => load_stmts.push(s),
            StmtKind::Sweep { .. } => sweep_stmts.push(s),
            // Lowered after the tracks, in `excitations` and `choices`.
            StmtKind::Spectrum { .. }
            | StmtKind::Roughness { .. }
            | StmtKind::Cost { .. }
            | StmtKind::Choose { .. }
            | StmtKind::ChooseAs { .. } => {}
            StmtKind::Compare { .. } => {
                cx.push(
                    Diagnostic::new(Code::Structure, s.span, "`compare` stands inside a track")
                        .with_label("inside a track")
                        .with_help("move `compare A against B` below the track blocks"),
                );
                ok = false;
            }
            StmtKind::Plugin { .. }
            | StmtKind::Version { .. }
            | StmtKind::Transfer { .. }
            | StmtKind::Limit { .. }
            | StmtKind::Profile { .. } => {
                cx.push(
                    Diagnostic::new(
                        Code::Structure,
                        s.span,
                        "this statement belongs at the top of the file, not inside a track",
                    )
                    .with_label("inside a track")
                    .with_help("move it above the first `track`"),
                );
                ok = false;
            }
        }
    }

    // Structure: non-empty, exactly one rock, last.
    let n_rock = components.iter().filter(|(c, _, _)| matches!(c.kind, ComponentKind::Rock { .. })).count();
    if block.body.iter().all(|i| !matches!(i, Item::Stmt(Stmt { kind: StmtKind::Component { .. }, .. }))) {
        if !block.broken.is_empty() {
            return None;
        }
        cx.push(
            Diagnostic::new(Code::Structure, header_span, format!("track `{track_name}` is empty"))
                .with_label("no components")
                .with_help("a track is a chain of components from the vehicle down to a `rock`"),
        );
        return None;
    }
    if !ok && components.is_empty() {
        return None;
    }
    if n_rock == 0 {
        if ok && block.broken.is_empty() {
            cx.push(
                Diagnostic::new(Code::Structure, header_span, format!("track `{track_name}` has no `rock`"))
                    .with_label("never reaches the rock")
                    .with_help("end the track with the tunnel floor, e.g. `rock floor rho=2700kg/m3 cp=5000m/s`"),
            );
        }
        return None;
    }
    // Whether the chain of components is whole and in order, so that the
    // nodes loads fall on are the ones the file describes.
    let mut chain_ok = failed.is_empty();
    let mut seen_rock: Option<Span> = None;
    for (c, name_span, stmt_span) in &components {
        if let Some(rock_span) = seen_rock {
            let (msg, help) = if matches!(c.kind, ComponentKind::Rock { .. }) {
                (
                    format!("track `{track_name}` has a second `rock`"),
                    "a track has exactly one `rock`, its last component: remove one".to_string(),
                )
            } else {
                (
                    format!("`{}` stands below the `rock`", c.name),
                    format!("the `rock` (the tunnel floor) ends the track: move `{}` above it", c.name),
                )
            };
            cx.push(
                Diagnostic::new(Code::Structure, *stmt_span, msg)
                    .with_label("after the rock")
                    .with_related(rock_span, "the rock")
                    .with_help(help),
            );
            ok = false;
            chain_ok = false;
            break;
        }
        if matches!(c.kind, ComponentKind::Rock { .. }) {
            seen_rock = Some(*name_span);
        }
    }

    // Grid and bands for this track.
    let (grid, gspan) = match grid {
        Some((g, s)) => (g, Some(s)),
        None => (default_grid, grid_span),
    };
    let (bands, bspan) = match bands {
        Some((b, s)) => (b, Some(s)),
        None => default_bands,
    };
    if ok {
        let span = bspan.or(gspan).unwrap_or(header_span);
        ok &= check_bands_cover(&grid, &bands, span, gspan, cx);
    }

    cx.elements = cx.elements.saturating_add(track_elements);
    if elements_refused {
        // Its nodes are not built.
        return None;
    }
    if ok {
        let work = budget::Work { elements: track_elements, frequencies: grid.len(), points: 1, designs: 1 };
        let ef = work.element_frequencies();
        if cx.work + ef > cx.limits.work {
            // At what drives it: the grid when it has more points than the track has elements.
            let (at, label, help) = match gspan {
                Some(g) if grid.len() >= track_elements => (
                    g,
                    "this grid",
                    "use fewer frequency points (a band result needs a few points per band), or fewer tracks",
                ),
                _ => {
                    (heaviest.0, "the most elements", "use fewer `sublayers` or components, or fewer frequency points")
                }
            };
            let mut d = budget::too_much_work(track_name, &work, &cx.limits, at, label, help);
            if cx.work > 0.0 {
                d.message += &format!(" (with the tracks above: {})", budget::count(cx.work + ef));
            }
            if !cx.refused {
                cx.refused = true;
                cx.push(d);
            }
            ok = false;
        }
        cx.work += ef;
    }

    ok &= profile::resolve(&mut components, spread.as_ref(), cx);

    // Nodes.
    let mut nodes: Vec<Option<String>> = vec![None];
    let mut node_spans: HashMap<String, Span> = HashMap::new();
    let mut cur = 0usize;
    let count = components.len();
    for (idx, (c, name_span, _)) in components.iter_mut().enumerate() {
        c.node = cur;
        let is_rock = idx + 1 == count && matches!(c.kind, ComponentKind::Rock { .. });
        if is_rock || nodes[cur].is_none() {
            nodes[cur] = Some(c.name.clone());
        }
        node_spans.entry(c.name.clone()).or_insert(*name_span);
        let add = c.kind.added_nodes();
        for k in 1..=add {
            let name = if k < add { Some(format!("{}_{k}", c.name)) } else { None };
            if let Some(n) = &name {
                if let Some(first) = comp_names.get(n) {
                    cx.push(
                        Diagnostic::new(
                            Code::DuplicateName,
                            *name_span,
                            format!("the slices of `{}` are named `{}_1` …, but `{n}` is taken", c.name, c.name),
                        )
                        .with_label("slice names clash")
                        .with_related(*first, "this component")
                        .with_help("rename the component or the layer"),
                    );
                    ok = false;
                }
            }
            nodes.push(name);
        }
        cur += add;
    }
    let nodes: Vec<String> =
        nodes.into_iter().enumerate().map(|(i, n)| n.unwrap_or_else(|| format!("node{i}"))).collect();

    // Loads.
    let load_schema = registry.load_schema();
    let mut loads = Vec::new();
    let coupling = components.last().and_then(|(c, _, _)| match c.kind {
        ComponentKind::Rock { coupling, .. } => Some(coupling),
        _ => None,
    });
    for s in load_stmts {
        let StmtKind::Load { target, amplitude, options } = &s.kind else {
            continue;
        };
        let amp = eval_quantity(amplitude, "load", None, &ParamType::Quantity(Dimension::FORCE), cx);
        let v = validate(load_schema, options, "`load`", s.span, &[], Some(amplitude), cx);
        let found = components.iter().position(|(c, _, _)| c.name == target.text);
        let node = match found {
            Some(ci) => Some((ci, components[ci].0.node)),
            None => nodes.iter().position(|n| *n == target.text).map(|ni| {
                let ci = components.iter().rposition(|(c, _, _)| c.node <= ni).unwrap_or(0);
                (ci, ni)
            }),
        };
        if node.is_none() && failed.contains(&target.text.as_str()) {
            // The component has its own error.
            ok = false;
            continue;
        }
        let Some((ci, node)) = node else {
            cx.push(unknown_component(
                track_name,
                target,
                nodes.iter().map(String::as_str).chain(comp_names.keys().map(String::as_str)),
                || {
                    format!(
                        "the components of `{track_name}` are {}",
                        list(comp_names.keys().map(String::as_str).collect())
                    )
                },
            ));
            ok = false;
            continue;
        };
        if chain_ok && node + 1 == nodes.len() && coupling == Some(Coupling::Rigid) {
            cx.push(
                Diagnostic::new(
                    Code::Structure,
                    target.span,
                    format!("`{}` is on the rock node, which does not move with `coupling=rigid`", target.text),
                )
                .with_label("load on a fixed node")
                .with_help("load a component above the rock, or give the rock `coupling=dashpot`"),
            );
            ok = false;
            continue;
        }
        let (Some(amp), true) = (amp, v.complete) else {
            ok = false;
            continue;
        };
        let phase = v.get(load_schema, "phase").unwrap_or(0.0);
        let src = cx.source(s.span);
        loads.push(ir::Load { component: ci, node, amplitude: amp, phase, source: src });
    }
    if ok && spread.is_none() && spread_span.is_none() && block.broken.is_empty() {
        cx.push(
            Diagnostic::new(Code::Structure, header_span, format!("track `{track_name}` has no `spread`"))
                .with_label("footprint unknown")
                .with_help(
                    "the floor velocity v = F/(ρ C A) needs the footprint area: add e.g. \
                     `spread angle=26.6deg length=2.6m width=0.3m` below the sleeper (`angle=0deg area=…` for a plain column)",
                ),
        );
        ok = false;
    }
    if ok && loads.is_empty() && block.broken.is_empty() {
        cx.push(
            Diagnostic::new(Code::Structure, header_span, format!("track `{track_name}` has no load"))
                .with_label("nothing excites this track")
                .with_help("add a harmonic force where it acts, e.g. `load axle 1kN`"),
        );
        ok = false;
    }
    if ok && !loads.is_empty() && loads.iter().all(|l| l.amplitude == 0.0) {
        let span = cx.sources[loads[0].source.0 as usize];
        cx.push(
            Diagnostic::new(Code::Structure, span, format!("every load of track `{track_name}` is zero"))
                .with_label("zero force")
                .with_help(
                    "every response would be zero and every insertion loss undefined: give the load an amplitude, \
                     e.g. `load axle 1kN`",
                ),
        );
        ok = false;
    }
    let _ = node_spans;
    let track = ir::Track {
        name: track_name.to_string(),
        source,
        grid,
        bands,
        spread,
        components: components.into_iter().map(|(c, _, _)| c).collect(),
        nodes,
        loads,
    };
    let sweep = lower_sweeps(&track, &sweep_stmts, &comp_values, &failed, cx);
    if !ok || sweep.as_ref().is_some_and(Option::is_none) {
        return None;
    }
    Some((track, sweep.flatten()))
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
