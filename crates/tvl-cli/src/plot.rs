//! `tvl plot`: check, solve and draw one figure of a file as SVG — the
//! accelerations at the interfaces of a track (the paper's Fig. 5(a)), the
//! insertion losses of its comparisons (Figs. 5(b), 6, 7) or the floor velocity
//! levels of its tracks.
//!
//! Frequency is on a log axis over the grid's range. Text is written as SVG
//! `<text>` in a generic sans-serif family, so no font library is needed.

use std::ops::Range;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use tvl_parser::ir::Bands;
use tvl_solver::{ComparisonSolution, ModelSolution, TrackSolution};

use crate::files;
use crate::output;

#[derive(Args, Debug)]
pub struct PlotArgs {
    /// The .tvl file to plot.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Write the SVG here (atomically: the old file or the new one, never half).
    #[arg(long, short, value_name = "PATH.svg")]
    pub output: PathBuf,
    /// The figure. Default: `insertion-loss` when the file has a `compare`,
    /// else `accelerations`.
    #[arg(long, value_enum, value_name = "WHAT")]
    pub what: Option<What>,
    /// `accelerations`: the track to draw (default: the first). `floor`: draw
    /// only this track. `insertion-loss`: only the comparisons this track is
    /// in (as the track or as the reference).
    #[arg(long, value_name = "NAME")]
    pub track: Option<String>,
    /// The insertion loss of `--what insertion-loss`: from the floor force
    /// (IL_F), from the floor acceleration (IL_a, which also counts the
    /// footprint), or both — IL_a solid and IL_F dashed, in the comparison's
    /// colour.
    #[arg(long, value_enum, default_value_t = Il::Both, value_name = "IL")]
    pub il: Il,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum What {
    /// |a| = ω²|U| at every node of one track, log scale, m/s² (Fig. 5(a));
    /// the rock node shows the floor acceleration a_t.
    Accelerations,
    /// Every comparison in dB: narrow-band curves and third-octave band
    /// values as steps (Figs. 5(b), 6, 7).
    InsertionLoss,
    /// Floor velocity level of every track, dB re 1e-9 m/s: narrow band and
    /// third-octave band values as steps.
    Floor,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Il {
    /// IL_F = 20 lg|F_R / F_T| (Figs. 5(b), 6).
    Force,
    /// IL_a = 20 lg|a_R / a_T| (eq. 8, Fig. 7).
    Acceleration,
    /// Both: IL_a solid, IL_F dashed.
    Both,
}

pub fn run(args: &PlotArgs, env: &crate::Env) -> u8 {
    if let Err(msg) = output::check_outputs(&[("--output", &args.output)], &[&args.file]) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    if let Some(ext) = args.output.extension() {
        if !ext.eq_ignore_ascii_case("svg") {
            eprintln!("tvl: `tvl plot` writes SVG only; name the output `….svg`, not `{}`", args.output.display());
            return 2;
        }
    }
    let src = match env.load_model(&args.file, "plotted") {
        Ok(s) => s,
        Err(code) => return code,
    };
    let model = src.checked.model.as_ref().expect("load_model returns a checked model");
    let what =
        args.what.unwrap_or(if model.comparisons.is_empty() { What::Accelerations } else { What::InsertionLoss });

    // Usage problems before the (possibly long) solve.
    let names: Vec<&str> = model.tracks.iter().map(|t| t.name.as_str()).collect();
    let track = match &args.track {
        None => None,
        Some(name) => match names.iter().position(|n| n == name) {
            Some(i) => Some(i),
            None => {
                eprintln!(
                    "tvl: {} has no track `{name}`; its tracks are: {}",
                    src.name,
                    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                );
                return 2;
            }
        },
    };
    if what == What::InsertionLoss {
        if model.comparisons.is_empty() {
            eprintln!(
                "tvl: {} has no `compare` statement, so no insertion loss to plot; try `--what accelerations` or `--what floor`",
                src.name
            );
            return 2;
        }
        if let Some(t) = track {
            if !model.comparisons.iter().any(|c| c.track == t || c.reference == t) {
                eprintln!("tvl: no `compare` in {} involves track `{}`", src.name, names[t]);
                return 2;
            }
        }
    }
    if what == What::Accelerations && model.tracks.is_empty() {
        eprintln!("tvl: {} has no track to plot", src.name);
        return 2;
    }

    if let Err(msg) = crate::solve::spectra_fit(model, "`tvl plot`") {
        eprintln!("tvl: {}: {msg}", src.name);
        return 2;
    }
    let solution = match tvl_solver::solve_model(model) {
        Ok(s) => s,
        Err(e) => {
            let d = crate::solve::solve_diagnostic(&src, &e);
            files::report(&src, std::slice::from_ref(&d));
            return 1;
        }
    };
    let file = Path::new(&src.name).file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or(src.name.clone());
    let figure = match what {
        What::Accelerations => accelerations(&solution.tracks[track.unwrap_or(0)], &file),
        What::InsertionLoss => insertion_loss(&solution, track, args.il, &file),
        What::Floor => floor(&solution, track, &file),
    };
    let svg = match render(&figure) {
        Ok(s) => s,
        Err(msg) => {
            eprintln!("tvl: cannot draw the figure: {msg}");
            return 2;
        }
    };
    match output::write_atomic(&args.output, |w| w.write_all(svg.as_bytes())) {
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("tvl: {msg}");
            2
        }
    }
}

// ---------------------------------------------------------------------------
// What a figure holds, independent of plotters

/// The Okabe–Ito palette (colour-blind safe) without its black, kept for the
/// rock floor, and with its yellow darkened to olive, which reads on white.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x99, 0x99, 0x33), // olive
];

