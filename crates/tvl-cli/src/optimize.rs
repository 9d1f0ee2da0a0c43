//! `tvl optimize`: evaluate every combination of a file's `choose`
//! alternatives against its `limit`, print the cheapest design that meets it,
//! a ranked shortlist, the Pareto front of cost against room level and a
//! sensitivity table (docs/language.md, `choose`; docs/outputs.md).
//!
//! The alternatives of each chosen component are checked once, as the file's
//! text with that value written in (so every value passes the same
//! diagnostics as a written file); the designs are then assembled from those
//! checked components and solved by the solver's design search
//! ([`tvl_solver::search`]), which shares the elimination of the chain above
//! each choice among the designs below it. Designs are streamed: only the
//! Pareto front, the shortlist, a sample for the figure and (with `--all`)
//! every design's numbers are kept. Where a component's checked form depends
//! on another choice (a layer whose `E=PROFILE` follows its depth) or the
//! excitation is a roughness (it needs the track's receptance), each design
//! is checked and solved as its own text instead, streamed the same way.
//! There is no cap on the number of designs: a search estimated to take more
//! than an hour, or more memory than the machine has, is refused with the
//! estimate.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use tvl_parser::ir::{Component, ExcitationKind, Model};
use tvl_parser::{Code, Diagnostic, Plugins};
use tvl_solver::search::{self, Criterion, Scorer, Slot, Space};
use tvl_solver::Floor;

use crate::files::{self, Source};

mod continuous;
use crate::{figure, report};
use crate::{output, solve_error};
pub use continuous::{Answer, Continuous};

/// The longest search `tvl optimize` starts, in seconds of estimated work on
/// the machine's cores.
pub const MAX_SECONDS: f64 = 3600.0;

/// Element-frequencies (as [`Space::work`] counts them) per second and core
/// of the shared search: 8.4·10^8 of them in 39.6 s on two loaded cores in
/// crates/tvl-solver/benches/search.rs (docs/performance.md, "Design
/// search"), rounded down so that the estimate errs long.
pub const SEARCH_SPEED_PER_CORE: f64 = 1.0e7;

/// Seconds to check one design as its own text (the per-design path).
const CHECK_SECONDS: f64 = 2e-4;

/// Designs drawn as dots in the figure at most (a regular sample of the search order).
const PLOT_SAMPLE: u64 = 4000;

/// Bytes one design kept by `--all` takes, in memory and as JSON.
const DESIGN_BYTES: f64 = 400.0;

#[derive(Args, Debug)]
pub struct OptimizeArgs {
    /// The .tvl file with `choose`, `cost` and `limit` statements.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// `table`: the cheapest design, the shortlist, the Pareto front and the
    /// sensitivity table; `json`, `csv` (one long table, one value per row)
    /// and `xlsx` (a workbook; needs `--output`): the same designs, for tools.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file (atomically) instead of standard output.
    #[arg(long, short, value_name = "PATH")]
    pub output: Option<PathBuf>,
    /// Also draw cost against room level (a sample of the designs, the Pareto
    /// front, the limit and the cheapest design that meets it) to this file,
    /// as SVG, PNG or PDF by its extension.
    #[arg(long, value_name = "PATH.svg|png|pdf")]
    pub plot: Option<PathBuf>,
    /// How many of the cheapest compliant designs the shortlist ranks.
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub top: usize,
    /// With `--format json|csv|xlsx`: also list every design (in the search
    /// order); without it they list the shortlist, the front and the cheapest.
    #[arg(long)]
    pub all: bool,
    /// Exit with status 1 when no design meets the limit (the results are
    /// still written).
    #[arg(long)]
    pub require_limit: bool,
    /// Treat warnings as errors: exit with status 1 when any warning is
    /// reported (for scripts and CI): nothing is searched or written then.
    #[arg(long)]
    pub deny_warnings: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Table,
    Json,
    Csv,
    Xlsx,
}

/// One evaluated design, as the outputs print it.
#[derive(Debug, Clone, Serialize)]
pub struct Design {
    pub track: String,
    /// Its place in the search order (each track's designs, its first
    /// `choose` varying slowest), from 0.
    pub index: u64,
    /// `COMPONENT.PARAM` → value as written, per `choose` of the track.
    pub choices: Vec<(String, String)>,
    pub cost_per_m: Option<f64>,
    /// The governing receiver's A-weighted level under its governing
    /// excitation, dB(A).
    pub total_dba: f64,
    /// The governing receiver's limit − level of its criterion nearest to
    /// failing (its dB(A) total or a band), dB, before the safety margin.
    pub margin_db: f64,
    /// Every receiver's every criterion under every excitation holds with its
    /// safety margin.
    pub pass: bool,
    /// The governing receiver: the one whose nearest criterion is the most
    /// over (or least under) its limit − safety margin.
    pub receiver: String,
    /// The excitation that governs that receiver (null: the track's loads).
    pub excitation: Option<String>,
    /// level − (limit − safety margin) of the governing criterion, dB: at most
    /// zero passes (up to rounding; `pass` is exact). The Pareto front is cost
    /// against this.
    pub exceedance_db: f64,
    /// Per receiver (file order): its worst excitation's level and margin, and pass.
    pub receivers: Vec<DesignReceiver>,
    /// Per `require` of the track: its value, bounds and verdict (left out
    /// of the JSON when the track has none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub requirements: Vec<crate::requirements::Met>,
}

/// One receiver's verdict on a design: under its worst excitation (the
/// smallest margin; the first of equals).
#[derive(Debug, Clone, Serialize)]
pub struct DesignReceiver {
    pub receiver: String,
    /// The governing excitation (null: the track's loads).
    pub excitation: Option<String>,
    pub total_dba: f64,
    /// limit − level of the nearest criterion, dB, before the safety margin.
    pub margin_db: f64,
    /// Whether it meets this receiver's limit with its safety margin.
    pub pass: bool,
}

/// A receiver as `tvl optimize` applies it.
#[derive(Debug, Clone, Serialize)]
pub struct ReceiverLimit {
    pub receiver: String,
    pub transfer: String,
    pub transfer_method: String,
    pub limit_dba: Option<f64>,
    /// Per band (nominal Hz, limit on the unweighted L_p in dB), if given.
    pub band_limits: Vec<(f64, f64)>,
    pub safety_margin_db: f64,
}

/// How the level and the cost move across the values of one `choose`, the
/// other choices at the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct Sensitivity {
    pub track: String,
    /// `COMPONENT.PARAM` (or `COMPONENT` for whole alternatives).
    pub choice: String,
    pub values: Vec<SensitivityValue>,
    /// Largest minus smallest level over the values, dB.
    pub level_range_db: f64,
    /// Largest minus smallest cost over the values; null without costs.
    pub cost_range: Option<f64>,
}

