//! `sweep COMPONENT.PARAM FROM..TO steps=N [log]`: the axes of a track's
//! sweep, checked against the component's schema and the file's limits.

use super::kind::build_kind;
use super::track::unknown_component;
use super::{budget, check_range, eval_quantity, list, Cx, Limits, Values};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir;
use crate::registry::{KindSchema, ParamSchema, ParamType};
use crate::suggest::closest;
use crate::syntax::{Ident, Opt, RangeAst, Stmt, StmtKind, Value};

/// The largest sweep grid accepted, in points (the product of every `steps`).
pub const MAX_SWEEP_POINTS: usize = 100_000;

/// One checked `sweep` statement.
struct Axis {
    component: usize,
    param: usize,
    values: ir::SweepAxis,
    name: String,
}

/// The validated values, schema and place of each component of a track.
type ComponentValues<'a> = [(Values, &'a KindSchema, Span)];

/// Check the `sweep` statements of a track and keep their axes. `None`: no
/// sweep; `Some(None)`: a sweep with errors (reported).
pub(super) fn lower_sweeps(
    track: &ir::Track,
    stmts: &[&Stmt],
    comp_values: &ComponentValues<'_>,
    failed: &[&str],
    cx: &mut Cx,
) -> Option<Option<ir::Sweep>> {
    let first = stmts.first()?;
    let mut axes: Vec<Axis> = Vec::new();
    let mut ok = true;
    let mut span = first.span;
    for s in stmts {
        span = span.join(s.span);
        let StmtKind::Sweep { component, param, range, options } = &s.kind else { continue };
        let statement = Statement { stmt: s, component, param, range, options };
        match axis(&statement, track, comp_values, failed, &axes, ok, cx) {
            Some((a, options_ok)) => {
                axes.push(a);
                ok &= options_ok;
            }
            None => ok = false,
        }
    }
    if !ok {
        return Some(None);
    }
    let Some(total) = grid_size(track, &axes, span, cx) else {
        return Some(None);
    };
    let mut touched: Vec<usize> = axes.iter().map(|a| a.component).collect();
    touched.sort_unstable();
    touched.dedup();
    if !fits(track, total, axes.len(), touched.len(), span, cx)
        || profiled(track, &touched, span, cx)
        || !points_build(&axes, total, &touched, comp_values, span, cx)
    {
        return Some(None);
    }
    let kinds = touched.iter().map(|&ci| swept_kind(track, &axes, ci, comp_values, span)).collect();
    let source = cx.source(span);
    Some(Some(ir::Sweep {
        track: usize::MAX,
        parameters: axes.iter().map(|a| a.name.clone()).collect(),
        axes: axes.iter().map(|a| a.values).collect(),
        components: touched,
        kinds,
        source,
    }))
}

/// The parts of one `sweep` statement.
struct Statement<'a> {
    stmt: &'a Stmt,
    component: &'a Ident,
    param: &'a Ident,
    range: &'a RangeAst,
    options: &'a [Opt],
}

/// One `sweep` statement as an axis: a quantity parameter of a component of
/// the track, not swept twice nor given by an alternative, over a range within
/// its bounds; with it, whether its options all checked (an axis whose
/// `steps` stands among bad options is still one, so that a second sweep of
/// its parameter is reported). `ok` is false when an earlier statement had an
/// error (then a missing `steps` is not reported again).
fn axis(
    s: &Statement<'_>,
    track: &ir::Track,
    comp_values: &ComponentValues<'_>,
    failed: &[&str],
    axes: &[Axis],
    ok: bool,
    cx: &mut Cx,
) -> Option<(Axis, bool)> {
    let (component, param, range) = (s.component, s.param, s.range);
    let Some(ci) = track.components.iter().position(|c| c.name == component.text) else {
        if !failed.contains(&component.text.as_str()) {
            cx.push(unknown_component(
                &track.name,
                component,
                track.components.iter().map(|c| c.name.as_str()),
                || "sweep a component of this track: `sweep COMPONENT.PARAM FROM..TO steps=N`".into(),
            ));
        }
        return None;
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
        return None;
    };
    let p = &schema.params[pi];
    if !matches!(p.ty, ParamType::Quantity(_)) {
        cx.push(
            Diagnostic::new(Code::Structure, param.span, format!("`{}` cannot be swept", p.name))
                .with_label("not a quantity")
                .with_help("a sweep varies a quantity; counts and choices (such as `sublayers`, `coupling`) change the model's structure: write one track per variant"),
        );
        return None;
    }
    if axes.iter().any(|a| a.component == ci && a.param == pi) {
        cx.push(
            Diagnostic::new(
                Code::DuplicateParam,
                s.stmt.span,
                format!("`{}.{}` is swept twice", component.text, p.name),
            )
            .with_label("second sweep")
            .with_help("give one `sweep` per parameter; several parameters form the full grid"),
        );
        return None;
    }
    if !replaces_no_alternative(schema, values, p, &owner, param.span, cx) {
        return None;
    }
    let from = eval_quantity(&range.from, &p.name, Some(p), &p.ty, cx);
    let to = eval_quantity(&range.to, &p.name, Some(p), &p.ty, cx);
    let (from, to) = (from?, to?);
    if !(check_range(p, from, &Value::Quantity(range.from.clone()), cx)
        & check_range(p, to, &Value::Quantity(range.to.clone()), cx))
    {
        return None;
    }
    let (steps, log, options_ok) = steps_and_log(s.options, cx);
    let Some(n) = steps else {
        if ok && options_ok {
            cx.push(
                Diagnostic::new(Code::MissingParam, s.stmt.span, "`sweep` needs `steps=N`")
                    .with_label("how many values?")
                    .with_help("write e.g. `sweep mat.s 10MN/m3..100MN/m3 steps=10 log`"),
            );
        }
        return None;
    };
    if log && (from <= 0.0 || to <= 0.0) {
        cx.push(
            Diagnostic::new(Code::Range, range.span, "a `log` sweep needs both ends above zero")
                .with_label("not positive")
                .with_help("drop `log` for a linear sweep"),
        );
        return None;
    }
    let values = ir::SweepAxis { from, to, steps: n as usize, log };
    Some((Axis { component: ci, param: pi, values, name: format!("{}.{}", component.text, p.name) }, options_ok))
}

