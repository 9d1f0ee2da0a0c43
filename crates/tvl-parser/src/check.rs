//! Syntax tree → checked IR: units and dimensions, schema-driven parameter
//! validation, names, structure, grids and bands. Every problem becomes a
//! diagnostic; checking goes on after each so all are reported at once.

use std::collections::HashMap;
use std::f64::consts::PI;

/// Names a node may not take: its CSV columns would be the floor's.
const FLOOR_COLUMNS: [&str; 2] = ["floor_force", "floor_velocity"];

use crate::budget::{self, Limits};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, Bands, ComponentKind, Coupling, Grid, MatMass, SourceId, Stiffness};
use crate::registry::{KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Registry};
use crate::suggest::closest;
use crate::syntax::{self, Ident, Item, Opt, Quantity, RangeAst, Stmt, StmtKind, SyntaxTree, TrackBlock, Value};
use crate::units::{self, Dimension};

mod levels;
mod plausibility;
mod profile;

/// The largest frequency grid accepted, in points (the paper sets none;
/// docs/language.md states it). Larger requests are a `tvl::frequency` error,
/// not an out-of-memory kill.
pub const MAX_GRID_POINTS: usize = 2_000_000;

/// What to do with `plugin "path"` statements.
pub enum Plugins<'a> {
    /// This build or caller cannot load plugins: the statement is an error.
    Unsupported,
    /// Do not load any library (`--no-plugins`, an editor without consent):
    /// plugin statements and components of unknown kinds get warnings.
    Skip { reason: &'a str },
    /// Load them through this host.
    Load(&'a mut dyn PluginHost),
}

/// Loads the library of a `plugin "path"` statement and adds its kinds.
pub trait PluginHost {
    /// `path` is as written in the file; the host resolves it. On success, the
    /// names of the kinds added.
    fn load(&mut self, path: &str, registry: &mut Registry) -> Result<Vec<String>, String>;
}

/// The result of checking a file.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The model, when there is no error.
    pub model: Option<ir::Model>,
    /// Errors and warnings, ordered by position.
    pub diagnostics: Vec<Diagnostic>,
    /// `SourceId` → span of the statement it names.
    pub sources: Vec<Span>,
    pub tree: SyntaxTree,
    /// The registry after plugins were added (for editors: completion, hover).
    pub registry: Registry,
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
    pub fn span_of(&self, id: SourceId) -> Span {
        self.sources.get(id.0 as usize).copied().unwrap_or_default()
    }
}

/// Check a whole file against a registry.
pub fn check(source: &str, registry: &Registry, plugins: Plugins<'_>) -> Checked {
    check_in(source, registry, plugins, None)
}

/// Check a whole file that lives in folder `dir`: `file="…"` values are read
/// relative to it. Without a folder, a `file=` value is an error.
pub fn check_in(source: &str, registry: &Registry, plugins: Plugins<'_>, dir: Option<&std::path::Path>) -> Checked {
    check_with(source, registry, plugins, dir, &[])
}

/// [`check_in`], where `file="…"` values may also be read from the folders
/// `allowed` (and below). Without them, a data file must lie in the folder of
/// the .tvl file or below it: an absolute path, a path through `..` or a
/// symbolic link that leads out of the folder is refused.
pub fn check_with(
    source: &str,
    registry: &Registry,
    plugins: Plugins<'_>,
    dir: Option<&std::path::Path>,
    allowed: &[std::path::PathBuf],
) -> Checked {
    check_limited(source, registry, plugins, dir, allowed, &Limits::CLI)
}

/// [`check_with`] within `limits` (the language server's are tighter): a file
/// that asks for more elements, work or memory gets a `tvl::too_large` error
/// before it is built ([`crate::budget`]).
pub fn check_limited(
    source: &str,
    registry: &Registry,
    plugins: Plugins<'_>,
    dir: Option<&std::path::Path>,
    allowed: &[std::path::PathBuf],
    limits: &Limits,
) -> Checked {
    let source = syntax::without_bom(source);
    let source = source.as_ref();
    let (tree, mut diags) = syntax::parse(source);
    let mut registry = registry.clone();
    let mut cx = Cx {
        diags: Vec::new(),
        sources: Vec::new(),
        skip_plugins: None,
        unloaded_kinds: false,
        dir: dir.map(std::path::Path::to_path_buf),
        allowed: allowed.to_vec(),
        profiles: HashMap::new(),
        profile_layers: Vec::new(),
        implausible: 0,
        limits: *limits,
        elements: 0,
        work: 0.0,
        memory: 0.0,
        refused: false,
    };
    load_plugins(&tree, &mut registry, plugins, &mut cx);
    let model = lower(&tree, &registry, &mut cx);
    if let Some(m) = &model {
        plausibility::derived(m, &tree, &mut cx);
    }
    diags.append(&mut cx.diags);
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    // A top-level statement is checked once per track that uses it (e.g. the
    // bands against each track's grid): say each thing once.
    let mut seen = std::collections::HashSet::new();
    diags.retain(|d| seen.insert((d.code, d.span, d.message.clone())));
    let has_err = diags.iter().any(Diagnostic::is_error);
    let model = if has_err || cx.unloaded_kinds { None } else { model };
    Checked { model, diagnostics: diags, sources: cx.sources, tree, registry }
}

struct Cx {
    diags: Vec<Diagnostic>,
    sources: Vec<Span>,
    /// Why plugins were not loaded, when they were skipped.
    skip_plugins: Option<String>,
    /// A component of an unloaded plugin kind was seen: no model can be built.
    unloaded_kinds: bool,
    /// The folder of the file, for `file="…"` values.
    dir: Option<std::path::PathBuf>,
    /// More folders `file="…"` values may be read from (`--allow-path`).
    allowed: Vec<std::path::PathBuf>,
    /// The `profile` statements, by name, with where each name stands.
    profiles: HashMap<String, (Option<profile::Profile>, Span)>,
    /// The layers with `E=PROFILE`, by their statement's source.
    profile_layers: Vec<(SourceId, profile::Pending)>,
    /// How many values were outside their typical range (see `plausibility`).
    implausible: usize,
    /// What this check may build, and what the file asks for so far.
    limits: Limits,
    /// Elements of the tracks lowered so far.
    elements: usize,
    /// Element-frequencies of solving the tracks (and sweeps) lowered so far.
    work: f64,
    /// Bytes of the sweep points lowered so far, and of their results.
    memory: f64,
    /// A limit was passed and said so: later tracks that pass it too are
    /// not built, without another diagnostic.
    refused: bool,
}

impl Cx {
    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }
    fn source(&mut self, span: Span) -> SourceId {
        self.sources.push(span);
        SourceId((self.sources.len() - 1) as u32)
    }
}

fn load_plugins(tree: &SyntaxTree, registry: &mut Registry, mut plugins: Plugins<'_>, cx: &mut Cx) {
    for item in &tree.items {
        let Item::Stmt(Stmt { kind: StmtKind::Plugin { path }, span }) = item else {
            continue;
        };
        match &mut plugins {
            Plugins::Unsupported => cx.push(
                Diagnostic::new(
                    Code::Plugin,
                    *span,
                    format!("cannot load plugin \"{}\": plugins are not supported here", path.text),
                )
                .with_label("plugin statement")
                .with_help("remove the statement, or run a tvl command that loads plugins"),
            ),
            Plugins::Skip { reason } => {
                cx.skip_plugins = Some(reason.to_string());
                cx.push(
                    Diagnostic::new(
                        Code::WarnPluginNotLoaded,
                        *span,
                        format!("plugin \"{}\" was not loaded: {reason}", path.text),
                    )
                    .with_label("not loaded")
                    .with_help("components of its kinds are not checked"),
                );
            }
            Plugins::Load(host) => {
                if let Err(msg) = host.load(&path.text, registry) {
                    cx.push(
                        Diagnostic::new(
                            Code::Plugin,
                            path.span,
                            format!("cannot load plugin \"{}\": {msg}", path.text),
                        )
                        .with_label("this library"),
                    );
                }
            }
        }
    }
}