impl Sensitivity {
    /// The row of one choice over `values`, with the ranges of their levels
    /// and costs.
    fn of(track: &str, choice: &str, values: Vec<SensitivityValue>) -> Sensitivity {
        let spread = |x: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = x.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
            hi - lo
        };
        let level_range_db = spread(&mut values.iter().map(|v| v.total_dba));
        let priced = values.iter().any(|v| v.cost_per_m.is_some());
        let cost_range = priced.then(|| spread(&mut values.iter().filter_map(|v| v.cost_per_m)));
        Sensitivity { track: track.to_string(), choice: choice.to_string(), values, level_range_db, cost_range }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct SensitivityValue {
    pub value: String,
    pub cost_per_m: Option<f64>,
    pub total_dba: f64,
    pub pass: bool,
    /// Whether this is the optimum's own value.
    pub optimum: bool,
}

/// Everything one search gives the outputs.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The first receiver's dB(A) limit (NaN: none).
    pub limit_dba: f64,
    /// Every receiver's limit, file order.
    pub receivers: Vec<ReceiverLimit>,
    /// Whether a track has several excitations (the worst of which governs).
    pub several_excitations: bool,
    /// Designs evaluated.
    pub designs: u64,
    /// Designs that meet the limit.
    pub compliant: u64,
    pub cheapest: Option<Design>,
    /// The cheapest compliant designs, cheapest first (`--top`).
    pub shortlist: Vec<Design>,
    /// Cost against level: the designs no other beats, cheapest first.
    pub pareto: Vec<Design>,
    /// Every design, in the search order (`--all` only).
    pub all: Option<Vec<Design>>,
    /// (cost, level) of a regular sample of the designs, for the figure.
    pub sample: Vec<(f64, f64)>,
    /// Those of the sample that meet the limit but break a requirement.
    pub broken: Vec<(f64, f64)>,
    /// (cost, governing exceedance) of the same sample.
    pub sample_exceedance: Vec<(f64, f64)>,
    /// (cost, governing exceedance) of those that meet the limits but break a requirement.
    pub broken_exceedance: Vec<(f64, f64)>,
    /// Per `choose` of the optimum's track (the cheapest compliant design,
    /// else the quietest), how level and cost move over its values.
    pub sensitivity: Vec<Sensitivity>,
    /// Per track with a continuous choice (`choose P FROM..TO`): how its
    /// search went and its cheapest compliant value.
    pub continuous: Vec<Continuous>,
    /// The `require` statements of the searched tracks, as written (every
    /// design is checked against those of its track).
    pub requirements: Vec<String>,
}

/// What to keep of a search.
#[derive(Debug, Clone, Copy)]
pub struct Keep {
    pub top: usize,
    pub all: bool,
}

impl Default for Keep {
    fn default() -> Self {
        Keep { top: 10, all: true }
    }
}

pub fn run(args: &OptimizeArgs, env: &crate::Env) -> u8 {
    let outputs: Vec<(&str, &std::path::Path)> = [("--output", &args.output), ("--plot", &args.plot)]
        .into_iter()
        .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
        .collect();
    if let Err(msg) = output::check_outputs(&outputs, &[&args.file]) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    if args.format == Format::Xlsx && args.output.is_none() {
        eprintln!(
            "tvl: --format xlsx writes a binary workbook: give `--output FILE.xlsx` (it is not written to standard \
             output)"
        );
        return 2;
    }
    if let Some(Err(msg)) = args.plot.as_deref().map(|p| figure::export::Format::of(p, "--plot")) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    let src = match env.load_model_denying(&args.file, "optimized", args.deny_warnings) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let model = src.checked.model.as_ref().expect("load_model returns a checked model");
    if model.limits.is_empty() {
        eprintln!("tvl: {}: `tvl optimize` needs a `limit` statement (e.g. `limit 32dBA transfer=NAME`)", src.name);
        return 2;
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    if std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("optimize [{bar:40}] {pos}/{len} designs, {eta} left (estimated {msg})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
    }
    let keep = Keep { top: args.top, all: args.all && args.format != Format::Table };
    let searched = search_with(&src, model, keep, &|done, total, estimate| {
        if bar.length() != Some(total) {
            bar.set_length(total);
            bar.set_message(estimate.to_string());
        }
        bar.set_position(done);
    });
    bar.finish_and_clear();
    let outcome = match searched {
        Ok(o) => o,
        Err(Failure::Refused(d)) => {
            files::report(&src, std::slice::from_ref(&d));
            return 1;
        }
        Err(Failure::Design { text, diagnostics }) => {
            eprintln!("tvl: a design of {} failed:", src.name);
            files::report_text(&format!("{} (design)", src.name), &text, &diagnostics);
            return 1;
        }
    };
    for c in &outcome.continuous {
        if let Some(warn) = &c.warning {
            eprintln!("tvl: warning: {}: track `{}`: {warn}", src.name, c.track);
        }
    }
    if let Some(path) = &args.plot {
        let file =
            std::path::Path::new(&src.name).file_name().map_or(src.name.clone(), |n| n.to_string_lossy().into_owned());
        let title = format!("Designs: cost against room level — {file}");
        let data = FigureData::of(&outcome);
        let fig = data.pareto(&title, (figure::style::WIDTH, figure::style::HEIGHT));
        let written = figure::pareto::draw(&fig)
            .map_err(|e| format!("cannot draw the figure: {e}"))
            .and_then(|svg| figure::export::write(path, &svg, "--plot"));
        if let Err(msg) = written {
            eprintln!("tvl: {msg}");
            return 2;
        }
    }
    let result = match args.format {
        Format::Xlsx => {
            let input = report::xlsx::Input { name: &src.name, text: &src.text, command: "optimize" };
            let path = args.output.as_deref().expect("refused above without --output");
            report::xlsx::optimize(&outcome, &input).and_then(|book| output::write_atomic(path, |w| w.write_all(&book)))
        }
        _ => output::emit(args.output.as_deref(), |w| match args.format {
            Format::Table => report::table::optimize(w, &src.name, &outcome),
            Format::Json => report::json::optimize(w, &outcome),
            Format::Csv | Format::Xlsx => report::csv::optimize(w, &outcome),
        }),
    };
    match result {
        Ok(()) if args.require_limit && outcome.cheapest.is_none() => {
            let limits: Vec<String> = outcome.receivers.iter().map(describe_limit).collect();
            eprintln!(
                "tvl: {}: no design meets the limit{} {}",
                src.name,
                if limits.len() == 1 { "" } else { "s" },
                limits.join("; ")
            );
            1
        }
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("tvl: {msg}");
            2
        }
    }
}

/// What the Pareto figure of an outcome draws. With one receiver that has a
/// dB(A) limit alone, cost against its room level and the line at limit −
/// margin; otherwise cost against the governing exceedance (level − (limit
/// − margin) of the criterion nearest to failing, over every receiver and
/// band) and the line at zero: the quantity the front is of.
pub struct FigureData {
    pub designs: Vec<(f64, f64)>,
    /// Those of `designs` that meet the limits but break a requirement.
    pub broken: Vec<(f64, f64)>,
    pub front: Vec<(f64, f64)>,
    pub limit: f64,
    pub cheapest: Option<((f64, f64), String)>,
    pub y_title: &'static str,
    pub unit: &'static str,
    pub limit_label: String,
}

impl FigureData {
    pub fn of(o: &Outcome) -> FigureData {
        let simple = match o.receivers.as_slice() {
            [r] => r.band_limits.is_empty() && r.limit_dba.is_some(),
            _ => false,
        };
        let y = |d: &Design| if simple { d.total_dba } else { d.exceedance_db };
        let front = o.pareto.iter().filter_map(|d| Some((d.cost_per_m?, y(d)))).collect();
        let cheapest = o.cheapest.as_ref().and_then(|d| Some(((d.cost_per_m?, y(d)), report::table::describe(d))));
        if simple {
            let r = &o.receivers[0];
            let l = r.limit_dba.unwrap_or(f64::NAN);
            let limit_label = if r.safety_margin_db == 0.0 {
                format!("limit {} dB(A)", crate::number::level(l))
            } else {
                format!(
                    "limit {} dB(A) − margin {} dB",
                    crate::number::level(l),
                    crate::number::level(r.safety_margin_db)
                )
            };
            FigureData {
                designs: o.sample.clone(),
                broken: o.broken.clone(),
                front,
                limit: l - r.safety_margin_db,
                cheapest,
                y_title: figure::pareto::ROOM_LEVEL,
                unit: "dB(A)",
                limit_label,
            }
        } else {
            FigureData {
                designs: o.sample_exceedance.clone(),
                broken: o.broken_exceedance.clone(),
                front,
                limit: if o.receivers.is_empty() { f64::NAN } else { 0.0 },
                cheapest,
                y_title: figure::pareto::EXCEEDANCE,
                unit: "dB over",
                limit_label: "limit − margin, every receiver".to_string(),
            }
        }
    }

    pub fn pareto<'a>(&'a self, title: &'a str, size: (u32, u32)) -> figure::pareto::Pareto<'a> {
        figure::pareto::Pareto {
            title,
            designs: &self.designs,
            broken: &self.broken,
            front: &self.front,
            limit: self.limit,
            y_title: self.y_title,
            unit: self.unit,
            limit_label: self.limit_label.clone(),
            cheapest: self.cheapest.clone(),
            size,
        }
    }
}

