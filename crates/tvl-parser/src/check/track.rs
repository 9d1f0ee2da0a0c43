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
use crate::ir::{self, Bands, Grid};
use crate::registry::{KindSchema, NeedsSpread, ParamType, Registry};
use crate::suggest::closest;
use crate::syntax::{self, Ident, Item, Opt, Stmt, StmtKind, TrackBlock};
use crate::units::Dimension;
use tvl_solver::kinds::rail::Rail;
use tvl_solver::kinds::rock::{Coupling, Rock};
use tvl_solver::kinds::KindExt;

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

/// The index of the component `target` names in a lowered track, or `None`
/// with the [`unknown_component`] error pushed.
pub(super) fn component_index(
    track: &ir::Track,
    target: &Ident,
    fallback: impl FnOnce() -> String,
    cx: &mut Cx,
) -> Option<usize> {
    let found = track.components.iter().position(|c| c.name == target.text);
    if found.is_none() {
        cx.push(unknown_component(&track.name, target, track.components.iter().map(|c| c.name.as_str()), fallback));
    }
    found
}

/// Lower one track block: its statements, then its structure, size, nodes
/// and loads, then its sweeps. `None` when it has errors (reported).
pub(super) fn lower_track(
    block: &TrackBlock,
    registry: &Registry,
    default_grid: Grid,
    grid_span: Option<Span>,
    default_bands: (Bands, Option<Span>),
    cx: &mut Cx,
) -> Option<(ir::Track, Option<ir::Sweep>)> {
    let source = cx.source(block.header);
    let mut b = Block::new(block);
    for item in &block.body {
        b.item(item, registry, cx);
    }
    let chain_ok = b.structure(cx)?;

    // Grid and bands for this track.
    let (grid, gspan) = match b.grid.take() {
        Some((g, s)) => (g, Some(s)),
        None => (default_grid, grid_span),
    };
    let (bands, bspan) = match b.bands.take() {
        Some((bs, s)) => (bs, Some(s)),
        None => default_bands,
    };
    if b.ok {
        let span = bspan.or(gspan).unwrap_or(b.header);
        b.ok &= check_bands_cover(&grid, &bands, span, gspan, cx);
    }

    cx.elements = cx.elements.saturating_add(b.elements);
    if b.elements_refused {
        // Its nodes are not built.
        return None;
    }
    if b.ok {
        b.ok &= b.work_fits(&grid, gspan, cx);
    }
    b.ok &= b.frequencies_inside(&grid, gspan, cx);

    b.ok &= profile::resolve(&mut b.components, b.spread.as_ref(), cx);
    let nodes = b.nodes(cx);
    let loads = b.loads(&nodes, chain_ok, registry, cx);
    b.excited(&loads, cx);
    let Block { name, ok, spread, components, comp_values, failed, sweep_stmts, .. } = b;
    let track = ir::Track {
        name: name.to_string(),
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

/// A track block as its statements are lowered.
struct Block<'a> {
    block: &'a TrackBlock,
    /// The track's name (`?` when it has none).
    name: &'a str,
    /// Its name, else its header: where track-wide problems are reported.
    header: Span,
    /// No error so far.
    ok: bool,
    grid: Option<(Grid, Span)>,
    bands: Option<(Bands, Span)>,
    spread: Option<ir::Spread>,
    spread_span: Option<Span>,
    /// (component, name span, statement span)
    components: Vec<(ir::Component, Span, Span)>,
    load_stmts: Vec<&'a Stmt>,
    sweep_stmts: Vec<&'a Stmt>,
    comp_names: HashMap<String, Span>,
    /// The validated values and schema of each lowered component, for sweeps.
    comp_values: Vec<(Values, &'a KindSchema, Span)>,
    /// The missing-`spread` error is given once, at the first component needing it.
    spread_reported: bool,
    /// Components that were written but could not be lowered (unknown kind, bad
    /// parameters): loads on them, and checks of where the nodes fall, would
    /// only repeat their errors.
    failed: Vec<&'a str>,
    /// Elements of this track, the component with the most, and whether the
    /// file's element limit was passed in it.
    elements: usize,
    heaviest: (Span, usize),
    elements_refused: bool,
}

impl<'a> Block<'a> {
    fn new(block: &'a TrackBlock) -> Self {
        let header = block.name.as_ref().map_or(block.header, |n| n.span);
        Block {
            block,
            name: block.name.as_ref().map_or("?", |n| n.text.as_str()),
            header,
            ok: block.name.is_some(),
            grid: None,
            bands: None,
            spread: None,
            spread_span: None,
            components: Vec::new(),
            load_stmts: Vec::new(),
            sweep_stmts: Vec::new(),
            comp_names: HashMap::new(),
            comp_values: Vec::new(),
            spread_reported: false,
            failed: block.broken_names.iter().map(String::as_str).collect(),
            elements: 0,
            heaviest: (header, 0),
            elements_refused: false,
        }
    }

    /// Whether a broken line (a syntax error) stands before `span`: the missing
    /// `spread` may be on it.
    fn broken_before(&self, span: Span) -> bool {
        self.block.broken.iter().any(|b| b.start < span.start)
    }

    /// One item of the block's body.
    fn item(&mut self, item: &'a Item, registry: &'a Registry, cx: &mut Cx) {
        let s = match item {
            Item::Track(inner) => {
                cx.push(
                    Diagnostic::new(Code::Structure, inner.header, "tracks cannot be nested")
                        .with_label("a track inside a track")
                        .with_related(self.block.header, "inside this track")
                        .with_help("close the outer track with `}` before opening the next"),
                );
                self.ok = false;
                return;
            }
            Item::Stmt(s) => s,
        };
        match &s.kind {
            StmtKind::Frequency { range, options } => {
                let g = lower_grid(range, options, registry, cx);
                self.ok &= g.is_some();
                set_once(&mut self.grid, g, s.span, "frequency", cx);
            }
            StmtKind::Bands { kind, range } => {
                let b = lower_bands(kind, range, cx);
                self.ok &= b.is_some();
                set_once(&mut self.bands, b, s.span, "bands", cx);
            }
            StmtKind::Spread { options } => self.spread(s, options, registry, cx),
            StmtKind::Component { kind, name, params } => self.component(s, kind, name, params, registry, cx),
            StmtKind::Load { .. } => self.load_stmts.push(s),
            StmtKind::Sweep { .. } => self.sweep_stmts.push(s),
            // Lowered after the tracks, in `excitations` and `choices`.
            StmtKind::Spectrum { .. }
            | StmtKind::Roughness { .. }
            | StmtKind::Cost { .. }
            | StmtKind::Require { .. }
            | StmtKind::Choose { .. }
            | StmtKind::ChooseAs { .. } => {}
            StmtKind::Compare { .. } => {
                cx.push(
                    Diagnostic::new(Code::Structure, s.span, "`compare` stands inside a track")
                        .with_label("inside a track")
                        .with_help("move `compare A against B` below the track blocks"),
                );
                self.ok = false;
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
                self.ok = false;
            }
        }
    }

    /// `spread angle=… length=… width=…` (or `area=…`): once per track.
    fn spread(&mut self, s: &Stmt, options: &[Opt], registry: &Registry, cx: &mut Cx) {
        if let Some(first) = self.spread_span {
            cx.push(
                Diagnostic::new(Code::Structure, s.span, "a track has one `spread` statement")
                    .with_label("second spread")
                    .with_related(first, "first here")
                    .with_help("the spreading angle is constant through the substructure: keep one `spread`"),
            );
            self.ok = false;
            return;
        }
        self.spread_span = Some(s.span);
        let schema = registry.spread_schema();
        let v = validate(schema, options, "`spread`", s.span, &[], None, cx);
        if !v.complete {
            self.ok = false;
            return;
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
        let source = cx.source(s.span);
        self.spread = Some(ir::Spread { angle, length, width, before_component: self.components.len(), shape, source });
    }

    /// A component statement `KIND NAME key=value …`.
    fn component(
        &mut self,
        s: &Stmt,
        kind: &Ident,
        name: &'a Ident,
        params: &[Opt],
        registry: &'a Registry,
        cx: &mut Cx,
    ) {
        let Some(schema) = self.schema(kind, name, registry, cx) else {
            return;
        };
        self.name_is_free(name, cx);
        let owner = format!("`{} {}`", kind.text, name.text);
        let at = kind.span.join(name.span);
        let (params, pending) = profile::layer_params(&kind.text, params, cx);
        let v = validate(schema, &params, &owner, at, &[], None, cx);
        let needs = match &schema.needs_spread {
            NeedsSpread::Never => false,
            NeedsSpread::Always => true,
            NeedsSpread::When(ps) => ps.iter().any(|p| v.given(schema, p)),
        };
        if needs {
            self.spread_stands_before(s, &owner, at, cx);
        }
        if !v.complete {
            self.failed.push(&name.text);
            self.ok = false;
            return;
        }
        let Some(ck) = build_kind(schema, &v, cx, at) else {
            self.failed.push(&name.text);
            self.ok = false;
            return;
        };
        if !needs && tvl_solver::kinds::limits(&ck).needs_spread {
            self.spread_stands_before(s, &owner, at, cx);
        }
        let src = cx.source(s.span);
        if let Some(p) = pending {
            cx.profile_layers.push((src, p));
        }
        // A discretely supported rail solves a block row per sleeper at
        // every frequency: its sleepers count towards the work like elements.
        let rail_rows = ck.get::<Rail>().map_or(0, |r| match r.support {
            tvl_solver::rail::Support::Discrete { sleepers, .. } => sleepers,
            tvl_solver::rail::Support::Continuous => 0,
        });
        self.count_elements(ck.added_nodes() + rail_rows, at, cx);
        self.comp_values.push((v, schema, at));
        self.components.push((
            ir::Component { name: name.text.clone(), source: src, node: 0, kind: ck },
            name.span,
            s.span,
        ));
    }

    /// The schema of a component's kind; an unknown kind is an error (or, when
    /// plugins were not loaded, a warning that it is not checked).
    fn schema(&mut self, kind: &Ident, name: &'a Ident, registry: &'a Registry, cx: &mut Cx) -> Option<&'a KindSchema> {
        if let Some(schema) = registry.get(&kind.text) {
            return Some(schema);
        }
        self.failed.push(&name.text);
        if cx.skip_plugins.is_some() {
            cx.push(
                Diagnostic::new(
                    Code::WarnPluginNotLoaded,
                    kind.span,
                    format!("kind `{}` is not built in; it may come from a plugin that was not loaded", kind.text),
                )
                .with_label("not checked"),
            );
            cx.unloaded_kinds = true;
            return None;
        }
        let cands: Vec<&str> = registry.kind_names().chain(syntax::KEYWORDS.iter().copied()).collect();
        let help = match closest(&kind.text, cands.iter().copied()) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!("the kinds are {}", list(registry.kind_names().collect())),
        };
        cx.push(
            Diagnostic::new(Code::UnknownKind, kind.span, format!("unknown component kind `{}`", kind.text))
                .with_label("unknown kind")
                .with_help(help),
        );
        self.ok = false;
        None
    }

    /// A component's name is unique in the track and is not the floor's.
    fn name_is_free(&mut self, name: &Ident, cx: &mut Cx) {
        if let Some(first) = self.comp_names.get(&name.text) {
            cx.push(
                Diagnostic::new(
                    Code::DuplicateName,
                    name.span,
                    format!("`{}` is already a component of track `{}`", name.text, self.name),
                )
                .with_label("second definition")
                .with_related(*first, "first defined here")
                .with_help("component names are unique in a track (loads and outputs refer to them)"),
            );
            self.ok = false;
        } else {
            self.comp_names.insert(name.text.clone(), name.span);
        }
        if let Some(column) = FLOOR_COLUMNS.iter().find(|c| **c == name.text) {
            // docs/language.md: the CSV has `<node>_re` per node and `floor_force_re`,
            // `floor_velocity_re` for the floor; this node's would repeat them.
            cx.push(
                Diagnostic::new(
                    Code::DuplicateName,
                    name.span,
                    format!(
                        "a component named `{column}` would repeat the CSV columns `{column}_re`, `{column}_im` of the floor"
                    ),
                )
                .with_label("name of the floor's columns")
                .with_help(format!("rename it, e.g. `{column}_node`")),
            );
            self.ok = false;
        }
    }

    /// A component that needs the load spreading needs a `spread` above it.
    /// A `spread` that stands but did not check has its own error.
    fn spread_stands_before(&mut self, s: &Stmt, owner: &str, at: Span, cx: &mut Cx) {
        if self.spread_span.is_some() || self.broken_before(s.span) || self.spread_reported {
            return;
        }
        self.spread_reported = true;
        let d = Diagnostic::new(
            Code::Structure,
            at,
            format!("{owner} needs the load spreading, but no `spread` stands before it"),
        )
        .with_label("area unknown here");
        // A `spread` further down acts only on what follows it.
        let later = self.block.body.iter().find_map(|i| match i {
            Item::Stmt(Stmt { kind: StmtKind::Spread { .. }, span }) if span.start > s.span.start => Some(*span),
            _ => None,
        });
        cx.push(match later {
            Some(sp) => d.with_related(sp, "the `spread`, below the component").with_help(format!(
                "move the existing `spread` up, above {owner}: a `spread` applies to the components after it"
            )),
            None => d.with_help(
                "add `spread angle=26.6deg length=2.6m width=0.3m` (or `area=…`) above the first area-dependent component",
            ),
        });
        self.ok = false;
    }

    /// Every component whose kind has a frequency range (a measured table)
    /// must cover the whole grid: else an error at its table (the first
    /// table parameter written), with the grid as related.
    fn frequencies_inside(&self, grid: &Grid, gspan: Option<Span>, cx: &mut Cx) -> bool {
        let f = grid.frequencies();
        let (Some(&lo), Some(&hi)) = (f.first(), f.last()) else { return true };
        let mut ok = true;
        for ((c, _, _), (v, schema, at)) in self.components.iter().zip(&self.comp_values) {
            let limits = tvl_solver::kinds::limits(&c.kind);
            let Some((a, z)) = limits.frequencies.filter(|_| !limits.covers(lo, hi)) else { continue };
            let span =
                schema.params.iter().position(|p| p.ty == ParamType::Table).and_then(|i| v.given[i]).unwrap_or(*at);
            let n = |x: f64| super::short(x);
            let mut extend = Vec::new();
            if lo < a * (1.0 - tvl_solver::kinds::RANGE_SLACK) {
                extend.push(format!("down to {} Hz", n(lo)));
            }
            if hi > z * (1.0 + tvl_solver::kinds::RANGE_SLACK) {
                extend.push(format!("up to {} Hz", n(hi)));
            }
            let mut d = Diagnostic::new(
                Code::Frequency,
                span,
                format!(
                    "`{} {}` is defined from {} to {} Hz, but the frequency grid runs from {} to {} Hz",
                    schema.name,
                    c.name,
                    n(a),
                    n(z),
                    n(lo),
                    n(hi)
                ),
            )
            .with_label(format!("defined {}–{} Hz", n(a), n(z)))
            .with_help(format!(
                "extend the table {}, or narrow `frequency` to {}–{} Hz",
                extend.join(" and "),
                n(a),
                n(z)
            ));
            if let Some(g) = gspan {
                d = d.with_related(g, "the grid");
            }
            cx.push(d);
            ok = false;
        }
        ok
    }

    /// The elements a component adds, against the file's element limit: the
    /// elements of every track so far are refused before its nodes are built.
    fn count_elements(&mut self, add: usize, at: Span, cx: &mut Cx) {
        self.elements = self.elements.saturating_add(add);
        if add > self.heaviest.1 {
            self.heaviest = (at, add);
        }
        if !self.elements_refused && cx.elements.saturating_add(self.elements) > cx.limits.elements {
            self.elements_refused = true;
            self.ok = false;
        }
        if self.elements_refused && !cx.refused {
            cx.refused = true;
            let have = cx.elements.saturating_add(self.elements);
            cx.push(
                Diagnostic::new(
                    Code::TooLarge,
                    at,
                    format!(
                        "the file reaches {have} elements (nodes − 1) here, more than the limit of {}: about {} to check",
                        cx.limits.elements,
                        budget::bytes(have as f64 * budget::BYTES_PER_NODE)
                    ),
                )
                .with_label("the limit is passed here")
                .with_help(
                    "use fewer `sublayers` or components (a few hundred slices resolve a layer), or split the file",
                ),
            );
        }
    }

    /// Structure: non-empty, exactly one rock, last. `None` when the track
    /// cannot be built at all; else whether the chain of components is whole
    /// and in order, so that the nodes loads fall on are the ones the file
    /// describes.
    fn structure(&mut self, cx: &mut Cx) -> Option<bool> {
        let is_rock = |c: &ir::Component| c.kind.is::<Rock>();
        let n_rock = self.components.iter().filter(|(c, _, _)| is_rock(c)).count();
        let block = self.block;
        if block.body.iter().all(|i| !matches!(i, Item::Stmt(Stmt { kind: StmtKind::Component { .. }, .. }))) {
            if !block.broken.is_empty() {
                return None;
            }
            cx.push(
                Diagnostic::new(Code::Structure, self.header, format!("track `{}` is empty", self.name))
                    .with_label("no components")
                    .with_help("a track is a chain of components from the vehicle down to a `rock`"),
            );
            return None;
        }
        if !self.ok && self.components.is_empty() {
            return None;
        }
        if n_rock == 0 {
            if self.ok && block.broken.is_empty() {
                cx.push(
                    Diagnostic::new(Code::Structure, self.header, format!("track `{}` has no `rock`", self.name))
                        .with_label("never reaches the rock")
                        .with_help("end the track with the tunnel floor, e.g. `rock floor rho=2700kg/m3 cp=5000m/s`"),
                );
            }
            return None;
        }
        let mut chain_ok = self.failed.is_empty();
        let mut seen_rock: Option<Span> = None;
        for (c, name_span, stmt_span) in &self.components {
            if let Some(rock_span) = seen_rock {
                let (msg, help) = if is_rock(c) {
                    (
                        format!("track `{}` has a second `rock`", self.name),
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
                self.ok = false;
                chain_ok = false;
                break;
            }
            if is_rock(c) {
                seen_rock = Some(*name_span);
            }
        }
        if !self.rail_in_place(cx) {
            chain_ok = false;
        }
        Some(chain_ok)
    }

    /// A `rail` stands once, above the `spread` and every component with a
    /// thickness (the substructure), with a support below it: the components
    /// above it are the vehicle, those below the support of one sleeper.
    fn rail_in_place(&mut self, cx: &mut Cx) -> bool {
        let mut rails = self.components.iter().enumerate().filter(|(_, (c, _, _))| c.kind.is::<Rail>());
        let Some((ri, (rail, rail_name, _))) = rails.next() else { return true };
        let owner = format!("`rail {}`", rail.name);
        let mut ds = Vec::new();
        if let Some((_, (second, _, stmt))) = rails.next() {
            ds.push(
                Diagnostic::new(Code::Structure, *stmt, format!("track `{}` has a second `rail`", self.name))
                    .with_label("second rail")
                    .with_related(*rail_name, "the first rail")
                    .with_help(format!(
                        "a track has one rail, on the support of one sleeper: remove `{}` (model the other rail of the pair in the sleeper's load share)",
                        second.name
                    )),
            );
        }
        if let (Some(sp), Some(sspan)) = (self.spread, self.spread_span) {
            if sp.before_component <= ri {
                ds.push(
                    Diagnostic::new(Code::Structure, *rail_name, format!("{owner} stands below the `spread`"))
                        .with_label("in the substructure")
                        .with_related(sspan, "the spread, above the rail")
                        .with_help("the rail is at the top of the substructure: move the `spread` below the sleeper, under the rail and its pad"),
                );
            }
        }
        if let Some((c, _, _)) = self.components[..ri].iter().find(|(c, _, _)| c.kind.thickness() > 0.0) {
            ds.push(
                Diagnostic::new(Code::Structure, *rail_name, format!("`{}` has a thickness and stands above {owner}", c.name))
                    .with_label("the rail is below part of the substructure")
                    .with_help(format!(
                        "the rail is at the top of the substructure: above it only the vehicle (wagon, wheel, contact); move `{}` below the rail",
                        c.name
                    )),
            );
        }
        if self.components.get(ri + 1).is_some_and(|(c, _, _)| c.kind.is::<Rock>()) {
            ds.push(
                Diagnostic::new(Code::Structure, *rail_name, format!("nothing supports {owner}: the `rock` follows it"))
                    .with_label("no pad, no sleeper")
                    .with_help("below the rail come the support of one sleeper: the pad, the sleeper and the substructure, e.g. `spring pad k=500MN/m damp=10%` and `mass sleeper mass=300kg`"),
            );
        }
        let ok = ds.is_empty();
        for d in ds {
            cx.push(d);
        }
        self.ok &= ok;
        ok
    }

    /// The work of solving this track, against the file's work limit (with
    /// the tracks above). Reported at what drives it: the grid when it has
    /// more points than the track has elements, else the heaviest component.
    fn work_fits(&self, grid: &Grid, gspan: Option<Span>, cx: &mut Cx) -> bool {
        let work = budget::Work { elements: self.elements, frequencies: grid.len(), points: 1, designs: 1 };
        let ef = work.element_frequencies();
        let fits = cx.work + ef <= cx.limits.work;
        if !fits {
            let (at, label, help) = match gspan {
                Some(g) if grid.len() >= self.elements => (
                    g,
                    "this grid",
                    "use fewer frequency points (a band result needs a few points per band), or fewer tracks",
                ),
                _ => (
                    self.heaviest.0,
                    "the most elements",
                    "use fewer `sublayers` or components, or fewer frequency points",
                ),
            };
            let mut d = budget::too_much_work(self.name, &work, &cx.limits, at, label, help);
            if cx.work > 0.0 {
                d.message += &format!(" (with the tracks above: {})", budget::count(cx.work + ef));
            }
            if !cx.refused {
                cx.refused = true;
                cx.push(d);
            }
        }
        cx.work += ef;
        fits
    }

    /// Number the nodes, top (0) to the rock floor: each component stands on
    /// the node above it and adds its own; the slices of a layer are named
    /// `NAME_1` … (a clash with a component's name is an error).
    fn nodes(&mut self, cx: &mut Cx) -> Vec<String> {
        let mut nodes: Vec<Option<String>> = vec![None];
        let mut cur = 0usize;
        let count = self.components.len();
        for (idx, (c, name_span, _)) in self.components.iter_mut().enumerate() {
            c.node = cur;
            let is_rock = idx + 1 == count && c.kind.is::<Rock>();
            if is_rock || nodes[cur].is_none() {
                nodes[cur] = Some(c.name.clone());
            }
            let add = c.kind.added_nodes();
            for k in 1..=add {
                let name = if k < add { Some(format!("{}_{k}", c.name)) } else { None };
                if let Some(n) = &name {
                    if let Some(first) = self.comp_names.get(n) {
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
                        self.ok = false;
                    }
                }
                nodes.push(name);
            }
            cur += add;
        }
        nodes.into_iter().enumerate().map(|(i, n)| n.unwrap_or_else(|| format!("node{i}"))).collect()
    }

    /// The `load TARGET AMPLITUDE [phase=…]` statements: each on a component
    /// or a node of this track, not on a rigid rock's node.
    fn loads(&mut self, nodes: &[String], chain_ok: bool, registry: &Registry, cx: &mut Cx) -> Vec<ir::Load> {
        let load_schema = registry.load_schema();
        let mut loads = Vec::new();
        let components = &self.components;
        let coupling = components.last().and_then(|(c, _, _)| c.kind.get::<Rock>().map(|r| r.coupling));
        let rail = components.iter().position(|(c, _, _)| c.kind.is::<Rail>()).map(|ri| (ri, components[ri].0.node));
        for s in &self.load_stmts {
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
            if node.is_none() && self.failed.contains(&target.text.as_str()) {
                // The component has its own error.
                self.ok = false;
                continue;
            }
            let Some((ci, node)) = node else {
                let track_name = self.name;
                let comp_names = &self.comp_names;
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
                self.ok = false;
                continue;
            };
            if let Some(rail) = rail.filter(|(ri, rn)| chain_ok && node > *rn && ci > *ri) {
                let rail_name = &components[rail.0].0.name;
                cx.push(
                    Diagnostic::new(
                        Code::Structure,
                        target.span,
                        format!("`{}` is below the rail `{rail_name}`", target.text),
                    )
                    .with_label("load in the support")
                    .with_help(format!(
                        "below the rail is the support of one sleeper, driven by the rail: load the rail (`load {rail_name} 1kN`, the wheel force at the rail) or a vehicle component above it"
                    )),
                );
                self.ok = false;
                continue;
            }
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
                self.ok = false;
                continue;
            }
            let (Some(amp), true) = (amp, v.complete) else {
                self.ok = false;
                continue;
            };
            let phase = v.get(load_schema, "phase").unwrap_or(0.0);
            let src = cx.source(s.span);
            loads.push(ir::Load { component: ci, node, amplitude: amp, phase, source: src });
        }
        loads
    }

    /// A track that checked must be excited: a `spread` (the floor's
    /// footprint) and a load that is not zero.
    fn excited(&mut self, loads: &[ir::Load], cx: &mut Cx) {
        let (name, header, unbroken) = (self.name, self.header, self.block.broken.is_empty());
        if self.ok && self.spread.is_none() && self.spread_span.is_none() && unbroken {
            cx.push(
                Diagnostic::new(Code::Structure, header, format!("track `{name}` has no `spread`"))
                    .with_label("footprint unknown")
                    .with_help(
                        "the floor velocity v = F/(ρ C A) needs the footprint area: add e.g. \
                         `spread angle=26.6deg length=2.6m width=0.3m` below the sleeper (`angle=0deg area=…` for a plain column)",
                    ),
            );
            self.ok = false;
        }
        if self.ok && loads.is_empty() && unbroken {
            cx.push(
                Diagnostic::new(Code::Structure, header, format!("track `{name}` has no load"))
                    .with_label("nothing excites this track")
                    .with_help("add a harmonic force where it acts, e.g. `load axle 1kN`"),
            );
            self.ok = false;
        }
        if self.ok && !loads.is_empty() && loads.iter().all(|l| l.amplitude == 0.0) {
            let span = cx.sources[loads[0].source.0 as usize];
            cx.push(
                Diagnostic::new(Code::Structure, span, format!("every load of track `{name}` is zero"))
                    .with_label("zero force")
                    .with_help(
                        "every response would be zero and every insertion loss undefined: give the load an amplitude, \
                         e.g. `load axle 1kN`",
                    ),
            );
            self.ok = false;
        }
    }
}

/// Whether a layer thickness `h` (m, written at `at`) can be solved; if not,
/// says so.
pub(super) fn layer_thick_enough(h: f64, at: Span, cx: &mut Cx) -> bool {
    match tvl_solver::kinds::layer::too_thin(h) {
        None => true,
        Some(r) => {
            cx.push(super::kind::rejection_diagnostic(Code::Range, r, at));
            false
        }
    }
}