fn lower(tree: &SyntaxTree, registry: &Registry, cx: &mut Cx) -> Option<ir::Model> {
    let mut grid: Option<(Grid, Span)> = None;
    let mut bands: Option<(Bands, Span)> = None;
    let mut track_blocks: Vec<&TrackBlock> = Vec::new();
    let mut compares: Vec<&Stmt> = Vec::new();
    // `transfer` and `limit` statements, lowered in `levels`.
    let mut level_stmts: Vec<&Stmt> = Vec::new();
    let mut first_stmt = true;
    for item in &tree.items {
        match item {
            Item::Track(t) => track_blocks.push(t),
            Item::Stmt(s) => match &s.kind {
                StmtKind::Version { number } => {
                    if !first_stmt {
                        cx.push(
                            Diagnostic::new(
                                Code::Structure,
                                s.span,
                                "the `tvl` version line must be the first statement",
                            )
                            .with_label("not the first statement")
                            .with_help("move `tvl 1` to the top of the file"),
                        );
                    } else if number.text != "1" {
                        cx.push(
                            Diagnostic::new(
                                Code::Structure,
                                number.span,
                                format!("unsupported language version `{}`", number.text),
                            )
                            .with_label("version")
                            .with_help("this tvl reads version 1: write `tvl 1`"),
                        );
                    }
                }
                StmtKind::Frequency { range, options } => {
                    set_once(&mut grid, lower_grid(range, options, registry, cx), s.span, "frequency", cx)
                }
                StmtKind::Bands { kind, range } => {
                    set_once(&mut bands, lower_bands(kind, range, cx), s.span, "bands", cx)
                }
                StmtKind::Plugin { .. } => {}
                StmtKind::Compare { .. } => compares.push(s),
                StmtKind::Transfer { .. } | StmtKind::Limit { .. } => level_stmts.push(s),
                StmtKind::Profile { .. } => profile::lower_profile(s, cx),
                other => cx.push(outside_track(other, s.span)),
            },
        }
        first_stmt = false;
    }

    if track_blocks.is_empty() {
        let span = tree.items.first().map_or(Span::new(0, 0), |i| match i {
            Item::Stmt(s) => s.span,
            Item::Track(t) => t.header,
        });
        cx.push(
            Diagnostic::new(Code::Structure, Span::new(span.start, span.start), "the file defines no track")
                .with_help("a file holds one or more blocks `track NAME { … }` ending in a `rock`"),
        );
    }

    let default_grid = grid.map(|(g, _)| g).unwrap_or_default();
    let default_bands = bands.map_or((Bands::default(), None), |(b, s)| (b, Some(s)));
    let grid_span = grid.map(|(_, s)| s);
    let mut tracks = Vec::new();
    let mut sweeps = Vec::new();
    let mut names: HashMap<String, (usize, Span)> = HashMap::new();
    let mut ok = true;
    for block in &track_blocks {
        if let Some(name) = &block.name {
            if let Some((_, first)) = names.get(&name.text) {
                cx.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        name.span,
                        format!("a track named `{}` is already defined", name.text),
                    )
                    .with_label("second definition")
                    .with_related(*first, "first defined here")
                    .with_help("track names are unique in a file: rename one of them"),
                );
            } else {
                names.insert(name.text.clone(), (tracks.len(), name.span));
            }
        }
        match lower_track(block, registry, default_grid, grid_span, default_bands, cx) {
            Some((t, sweep)) => {
                if let Some(mut sw) = sweep {
                    sw.track = tracks.len();
                    sweeps.push(sw);
                }
                tracks.push(t)
            }
            None => {
                ok = false;
                // Keep indices aligned with names: a placeholder that is never used.
                tracks.push(placeholder_track());
            }
        }
    }

    let mut comparisons = Vec::new();
    let mut pairs: HashMap<(usize, usize), Span> = HashMap::new();
    for s in compares {
        let StmtKind::Compare { tracks: compared, reference } = &s.kind else {
            continue;
        };
        let source = cx.source(s.span);
        let resolve = |id: &Ident, cx: &mut Cx| -> Option<usize> {
            match names.get(&id.text) {
                Some((i, _)) => Some(*i),
                None => {
                    let help = closest(&id.text, names.keys().map(String::as_str))
                        .map(|c| format!("did you mean `{c}`?"))
                        .unwrap_or_else(|| {
                            format!("defined tracks: {}", list(names.keys().map(String::as_str).collect::<Vec<_>>()))
                        });
                    cx.push(
                        Diagnostic::new(Code::UnknownName, id.span, format!("no track named `{}`", id.text))
                            .with_label("unknown track")
                            .with_help(help),
                    );
                    None
                }
            }
        };
        let r = resolve(reference, cx);
        for t in compared {
            let ti = resolve(t, cx);
            if let (Some(ti), Some(r)) = (ti, r) {
                if ti == r {
                    cx.push(
                        Diagnostic::new(Code::Structure, t.span, format!("`{}` is compared with itself", t.text))
                            .with_label("also the reference")
                            .with_help("an insertion loss needs two tracks: `compare WITH_MAT against REFERENCE`"),
                    );
                    continue;
                }
                if let Some(first) = pairs.get(&(ti, r)) {
                    cx.push(
                        Diagnostic::new(
                            Code::DuplicateName,
                            t.span,
                            format!("`{}` is already compared against `{}`", t.text, reference.text),
                        )
                        .with_label("second comparison")
                        .with_related(*first, "first here")
                        .with_help("each comparison once: remove this one"),
                    );
                    continue;
                }
                pairs.insert((ti, r), t.span);
                if ok && !tracks[ti].grid.same_points(&tracks[r].grid) {
                    cx.push(
                        Diagnostic::new(
                            Code::Frequency,
                            t.span,
                            format!("`{}` and `{}` have different frequency grids", t.text, reference.text),
                        )
                        .with_label("compared here")
                        .with_help(
                            "tracks compared must share one frequency grid: give them the same `frequency` statement",
                        ),
                    );
                }
                if ok {
                    different_excitation(&tracks[ti], &tracks[r], t, reference, cx);
                }
                comparisons.push(ir::Comparison { track: ti, reference: r, source });
            }
        }
    }
    // A swept track's results grow with the comparisons it is in.
    if ok {
        for sw in &sweeps {
            let compared = comparisons.iter().filter(|c| c.track == sw.track).count();
            if compared == 0 {
                continue;
            }
            let bands = tracks[sw.track].bands.len();
            let more =
                sw.len() as f64 * (budget::sweep_result_bytes(bands, compared) - budget::sweep_result_bytes(bands, 0));
            if cx.memory + more > cx.limits.memory {
                let span = cx.sources[sw.source.0 as usize];
                cx.push(budget::too_much_memory(
                    &format!(
                        "the sweep of track `{}` ({} points, compared against {compared} tracks)",
                        tracks[sw.track].name,
                        sw.len()
                    ),
                    cx.memory + more,
                    &cx.limits,
                    span,
                    "this sweep",
                    "use fewer `steps` or comparisons, or split the study into several files",
                ));
                ok = false;
                break;
            }
            cx.memory += more;
        }
    }
    let (transfers, limit) = levels::lower_levels(&level_stmts, &tree.broken_transfers, ok.then_some(&tracks[..]), cx);
    let excitations = levels::lower_excitations(&track_blocks, registry, ok.then_some(&tracks[..]), cx);
    let costs = levels::lower_costs(&track_blocks, ok.then_some(&tracks[..]), cx);
    let choices = levels::lower_choices(&track_blocks, registry, ok.then_some(&tracks[..]), cx);
    ok.then_some(ir::Model { tracks, comparisons, sweeps, transfers, limit, excitations, costs, choices })
}

/// The loads of a track summed per node, by node name (nodes whose loads
/// cancel left out), in the order the nodes are first loaded.
fn loads_by_node(track: &ir::Track) -> Vec<(&str, (f64, f64))> {
    let mut out: Vec<(&str, (f64, f64))> = Vec::new();
    for l in &track.loads {
        let name = track.nodes[l.node].as_str();
        let (re, im) = l.complex();
        match out.iter_mut().find(|(n, _)| *n == name) {
            Some((_, q)) => *q = (q.0 + re, q.1 + im),
            None => out.push((name, (re, im))),
        }
    }
    let total: f64 = track.loads.iter().map(|l| l.amplitude.abs()).sum();
    out.retain(|(_, q)| q.0.hypot(q.1) > 1e-12 * total);
    out
}