/// A receiver's limit in words: `32 dB(A)`, `of receiver bedroom: 32 dB(A)
/// and per band, margin 3 dB`.
pub fn describe_limit(r: &ReceiverLimit) -> String {
    let mut parts = Vec::new();
    if let Some(l) = r.limit_dba {
        parts.push(format!("{} dB(A)", l));
    }
    if !r.band_limits.is_empty() {
        parts.push("per band".to_string());
    }
    let mut s = format!("of receiver {}: {}", r.receiver, parts.join(" and "));
    if r.safety_margin_db != 0.0 {
        s.push_str(&format!(", margin {} dB", r.safety_margin_db));
    }
    s
}

/// Why [`search`] found no designs.
#[derive(Debug)]
pub enum Failure {
    /// Too much work or memory (`tvl::too_large`), at the file's first `choose`.
    Refused(Diagnostic),
    /// A design did not check or solve: its text and its diagnostics.
    Design { text: String, diagnostics: Vec<Diagnostic> },
}

/// Every design of the file (`src`, checked as `model`, which has a `limit`),
/// keeping every design ([`Keep::default`]). `progress(done, total)` is
/// called now and then.
pub fn search(src: &Source, model: &Model, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Outcome, Failure> {
    search_with(src, model, Keep::default(), &|done, total, _| progress(done as usize, total as usize))
}

/// The text of `tvl optimize --format json` (with its final newline).
pub fn json(outcome: &Outcome) -> String {
    let mut out = Vec::new();
    report::json::optimize(&mut out, outcome).expect("writing to memory does not fail");
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

/// One design as the sinks keep it: no allocation.
#[derive(Debug, Clone, Copy)]
struct Rec {
    /// Index of the track in the model.
    track: usize,
    /// Global search order: the designs of the tracks before, then this one's index.
    order: u64,
    index: u64,
    cost: Option<f64>,
    /// The governing receiver's level, dB(A).
    level: f64,
    /// Every criterion holds: every receiver's limit and every requirement.
    pass: bool,
    /// level − (limit − margin) of the governing criterion, dB.
    exceed: f64,
    /// Where the per-receiver verdicts of this design start in its sink's
    /// `seen` ([`NOT_SEEN`] until the design is kept).
    seen: usize,
    /// The resonance frequency from the design's floor spectra (NaN unless
    /// a requirement needs it).
    resonance: f64,
}

const NOT_SEEN: usize = usize::MAX;

/// Index of "the track's loads as given" among a design's excitations.
const LOADS: u32 = u32::MAX;

/// One receiver's verdict on a design: under its worst excitation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Seen {
    level: f64,
    /// limit − level of the nearest criterion, dB, before the safety margin.
    margin: f64,
    pass: bool,
    /// Index of the governing excitation among the track's, or [`LOADS`].
    excitation: u32,
}

/// The governing receiver of verdicts `seen` (the largest exceedance
/// safety − margin, the first of equals), that exceedance, and whether all pass.
fn govern(seen: &[Seen], safety: &[f64]) -> (usize, f64, bool) {
    let mut g = 0;
    let mut worst = f64::NEG_INFINITY;
    let mut pass = true;
    for (r, (x, m)) in seen.iter().zip(safety).enumerate() {
        let e = m - x.margin;
        if e > worst || (r == 0 && e.is_nan()) {
            worst = e;
            g = r;
        }
        pass &= x.pass;
    }
    (g, worst, pass)
}

/// Cost to the cent, then the governing exceedance (for one receiver: the
/// room level), then the search order; designs without a cost rank after
/// every design with one.
fn rank(x: &Rec, y: &Rec) -> std::cmp::Ordering {
    let cost = |d: &Rec| d.cost.unwrap_or(f64::INFINITY);
    crate::cost::cmp(cost(x), cost(y)).then(x.exceed.total_cmp(&y.exceed)).then(x.order.cmp(&y.order))
}

/// What one part of a search keeps.
#[derive(Debug, Clone)]
struct Sink {
    top: usize,
    shortlist: Vec<Rec>,
    front: Vec<Rec>,
    count: u64,
    compliant: u64,
    sample: Vec<Rec>,
    stride: u64,
    all: Option<Vec<Rec>>,
    levels: Vec<f64>,
    /// The per-receiver verdicts of the kept designs (each `Rec::seen` on).
    seen: Vec<Seen>,
    /// The verdicts of the design being offered.
    cur: Vec<Seen>,
}

impl Sink {
    fn new(keep: Keep, stride: u64, bands: usize) -> Sink {
        Sink {
            top: keep.top,
            shortlist: Vec::new(),
            front: Vec::new(),
            count: 0,
            compliant: 0,
            sample: Vec::new(),
            stride,
            all: keep.all.then(Vec::new),
            levels: vec![0.0; bands],
            seen: Vec::new(),
            cur: Vec::new(),
        }
    }

    /// Keeps the verdicts in `cur` for `r` (once).
    fn stash(&mut self, r: &mut Rec) {
        if r.seen == NOT_SEEN {
            r.seen = self.seen.len();
            self.seen.extend_from_slice(&self.cur);
        }
    }

    /// Offers design `r`, its per-receiver verdicts in `self.cur`.
    fn offer(&mut self, mut r: Rec) {
        self.count += 1;
        if r.index.is_multiple_of(self.stride) {
            self.sample.push(r);
        }
        if self.all.is_some() {
            self.stash(&mut r);
            self.all.as_mut().expect("checked").push(r);
        }
        if r.pass && r.cost.is_some() {
            self.compliant += 1;
            if self.top > 0 {
                let at = self.shortlist.partition_point(|x| rank(x, &r).is_lt());
                if at < self.top {
                    self.stash(&mut r);
                    self.shortlist.insert(at, r);
                    self.shortlist.truncate(self.top);
                }
            }
        } else if r.pass {
            self.compliant += 1;
        }
        // The front: along it the cost rises and the exceedance falls
        // strictly; a NaN is beaten by nothing and beats nothing.
        if r.cost.is_none() || r.exceed.is_nan() {
            return;
        }
        let at = self.front.partition_point(|x| rank(x, &r).is_lt());
        if at > 0 && self.front[at - 1].exceed <= r.exceed {
            return;
        }
        self.stash(&mut r);
        let end = at + self.front[at..].iter().take_while(|x| x.exceed >= r.exceed).count();
        self.front.splice(at..end, std::iter::once(r));
    }

    fn merge(mut self, other: Sink) -> Sink {
        let (count, compliant) = (self.count + other.count, self.compliant + other.compliant);
        let base = self.seen.len();
        self.seen.extend_from_slice(&other.seen);
        let moved = |mut r: Rec| {
            if r.seen != NOT_SEEN {
                r.seen += base;
            }
            r
        };
        for r in other.front {
            self.count = 0;
            self.offer_front(moved(r));
        }
        for r in other.shortlist {
            let r = moved(r);
            let at = self.shortlist.partition_point(|x| rank(x, &r).is_lt());
            if at < self.top {
                self.shortlist.insert(at, r);
                self.shortlist.truncate(self.top);
            }
        }
        self.sample.extend(other.sample);
        if let (Some(a), Some(b)) = (&mut self.all, other.all) {
            a.extend(b.into_iter().map(moved));
        }
        self.count = count;
        self.compliant = compliant;
        self
    }

    fn offer_front(&mut self, r: Rec) {
        let at = self.front.partition_point(|x| rank(x, &r).is_lt());
        if at > 0 && self.front[at - 1].exceed <= r.exceed {
            return;
        }
        let end = at + self.front[at..].iter().take_while(|x| x.exceed >= r.exceed).count();
        self.front.splice(at..end, std::iter::once(r));
    }
}

/// One track's search, prepared: its choices, how each design is assembled
/// and priced, and how it is evaluated.
struct Prepared {
    ti: usize,
    /// Indices into `model.choices` of the track's choices, in file order.
    choices: Vec<usize>,
    /// The value counts of those choices, and their strides in the search order.
    counts: Vec<usize>,
    strides: Vec<u64>,
    designs: u64,
    mode: Mode,
    /// The names of the track's excitations (empty: its loads as given).
    excitations: Vec<String>,
    /// Per choice, the values' texts in place of the model's (the values a
    /// continuous search evaluated); `None`: the model's.
    texts: Option<Vec<Option<Vec<String>>>>,
    /// The continuous search's state (a track with a range).
    cont: Option<Box<continuous::Cont>>,
}

impl Prepared {
    /// The text of value `v` of the track's choice `j`.
    fn value_text<'a>(&'a self, model: &'a Model, j: usize, v: usize) -> &'a str {
        match self.texts.as_ref().and_then(|t| t[j].as_ref()) {
            Some(t) => &t[v],
            None => &model.choices[self.choices[j]].values_text[v],
        }
    }
}

enum Mode {
    /// Designs assembled from checked alternatives, solved by the shared search.
    Shared(Box<Shared>),
    /// Each design checked and solved as its own text.
    Texts,
}

struct Shared {
    space: Space,
    /// Per receiver, per excitation (or the one of the loads): its scorer,
    /// at `r * excitations + e`.
    scorers: Vec<Scorer>,
    /// Per receiver: its limit over the scorers' bands.
    criteria: Vec<Criterion>,
    /// The excitation count the scorers are per (at least one).
    excitations: usize,
    /// Whether those are the track's excitations (else its loads as given).
    excitations_named: bool,
    hz: Vec<f64>,
    /// Per slot, the choice positions (into `Prepared::choices`) it sets and,
    /// per alternative, their value indices, its cost and its search-order index part.
    slots: Vec<SlotInfo>,
    fixed_cost: f64,
    priced: bool,
    /// The track's `require` statements, per design from tables.
    requirements: Option<crate::requirements::Tables>,
}

impl Shared {
    /// Every receiver's verdict on the design of floor spectra `floor` into
    /// `out` (one per receiver); `levels` is scratch of one per band.
    fn judge(&self, floor: &[Floor], levels: &mut [f64], out: &mut [Seen]) {
        let n = self.excitations;
        for (r, (c, o)) in self.criteria.iter().zip(out.iter_mut()).enumerate() {
            let mut pass = true;
            let mut best: Option<Seen> = None;
            for (e, scorer) in self.scorers[r * n..(r + 1) * n].iter().enumerate() {
                let v = scorer.verdict(floor, c, levels);
                pass &= v.pass;
                if best.is_none_or(|b| v.margin_db < b.margin) {
                    let excitation = if self.excitations_named { e as u32 } else { LOADS };
                    best = Some(Seen { level: v.total_dba, margin: v.margin_db, pass: v.pass, excitation });
                }
            }
            *o = Seen { pass, ..best.expect("at least one excitation") };
        }
    }
}

struct SlotInfo {
    positions: Vec<usize>,
    combos: Vec<Vec<usize>>,
    cost: Vec<f64>,
    index: Vec<u64>,
}

/// The component a choice changes: its index in the track.
fn choice_component(model: &Model, ci: usize) -> Option<usize> {
    let c = &model.choices[ci];
    let name = if c.alternatives.is_some() { c.parameter.as_str() } else { c.parameter.split('.').next()? };
    model.tracks[c.track].components.iter().position(|k| k.name == name)
}

/// Checks one design text of track `ti` (value indices `idx`): the model of
/// its one track.
fn check_design(src: &Source, model: &Model, ti: usize, idx: &[usize]) -> Result<Model, Failure> {
    let text = design_text(src, model, ti, idx);
    let checked = tvl_parser::check_with(
        &text,
        &src.checked.registry,
        Plugins::Skip { reason: "loaded once, for the file" },
        Some(&src.dir),
        crate::files::allowed_paths(),
    );
    match checked.model {
        Some(m) => Ok(m),
        None => Err(Failure::Design { text, diagnostics: checked.diagnostics }),
    }
}

/// The cost statements of component `ci` of the one-track model `m`.
fn component_cost(m: &Model, ci: usize) -> (f64, bool) {
    let mut any = false;
    let mut sum = 0.0;
    for c in m.costs.iter().filter(|c| c.track == 0 && c.component == ci) {
        any = true;
        sum += c.per_metre;
    }
    (sum, any)
}

fn prepare(src: &Source, model: &Model, ti: usize) -> Result<Prepared, Failure> {
    let choices: Vec<usize> = (0..model.choices.len()).filter(|&i| model.choices[i].track == ti).collect();
    let counts: Vec<usize> = choices.iter().map(|&i| model.choices[i].values.len().max(1)).collect();
    let mut strides = vec![1u64; counts.len()];
    for j in (0..counts.len().saturating_sub(1)).rev() {
        strides[j] = strides[j + 1].saturating_mul(counts[j + 1] as u64);
    }
    let designs = counts.iter().fold(1u64, |a, &c| a.saturating_mul(c as u64));
    let excitations: Vec<String> = model.excitations.iter().filter(|e| e.track == ti).map(|e| e.name.clone()).collect();
    let texts = |designs| Prepared {
        ti,
        choices: choices.clone(),
        counts: counts.clone(),
        strides: strides.clone(),
        designs,
        mode: Mode::Texts,
        texts: None,
        cont: None,
        excitations: excitations.clone(),
    };
    let zeros = vec![0; choices.len()];
    let m0 = check_design(src, model, ti, &zeros)?;
    let rough = m0.excitations.iter().any(|e| matches!(e.kind, ExcitationKind::Roughness { .. }));
    let t0 = &m0.tracks[0];
    if rough || m0.limits.is_empty() {
        return Ok(texts(designs));
    }
    // One scorer per receiver and excitation, from the same floor spectra.
    let excited: Vec<Option<&tvl_parser::ir::Excitation>> = {
        let e: Vec<_> = m0.excitations.iter().filter(|e| e.track == 0).map(Some).collect();
        if e.is_empty() {
            vec![None]
        } else {
            e
        }
    };
    let mut scorers = Vec::with_capacity(m0.limits.len() * excited.len());
    let mut criteria = Vec::with_capacity(m0.limits.len());
    for limit in &m0.limits {
        for e in &excited {
            match Scorer::new(t0, &m0.transfers[limit.transfer], *e) {
                Ok(s) => scorers.push(s),
                Err(_) => return Ok(texts(designs)),
            }
        }
        match Criterion::new(limit, scorers[scorers.len() - 1].bands()) {
            Some(c) => criteria.push(c),
            None => return Ok(texts(designs)),
        }
    }
    // The choices of each component, chain order.
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (j, &ci) in choices.iter().enumerate() {
        match choice_component(model, ci) {
            Some(c) => groups.entry(c).or_default().push(j),
            None => return Ok(texts(designs)),
        }
    }
    let same = |a: &Component, b: &Component| a.name == b.name && a.kind == b.kind;
    let (total0, priced0) = (m0.track_cost(0).unwrap_or(0.0), m0.track_cost(0).is_some());
    let mut priced = priced0;
    let mut fixed_cost = total0;
    let mut slots = Vec::new();
    let mut infos = Vec::new();
    let mut slot_components = Vec::new();
    for (&comp, positions) in &groups {
        slot_components.push(comp);
        let n: usize = positions.iter().map(|&j| counts[j]).product();
        let mut alternatives = Vec::with_capacity(n);
        let mut combos = Vec::with_capacity(n);
        let mut cost = Vec::with_capacity(n);
        let mut index = Vec::with_capacity(n);
        let (base_cost, _) = component_cost(&m0, comp);
        fixed_cost -= base_cost;
        for k in 0..n {
            let mut combo = vec![0; positions.len()];
            let mut rest = k;
            for (q, &j) in positions.iter().enumerate().rev() {
                combo[q] = rest % counts[j];
                rest /= counts[j];
            }
            let m = if k == 0 {
                None
            } else {
                let mut idx = zeros.clone();
                for (q, &j) in positions.iter().enumerate() {
                    idx[j] = combo[q];
                }
                Some(check_design(src, model, ti, &idx)?)
            };
            let mv = m.as_ref().unwrap_or(&m0);
            let t = &mv.tracks[0];
            // The alternative stands alone only if nothing else changed with it.
            let alone = t.components.len() == t0.components.len()
                && t.components.iter().zip(&t0.components).enumerate().all(|(i, (a, b))| i == comp || same(a, b))
                && t.spread == t0.spread
                && t.loads.len() == t0.loads.len()
                && t.loads
                    .iter()
                    .zip(&t0.loads)
                    .all(|(a, b)| a.amplitude == b.amplitude && a.phase == b.phase && a.component == b.component)
                && mv.costs.iter().filter(|c| c.component != comp).map(|c| (c.component, c.per_metre)).eq(m0
                    .costs
                    .iter()
                    .filter(|c| c.component != comp)
                    .map(|c| (c.component, c.per_metre)))
                && mv.excitations == m0.excitations
                && t.grid.same_points(&t0.grid)
                && t.bands == t0.bands;
            if !alone {
                return Ok(texts(designs));
            }
            let (c, any) = component_cost(mv, comp);
            priced |= any;
            cost.push(c);
            index.push(positions.iter().zip(&combo).map(|(&j, &v)| strides[j] * v as u64).sum());
            alternatives.push(t.components[comp].clone());
            combos.push(combo);
        }
        slots.push(Slot { component: comp, alternatives });
        infos.push(SlotInfo { positions: positions.clone(), combos, cost, index });
    }
    let space = match Space::new(t0.clone(), slots) {
        Ok(s) => s,
        Err(_) => return Ok(texts(designs)),
    };
    let hz: Vec<f64> = (0..t0.grid.len()).map(|i| t0.grid.frequency(i)).collect();
    let slot_counts: Vec<usize> = infos.iter().map(|i| i.combos.len()).collect();
    let requirements = match crate::requirements::Tables::new(&m0, 0, &space, &slot_components, &slot_counts, &hz) {
        Ok(r) => r,
        Err(e) => return Err(design_failure(src, model, &texts(designs), &zeros, e)),
    };
    let shared = Shared {
        space,
        scorers,
        criteria,
        excitations: excited.len(),
        excitations_named: excited[0].is_some(),
        hz,
        slots: infos,
        fixed_cost,
        priced,
        requirements,
    };
    Ok(Prepared {
        ti,
        choices,
        counts,
        strides,
        designs,
        mode: Mode::Shared(Box::new(shared)),
        texts: None,
        cont: None,
        excitations,
    })
}

/// The work of the shared search of track `ti` from the file as checked,
/// before any alternative is (element-frequencies, as
/// [`Space::work`] counts them): per level of the design tree (the chosen
/// components in chain order), its tree nodes times the rows of its segment.
fn shared_work(model: &Model, ti: usize) -> f64 {
    let t = &model.tracks[ti];
    let mut groups: BTreeMap<usize, (f64, usize)> = BTreeMap::new();
    for (i, c) in model.choices.iter().enumerate().filter(|(_, c)| c.track == ti) {
        let Some(comp) = choice_component(model, i) else { continue };
        let e = groups.entry(comp).or_insert((1.0, 0));
        e.0 *= c.values.len().max(1) as f64;
        if c.alternatives.is_some() {
            let most = c.values_text.iter().map(|s| tvl_parser::budget::statement_elements(s)).max().unwrap_or(0);
            e.1 = e.1.max(most);
        }
    }
    let added = |c: usize| {
        let next = t.components.get(c + 1).map_or(t.nodes.len() - 1, |n| n.node);
        next - t.components[c].node
    };
    let mut cuts: Vec<usize> = groups.keys().copied().collect();
    if cuts.first() != Some(&0) {
        cuts.insert(0, 0);
    }
    let (mut nodes, mut total) = (1.0, 0.0);
    for (k, &c0) in cuts.iter().enumerate() {
        let c1 = cuts.get(k + 1).copied().unwrap_or(t.components.len());
        let (n, alt) = groups.get(&c0).copied().unwrap_or((1.0, 0));
        nodes *= n;
        let rows: usize = (c0..c1).map(|c| if c == c0 { added(c).max(alt) } else { added(c) }).sum();
        total += nodes * rows.max(1) as f64;
    }
    (total + nodes) * t.grid.len() as f64
}

/// The bytes of memory the machine has free (Linux: `MemAvailable`), or the
/// command line's memory limit where that cannot be read.
fn available_memory() -> f64 {
    #[cfg(target_os = "linux")]
    {
        if let Ok(text) = std::fs::read_to_string("/proc/meminfo") {
            for line in text.lines() {
                if let Some(rest) = line.strip_prefix("MemAvailable:") {
                    if let Some(kb) = rest.trim().strip_suffix("kB").and_then(|k| k.trim().parse::<f64>().ok()) {
                        return kb * 1024.0;
                    }
                }
            }
        }
    }
    tvl_parser::budget::Limits::CLI.memory
}

/// Estimated seconds and bytes of a prepared search on `threads` cores.
fn estimate(p: &Prepared, model: &Model, keep: Keep, threads: usize) -> (f64, f64) {
    let t = &model.tracks[p.ti];
    let frequencies = t.grid.len() as f64;
    let n = p.designs as f64;
    let (seconds, bytes) = match &p.mode {
        Mode::Shared(s) => {
            let work = s.space.work(t.grid.len());
            let rows = s.space.base().nodes.len() as f64;
            (work / (SEARCH_SPEED_PER_CORE * threads as f64), threads as f64 * rows * frequencies * 96.0)
        }
        Mode::Texts => {
            let d = tvl_parser::budget::designs(model, p.ti);
            let work = d.element_frequencies / (tvl_parser::budget::SPEED_PER_CORE * threads as f64);
            (work + n * CHECK_SECONDS / threads as f64, threads as f64 * (d.max_elements as f64 + 1.0) * 4000.0)
        }
    };
    let kept = if keep.all { n * DESIGN_BYTES } else { 0.0 };
    (seconds, bytes + kept)
}

fn duration(seconds: f64) -> String {
    if seconds < 1.0 {
        "under 1 s".into()
    } else if seconds < 120.0 {
        format!("about {:.0} s", seconds)
    } else if seconds < 7200.0 {
        format!("about {:.0} min", seconds / 60.0)
    } else {
        format!("about {:.1} h", seconds / 3600.0)
    }
}

/// The search with what to keep; `progress(done, total, estimate)`.
pub fn search_with(
    src: &Source,
    model: &Model,
    keep: Keep,
    progress: &(dyn Fn(u64, u64, &str) + Sync),
) -> Result<Outcome, Failure> {
    let limit = model.limits.first().and_then(|l| l.level_dba).unwrap_or(f64::NAN);
    let threads = rayon::current_num_threads().max(1);
    // Per track: prepared, or (with a range) its index, searched below.
    let mut plans: Vec<Result<Prepared, usize>> = Vec::new();
    let (mut seconds, mut bytes, mut total) = (0.0, 0.0, 0u64);
    for ti in 0..model.tracks.len() {
        if continuous::has_range(model, ti) {
            // Refuse on the most trials the search may make, bisection included.
            let em = continuous::estimate_model(model, ti);
            let d = tvl_parser::budget::designs(&em, ti);
            let count = d.count.map_or(u64::MAX, |c| c as u64);
            let rounds = continuous::trials_per_design(model, ti) as f64;
            let alternatives: usize =
                model.choices.iter().filter(|c| c.track == ti && c.range.is_none()).map(|c| c.values.len()).sum();
            seconds += shared_work(&em, ti) / (SEARCH_SPEED_PER_CORE * threads as f64)
                + rounds * (alternatives + 1) as f64 * CHECK_SECONDS;
            let rows = model.tracks[ti].nodes.len() as f64 * model.tracks[ti].grid.len() as f64;
            bytes += threads as f64 * rows * 96.0 + if keep.all { count as f64 * DESIGN_BYTES } else { 0.0 };
            if count == u64::MAX || seconds > MAX_SECONDS || bytes > available_memory() {
                return Err(Failure::Refused(refusal(src, &em, ti, count, seconds, bytes)));
            }
            total = total.saturating_add(count);
            plans.push(Err(ti));
            continue;
        }
        // Refuse on the counts before checking any alternative.
        let d = tvl_parser::budget::designs(model, ti);
        let count = d.count.map_or(u64::MAX, |c| c as u64);
        let rough = shared_work(model, ti) / (SEARCH_SPEED_PER_CORE * threads as f64);
        if count == u64::MAX || rough > MAX_SECONDS {
            return Err(Failure::Refused(refusal(src, model, ti, count, rough, 0.0)));
        }
        let p = prepare(src, model, ti)?;
        let (s, b) = estimate(&p, model, keep, threads);
        seconds += s;
        bytes += b;
        total = total.saturating_add(p.designs);
        if seconds > MAX_SECONDS || bytes > available_memory() {
            return Err(Failure::Refused(refusal(src, model, ti, p.designs, seconds, bytes)));
        }
        plans.push(Ok(p));
    }
    let est = duration(seconds);
    let stride = total.div_ceil(PLOT_SAMPLE).max(1);
    let done = std::sync::atomic::AtomicU64::new(0);
    let mut sinks = Vec::new();
    let mut order = 0u64;
    let mut prepared = Vec::new();
    let mut reports = Vec::new();
    for plan in plans {
        let base = done.load(std::sync::atomic::Ordering::Relaxed);
        let tick = |n: u64| progress(base + n, total, &est);
        let (p, sink) = match plan {
            Ok(p) => {
                let bands = model.tracks[p.ti].bands.numbers().count();
                let sink = match &p.mode {
                    Mode::Shared(s) => shared_search(src, model, &p, s, keep, stride, bands, order, &tick)?,
                    Mode::Texts => text_search(src, model, &p, keep, stride, order, &tick)?,
                };
                (p, sink)
            }
            Err(ti) => {
                let (p, sink, report) = continuous::search(src, model, ti, keep, stride, order, &tick)?;
                reports.push(report);
                (p, sink)
            }
        };
        done.fetch_add(p.designs, std::sync::atomic::Ordering::Relaxed);
        order += p.designs;
        sinks.push(sink);
        prepared.push(p);
    }
    let sink = sinks.into_iter().reduce(Sink::merge).unwrap_or_else(|| Sink::new(keep, stride, 0));
    let design = |r: &Rec| to_design(src, model, &prepared, &sink.seen, r);
    let mut sample: Vec<Rec> = sink.sample.clone();
    sample.sort_by_key(|r| r.order);
    let all = sink.all.as_ref().map(|a| {
        let mut a = a.clone();
        a.sort_by_key(|r| r.order);
        a.iter().map(design).collect()
    });
    let cheapest = sink.shortlist.first().map(design);
    let optimum = sink.shortlist.first().or(sink.front.last()).copied();
    let sensitivity = match optimum {
        Some(r) => sensitivity(src, model, &prepared, &r)?,
        None => Vec::new(),
    };
    let receivers = model
        .limits
        .iter()
        .map(|l| ReceiverLimit {
            receiver: l.name.clone(),
            transfer: model.transfers[l.transfer].name.clone(),
            transfer_method: model.transfers[l.transfer].method.as_str().to_string(),
            limit_dba: l.level_dba,
            band_limits: l.bands.iter().map(|&(n, v)| (tvl_parser::ir::Bands::nominal(n), v)).collect(),
            safety_margin_db: l.margin_db,
        })
        .collect();
    Ok(Outcome {
        limit_dba: limit,
        receivers,
        several_excitations: (0..model.tracks.len())
            .any(|ti| model.excitations.iter().filter(|e| e.track == ti).count() > 1),
        designs: sink.count,
        compliant: sink.compliant,
        cheapest,
        shortlist: sink.shortlist.iter().map(design).collect(),
        pareto: sink.front.iter().map(design).collect(),
        all,
        sample: sample.iter().filter_map(|r| Some((r.cost?, r.level))).collect(),
        broken: sample.iter().filter(|r| !r.pass && r.exceed <= 0.0).filter_map(|r| Some((r.cost?, r.level))).collect(),
        broken_exceedance: sample
            .iter()
            .filter(|r| !r.pass && r.exceed <= 0.0)
            .filter_map(|r| Some((r.cost?, r.exceed)))
            .collect(),
        sample_exceedance: sample.iter().filter_map(|r| Some((r.cost?, r.exceed))).collect(),
        sensitivity,
        continuous: reports,
        requirements: model.requirements.iter().map(|r| r.text.clone()).collect(),
    })
}

fn refusal(src: &Source, model: &Model, ti: usize, designs: u64, seconds: f64, bytes: f64) -> Diagnostic {
    let t = &model.tracks[ti];
    let at = model
        .choices
        .iter()
        .find(|c| c.track == ti)
        .map_or_else(|| src.checked.span_of(t.source), |c| src.checked.span_of(c.source));
    let shown = if designs == u64::MAX { "more than 1.8e19".to_string() } else { designs.to_string() };
    let (what, label) = if seconds > MAX_SECONDS || designs == u64::MAX {
        (
            format!("{} on {} cores, more than the limit of 1 h", duration(seconds), rayon::current_num_threads()),
            "too much work",
        )
    } else {
        (
            format!(
                "{} of memory, more than the {} the machine has free",
                tvl_parser::budget::bytes(bytes),
                tvl_parser::budget::bytes(available_memory())
            ),
            "too much memory",
        )
    };
    Diagnostic::new(
        Code::TooLarge,
        at,
        format!(
            "optimizing track `{}`: {shown} designs of up to {} nodes × {} frequencies would take {what}",
            t.name,
            t.nodes.len(),
            t.grid.len()
        ),
    )
    .with_label(label)
    .with_help(
        "tvl optimize searches exhaustively and does not sample: drop alternatives, use a coarser grid \
         (it finds the design; check it finely), or split the file",
    )
}

/// The value indices (per choice of the track) of design `index`.
fn indices(p: &Prepared, index: u64) -> Vec<usize> {
    p.counts.iter().zip(&p.strides).map(|(&c, &s)| ((index / s) % c as u64) as usize).collect()
}

/// The safety margins of the receivers, file order.
fn safety(model: &Model) -> Vec<f64> {
    model.limits.iter().map(|l| l.margin_db).collect()
}

fn to_design(src: &Source, model: &Model, prepared: &[Prepared], seen: &[Seen], r: &Rec) -> Design {
    let p = prepared.iter().find(|p| p.ti == r.track).expect("a prepared track");
    let n = model.limits.len();
    let seen: &[Seen] = if r.seen == NOT_SEEN { &[] } else { &seen[r.seen..r.seen + n] };
    let (g, _, _) = govern(seen, &safety(model));
    let name = |e: u32| (e != LOADS).then(|| p.excitations[e as usize].clone());
    let receivers: Vec<DesignReceiver> = seen
        .iter()
        .zip(&model.limits)
        .map(|(x, l)| DesignReceiver {
            receiver: l.name.clone(),
            excitation: name(x.excitation),
            total_dba: x.level,
            margin_db: x.margin,
            pass: x.pass,
        })
        .collect();
    let idx = indices(p, r.index);
    let requirements = match &p.mode {
        Mode::Shared(s) => s.requirements.as_ref().map_or_else(Vec::new, |t| t.mets(&slot_picks(s, &idx), r.resonance)),
        // Only what the requirements need: a design checked and solved again.
        Mode::Texts if !model.requirements.iter().any(|q| q.track == p.ti) => Vec::new(),
        Mode::Texts => match &p.cont {
            Some(c) => evaluate(src, &c.evaluated(model), p.ti, &idx),
            None => evaluate(src, model, p.ti, &idx),
        }
        .map(|e| e.2)
        .unwrap_or_default(),
    };
    let choices = p
        .choices
        .iter()
        .zip(&idx)
        .enumerate()
        .map(|(j, (&ci, &v))| (model.choices[ci].parameter.clone(), p.value_text(model, j, v).to_string()))
        .collect();
    Design {
        track: model.tracks[r.track].name.clone(),
        index: r.index,
        choices,
        cost_per_m: r.cost,
        total_dba: r.level,
        margin_db: seen.get(g).map_or(f64::NAN, |x| x.margin),
        pass: r.pass,
        requirements,
        receiver: model.limits.get(g).map_or(String::new(), |l| l.name.clone()),
        excitation: seen.get(g).and_then(|x| name(x.excitation)),
        exceedance_db: r.exceed,
        receivers,
    }
}

/// The slot picks of the design with value indices `idx`.
fn slot_picks(s: &Shared, idx: &[usize]) -> Vec<usize> {
    s.slots
        .iter()
        .map(|info| {
            info.combos
                .iter()
                .position(|c| info.positions.iter().zip(c).all(|(&j, &v)| idx[j] == v))
                .expect("every combination is an alternative")
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn shared_search(
    src: &Source,
    model: &Model,
    p: &Prepared,
    s: &Shared,
    keep: Keep,
    stride: u64,
    bands: usize,
    order: u64,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Sink, Failure> {
    let safety = safety(model);
    let receivers = s.criteria.len();
    let sinks = search::search(
        &s.space,
        &s.hz,
        || Sink::new(keep, stride, bands),
        |sink: &mut Sink, picks, floor| {
            let mut cost = s.fixed_cost;
            let mut index = 0;
            for (info, &k) in s.slots.iter().zip(picks) {
                cost += info.cost[k];
                index += info.index[k];
            }
            let mut levels = std::mem::take(&mut sink.levels);
            let mut cur = std::mem::take(&mut sink.cur);
            cur.resize(receivers, Seen { level: f64::NAN, margin: f64::NAN, pass: false, excitation: LOADS });
            s.judge(floor, &mut levels, &mut cur);
            let (g, exceed, pass) = govern(&cur, &safety);
            let level = cur[g].level;
            sink.levels = levels;
            let (resonance, met) = match &s.requirements {
                Some(t) => {
                    let f = t.resonance(floor);
                    (f, t.pass(picks, f))
                }
                None => (f64::NAN, true),
            };
            sink.cur = cur;
            sink.offer(Rec {
                track: p.ti,
                order: order + index,
                index,
                cost: s.priced.then_some(cost),
                level,
                pass: pass && met,
                exceed,
                seen: NOT_SEEN,
                resonance,
            });
        },
        tick,
    );
    match sinks {
        Ok(v) => Ok(v.into_iter().reduce(Sink::merge).unwrap_or_else(|| Sink::new(keep, stride, bands))),
        Err(e) => {
            // Report the design as its own text, the way `tvl solve` would.
            let idx: Vec<usize> = s.slots.iter().zip(&e.picks).fold(vec![0; p.choices.len()], |mut idx, (info, &k)| {
                for (&j, &v) in info.positions.iter().zip(&info.combos[k]) {
                    idx[j] = v;
                }
                idx
            });
            Err(design_failure(src, model, p, &idx, e.error))
        }
    }
}

/// A design the shared search could not solve, reported as its own text
/// (checked and solved the way `tvl solve` would, so that the diagnostic
/// points at the design's statements).
fn design_failure(src: &Source, model: &Model, p: &Prepared, idx: &[usize], error: tvl_solver::SolveError) -> Failure {
    match evaluate(src, model, p.ti, idx) {
        Err((text, diagnostics)) => Failure::Design { text, diagnostics },
        Ok(_) => {
            let text = design_text(src, model, p.ti, idx);
            let at = tvl_parser::Span::new(0, 0);
            Failure::Design { text, diagnostics: vec![Diagnostic::new(Code::Structure, at, error.to_string())] }
        }
    }
}

fn text_search(
    src: &Source,
    model: &Model,
    p: &Prepared,
    keep: Keep,
    stride: u64,
    order: u64,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Sink, Failure> {
    let bands = model.tracks[p.ti].bands.numbers().count();
    let safety = safety(model);
    let done = std::sync::atomic::AtomicU64::new(0);
    (0..p.designs)
        .into_par_iter()
        .try_fold(
            || Sink::new(keep, stride, bands),
            |mut sink, index| {
                let idx = indices(p, index);
                let (cost, seen, met) = evaluate(src, model, p.ti, &idx)
                    .map_err(|(text, diagnostics)| Failure::Design { text, diagnostics })?;
                let (g, exceed, pass) = govern(&seen, &safety);
                let pass = pass && met.iter().all(|m| m.pass);
                let level = seen.get(g).map_or(f64::NAN, |x| x.level);
                sink.cur = seen;
                sink.offer(Rec {
                    track: p.ti,
                    order: order + index,
                    index,
                    cost,
                    level,
                    pass,
                    exceed,
                    seen: NOT_SEEN,
                    resonance: f64::NAN,
                });
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if n.is_multiple_of(64) {
                    tick(n);
                }
                Ok(sink)
            },
        )
        .try_reduce(|| Sink::new(keep, stride, bands), |a, b| Ok(a.merge(b)))
}

/// For each choice of the optimum's track, every value with the others at the optimum.
fn sensitivity(src: &Source, model: &Model, prepared: &[Prepared], r: &Rec) -> Result<Vec<Sensitivity>, Failure> {
    let p = prepared.iter().find(|p| p.ti == r.track).expect("a prepared track");
    let safety = safety(model);
    let at = indices(p, r.index);
    if p.cont.is_some() {
        return continuous::sensitivity(src, model, p, &at);
    }
    let mut out = Vec::new();
    for (j, &ci) in p.choices.iter().enumerate() {
        let c = &model.choices[ci];
        let mut values = Vec::with_capacity(c.values_text.len());
        let mut results: Vec<(Option<f64>, f64, bool)> = Vec::with_capacity(p.counts[j]);
        match &p.mode {
            Mode::Shared(s) => {
                // The designs of this choice's values, the others at the
                // optimum: a small space of its own, searched the shared way.
                let opt = slot_picks(s, &at);
                let mut keep: Vec<Vec<usize>> = opt.iter().map(|&k| vec![k]).collect();
                let (slot, q) = s
                    .slots
                    .iter()
                    .enumerate()
                    .find_map(|(k, info)| info.positions.iter().position(|&x| x == j).map(|q| (k, q)))
                    .expect("every choice is in a slot");
                let info = &s.slots[slot];
                keep[slot] = (0..p.counts[j])
                    .map(|v| {
                        info.combos
                            .iter()
                            .position(|c| {
                                c.iter()
                                    .enumerate()
                                    .all(|(x, &cv)| if x == q { cv == v } else { cv == info.combos[opt[slot]][x] })
                            })
                            .expect("every combination is an alternative")
                    })
                    .collect();
                let space = s.space.restricted(&keep).expect("a restriction of a valid space");
                let found = search::search(
                    &space,
                    &s.hz,
                    Vec::new,
                    |out: &mut Vec<(usize, Option<f64>, f64, bool)>, picks, floor| {
                        let mut levels = vec![0.0; s.scorers[0].bands().len()];
                        let none = Seen { level: f64::NAN, margin: f64::NAN, pass: false, excitation: LOADS };
                        let mut seen = vec![none; s.criteria.len()];
                        s.judge(floor, &mut levels, &mut seen);
                        let (g, _, pass) = govern(&seen, &safety);
                        let level = seen[g].level;
                        let cost = s.fixed_cost
                            + s.slots
                                .iter()
                                .zip(picks)
                                .enumerate()
                                .map(|(k, (i, &pk))| i.cost[keep[k][pk]])
                                .sum::<f64>();
                        let met = s.requirements.as_ref().is_none_or(|t| {
                            let full: Vec<usize> = picks.iter().enumerate().map(|(k, &pk)| keep[k][pk]).collect();
                            t.pass(&full, t.resonance(floor))
                        });
                        out.push((picks[slot], s.priced.then_some(cost), level, pass && met));
                    },
                    &|_| {},
                )
                .map_err(|e| {
                    let mut idx = at.clone();
                    idx[j] = e.picks[slot];
                    design_failure(src, model, p, &idx, e.error)
                })?;
                let mut all: Vec<(usize, Option<f64>, f64, bool)> = found.into_iter().flatten().collect();
                all.sort_by_key(|x| x.0);
                results.extend(all.into_iter().map(|x| (x.1, x.2, x.3)));
            }
            Mode::Texts => {
                for v in 0..p.counts[j] {
                    let mut idx = at.clone();
                    idx[j] = v;
                    let (cost, seen, met) = evaluate(src, model, p.ti, &idx)
                        .map_err(|(text, diagnostics)| Failure::Design { text, diagnostics })?;
                    let (g, _, pass) = govern(&seen, &safety);
                    let pass = pass && met.iter().all(|m| m.pass);
                    results.push((cost, seen.get(g).map_or(f64::NAN, |x| x.level), pass));
                }
            }
        }
        for (v, (cost, level, pass)) in results.into_iter().enumerate() {
            values.push(SensitivityValue {
                value: c.values_text[v].clone(),
                cost_per_m: cost,
                total_dba: level,
                pass,
                optimum: v == at[j],
            });
        }
        out.push(Sensitivity::of(&model.tracks[p.ti].name, &c.parameter, values));
    }
    Ok(out)
}

/// What a design is checked as: the file's text with design `idx` of track
/// `ti` written in, every `choose` line removed, and without the other
/// tracks, the `compare` statements and the `sweep` statements, so that a design
/// costs the check of its own track, not of the whole file (its track is
/// then the model's first).
pub fn design_text(src: &Source, model: &Model, ti: usize, idx: &[usize]) -> String {
    use tvl_parser::syntax::{Item, StmtKind};
    let mut cut: Vec<(usize, usize)> = Vec::new();
    let mut track = 0;
    for item in &src.checked.tree.items {
        match item {
            Item::Track(b) => {
                if track != ti {
                    cut.push((b.header.start, b.close.map_or(src.text.len(), |c| c.end)));
                } else {
                    for inner in &b.body {
                        if let Item::Stmt(st) = inner {
                            if matches!(st.kind, StmtKind::Sweep { .. }) {
                                cut.push((st.span.start, st.span.end));
                            }
                        }
                    }
                }
                track += 1;
            }
            Item::Stmt(st) if matches!(st.kind, StmtKind::Compare { .. }) => cut.push((st.span.start, st.span.end)),
            Item::Stmt(_) => {}
        }
    }
    let inside = |a: usize, b: usize| cut.iter().any(|&(s, e)| s <= a && b <= e);
    let mut edits: Vec<(usize, usize, String)> =
        variant_edits(src, model, ti, idx).into_iter().filter(|e| !inside(e.0, e.1)).collect();
    edits.extend(cut.iter().map(|&(a, b)| (a, b, String::new())));
    apply(&src.text, edits)
}

/// Applies (start, end, replacement) edits that do not overlap, from the back.
fn apply(text: &str, mut edits: Vec<(usize, usize, String)>) -> String {
    edits.sort_by_key(|e| std::cmp::Reverse((e.0, e.1)));
    let mut out = text.to_string();
    for (a, b, r) in edits {
        out.replace_range(a..b, &r);
    }
    out
}

/// The edits that write design `idx` of track `ti` in and remove every `choose` line.
fn variant_edits(src: &Source, model: &Model, ti: usize, idx: &[usize]) -> Vec<(usize, usize, String)> {
    // (start, end, replacement), applied from the back.
    let mut edits: Vec<(usize, usize, String)> = Vec::new();
    for c in &model.choices {
        let also = c.alternatives.iter().flat_map(|a| a.also.iter());
        for id in std::iter::once(&c.source).chain(also) {
            let s = src.checked.span_of(*id);
            edits.push((s.start, s.end, String::new()));
        }
    }
    for (j, c) in model.choices.iter().filter(|c| c.track == ti).enumerate() {
        let t = src.checked.span_of(c.target);
        if let Some(alt) = &c.alternatives {
            // A whole component: its statement, and its own cost if it has one.
            edits.push((t.start, t.end, c.values_text[idx[j]].clone()));
            if let Some(cost) = &alt.costs[idx[j]] {
                let at = src.checked.span_of(alt.cost_target);
                let cost = if alt.cost_replace { cost.clone() } else { format!("\n  {cost}") };
                edits.push((at.start, at.end, cost));
            }
            continue;
        }
        let param = c.parameter.split('.').nth(1).unwrap_or("");
        let text = format!("{param}={}", c.values_text[idx[j]]);
        // The value's own price, in place of the component's `cost` (pushed
        // first: an insertion at the statement's end then lands after the
        // parameter inserted there, edits being applied from the back).
        if let Some(prices) = &c.prices {
            if let Some(cost) = &prices.costs[idx[j]] {
                let at = src.checked.span_of(prices.cost_target);
                let cost = if prices.cost_replace { cost.clone() } else { format!("\n  {cost}") };
                edits.push((at.start, at.end, cost));
            }
        }
        edits.push((t.start, t.end, if c.replace { text } else { format!(" {text}") }));
    }
    edits
}

/// One design checked and solved as its own text: its cost, every
/// receiver's verdict (file order) and its requirements (it passes when
/// every receiver passes and every requirement is met).
#[allow(clippy::type_complexity)]
fn evaluate(
    src: &Source,
    model: &Model,
    ti: usize,
    idx: &[usize],
) -> Result<(Option<f64>, Vec<Seen>, Vec<crate::requirements::Met>), (String, Vec<Diagnostic>)> {
    let text = design_text(src, model, ti, idx);
    // The registry already holds the kinds of the file's plugins.
    let checked = tvl_parser::check_with(
        &text,
        &src.checked.registry,
        Plugins::Skip { reason: "loaded once, for the file" },
        Some(&src.dir),
        crate::files::allowed_paths(),
    );
    let Some(m) = checked.model.as_ref() else {
        return Err((text, checked.diagnostics));
    };
    // The design text holds track `ti` alone: a model of that one track.
    debug_assert_eq!(m.tracks.len(), 1);
    let mut one = m.clone();
    one.comparisons.clear();
    one.sweeps.clear();
    one.choices.clear();
    let full = one.excitations.iter().any(|e| matches!(e.kind, ExcitationKind::Roughness { .. }));
    let options = tvl_solver::SolveOptions { threads: std::num::NonZeroUsize::MIN };
    let solved = if full { tvl_solver::solve_model(&one) } else { tvl_solver::solve_model_bands(&one, options) };
    let sol = match solved {
        Ok(s) => s,
        // The one mapping of solve errors to diagnostics that `tvl solve` uses.
        Err(e) => return Err((text, vec![solve_error::diagnostic(&checked, &e)])),
    };
    let met = match crate::requirements::of_track(&one, 0) {
        Ok(m) => m,
        Err(e) => return Err((text, vec![solve_error::diagnostic(&checked, &e)])),
    };
    let names: Vec<&str> = one.excitations.iter().filter(|e| e.track == 0).map(|e| e.name.as_str()).collect();
    let seen = tvl_solver::levels::assess_model(&one, &sol)
        .iter()
        .map(|report| {
            let a = &report.tracks[0];
            let excitation =
                a.excitation.as_deref().and_then(|n| names.iter().position(|x| *x == n)).map_or(LOADS, |i| i as u32);
            Seen { level: a.levels.total_dba, margin: a.margin_db, pass: a.pass, excitation }
        })
        .collect();
    Ok((one.track_cost(0), seen, met))
}