/// The colour of the i-th curve, and whether it must be dashed to stay apart
/// from an earlier one of the same colour (past the palette's seven).
fn colour(i: usize) -> (RGBColor, bool) {
    (PALETTE[i % PALETTE.len()], (i / PALETTE.len()) % 2 == 1)
}

const KEY_GREY: RGBColor = RGBColor(0x55, 0x55, 0x55);

#[derive(Clone, Copy, Debug, PartialEq)]
struct Stroke {
    colour: RGBColor,
    width: u32,
    dashed: bool,
}

/// One curve in data coordinates (Hz, and the y quantity).
struct Series {
    stroke: Stroke,
    points: Vec<(f64, f64)>,
}

/// A legend line: a sample of the stroke and its text; `None` stroke is a heading.
struct LegendEntry {
    stroke: Option<Stroke>,
    text: String,
}

struct Figure {
    title: String,
    y_desc: String,
    /// Log y axis (values must be positive).
    y_log: bool,
    /// Put 0 inside the y range and draw it darker.
    zero_line: bool,
    /// The frequency range, Hz (the grids'); `None`: the data's.
    x_range: Option<(f64, f64)>,
    series: Vec<Series>,
    legend: Vec<LegendEntry>,
}

fn heading(text: impl Into<String>) -> LegendEntry {
    LegendEntry { stroke: None, text: text.into() }
}

fn entry(stroke: Stroke, text: impl Into<String>) -> LegendEntry {
    LegendEntry { stroke: Some(stroke), text: text.into() }
}

/// Third-octave band values as steps: a horizontal segment over each band's
/// edges centre·10^(±1/20) (docs/model.md, "Third-octave bands"), joined where bands meet.
fn band_steps(numbers: &[i32], values: &[f64]) -> Vec<(f64, f64)> {
    let mut pts = Vec::with_capacity(2 * numbers.len());
    for (&n, &v) in numbers.iter().zip(values) {
        let (lo, hi) = Bands::edges(n);
        if !v.is_finite() {
            // A gap: clip_polyline breaks the line at non-finite points.
            pts.push((lo, f64::NAN));
            continue;
        }
        pts.push((lo, v));
        pts.push((hi, v));
    }
    pts
}

/// The span of the tracks' frequency grids, Hz.
fn grid_range<'a>(tracks: impl IntoIterator<Item = &'a TrackSolution>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for t in tracks {
        for &f in &t.frequency_hz {
            if f.is_finite() && f > 0.0 {
                (lo, hi) = (lo.min(f), hi.max(f));
            }
        }
    }
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