/// `compare T against R` divides each track's responses by its applied load,
/// so loads that differ only by a factor compare transfer functions of one
/// excitation. Loads at different nodes, or whose amplitudes and phases are not
/// in the same proportion at every node, make the IL compare different
/// excitations: a `tvl::warning::different_excitation`.
fn different_excitation(t: &ir::Track, r: &ir::Track, t_id: &Ident, r_id: &Ident, cx: &mut Cx) {
    let (qt, qr) = (loads_by_node(t), loads_by_node(r));
    let names = |q: &[(&str, (f64, f64))]| -> String {
        let mut v: Vec<&str> = q.iter().map(|(n, _)| *n).collect();
        v.sort_unstable();
        v.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
    };
    let (nt, nr) = (names(&qt), names(&qr));
    let what = if nt != nr {
        format!("`{}` is loaded at {nt}, `{}` at {nr}", t_id.text, r_id.text)
    } else {
        // Q_T = c·Q_R at every node, c from the first node.
        let at = |q: &[(&str, (f64, f64))], n: &str| q.iter().find(|(m, _)| *m == n).map_or((0.0, 0.0), |x| x.1);
        let (a, b) = (qt[0].1, at(&qr, qt[0].0));
        let d = b.0 * b.0 + b.1 * b.1;
        let c = ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d);
        let scale = qt.iter().map(|(_, q)| q.0.hypot(q.1)).fold(0.0, f64::max);
        let same = qt.iter().all(|(n, q)| {
            let p = at(&qr, n);
            let (re, im) = (c.0 * p.0 - c.1 * p.1, c.0 * p.1 + c.1 * p.0);
            (q.0 - re).hypot(q.1 - im) <= 1e-9 * scale
        });
        if same {
            return;
        }
        format!(
            "`{}` and `{}` are loaded at the same nodes ({nt}) but not in the same proportions",
            t_id.text, r_id.text
        )
    };
    let mut d = Diagnostic::new(
        Code::WarnDifferentExcitation,
        t_id.span,
        format!("{what}: the insertion loss compares different excitations"),
    )
    .with_label("compared here")
    .with_help(
        "an insertion loss is the ratio of two tracks' transfer functions from one excitation; each track's \
         responses are divided by its applied load, so only the loads' nodes and proportions matter: load both \
         tracks at the same nodes with the same relative amplitudes and phases",
    );
    for (track, label) in [(t, "this track's loads"), (r, "the reference's loads")] {
        if let Some(l) = track.loads.first() {
            if let Some(&span) = cx.sources.get(l.source.0 as usize) {
                d = d.with_related(span, label);
            }
        }
    }
    cx.push(d);
}

fn placeholder_track() -> ir::Track {
    ir::Track {
        name: String::new(),
        source: SourceId(u32::MAX),
        grid: Grid::default(),
        bands: Bands::default(),
        spread: None,
        components: Vec::new(),
        nodes: Vec::new(),
        loads: Vec::new(),
    }
}

fn set_once<T>(slot: &mut Option<(T, Span)>, value: Option<T>, span: Span, what: &str, cx: &mut Cx) {
    if let Some((_, first)) = slot {
        cx.push(
            Diagnostic::new(Code::Structure, span, format!("a second `{what}` statement in the same scope"))
                .with_label("second")
                .with_related(*first, "first here")
                .with_help(format!(
                    "give one `{what}` at the top (for every track) or one inside a track (for that track)"
                )),
        );
    } else if let Some(v) = value {
        *slot = Some((v, span));
    }
}

fn outside_track(kind: &StmtKind, span: Span) -> Diagnostic {
    let what = match kind {
        StmtKind::Component { kind, .. } => format!("component `{}`", kind.text),
        StmtKind::Spread { .. } => "`spread`".into(),
        StmtKind::Load { .. } => "`load`".into(),
        StmtKind::Sweep { .. } => "`sweep`".into(),
        StmtKind::Spectrum { .. } => "`spectrum`".into(),
        StmtKind::Roughness { .. } => "`roughness`".into(),
        StmtKind::Cost { .. } => "`cost`".into(),
        StmtKind::Choose { .. } | StmtKind::ChooseAs { .. } => "`choose`".into(),
        _ => "this statement".into(),
    };
    Diagnostic::new(Code::Structure, span, format!("{what} stands outside a track"))
        .with_label("outside any track")
        .with_help(
            "put components, `spread`, `load`, `sweep`, `spectrum`, `roughness`, `cost` and `choose` inside a block \
             `track NAME { … }`",
        )
}

fn list(mut items: Vec<&str>) -> String {
    items.sort_unstable();
    items.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
}

// ---------------------------------------------------------------------------
// Quantities and parameters

/// Format an SI value for messages, in the display unit of its dimension.
pub fn format_value(v: f64, dim: Option<Dimension>) -> String {
    match dim {
        Some(d) if d == Dimension::ANGLE => format!("{}°", short(v.to_degrees())),
        Some(d) if d == Dimension::RATIO => format!("{} %", short(v * 100.0)),
        Some(d) => {
            let u = d.si_unit();
            if u.is_empty() {
                short(v)
            } else {
                format!("{} {u}", short(v))
            }
        }
        None => short(v),
    }
}

fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e7).contains(&a) {
        let s = format!("{:.6}", v);
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{:.6e}", v);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        format!("{m}e{e}")
    }
}

/// Evaluate a quantity to SI for the expected type. Reports and returns `None`
/// on a bad number, unit or dimension.
fn eval_quantity(
    q: &Quantity,
    pname: &str,
    param: Option<&ParamSchema>,
    expected: &ParamType,
    cx: &mut Cx,
) -> Option<f64> {
    let n: f64 = match q.number.parse() {
        Ok(n) => n,
        Err(_) => {
            cx.push(Diagnostic::new(Code::Syntax, q.number_span, format!("`{}` is not a number", q.number)));
            return None;
        }
    };
    if !n.is_finite() {
        cx.push(
            Diagnostic::new(Code::Range, q.number_span, format!("the number `{}` is too large to represent", q.number))
                .with_label("overflows")
                .with_help("numbers must be finite 64-bit values (below about 1.8e308)"),
        );
        return None;
    }
    let (factor, dim) = match &q.unit {
        None => (1.0, None),
        Some(u) => match units::parse_unit(&u.text) {
            Ok(unit) => (unit.factor, Some(unit.dim)),
            // `mass=2*1250kg`: arithmetic is not part of the language.
            Err(_) if u.text.starts_with(['*', '/', '+']) && u.text[1..].starts_with(|c: char| c.is_ascii_digit()) => {
                cx.push(expression(q, n, u, expected));
                return None;
            }
            Err(e) => {
                let start = u.span.start + e.offset.min(u.text.len());
                let end = (start + e.len.max(1)).min(u.span.end);
                let unknown = e.message.starts_with("unknown unit");
                let help = match expected {
                    ParamType::Quantity(want) if unknown => {
                        unit_for_dimension(&u.text, *want, pname, e.help.as_deref()).or(e.help)
                    }
                    _ => e.help,
                };
                cx.push(
                    Diagnostic::new(Code::Unit, Span::new(start, end), e.message)
                        .with_label(if unknown { "unknown unit" } else { "bad unit" })
                        .with_help_opt(help),
                );
                return None;
            }
        },
    };
    if let Some(found) = dim {
        let unit_text = q.unit.as_ref().map(|u| u.text.as_str()).unwrap_or("");
        match expected {
            ParamType::Quantity(want) if *want == found => {}
            ParamType::Quantity(want) => {
                let eg = typical_unit(*want).map(|u| format!(" (e.g. {u})")).unwrap_or_default();
                let units = want.example_units();
                let what = match param {
                    Some(p) => format!("`{pname}` is the {}", p.doc),
                    None => subject(pname, *want),
                };
                let help = Some(if units.is_empty() {
                    format!("{what}: write it as a plain number")
                } else {
                    format!("{what}: write it in {}", or_list(units))
                });
                cx.push(
                    Diagnostic::new(
                        Code::Dimension,
                        q.span,
                        format!("expected {}{eg}, found {} ({unit_text})", want.describe(), found.describe()),
                    )
                    .with_label(format!("{} here", found.describe()))
                    .with_help_opt(help),
                );
                return None;
            }
            ParamType::Integer => {
                cx.push(
                    Diagnostic::new(
                        Code::Dimension,
                        q.span,
                        format!("expected a whole number, found {} ({unit_text})", found.describe()),
                    )
                    .with_label("has a unit")
                    .with_help(format!("`{pname}` is a count: write it without a unit, e.g. `{pname}=4`")),
                );
                return None;
            }
            ParamType::Choice(_) => unreachable!("choices are not quantities"),
        }
    }
    let v = match &q.unit {
        Some(_) => units::Unit { factor, dim: dim.unwrap_or_default() }.to_si(n),
        None => n,
    };
    if !v.is_finite() {
        cx.push(
            Diagnostic::new(Code::Range, q.span, format!("`{}` overflows when converted to SI", q.span_text_hint()))
                .with_label("overflows")
                .with_help("numbers must be finite 64-bit values in SI"),
        );
        return None;
    }
    Some(v)
}

