//! Syntax tree → checked IR. Every problem becomes a diagnostic; checking
//! goes on after each so all are reported at once.
//!
//! This module holds the entry points ([`check()`], [`check_with`],
//! [`check_limited`], …) and the file-level pass: the version line, which
//! statements stand where, the tracks' names and the `compare` statements.
//! Each concern has a module of its own:
//!
//! - `values`: quantities and units, `key=value` parameters against a kind's
//!   schema, ranges and cautions;
//! - `grid`: the `frequency` grid and the `bands`;
//! - `track`: a track block's structure (components, the `rock`, nodes,
//!   `spread`, loads) and its size;
//! - `kind`: validated values → the IR of a component kind;
//! - `sweeps`: `sweep COMPONENT.PARAM …` axes;
//! - `choices`: `cost`, `choose` and `choose … as`;
//! - `excitations`: `transfer`, `limit`, `spectrum` and `roughness`;
//! - `data_files`: band values read from `file="…"` CSV files;
//! - `profile`: `profile NAME …`, Young's modulus against depth;
//! - `plausibility`: values that are legal but cannot be what was meant;
//! - `revalue`: new numbers put into a checked model by these same rules,
//!   without parsing the file again (for loops over variants).

use std::collections::HashMap;

use crate::budget::{self, Limits};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, Bands, Grid, SourceId};
use crate::registry::Registry;
use crate::suggest::closest;
use crate::syntax::{self, Ident, Item, Stmt, StmtKind, SyntaxTree, TrackBlock};

mod choices;
mod data_files;
mod excitations;
mod grid;
mod kind;
mod plausibility;
mod profile;
mod requirements;
mod revalue;
mod sweeps;
mod track;
mod values;

use grid::{lower_bands, lower_grid};
use track::lower_track;
// The helpers every concern uses, named here so that its modules reach them
// as `super::…`.
use values::{check_range, eval_quantity, eval_value, quantity_of, short, validate, SpanTextHint};

pub use requirements::QUANTITIES as REQUIRED_QUANTITIES;
pub use revalue::{revalue, written, NewValue};
pub use sweeps::MAX_SWEEP_POINTS;
pub use values::{format_value, Values};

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
    let mut cx = Cx::new(dir, allowed, limits);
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
    fn new(dir: Option<&std::path::Path>, allowed: &[std::path::PathBuf], limits: &Limits) -> Cx {
        Cx {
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
        }
    }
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
    // `transfer` and `limit` statements, lowered in `excitations`.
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

    let comparisons = lower_comparisons(&compares, &names, &tracks, ok, cx);
    ok = ok && compared_sweeps_fit(&sweeps, &comparisons, &tracks, cx);
    let (transfers, limits) =
        excitations::lower_levels(&level_stmts, &tree.broken_transfers, ok.then_some(&tracks[..]), cx);
    let excitations = excitations::lower_excitations(&track_blocks, registry, ok.then_some(&tracks[..]), cx);
    let costs = choices::lower_costs(&track_blocks, ok.then_some(&tracks[..]), cx);
    let choices = choices::lower_choices(&track_blocks, registry, ok.then_some(&tracks[..]), cx);
    let requirements = requirements::lower_requirements(&track_blocks, ok.then_some(&tracks[..]), cx);
    ok.then_some(ir::Model {
        tracks,
        comparisons,
        sweeps,
        transfers,
        limits,
        excitations,
        costs,
        choices,
        requirements,
    })
}

/// The `compare T… against R` statements: each names defined tracks, not
/// itself, once per pair; when every track lowered (`ok`), the tracks share a
/// grid and (a warning otherwise) one excitation.
fn lower_comparisons(
    compares: &[&Stmt],
    names: &HashMap<String, (usize, Span)>,
    tracks: &[ir::Track],
    ok: bool,
    cx: &mut Cx,
) -> Vec<ir::Comparison> {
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
    comparisons
}

/// A swept track's results grow with the comparisons it is in: their
/// memory, against the file's limit (counted when it fits).
fn compared_sweeps_fit(
    sweeps: &[ir::Sweep],
    comparisons: &[ir::Comparison],
    tracks: &[ir::Track],
    cx: &mut Cx,
) -> bool {
    for sw in sweeps {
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
            return false;
        }
        cx.memory += more;
    }
    true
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
        StmtKind::Require { .. } => "`require`".into(),
        StmtKind::Choose { .. } | StmtKind::ChooseAs { .. } => "`choose`".into(),
        _ => "this statement".into(),
    };
    Diagnostic::new(Code::Structure, span, format!("{what} stands outside a track"))
        .with_label("outside any track")
        .with_help(
        "put components, `spread`, `load`, `sweep`, `spectrum`, `roughness`, `cost`, `choose` and `require` inside \
             a block `track NAME { … }`",
    )
}

fn list(mut items: Vec<&str>) -> String {
    items.sort_unstable();
    items.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
}