fn accelerations(t: &TrackSolution, file: &str) -> Figure {
    let last = t.nodes.len().saturating_sub(1);
    let mut series = vec![];
    let mut legend = vec![heading("Interface (top to rock)")];
    for (j, node) in t.nodes.iter().enumerate() {
        let (c, dashed) = if j == last { (BLACK, false) } else { colour(j) };
        let stroke = Stroke { colour: c, width: 2, dashed };
        let points = if j == last {
            // The rock node: with rigid coupling U_N = 0, and the floor moves
            // with a_t = iω v_t (eq. 7); with a dashpot a_t = −ω² U_N.
            t.frequency_hz.iter().zip(&t.floor.acceleration).map(|(&f, a)| (f, a.norm())).collect()
        } else {
            t.frequency_hz
                .iter()
                .zip(&node.displacement)
                .map(|(&f, u)| {
                    let w = 2.0 * std::f64::consts::PI * f;
                    (f, w * w * u.norm())
                })
                .collect()
        };
        series.push(Series { stroke, points });
        let text = if j == last { format!("{} (rock)", node.name) } else { node.name.clone() };
        legend.push(entry(stroke, text));
    }
    Figure {
        title: format!("Accelerations at the interfaces — track {} ({file})", t.name),
        y_desc: "Acceleration |a| (m/s²)".into(),
        y_log: true,
        zero_line: false,
        x_range: grid_range([t]),
        series,
        legend,
    }
}

fn insertion_loss(sol: &ModelSolution, track: Option<usize>, il: Il, file: &str) -> Figure {
    let mut series = vec![];
    let mut legend = vec![heading("Track vs reference")];
    let shown = |c: &&ComparisonSolution| track.is_none_or(|t| c.track == t || c.reference == t);
    for (i, c) in sol.comparisons.iter().filter(shown).enumerate() {
        let (col, dashed_colour) = colour(i);
        let t = &sol.tracks[c.track];
        let mut quantities: Vec<(&[f64], &[f64], bool)> = vec![];
        if il != Il::Force {
            quantities.push((&c.il_acceleration_db, &c.bands.il_acceleration_db, false));
        }
        if il != Il::Acceleration {
            quantities.push((&c.il_force_db, &c.bands.il_force_db, il == Il::Both));
        }
        for (narrow, bands, dashed) in quantities {
            let dashed = dashed || dashed_colour;
            series.push(Series {
                stroke: Stroke { colour: col, width: 1, dashed },
                points: t.frequency_hz.iter().copied().zip(narrow.iter().copied()).collect(),
            });
            series.push(Series {
                stroke: Stroke { colour: col, width: 3, dashed },
                points: band_steps(&c.bands.layout.number, bands),
            });
        }
        let stroke = Stroke { colour: col, width: 3, dashed: dashed_colour };
        legend.push(entry(stroke, format!("{} vs {}", t.name, sol.tracks[c.reference].name)));
    }
    legend.push(heading("Line"));
    if il == Il::Both {
        legend.push(entry(Stroke { colour: KEY_GREY, width: 2, dashed: false }, "IL_a (floor acceleration)"));
        legend.push(entry(Stroke { colour: KEY_GREY, width: 2, dashed: true }, "IL_F (floor force)"));
    }
    legend.push(entry(Stroke { colour: KEY_GREY, width: 1, dashed: false }, "narrow band"));
    legend.push(entry(Stroke { colour: KEY_GREY, width: 3, dashed: false }, "third-octave bands"));
    let y_desc = match il {
        Il::Force => "Insertion loss IL_F (dB)",
        Il::Acceleration => "Insertion loss IL_a (dB)",
        Il::Both => "Insertion loss (dB)",
    };
    let what = match il {
        Il::Force => "Force insertion loss",
        Il::Acceleration => "Acceleration insertion loss",
        Il::Both => "Insertion loss",
    };
    let title = match track {
        Some(t) => format!("{what} — comparisons with track {} ({file})", sol.tracks[t].name),
        None => format!("{what} — {file}"),
    };
    let x_range = grid_range(sol.comparisons.iter().filter(|c| shown(c)).map(|c| &sol.tracks[c.track]));
    Figure { title, y_desc: y_desc.into(), y_log: false, zero_line: true, x_range, series, legend }
}

