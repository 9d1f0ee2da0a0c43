//! Quantities and `key=value` parameters: a number and its unit to SI, its
//! dimension against the one expected, a statement's options against its
//! kind's schema (unknown, repeated, missing and conflicting parameters), and
//! each value's range, cautions and typical range.

use super::{list, plausibility, Cx};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::registry::{KindSchema, ParamSchema, ParamType};
use crate::suggest::closest;
use crate::syntax::{Ident, Opt, Quantity, Value};
use crate::units::{self, Dimension};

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

pub(super) fn short(v: f64) -> String {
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
pub(super) fn eval_quantity(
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
            ParamType::Table => {
                cx.push(table_takes_path(pname, q.span));
                return None;
            }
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

pub(super) trait SpanTextHint {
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
    /// Per parameter, the table read for a [`ParamType::Table`] one.
    pub tables: Vec<Option<std::sync::Arc<crate::ir::schema::DataTable>>>,
}

impl Values {
    pub(super) fn get(&self, schema: &KindSchema, name: &str) -> Option<f64> {
        schema.param_index(name).and_then(|i| self.values[i])
    }
    pub(super) fn given(&self, schema: &KindSchema, name: &str) -> bool {
        schema.param_index(name).is_some_and(|i| self.given[i].is_some())
    }
}

/// Check `key=value` options against a schema. `owner` names the statement in
/// messages (e.g. "`layer ballast`"); `at` is where a missing parameter is
/// reported. `flags` are the bare words the statement accepts. `lead` is the
/// quantity standing before the options, if any (a load's amplitude, the top
/// of a frequency range), so that `1 kN` is reported as a unit set apart.
pub(super) fn validate(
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
    let mut tables: Vec<Option<std::sync::Arc<crate::ir::schema::DataTable>>> = vec![None; n];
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
        if p.ty == ParamType::Table {
            match super::data_files::table(value, &p.name, owner, cx) {
                Some(t) => {
                    values[idx] = Some(0.0);
                    tables[idx] = Some(std::sync::Arc::new(t));
                }
                None => complete = false,
            }
            continue;
        }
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

    complete &= alternatives_complete(schema, &given, &suggested, owner, at, cx);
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
    Values { values, given, complete, tables }
}

/// The error of a table parameter given something other than a path.
pub(super) fn table_takes_path(pname: &str, span: Span) -> Diagnostic {
    Diagnostic::new(Code::Syntax, span, format!("`{pname}` takes a quoted path to a CSV table"))
        .with_label("expected a string")
        .with_help(format!("write e.g. `{pname}=\"table.csv\"` (relative to the .tvl file's folder)"))
}

/// The alternatives of a schema against the parameters `given`: at most one
/// set, each complete; exactly one when required. Parameters an unknown key
/// was taken for (`suggested`) are not reported missing again. Whether all
/// hold.
fn alternatives_complete(
    schema: &KindSchema,
    given: &[Option<Span>],
    suggested: &[&str],
    owner: &str,
    at: Span,
    cx: &mut Cx,
) -> bool {
    let mut complete = true;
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
    complete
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
        ParamType::Table => "\"table.csv\"".into(),
    };
    format!("{}={v}", p.name)
}

pub(super) fn eval_value(value: &Value, p: &ParamSchema, cx: &mut Cx) -> Option<f64> {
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
pub(super) fn check_range(p: &ParamSchema, v: f64, value: &Value, cx: &mut Cx) -> bool {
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
                Diagnostic::new(
                    crate::registry::caution_code(c.code),
                    value.span(),
                    format!("`{}={}`: {}", p.name, format_value(v, dim), c.message),
                )
                .with_label("suspicious value"),
            );
            // The caution says what is odd about this value; no second warning.
            return true;
        }
    }
    plausibility::typical_value(p, v, value, cx);
    true
}

pub(super) fn quantity_of(q: &Quantity, what: &str, dim: Dimension, cx: &mut Cx) -> Option<f64> {
    eval_quantity(q, what, None, &ParamType::Quantity(dim), cx)
}