/// `mass=2*1250kg`: a value is one quantity; the help writes the result
/// when the rest reads as a number and a unit of the wanted dimension.
fn expression(q: &Quantity, n: f64, u: &Ident, expected: &ParamType) -> Diagnostic {
    let op = u.text.chars().next().unwrap_or('*');
    let rest = &u.text[1..];
    let split = rest.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(rest.len());
    let (m, unit) = rest.split_at(split);
    let result = m.parse::<f64>().ok().map(|m| match op {
        '*' => n * m,
        '/' => n / m,
        _ => n + m,
    });
    let fits = match (expected, units::parse_unit(unit)) {
        (ParamType::Quantity(want), Ok(parsed)) => parsed.dim == *want,
        (_, _) => unit.is_empty(),
    };
    let help = match result {
        Some(r) if r.is_finite() && fits => {
            format!("work it out and write the one quantity: `{}{unit}`", short(r))
        }
        _ => "work it out and write the one quantity, a number and its unit (`2500kg`)".to_string(),
    };
    Diagnostic::new(
        Code::Syntax,
        q.span,
        format!("`{}{}` is an expression: a value is a single quantity, a number and its unit", q.number, u.text),
    )
    .with_label(format!("`{op}` is not part of a value"))
    .with_help(help)
}

/// What a value without a parameter schema is, for help lines: "a load is a
/// force", "the bounds of a range are frequencies".
fn subject(what: &str, dim: Dimension) -> String {
    match what {
        "load" => format!("a load is {}", dim.describe()),
        "frequency" | "band" => "each bound of the range is a frequency".into(),
        other => format!("`{other}` is {}", dim.describe()),
    }
}

/// A better help for an unknown unit, knowing the dimension wanted: the
/// closest unit of that dimension (`300kgs` for a mass → `kg`, not `kg*s`), or
/// the units of that dimension when none is close. `None` keeps the unit
/// parser's own help, when it already names that unit.
fn unit_for_dimension(text: &str, want: Dimension, pname: &str, help: Option<&str>) -> Option<String> {
    let units = want.example_units();
    if units.is_empty() {
        return None;
    }
    let n = text.chars().count();
    // Case first (`mpa` is `MPa`, not `Pa`), then spelling.
    let best = units.iter().find(|u| u.eq_ignore_ascii_case(text)).map(|u| (*u, 0)).or_else(|| {
        units
            .iter()
            .map(|u| (*u, crate::suggest::edit_distance(&text.to_lowercase(), &u.to_lowercase())))
            .filter(|&(_, d)| d <= 2 && d < n)
            .min_by_key(|&(_, d)| d)
    });
    let what = subject(pname, want);
    match best {
        Some((u, _)) if help.is_some_and(|h| h.contains(&format!("`{u}`"))) => None,
        Some((u, _)) => Some(format!("did you mean `{u}`? {what}")),
        None if help.is_some_and(|h| h.starts_with("did you mean")) => None,
        None => Some(format!("{what}: write it in {}", or_list(units))),
    }
}

trait SpanTextHint {
    fn span_text_hint(&self) -> String;
}

impl SpanTextHint for Quantity {
    fn span_text_hint(&self) -> String {
        format!("{}{}", self.number, self.unit.as_ref().map_or("", |u| u.text.as_str()))
    }
}