fn floor(sol: &ModelSolution, track: Option<usize>, file: &str) -> Figure {
    let mut series = vec![];
    let mut legend = vec![heading("Track")];
    let tracks: Vec<&TrackSolution> =
        sol.tracks.iter().enumerate().filter(|(i, _)| track.is_none_or(|t| t == *i)).map(|(_, t)| t).collect();
    for (i, t) in tracks.iter().enumerate() {
        let (col, dashed) = colour(i);
        let level = |v: f64| 20.0 * (v / 1e-9).log10();
        series.push(Series {
            stroke: Stroke { colour: col, width: 1, dashed },
            points: t.frequency_hz.iter().zip(&t.floor.velocity).map(|(&f, v)| (f, level(v.norm()))).collect(),
        });
        series.push(Series {
            stroke: Stroke { colour: col, width: 3, dashed },
            points: band_steps(&t.bands.layout.number, &t.bands.floor_velocity_db),
        });
        legend.push(entry(Stroke { colour: col, width: 3, dashed }, t.name.clone()));
    }
    legend.push(heading("Line"));
    legend.push(entry(Stroke { colour: KEY_GREY, width: 1, dashed: false }, "narrow band"));
    legend.push(entry(Stroke { colour: KEY_GREY, width: 3, dashed: false }, "third-octave bands"));
    let title = match track {
        Some(t) => format!("Floor velocity level — track {} ({file})", sol.tracks[t].name),
        None => format!("Floor velocity level — {file}"),
    };
    Figure {
        title,
        y_desc: "Floor velocity level L_v (dB re 10⁻⁹ m/s)".into(),
        y_log: false,
        zero_line: false,
        x_range: grid_range(tracks.iter().copied()),
        series,
        legend,
    }
}

// ---------------------------------------------------------------------------
// Axes

/// An axis in plot coordinates (log10 for log axes): its range, labelled ticks
/// and light grid lines.
#[derive(Clone, Debug)]
struct Axis {
    range: (f64, f64),
    ticks: Vec<f64>,
    light: Vec<f64>,
}

/// A linear coordinate with exactly our ticks (labels come from the mesh's
/// formatters).
impl Ranged for Axis {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let (a, b) = self.range;
        let t = (value - a) / (b - a);
        limit.0 + ((limit.1 - limit.0) as f64 * t).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.0..self.range.1
    }
}

/// The log frequency axis over `[lo, hi]` Hz: ticks at 1, 2, 5 × 10^k, light
/// lines at every integer × 10^k.
fn frequency_axis(lo: f64, hi: f64) -> Axis {
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo / 1.5, lo * 1.5) };
    let inside = |f: f64| f >= lo * (1.0 - 1e-9) && f <= hi * (1.0 + 1e-9);
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mut ticks = vec![];
    let mut light = vec![];
    for k in k0..=k1 {
        let d = 10f64.powi(k);
        for m in 1..10 {
            let f = m as f64 * d;
            if inside(f) {
                light.push(f);
                if matches!(m, 1 | 2 | 5) {
                    ticks.push(f);
                }
            }
        }
    }
    if ticks.len() < 3 {
        ticks = light.clone();
    }
    if ticks.len() < 2 {
        ticks = vec![lo, hi];
    }
    Axis {
        range: (lo.log10(), hi.log10()),
        ticks: ticks.iter().map(|f| f.log10()).collect(),
        light: light.iter().map(|f| f.log10()).collect(),
    }
}

/// Room left above and below the data, as a fraction of its span.
const PAD: f64 = 0.03;

/// A log y axis over `[lo, hi]` (positive, at most 12 decades below `hi`),
/// padded a little: ticks at the decades inside (every other past eight), or
/// at 1, 2, 5 × 10^k when fewer than two decades fall inside.
fn log_axis(lo: f64, hi: f64) -> Axis {
    let (l, h) = (lo.log10().max(hi.log10() - 12.0), hi.log10());
    let (l, h) = if h - l > 0.05 { (l, h) } else { (l - 0.5, h + 0.5) };
    let pad = PAD * (h - l);
    let (l, h) = (l - pad, h + pad);
    let decades: Vec<i32> = (l.ceil() as i32..=h.floor() as i32).collect();
    let every = if decades.len() > 9 { 2 } else { 1 };
    let top = decades.last().copied().unwrap_or(0);
    let mut ticks: Vec<f64> = decades.iter().filter(|&&k| (top - k) % every == 0).map(|&k| k as f64).collect();
    let mut light = vec![];
    for k in (l.floor() as i32)..=(h.ceil() as i32) {
        for m in 1..10 {
            let e = k as f64 + (m as f64).log10();
            if e >= l && e <= h {
                if decades.len() < 2 && matches!(m, 1 | 2 | 5) && !ticks.contains(&e) {
                    ticks.push(e);
                }
                if decades.len() <= 3 && m > 1 {
                    light.push(e);
                }
            }
        }
    }
    if ticks.len() < 2 {
        ticks = light.clone();
    }
    ticks.sort_by(f64::total_cmp);
    Axis { range: (l, h), ticks, light }
}