/// A swept parameter takes the place of its alternatives: one that the
/// component gives instead (`k` for a swept `s`) is an error.
fn replaces_no_alternative(
    schema: &KindSchema,
    values: &Values,
    p: &ParamSchema,
    owner: &str,
    at: Span,
    cx: &mut Cx,
) -> bool {
    let Some(alt) = schema.alternative_of(&p.name) else {
        return true;
    };
    let other = alt
        .sets
        .iter()
        .flatten()
        .filter(|n| **n != p.name)
        .find(|n| values.given(schema, n) && !alt.sets.iter().any(|set| set.contains(n) && set.contains(&p.name)));
    let Some(other) = other else {
        return true;
    };
    cx.push(
        Diagnostic::new(
            Code::ConflictingParams,
            at,
            format!("{owner} gives `{other}`, so `{}` cannot be swept", p.name),
        )
        .with_label(format!("conflicts with `{other}`"))
        .with_help(format!("sweep `{other}` instead, or give the component `{}` in place of `{other}`", p.name)),
    );
    false
}

/// The options of a `sweep`: `steps=N` (a whole number in [2,
/// MAX_SWEEP_POINTS]) and `log`. Also whether every option checked.
fn steps_and_log(options: &[Opt], cx: &mut Cx) -> (Option<f64>, bool, bool) {
    let mut steps: Option<f64> = None;
    let mut log = false;
    let mut ok = true;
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
                            format!("`steps` must be a whole number in [2, {MAX_SWEEP_POINTS}], found {}", q.number),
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
    (steps, log, ok)
}

/// The number of points of the axes' full grid, if at most [`MAX_SWEEP_POINTS`].
fn grid_size(track: &ir::Track, axes: &[Axis], span: Span, cx: &mut Cx) -> Option<usize> {
    let total = axes.iter().try_fold(1usize, |acc, a| acc.checked_mul(a.values.steps));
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
        return None;
    }
    total
}

/// The work and memory of solving `total` points, against the file's limits
/// (refused before any point is made); counted when they fit.
fn fits(track: &ir::Track, total: usize, n_axes: usize, n_touched: usize, span: Span, cx: &mut Cx) -> bool {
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
        return false;
    }
    let per_point = budget::sweep_point_bytes(n_axes, n_touched) + budget::sweep_result_bytes(track.bands.len(), 0);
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
        return false;
    }
    cx.work += ef;
    cx.memory += need;
    true
}

/// Whether a swept component takes its E from a `profile` (an error: its
/// slices were resolved for the value as written).
fn profiled(track: &ir::Track, touched: &[usize], span: Span, cx: &mut Cx) -> bool {
    for &ci in touched {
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
            return true;
        }
    }
    false
}

/// Every point is checked as it will be solved, one at a time: its kinds are
/// made and dropped, so that the check holds no point. False at the first
/// that cannot be built (reported).
fn points_build(
    axes: &[Axis],
    total: usize,
    touched: &[usize],
    comp_values: &ComponentValues<'_>,
    span: Span,
    cx: &mut Cx,
) -> bool {
    let mut pick = vec![0usize; axes.len()];
    for idx in 0..total {
        // Mixed radix: the first axis varies slowest (as `ir::Sweep::point`).
        let mut rem = idx;
        for (k, a) in axes.iter().enumerate().rev() {
            pick[k] = rem % a.values.steps;
            rem /= a.values.steps;
        }
        for &ci in touched {
            let (values, schema, at) = &comp_values[ci];
            let own: Vec<(usize, f64)> = axes
                .iter()
                .zip(&pick)
                .filter(|(a, _)| a.component == ci)
                .map(|(a, &k)| (a.param, a.values.value(k)))
                .collect();
            if build_kind(schema, &at_point(values, &own, span), cx, *at).is_none() {
                return false;
            }
        }
    }
    true
}

/// How component `ci` is made at a point: its kind's lowering, with the
/// values of its axes set.
fn swept_kind(
    track: &ir::Track,
    axes: &[Axis],
    ci: usize,
    comp_values: &ComponentValues<'_>,
    span: Span,
) -> ir::SweptKind {
    let (values, schema, at) = &comp_values[ci];
    let own: Vec<usize> = (0..axes.len()).filter(|&k| axes[k].component == ci).collect();
    let params: Vec<usize> = own.iter().map(|&k| axes[k].param).collect();
    let written = track.components[ci].kind.clone();
    let (values, schema, at, set_params) = (values.clone(), (*schema).clone(), *at, params.clone());
    ir::SweptKind::new(own, written, params, move |x: &[f64]| {
        let set: Vec<(usize, f64)> = set_params.iter().copied().zip(x.iter().copied()).collect();
        // Checked when the model was built: no diagnostic is left to report.
        let mut scratch = Cx::new(None, &[], &Limits::CLI);
        build_kind(&schema, &at_point(&values, &set, span), &mut scratch, at)
    })
}

/// A component's values with the swept parameters `set` (index, SI value)
/// given by the sweep statement at `span`.
fn at_point(values: &Values, set: &[(usize, f64)], span: Span) -> Values {
    let mut v = values.clone();
    for &(param, x) in set {
        v.values[param] = Some(x);
        v.given[param] = Some(span);
    }
    v
}