fn or_list(items: &[&str]) -> String {
    match items {
        [] => String::new(),
        [a] => a.to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// Validated parameter values of one statement, in schema order (SI; a choice
/// is stored as the index of its word).
#[derive(Debug, Clone)]
pub struct Values {
    pub values: Vec<Option<f64>>,
    pub given: Vec<Option<Span>>,
    pub complete: bool,
}

impl Values {
    fn get(&self, schema: &KindSchema, name: &str) -> Option<f64> {
        schema.param_index(name).and_then(|i| self.values[i])
    }
    fn given(&self, schema: &KindSchema, name: &str) -> bool {
        schema.param_index(name).is_some_and(|i| self.given[i].is_some())
    }
}

/// Check `key=value` options against a schema. `owner` names the statement in
/// messages (e.g. "`layer ballast`"); `at` is where a missing parameter is
/// reported. `flags` are the bare words the statement accepts. `lead` is the
/// quantity standing before the options, if any (a load's amplitude, the top
/// of a frequency range), so that `1 kN` is reported as a unit set apart.
fn validate(
    schema: &KindSchema,
    opts: &[Opt],
    owner: &str,
    at: Span,
    flags: &[&str],
    lead: Option<&Quantity>,
    cx: &mut Cx,
) -> Values {
    let n = schema.params.len();
    let mut values: Vec<Option<f64>> = vec![None; n];
    let mut given: Vec<Option<Span>> = vec![None; n];
    let mut complete = true;
    // Parameters an unknown key was taken for (`thicknes` → `thickness`): their
    // "missing" error would only repeat the did-you-mean.
    let mut suggested: Vec<&str> = Vec::new();
    let mut before: Option<&Quantity> = lead;
    for opt in opts {
        let key = &opt.key.text;
        let prev = std::mem::replace(
            &mut before,
            match &opt.value {
                Some(Value::Quantity(q)) => Some(q),
                _ => None,
            },
        );
        let Some(idx) = schema.param_index(key) else {
            if opt.value.is_none() && flags.contains(&key.as_str()) {
                continue;
            }
            // `thickness=0.3 m`: a unit set apart from its number.
            if let (None, Some(q)) = (&opt.value, prev.filter(|q| q.unit.is_none())) {
                if units::parse_unit(key).is_ok() {
                    cx.push(
                        Diagnostic::new(
                            Code::Syntax,
                            opt.key.span,
                            format!("the unit `{key}` stands apart from its number"),
                        )
                        .with_label("unit after a space")
                        .with_related(q.span, "its number")
                        .with_help(format!(
                            "write `{}{key}`: a quantity has no space between number and unit",
                            q.number
                        )),
                    );
                    complete = false;
                    continue;
                }
            }
            let names: Vec<&str> = schema.params.iter().map(|p| p.name.as_str()).chain(flags.iter().copied()).collect();
            let help = match closest(key, names.iter().copied()) {
                Some(c) => {
                    suggested.extend(schema.params.iter().map(|p| p.name.as_str()).find(|n| *n == c));
                    format!("did you mean `{c}`?")
                }
                None => format!("{owner} takes {}", list(names)),
            };
            cx.push(
                Diagnostic::new(Code::UnknownParam, opt.key.span, format!("{owner} has no parameter `{key}`"))
                    .with_label("unknown parameter")
                    .with_help(help),
            );
            complete = false;
            continue;
        };
        let p = &schema.params[idx];
        if let Some(first) = given[idx] {
            cx.push(
                Diagnostic::new(Code::DuplicateParam, opt.key.span, format!("`{key}` is given twice"))
                    .with_label("again here")
                    .with_related(first, "first given here")
                    .with_help(format!("remove one of the two `{key}=…`")),
            );
            continue;
        }
        given[idx] = Some(opt.span);
        let Some(value) = &opt.value else {
            cx.push(
                Diagnostic::new(Code::Syntax, opt.span, format!("`{key}` needs a value"))
                    .with_label("no value")
                    .with_help(format!("write `{key}=…`, e.g. `{}`", example_for(p))),
            );
            complete = false;
            continue;
        };
        match eval_value(value, p, cx) {
            Some(v) => {
                if check_range(p, v, value, cx) {
                    values[idx] = Some(v);
                } else {
                    complete = false;
                }
            }
            None => complete = false,
        }
    }

    // Alternatives: at most one set, each complete; exactly one when required.
    for alt in &schema.alternatives {
        let touched: Vec<(usize, Vec<usize>)> = alt
            .sets
            .iter()
            .enumerate()
            .filter_map(|(si, set)| {
                let g: Vec<usize> =
                    set.iter().filter_map(|p| schema.param_index(p)).filter(|&i| given[i].is_some()).collect();
                (!g.is_empty()).then_some((si, g))
            })
            .collect();
        if touched.len() > 1 {
            let a = touched[0].1[0];
            let b = touched[1].1[0];
            let (na, nb) = (&schema.params[a].name, &schema.params[b].name);
            cx.push(
                Diagnostic::new(
                    Code::ConflictingParams,
                    given[b].unwrap_or(at),
                    format!("{owner} has both `{na}` and `{nb}`; give only one"),
                )
                .with_label(format!("conflicts with `{na}`"))
                .with_related(given[a].unwrap_or(at), format!("`{na}` given here"))
                .with_help(format!(
                    "they say the same thing two ways; keep one. `{na}` is the {}; `{nb}` is the {}",
                    schema.params[a].doc, schema.params[b].doc
                )),
            );
            complete = false;
        } else if let Some((si, g)) = touched.first() {
            let set = &alt.sets[*si];
            for p in set {
                let i = schema.param_index(p).expect("schema: alternative names a parameter");
                if given[i].is_none() && suggested.contains(&p.as_str()) {
                    complete = false;
                } else if given[i].is_none() {
                    let with: Vec<&str> = g.iter().map(|&j| schema.params[j].name.as_str()).collect();
                    cx.push(
                        Diagnostic::new(
                            Code::MissingParam,
                            at,
                            format!("{owner} needs `{p}` together with {}", list(with)),
                        )
                        .with_label(format!("`{p}` missing"))
                        .with_help(format!("add `{}`", example_for(&schema.params[i]))),
                    );
                    complete = false;
                }
            }
        } else if alt.required && alt.sets.iter().flatten().any(|p| suggested.contains(&p.as_str())) {
            complete = false;
        } else if alt.required {
            let opts: Vec<String> =
                alt.sets.iter().map(|s| s.iter().map(|p| format!("`{p}`")).collect::<Vec<_>>().join(" and ")).collect();
            let first = schema.param_index(&alt.sets[0][0]).expect("schema");
            cx.push(
                Diagnostic::new(Code::MissingParam, at, format!("{owner} needs {}", opts.join(" or ")))
                    .with_label("missing parameter")
                    .with_help(format!("add one, e.g. `{}`", example_for(&schema.params[first]))),
            );
            complete = false;
        }
    }
    // Required parameters outside alternatives; defaults.
    for (i, p) in schema.params.iter().enumerate() {
        if given[i].is_some() {
            continue;
        }
        if schema.alternative_of(&p.name).is_some() {
            continue;
        }
        match p.default {
            Some(d) => values[i] = Some(d),
            None if suggested.contains(&p.name.as_str()) => complete = false,
            None => {
                cx.push(
                    Diagnostic::new(Code::MissingParam, at, format!("{owner} needs `{}`", p.name))
                        .with_label(format!("`{}` missing", p.name))
                        .with_help(format!("add `{}` ({})", example_for(p), p.doc)),
                );
                complete = false;
            }
        }
    }
    // Defaults of untouched alternative members (damp, loss, mass).
    for (i, p) in schema.params.iter().enumerate() {
        if values[i].is_none() && given[i].is_none() {
            if let Some(d) = p.default {
                values[i] = Some(d);
            }
        }
    }
    Values { values, given, complete }
}

/// The unit a practising engineer writes a quantity of this dimension in:
/// "expected a pressure (e.g. MPa)".
fn typical_unit(d: Dimension) -> Option<&'static str> {
    let u = if d == Dimension::PRESSURE {
        "MPa"
    } else if d == Dimension::STIFFNESS {
        "MN/m"
    } else if d == Dimension::BED_MODULUS {
        "MN/m3"
    } else if d == Dimension::FORCE {
        "kN"
    } else {
        return d.example_units().first().copied();
    };
    Some(u)
}

fn example_for(p: &ParamSchema) -> String {
    let v = match &p.ty {
        ParamType::Quantity(d) => {
            let u = typical_unit(*d).unwrap_or("");
            let num = match p.name.as_str() {
                "thickness" => "0.3",
                "damp" => "10",
                "angle" => "26.6",
                "E" => "200",
                "rho" => "2000",
                "cp" => "5000",
                "k" => "500",
                "s" => "20",
                "mass" => "1500",
                "f0" => "3",
                "length" => "2.6",
                "width" => "0.3",
                "area" => "0.78",
                "step" => "1",
                _ => "1",
            };
            format!("{num}{u}")
        }
        ParamType::Integer => "4".into(),
        ParamType::Choice(c) => c.first().cloned().unwrap_or_default(),
    };
    format!("{}={v}", p.name)
}

fn eval_value(value: &Value, p: &ParamSchema, cx: &mut Cx) -> Option<f64> {
    match (&p.ty, value) {
        (ParamType::Choice(words), Value::Name(w)) => match words.iter().position(|x| *x == w.text) {
            Some(i) => Some(i as f64),
            None => {
                let help = closest(&w.text, words.iter().map(String::as_str))
                    .map(|c| format!("did you mean `{c}`?"))
                    .unwrap_or_else(|| {
                        format!("`{}` is one of {}", p.name, list(words.iter().map(String::as_str).collect()))
                    });
                cx.push(
                    Diagnostic::new(
                        Code::Range,
                        w.span,
                        format!(
                            "`{}` must be one of {}, found `{}`",
                            p.name,
                            list(words.iter().map(String::as_str).collect()),
                            w.text
                        ),
                    )
                    .with_label("not allowed")
                    .with_help(help),
                );
                None
            }
        },
        (ParamType::Choice(words), other) => {
            cx.push(
                Diagnostic::new(
                    Code::Syntax,
                    other.span(),
                    format!("`{}` takes a word: one of {}", p.name, list(words.iter().map(String::as_str).collect())),
                )
                .with_label("expected a word")
                .with_help(format!(
                    "write e.g. `{}={}`",
                    p.name,
                    words.first().map_or("", String::as_str)
                )),
            );
            None
        }
        (ty, Value::Quantity(q)) => {
            let v = eval_quantity(q, &p.name, Some(p), ty, cx)?;
            if matches!(ty, ParamType::Integer) && v.fract() != 0.0 {
                cx.push(
                    Diagnostic::new(
                        Code::Range,
                        q.span,
                        format!("`{}` must be a whole number, found {}", p.name, short(v)),
                    )
                    .with_label("not whole")
                    .with_help(format!("`{}` is a count, e.g. `{}`", p.name, example_for(p))),
                );
                return None;
            }
            Some(v)
        }
        (ty, other) => {
            let what = match ty {
                ParamType::Quantity(d) => {
                    let eg = d.example_units().first().map(|u| format!(" (e.g. 1{u})")).unwrap_or_default();
                    format!("{}{eg}", d.describe())
                }
                _ => "a whole number".into(),
            };
            let found = match other {
                Value::Name(n) => format!("the name `{}`", n.text),
                Value::Str(_) => "a string".into(),
                Value::Quantity(_) => unreachable!(),
            };
            cx.push(
                Diagnostic::new(Code::Syntax, other.span(), format!("`{}` takes {what}, found {found}", p.name))
                    .with_label("expected a number")
                    .with_help(format!("write e.g. `{}`", example_for(p))),
            );
            None
        }
    }
}

/// Range check and cautions; returns whether the value is allowed.
fn check_range(p: &ParamSchema, v: f64, value: &Value, cx: &mut Cx) -> bool {
    if matches!(p.ty, ParamType::Choice(_)) {
        return true;
    }
    let dim = p.dimension();
    let low = p.min.is_some_and(|b| if b.inclusive { v < b.value } else { v <= b.value });
    let high = p.max.is_some_and(|b| if b.inclusive { v > b.value } else { v >= b.value });
    if low || high {
        let cond = match (p.min, p.max) {
            (Some(lo), None) => format!("{} {}", if lo.inclusive { "≥" } else { ">" }, format_value(lo.value, dim)),
            (None, Some(hi)) => format!("{} {}", if hi.inclusive { "≤" } else { "<" }, format_value(hi.value, dim)),
            (Some(lo), Some(hi)) => format!(
                "in {}{}, {}{}",
                if lo.inclusive { "[" } else { "(" },
                format_value(lo.value, dim),
                format_value(hi.value, dim),
                if hi.inclusive { "]" } else { ")" }
            ),
            (None, None) => unreachable!(),
        };
        let bare = matches!(value, Value::Quantity(q) if q.unit.is_none());
        let help = if bare && dim == Some(Dimension::RATIO) && v > 1.0 && v <= 100.0 {
            format!("a bare number is a fraction: write `{}={}%` for {} percent", p.name, short(v), short(v))
        } else if bare && dim == Some(Dimension::ANGLE) {
            format!("a bare angle is in radians: write `{}={}deg` for degrees", p.name, short(v))
        } else {
            format!("`{}` is the {}; it must be {cond}", p.name, p.doc)
        };
        cx.push(
            Diagnostic::new(
                Code::Range,
                value.span(),
                format!("`{}` must be {cond}, found {}", p.name, format_value(v, dim)),
            )
            .with_label("out of range")
            .with_help(help),
        );
        return false;
    }
    if let Some(c) = &p.caution {
        if c.above.is_some_and(|a| v > a) || c.below.is_some_and(|b| v < b) {
            cx.push(
                Diagnostic::new(c.code, value.span(), format!("`{}={}`: {}", p.name, format_value(v, dim), c.message))
                    .with_label("suspicious value"),
            );
            // The caution says what is odd about this value; no second warning.
            return true;
        }
    }
    plausibility::typical_value(p, v, value, cx);
    true
}

// ---------------------------------------------------------------------------
// Grids and bands

fn quantity_of(q: &Quantity, what: &str, dim: Dimension, cx: &mut Cx) -> Option<f64> {
    eval_quantity(q, what, None, &ParamType::Quantity(dim), cx)
}

fn lower_grid(range: &RangeAst, options: &[Opt], registry: &Registry, cx: &mut Cx) -> Option<Grid> {
    let lo = quantity_of(&range.from, "frequency", Dimension::FREQUENCY, cx);
    let hi = quantity_of(&range.to, "frequency", Dimension::FREQUENCY, cx);
    let schema = registry.frequency_schema();
    let vals = validate(schema, options, "`frequency`", range.span, &["log"], Some(&range.to), cx);
    let log = options.iter().find(|o| o.key.text == "log" && o.value.is_none());
    let (lo, hi) = (lo?, hi?);
    let mut ok = vals.complete;
    if lo <= 0.0 {
        cx.push(
            Diagnostic::new(
                Code::Range,
                range.from.span,
                format!("frequencies must be > 0 Hz, found {}", format_value(lo, Some(Dimension::FREQUENCY))),
            )
            .with_label("not positive")
            .with_help(format!("start the grid above 0 Hz, e.g. `1Hz..{}`", range.to.span_text_hint())),
        );
        ok = false;
    }
    if hi <= lo {
        let help = if hi == lo {
            "a range needs two different frequencies, e.g. `10Hz..500Hz`".to_string()
        } else {
            format!(
                "write the range low to high, e.g. `{}..{}`",
                range.to.span_text_hint(),
                range.from.span_text_hint()
            )
        };
        cx.push(
            Diagnostic::new(Code::Range, range.to.span, "the upper frequency must be above the lower")
                .with_label("not above the lower bound")
                .with_help(help),
        );
        ok = false;
    }
    if !ok {
        return None;
    }
    let step = vals.get(schema, "step");
    let points = vals.get(schema, "points");
    let grid = match (step, points) {
        (_, Some(n)) => {
            if n > MAX_GRID_POINTS as f64 {
                cx.push(too_many_points(n, range.span.join(options.last().map_or(range.span, |o| o.span))));
                return None;
            }
            Grid::Points { start: lo, stop: hi, n: n as usize, log: log.is_some() }
        }
        (s, None) => {
            if let Some(l) = log {
                cx.push(
                    Diagnostic::new(Code::Frequency, l.span, "`log` applies to a grid given by `points=N`")
                        .with_label("no effect on a step grid")
                        .with_help("write `frequency 10Hz..500Hz points=300 log`"),
                );
                return None;
            }
            let step = s.unwrap_or(1.0);
            let n = Grid::step_count(lo, hi, step);
            match n {
                Some(n) if n <= MAX_GRID_POINTS => {}
                _ => {
                    let n = ((hi - lo) / step).floor() + 1.0;
                    cx.push(too_many_points(n, range.span.join(options.last().map_or(range.span, |o| o.span))));
                    return None;
                }
            }
            Grid::Step { start: lo, stop: hi, step }
        }
    };
    if grid.len() < 2 {
        cx.push(
            Diagnostic::new(Code::Frequency, range.span, "the frequency grid has a single point")
                .with_label("one point")
                .with_help("use a smaller `step`, or `points=N` with N ≥ 2"),
        );
        return None;
    }
    Some(grid)
}

fn too_many_points(n: f64, span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::Frequency,
        span,
        format!("the frequency grid has {} points, more than the limit of {MAX_GRID_POINTS}", short(n)),
    )
    .with_label("too many points")
    .with_help("use a coarser `step` or fewer `points`; split a very fine study into several ranges")
}