/// A linear axis over `[lo, hi]`, padded a little, with ticks every
/// 1, 2, 5 × 10^k and light lines halfway.
fn linear_axis(lo: f64, hi: f64) -> Axis {
    let (lo, hi) = if hi - lo > 1e-9 { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
    let pad = PAD * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    // The finest 1, 2, 5 × 10^k step that gives at most eleven ticks.
    let raw = (hi - lo) / 11.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|&s| s >= raw).unwrap_or(10.0 * mag);
    let (a, b) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    let ticks: Vec<f64> = (a..=b).map(|i| i as f64 * step).collect();
    let light = if ticks.len() <= 7 {
        (a - 1..=b).map(|i| (i as f64 + 0.5) * step).filter(|v| (lo..=hi).contains(v)).collect()
    } else {
        vec![]
    };
    Axis { range: (lo, hi), ticks, light }
}

/// A frequency tick label: 1, 2, 5, 10, 20, 0.5 …
fn frequency_label(x: f64) -> String {
    let f = 10f64.powf(x);
    let digits = (3 - f.log10().floor() as i32).max(0) as usize;
    let s = format!("{f:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A log tick label: 10^k with a superscript exponent, or m×10^k between
/// decades.
fn decade_label(e: f64) -> String {
    let k = e.floor() as i32;
    let m = 10f64.powf(e - k as f64).round() as i32;
    let (k, m) = if m >= 10 { (k + 1, 1) } else { (k, m) };
    let power = match k {
        0 => String::new(),
        1 => "10".into(),
        _ => {
            let sup: String = k
                .to_string()
                .chars()
                .map(|c| match c {
                    '-' => '⁻',
                    '0' => '⁰',
                    '1' => '¹',
                    '2' => '²',
                    '3' => '³',
                    '4' => '⁴',
                    '5' => '⁵',
                    '6' => '⁶',
                    '7' => '⁷',
                    '8' => '⁸',
                    _ => '⁹',
                })
                .collect();
            format!("10{sup}")
        }
    };
    match (m, power.is_empty()) {
        (1, true) => "1".into(),
        (1, false) => power,
        (m, true) => m.to_string(),
        (m, false) => format!("{m}×{power}"),
    }
}

fn linear_label(y: f64) -> String {
    let s = format!("{y:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// Split a polyline (plot coordinates) into the pieces inside `y ∈ [lo, hi]`,
/// breaking at non-finite points and cutting where it leaves the range.
fn clip_polyline(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = vec![];
    let mut cur: Vec<(f64, f64)> = vec![];
    let inside = |y: f64| (lo..=hi).contains(&y);
    let mut prev: Option<(f64, f64)> = None;
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            if cur.len() > 1 {
                pieces.push(std::mem::take(&mut cur));
            }
            cur.clear();
            prev = None;
            continue;
        }
        if let Some((px, py)) = prev {
            let cross = |yb: f64| (px + (x - px) * (yb - py) / (y - py), yb);
            match (inside(py), inside(y)) {
                (true, true) => cur.push((x, y)),
                (true, false) => {
                    cur.push(cross(if y > hi { hi } else { lo }));
                    if cur.len() > 1 {
                        pieces.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                }
                (false, true) => {
                    cur.push(cross(if py > hi { hi } else { lo }));
                    cur.push((x, y));
                }
                (false, false) => {
                    // Crossing the whole range from one side to the other.
                    if (py < lo && y > hi) || (py > hi && y < lo) {
                        let (a, b) = if py < lo { (lo, hi) } else { (hi, lo) };
                        pieces.push(vec![cross(a), cross(b)]);
                    }
                }
            }
        } else if inside(y) {
            cur.push((x, y));
        }
        prev = Some((x, y));
    }
    if cur.len() > 1 {
        pieces.push(cur);
    }
    pieces
}

// ---------------------------------------------------------------------------
// Drawing

const WIDTH: u32 = 900;
const HEIGHT: u32 = 560;
const FONT: &str = "sans-serif";
/// Legend font size, px.
const LEGEND_PX: u32 = 14;

/// A font of `px` pixels in the SVG (plotters writes size / 1.24).
fn font(px: u32) -> FontDesc<'static> {
    (FONT, px as f64 * 1.24).into_font()
}

/// A rough width of `text` in the legend font, px (the SVG has no metrics).
fn text_width(text: &str, px: u32) -> u32 {
    (text.chars().count() as f64 * px as f64 * 0.58).ceil() as u32
}

fn render(fig: &Figure) -> Result<String, String> {
    let mut svg = String::new();
    draw(fig, &mut svg).map_err(|e| e.to_string())?;
    Ok(svg)
}

fn draw(fig: &Figure, svg: &mut String) -> Result<(), Box<dyn std::error::Error>> {
    let map_y = |y: f64| {
        if fig.y_log {
            if y > 0.0 {
                y.log10()
            } else {
                f64::NAN
            }
        } else {
            y
        }
    };
    // Data ranges over every finite point.
    let (mut flo, mut fhi, mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in &fig.series {
        for &(f, y) in &s.points {
            if f.is_finite() && f > 0.0 && y.is_finite() {
                flo = flo.min(f);
                fhi = fhi.max(f);
                if !fig.y_log || y > 0.0 {
                    ylo = ylo.min(y);
                    yhi = yhi.max(y);
                }
            }
        }
    }
    if !flo.is_finite() {
        (flo, fhi) = (10.0, 500.0);
    }
    if !ylo.is_finite() {
        (ylo, yhi) = if fig.y_log { (1e-3, 1.0) } else { (0.0, 1.0) };
    }
    if fig.zero_line {
        (ylo, yhi) = (ylo.min(0.0), yhi.max(0.0));
    }
    // The frequency grid sets the x range; band edges are clipped to it.
    if let Some((lo, hi)) = fig.x_range {
        (flo, fhi) = (lo, hi);
    }
    let x = frequency_axis(flo, fhi);
    let y = if fig.y_log { log_axis(ylo, yhi) } else { linear_axis(ylo, yhi) };

    let legend_w = fig
        .legend
        .iter()
        .map(|e| text_width(&e.text, LEGEND_PX) + if e.stroke.is_some() { 52 } else { 22 })
        .max()
        .unwrap_or(0)
        .clamp(170, 330);

    let root = SVGBackend::with_string(svg, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE)?;
    let body = root.titled(&fig.title, font(19).color(&BLACK))?;
    let (plot_area, legend_area) = body.split_horizontally(WIDTH - legend_w);

    let mut chart = ChartBuilder::on(&plot_area)
        .margin_top(8)
        .margin_left(8)
        .margin_right(14)
        .margin_bottom(6)
        .x_label_area_size(52)
        .y_label_area_size(if fig.y_log { 66 } else { 60 })
        .build_cartesian_2d(x.clone(), y.clone())?;
    let x_fmt = |v: &f64| frequency_label(*v);
    let y_fmt = |v: &f64| if fig.y_log { decade_label(*v) } else { linear_label(*v) };
    chart
        .configure_mesh()
        .x_desc("Frequency (Hz)")
        .y_desc(fig.y_desc.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .axis_desc_style(font(15).color(&BLACK))
        .label_style(font(13).color(&RGBColor(0x22, 0x22, 0x22)))
        .bold_line_style(RGBColor(0xC8, 0xC8, 0xC8).stroke_width(1))
        .light_line_style(RGBColor(0xEC, 0xEC, 0xEC).stroke_width(1))
        .axis_style(RGBColor(0x44, 0x44, 0x44).stroke_width(1))
        .draw()?;
    if fig.zero_line && y.range.0 < 0.0 && y.range.1 > 0.0 {
        chart.draw_series(LineSeries::new(vec![(x.range.0, 0.0), (x.range.1, 0.0)], BLACK.mix(0.6).stroke_width(1)))?;
    }

    // Thin (narrow-band) curves first, thick band steps on top.
    let mut order: Vec<&Series> = fig.series.iter().collect();
    order.sort_by_key(|s| s.stroke.width);
    for s in order {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|&(f, v)| (if f > 0.0 { f.log10().clamp(x.range.0, x.range.1) } else { f64::NAN }, map_y(v)))
            .collect();
        let style = s.stroke.colour.stroke_width(s.stroke.width);
        for piece in clip_polyline(&pts, y.range.0, y.range.1) {
            if s.stroke.dashed {
                let dash = 5 + 2 * s.stroke.width as i32;
                chart.draw_series(DashedLineSeries::new(piece, dash, dash * 2 / 3 + 1, style))?;
            } else {
                chart.draw_series(LineSeries::new(piece, style))?;
            }
        }
    }

    draw_legend(&legend_area, &fig.legend)?;
    root.present()?;
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    legend: &[LegendEntry],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    if legend.is_empty() {
        return Ok(());
    }
    let (w, _) = area.dim_in_pixel();
    let row = 22;
    let (x0, y0) = (4, 12);
    let mut y = y0 + row / 2 + 4;
    let left = |style: TextStyle<'static>| style.pos(Pos::new(HPos::Left, VPos::Center));
    for (i, e) in legend.iter().enumerate() {
        match e.stroke {
            None => {
                if i > 0 {
                    y += row / 3;
                }
                area.draw(&Text::new(
                    e.text.clone(),
                    (x0 + 10, y),
                    left(font(LEGEND_PX).style(FontStyle::Bold).color(&BLACK)),
                ))?;
            }
            Some(s) => {
                let (a, b) = ((x0 + 12, y), (x0 + 42, y));
                let style = s.colour.stroke_width(s.width);
                if s.dashed {
                    area.draw(&DashedPathElement::new(vec![a, b], 7, 5, style))?;
                } else {
                    area.draw(&PathElement::new(vec![a, b], style))?;
                }
                area.draw(&Text::new(e.text.clone(), (x0 + 50, y), left(font(LEGEND_PX).color(&BLACK))))?;
            }
        }
        y += row;
    }
    area.draw(&Rectangle::new(
        [(x0, y0), (w as i32 - 8, y - row / 2 + 4)],
        RGBColor(0xB0, 0xB0, 0xB0).stroke_width(1),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequency_ticks_are_1_2_5() {
        let a = frequency_axis(10.0, 500.0);
        let labels: Vec<String> = a.ticks.iter().map(|&t| frequency_label(t)).collect();
        assert_eq!(labels, ["10", "20", "50", "100", "200", "500"]);
        let a = frequency_axis(1.0, 500.0);
        assert_eq!(frequency_label(a.ticks[0]), "1");
        assert_eq!(a.ticks.len(), 9);
    }

    #[test]
    fn decade_labels_use_superscripts() {
        assert_eq!(decade_label(-3.0), "10⁻³");
        assert_eq!(decade_label(0.0), "1");
        assert_eq!(decade_label(2.0), "10²");
        assert_eq!(decade_label(2f64.log10() - 3.0), "2×10⁻³");
        assert_eq!(decade_label(5f64.log10()), "5");
    }

    #[test]
    fn steps_span_band_edges() {
        let pts = band_steps(&[13, 14], &[1.0, 2.0]);
        assert_eq!(pts.len(), 4);
        assert!((pts[0].0 - 10f64.powf(1.25)).abs() < 1e-9);
        assert!((pts[1].0 - pts[2].0).abs() < 1e-9, "adjacent bands share an edge");
        assert_eq!((pts[1].1, pts[2].1), (1.0, 2.0));
    }

    #[test]
    fn clipping_cuts_at_the_range() {
        let pieces =
            clip_polyline(&[(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, f64::NAN), (4.0, 0.5), (5.0, 0.5)], -1.0, 1.0);
        assert_eq!(pieces.len(), 3);
        assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0)]);
        assert_eq!(pieces[2], vec![(4.0, 0.5), (5.0, 0.5)]);
    }

    #[test]
    fn linear_axis_steps() {
        let a = linear_axis(-9.6, 39.5);
        assert!(a.range.0 < -9.6 && a.range.1 > 39.5);
        assert_eq!(a.ticks, [-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]);
        let a = log_axis(2e-5, 1.2);
        assert_eq!(a.ticks, [-4.0, -3.0, -2.0, -1.0, 0.0]);
        let a = log_axis(0.3, 0.9);
        assert!(a.ticks.len() >= 2, "{:?}", a.ticks);
    }
}
