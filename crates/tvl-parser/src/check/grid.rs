//! The `frequency` grid and the third-octave `bands`: each checked where it is
//! written, and the bands against the grid of every track that uses them.

use super::{format_value, quantity_of, short, validate, Cx, SpanTextHint as _, MAX_GRID_POINTS};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{Bands, Grid};
use crate::registry::Registry;
use crate::syntax::{Ident, Opt, Quantity, RangeAst};
use crate::units::Dimension;

pub(super) fn lower_grid(range: &RangeAst, options: &[Opt], registry: &Registry, cx: &mut Cx) -> Option<Grid> {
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

/// The third-octave band a quantity names (its nominal label or exact centre);
/// a frequency that names no band is a `tvl::frequency` error with the nearest.
pub(super) fn band_of(q: &Quantity, what: &str, cx: &mut Cx) -> Option<i32> {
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

pub(super) fn lower_bands(kind: &Ident, range: &RangeAst, cx: &mut Cx) -> Option<Bands> {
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
pub(super) fn check_bands_cover(grid: &Grid, bands: &Bands, span: Span, grid_span: Option<Span>, cx: &mut Cx) -> bool {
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