/// `track T has no component NAME`, with the closest name as help, else `fallback`.
fn unknown_component<'a>(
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

/// The third-octave band a quantity names (its nominal label or exact centre);
/// a frequency that names no band is a `tvl::frequency` error with the nearest.
fn band_of(q: &Quantity, what: &str, cx: &mut Cx) -> Option<i32> {
    let f = quantity_of(q, what, Dimension::FREQUENCY, cx)?;
    let n = Bands::from_frequency(f);
    if n.is_none() {
        let near = (10.0 * f.log10()).round().clamp(Bands::MIN_BAND as f64, Bands::MAX_BAND as f64) as i32;
        cx.push(
            Diagnostic::new(
                Code::Frequency,
                q.span,
                format!("{} is not a third-octave band", format_value(f, Some(Dimension::FREQUENCY))),
            )
            .with_label("not a band centre")
            .with_help(format!(
                "bands are named by their nominal centre (… 16, 20, 25, 31.5, 40 …); the nearest is {} Hz",
                short(Bands::nominal(near))
            )),
        );
    }
    n
}

fn lower_bands(kind: &Ident, range: &RangeAst, cx: &mut Cx) -> Option<Bands> {
    if kind.text != "third-octave" {
        cx.push(
            Diagnostic::new(Code::Frequency, kind.span, format!("unknown band kind `{}`", kind.text))
                .with_label("unknown")
                .with_help("tvl computes `third-octave` bands: write `bands third-octave 20Hz..315Hz`"),
        );
        return None;
    }
    let a = band_of(&range.from, "band", cx);
    let b = band_of(&range.to, "band", cx);
    let (a, b) = (a?, b?);
    if b < a {
        cx.push(
            Diagnostic::new(Code::Range, range.to.span, "the upper band must not be below the lower")
                .with_label("below the lower band")
                .with_help(format!(
                    "write the range low to high, e.g. `{}..{}`",
                    range.to.span_text_hint(),
                    range.from.span_text_hint()
                )),
        );
        return None;
    }
    Some(Bands { first: a, last: b })
}

/// Every band must hold at least one grid point. One diagnostic names all the
/// empty bands, at `span` (the `bands` statement, else the grid's).
fn check_bands_cover(grid: &Grid, bands: &Bands, span: Span, grid_span: Option<Span>, cx: &mut Cx) -> bool {
    let f = grid.frequencies();
    let empty: Vec<i32> = bands
        .numbers()
        .filter(|&n| {
            let (lo, hi) = Bands::edges(n);
            let i = f.partition_point(|&x| x < lo);
            i >= f.len() || f[i] >= hi
        })
        .collect();
    if empty.is_empty() {
        partial_bands(&f, bands, span, grid_span, cx);
    }
    let message = match empty.as_slice() {
        [] => return true,
        [n] => {
            let (lo, hi) = Bands::edges(*n);
            format!(
                "the {} Hz band ({:.1}–{:.1} Hz) holds no point of the frequency grid",
                short(Bands::nominal(*n)),
                lo,
                hi
            )
        }
        [init @ .., last] => format!(
            "the {} and {} Hz bands hold no point of the frequency grid",
            init.iter().map(|&n| short(Bands::nominal(n))).collect::<Vec<_>>().join(", "),
            short(Bands::nominal(*last))
        ),
    };
    let mut d = Diagnostic::new(Code::Frequency, span, message)
        .with_label(if empty.len() == 1 { "empty band" } else { "empty bands" })
        .with_help("widen or refine the `frequency` grid, or narrow the `bands` range");
    if let Some(g) = grid_span.filter(|g| *g != span) {
        d = d.with_related(g, "the grid");
    }
    cx.push(d);
    false
}

/// A band the grid covers only in part (a 10 Hz band on a grid from 10 Hz)
/// is a `tvl::warning::partial_band`: its value is the mean over the covered
/// part. One warning names every such band; a file-level statement shared by
/// several tracks is warned about once.
fn partial_bands(f: &[f64], bands: &Bands, span: Span, grid_span: Option<Span>, cx: &mut Cx) {
    let (Some(&first), Some(&last)) = (f.first(), f.last()) else {
        return;
    };
    let partial: Vec<i32> = bands
        .numbers()
        .filter(|&n| {
            let (lo, hi) = Bands::edges(n);
            first > lo * (1.0 + 1e-9) || last < hi * (1.0 - 1e-9)
        })
        .collect();
    let describe = |n: i32| {
        let (lo, hi) = Bands::edges(n);
        format!("{} Hz ({:.2}–{:.2} Hz)", short(Bands::nominal(n)), lo, hi)
    };
    let message = match partial.as_slice() {
        [] => return,
        [n] => format!("the frequency grid covers only part of the {} band", describe(*n)),
        many => format!(
            "the frequency grid covers only part of the {} bands",
            many.iter().map(|&n| describe(n)).collect::<Vec<_>>().join(" and ")
        ),
    };
    if cx.diags.iter().any(|d| d.code == Code::WarnPartialBand && d.span == span && d.message == message) {
        return;
    }
    let mut d =
        Diagnostic::new(Code::WarnPartialBand, span, message).with_label("band beyond the grid").with_help(format!(
            "the grid runs {}–{} Hz; a band's value is then the mean over the part the grid covers, not the whole \
             band: extend the `frequency` grid over the band, or narrow the `bands` range",
            short(first),
            short(last)
        ));
    if let Some(g) = grid_span.filter(|g| *g != span) {
        d = d.with_related(g, "the grid");
    }
    cx.push(d);
}

// ---------------------------------------------------------------------------
// Tracks

fn lower_track(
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
            // Lowered with the tracks' levels, in `levels`.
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

/// The largest sweep grid accepted, in points (the product of every `steps`).
pub const MAX_SWEEP_POINTS: usize = 100_000;

/// One checked `sweep` statement.
struct SweepAxis {
    component: usize,
    param: usize,
    values: Vec<f64>,
    name: String,
}

/// Check the `sweep` statements of a track and build every variant. `None`:
/// no sweep; `Some(None)`: a sweep with errors (reported).
fn lower_sweeps(
    track: &ir::Track,
    stmts: &[&Stmt],
    comp_values: &[(Values, &KindSchema, Span)],
    failed: &[&str],
    cx: &mut Cx,
) -> Option<Option<ir::Sweep>> {
    let first = stmts.first()?;
    let mut axes: Vec<SweepAxis> = Vec::new();
    let mut ok = true;
    let mut span = first.span;
    for s in stmts {
        span = span.join(s.span);
        let StmtKind::Sweep { component, param, range, options } = &s.kind else { continue };
        let Some(ci) = track.components.iter().position(|c| c.name == component.text) else {
            if !failed.contains(&component.text.as_str()) {
                cx.push(unknown_component(
                    &track.name,
                    component,
                    track.components.iter().map(|c| c.name.as_str()),
                    || "sweep a component of this track: `sweep COMPONENT.PARAM FROM..TO steps=N`".into(),
                ));
            }
            ok = false;
            continue;
        };
        let (values, schema, _) = &comp_values[ci];
        let owner = format!("`{} {}`", schema.name, component.text);
        let Some(pi) = schema.param_index(&param.text) else {
            let help = closest(&param.text, schema.params.iter().map(|p| p.name.as_str()))
                .map(|c| format!("did you mean `{c}`?"))
                .unwrap_or_else(|| {
                    format!("{owner} takes {}", list(schema.params.iter().map(|p| p.name.as_str()).collect()))
                });
            cx.push(
                Diagnostic::new(Code::UnknownParam, param.span, format!("{owner} has no parameter `{}`", param.text))
                    .with_label("unknown parameter")
                    .with_help(help),
            );
            ok = false;
            continue;
        };
        let p = &schema.params[pi];
        if !matches!(p.ty, ParamType::Quantity(_)) {
            cx.push(
                Diagnostic::new(Code::Structure, param.span, format!("`{}` cannot be swept", p.name))
                    .with_label("not a quantity")
                    .with_help("a sweep varies a quantity; counts and choices (such as `sublayers`, `coupling`) change the model's structure: write one track per variant"),
            );
            ok = false;
            continue;
        }
        if axes.iter().any(|a| a.component == ci && a.param == pi) {
            cx.push(
                Diagnostic::new(
                    Code::DuplicateParam,
                    s.span,
                    format!("`{}.{}` is swept twice", component.text, p.name),
                )
                .with_label("second sweep")
                .with_help("give one `sweep` per parameter; several parameters form the full grid"),
            );
            ok = false;
            continue;
        }
        // A swept parameter takes the place of its alternatives.
        if let Some(alt) = schema.alternative_of(&p.name) {
            let other = alt.sets.iter().flatten().filter(|n| **n != p.name).find(|n| {
                values.given(schema, n) && !alt.sets.iter().any(|set| set.contains(n) && set.contains(&p.name))
            });
            if let Some(other) = other {
                cx.push(
                    Diagnostic::new(
                        Code::ConflictingParams,
                        param.span,
                        format!("{owner} gives `{other}`, so `{}` cannot be swept", p.name),
                    )
                    .with_label(format!("conflicts with `{other}`"))
                    .with_help(format!(
                        "sweep `{other}` instead, or give the component `{}` in place of `{other}`",
                        p.name
                    )),
                );
                ok = false;
                continue;
            }
        }
        let from = eval_quantity(&range.from, &p.name, Some(p), &p.ty, cx);
        let to = eval_quantity(&range.to, &p.name, Some(p), &p.ty, cx);
        let (Some(from), Some(to)) = (from, to) else {
            ok = false;
            continue;
        };
        if !(check_range(p, from, &Value::Quantity(range.from.clone()), cx)
            & check_range(p, to, &Value::Quantity(range.to.clone()), cx))
        {
            ok = false;
            continue;
        }
        let mut steps: Option<f64> = None;
        let mut log = false;
        for o in options {
            match (o.key.text.as_str(), &o.value) {
                ("log", None) => log = true,
                ("steps", Some(Value::Quantity(q))) if q.unit.is_none() => match q.number.parse::<f64>() {
                    Ok(n) if n.fract() == 0.0 && (2.0..=MAX_SWEEP_POINTS as f64).contains(&n) => steps = Some(n),
                    _ => {
                        cx.push(
                            Diagnostic::new(
                                Code::Range,
                                q.span,
                                format!(
                                    "`steps` must be a whole number in [2, {MAX_SWEEP_POINTS}], found {}",
                                    q.number
                                ),
                            )
                            .with_label("out of range")
                            .with_help("`steps=N` gives N values including both ends"),
                        );
                        ok = false;
                    }
                },
                (key, _) => {
                    let help = closest(key, ["steps", "log"])
                        .map(|c| format!("did you mean `{c}`?"))
                        .unwrap_or_else(|| "a sweep takes `steps=N` and, optionally, `log`".into());
                    cx.push(
                        Diagnostic::new(Code::UnknownParam, o.span, format!("`sweep` has no option `{}`", o.key.text))
                            .with_label("unknown option")
                            .with_help(help),
                    );
                    ok = false;
                }
            }
        }
        let Some(n) = steps else {
            if ok {
                cx.push(
                    Diagnostic::new(Code::MissingParam, s.span, "`sweep` needs `steps=N`")
                        .with_label("how many values?")
                        .with_help("write e.g. `sweep mat.s 10MN/m3..100MN/m3 steps=10 log`"),
                );
            }
            ok = false;
            continue;
        };
        if log && (from <= 0.0 || to <= 0.0) {
            cx.push(
                Diagnostic::new(Code::Range, range.span, "a `log` sweep needs both ends above zero")
                    .with_label("not positive")
                    .with_help("drop `log` for a linear sweep"),
            );
            ok = false;
            continue;
        }
        let n = n as usize;
        let values: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                if i + 1 == n {
                    to
                } else if log {
                    from * (to / from).powf(t)
                } else {
                    from + (to - from) * t
                }
            })
            .collect();
        axes.push(SweepAxis { component: ci, param: pi, values, name: format!("{}.{}", component.text, p.name) });
    }
    if !ok {
        return Some(None);
    }
    let total = axes.iter().try_fold(1usize, |acc, a| acc.checked_mul(a.values.len()));
    if total.is_none_or(|t| t > MAX_SWEEP_POINTS) {
        cx.push(
            Diagnostic::new(
                Code::Range,
                span,
                format!("the sweeps of track `{}` form more than {MAX_SWEEP_POINTS} points", track.name),
            )
            .with_label("grid too large")
            .with_help("use fewer `steps`, or split the study into several files"),
        );
        return Some(None);
    }
    let total = total.unwrap_or(0);
    // Work and memory, refused before any point is made.
    let work = budget::Work {
        elements: track.nodes.len().saturating_sub(1),
        frequencies: track.grid.len(),
        points: total,
        designs: 1,
    };
    let ef = work.element_frequencies();
    // The work of the file's other tracks (this one's solve as written is its own).
    let own = budget::Work { points: 1, ..work }.element_frequencies();
    let others = cx.work - own;
    if cx.work + ef > cx.limits.work {
        let mut d = budget::too_much_work(
            &track.name,
            &work,
            &cx.limits,
            span,
            "this sweep",
            "use fewer `steps` (a coarse sweep finds the region; sweep it again finely), or fewer sublayers or \
             frequency points",
        );
        if others > 0.0 {
            d.message += &format!(" (with the tracks above: {})", budget::count(cx.work + ef));
        }
        if !cx.refused {
            cx.refused = true;
            cx.push(d);
        }
        return Some(None);
    }
    let mut touched: Vec<usize> = axes.iter().map(|a| a.component).collect();
    touched.sort_unstable();
    touched.dedup();
    let per_point =
        budget::sweep_point_bytes(axes.len(), touched.len()) + budget::sweep_result_bytes(track.bands.len(), 0);
    let need = total as f64 * per_point;
    if cx.memory + need > cx.limits.memory {
        cx.refused = true;
        cx.push(budget::too_much_memory(
            &format!("the sweep of track `{}` ({total} points)", track.name),
            cx.memory + need,
            &cx.limits,
            span,
            "this sweep",
            "use fewer `steps`, or split the study into several files",
        ));
        return Some(None);
    }
    cx.work += ef;
    cx.memory += need;
    for &ci in &touched {
        let src = track.components[ci].source;
        if cx.profile_layers.iter().any(|(s, _)| *s == src) {
            cx.push(
                Diagnostic::new(
                    Code::Structure,
                    span,
                    format!("`{}` takes its E from a `profile`: it cannot be swept", track.components[ci].name),
                )
                .with_label("profiled layer")
                .with_help("sweep a layer with a plain `E=…`, or write one track per value"),
            );
            return Some(None);
        }
    }
    let mut points = Vec::with_capacity(total);
    let mut kinds = Vec::with_capacity(total);
    let mut pick = vec![0usize; axes.len()];
    for idx in 0..total {
        // Mixed radix: the first axis varies slowest.
        let mut rem = idx;
        for (k, a) in axes.iter().enumerate().rev() {
            pick[k] = rem % a.values.len();
            rem /= a.values.len();
        }
        let point: Vec<f64> = axes.iter().zip(&pick).map(|(a, &i)| a.values[i]).collect();
        let mut changed = Vec::with_capacity(touched.len());
        for &ci in &touched {
            let (values, schema, at) = &comp_values[ci];
            let mut v = values.clone();
            for (a, &x) in axes.iter().zip(&point) {
                if a.component == ci {
                    v.values[a.param] = Some(x);
                    v.given[a.param] = Some(span);
                }
            }
            match build_kind(schema, &v, cx, *at) {
                Some(kind) => changed.push(kind),
                None => return Some(None),
            }
        }
        points.push(point);
        kinds.push(changed);
    }
    let source = cx.source(span);
    Some(Some(ir::Sweep {
        track: usize::MAX,
        parameters: axes.into_iter().map(|a| a.name).collect(),
        values: points,
        components: touched,
        kinds,
        source,
    }))
}

fn damping_of(schema: &KindSchema, v: &Values) -> f64 {
    if v.given(schema, "loss") {
        v.get(schema, "loss").unwrap_or(0.0) / 2.0
    } else {
        v.get(schema, "damp").unwrap_or(0.0)
    }
}

/// Map validated values of a kind onto its IR.
fn build_kind(schema: &KindSchema, v: &Values, cx: &mut Cx, at: Span) -> Option<ComponentKind> {
    let g = |n: &str| v.get(schema, n);
    let given = |n: &str| v.given(schema, n);
    let stiffness = || {
        if given("s") {
            Stiffness::PerArea(g("s").unwrap_or(0.0))
        } else {
            Stiffness::Total(g("k").unwrap_or(0.0))
        }
    };
    match &schema.origin {
        Origin::Builtin => {}
        Origin::Plugin { stiffness, .. } => {
            let values: Vec<f64> = v.values.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
            let thickness = schema.has_thickness.then(|| g("thickness").unwrap_or(0.0));
            return Some(ComponentKind::External(ir::External { kind: stiffness.clone(), values, thickness }));
        }
        Origin::Unloaded => {
            cx.unloaded_kinds = true;
            let _ = at;
            return None;
        }
    }
    let damping = damping_of(schema, v);
    Some(match schema.name.as_str() {
        "mass" => ComponentKind::Mass { mass: g("mass")? },
        "spring" => ComponentKind::Spring { stiffness: stiffness(), damping },
        "mass_spring" => {
            let m = g("mass")?;
            let k = if given("f0") { m * (2.0 * PI * g("f0")?).powi(2) } else { g("k")? };
            if k <= 0.0 {
                cx.push(
                    Diagnostic::new(Code::Range, at, "`f0` with a zero mass gives no stiffness")
                        .with_label("k = m(2πf0)² = 0")
                        .with_help("give `k` directly, or a mass > 0"),
                );
                return None;
            }
            ComponentKind::MassSpring { mass: m, k, damping }
        }
        "mat" => ComponentKind::Mat {
            thickness: g("thickness")?,
            stiffness: stiffness(),
            mass: if given("rho") { MatMass::Density(g("rho")?) } else { MatMass::Total(g("mass").unwrap_or(0.0)) },
            damping,
        },
        "layer" => {
            let rho = g("rho")?;
            let e = if given("cp") { rho * g("cp")?.powi(2) } else { g("E")? };
            let thickness = g("thickness")?;
            let thickness_at = schema.param_index("thickness").and_then(|i| v.given[i]).unwrap_or(at);
            if !levels::layer_thick_enough(thickness, thickness_at, cx) {
                return None;
            }
            ComponentKind::Layer {
                thickness,
                rho,
                e,
                damping,
                sublayers: g("sublayers").unwrap_or(1.0) as u32,
                slice_e: None,
            }
        }
        "rock" => {
            let rho = g("rho")?;
            let cp = if given("E") { (g("E")? / rho).sqrt() } else { g("cp")? };
            let choice = g("coupling").unwrap_or(0.0) as usize;
            let cone_param = ["nu", "cs"].into_iter().find(|p| given(p));
            let span_of = |p: &str| schema.param_index(p).and_then(|i| v.given[i]).unwrap_or(at);
            if choice != 2 {
                if let Some(p) = cone_param {
                    cx.push(
                        Diagnostic::new(
                            Code::ConflictingParams,
                            span_of(p),
                            format!("`{p}` is a parameter of the cone coupling only"),
                        )
                        .with_label(format!("`{p}` without `coupling=cone`"))
                        .with_help("add `coupling=cone` (Wolf's cone model of the floor), or remove it"),
                    );
                    return None;
                }
            }
            let coupling = match choice {
                1 => Coupling::Dashpot,
                2 => {
                    let nu = if given("cs") {
                        let r2 = (cp / g("cs")?).powi(2);
                        let nu = (r2 - 2.0) / (2.0 * (r2 - 1.0));
                        if !(0.0..0.5).contains(&nu) {
                            cx.push(
                                Diagnostic::new(
                                    Code::Range,
                                    span_of("cs"),
                                    "`cs` must be below cp/√2 (Poisson's ratio in [0, 0.5))",
                                )
                                .with_label(format!("cp/cs = {:.4} gives ν = {nu:.4}", r2.sqrt()))
                                .with_help("a solid has cp/cs ≥ √2; check the two wave speeds, or give `nu`"),
                            );
                            return None;
                        }
                        nu
                    } else if given("nu") {
                        g("nu")?
                    } else {
                        cx.push(
                            Diagnostic::new(Code::MissingParam, at, "`coupling=cone` needs Poisson's ratio")
                                .with_label("neither `nu` nor `cs`")
                                .with_help("give `nu=0.25` (Poisson's ratio) or `cs=…` (the shear wave speed)"),
                        );
                        return None;
                    };
                    Coupling::Cone { nu }
                }
                _ => Coupling::Rigid,
            };
            ComponentKind::Rock { rho, cp, coupling }
        }
        other => unreachable!("built-in kind `{other}` without IR mapping"),
    })
}
