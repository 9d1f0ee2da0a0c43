//! `--format csv` of `tvl solve` and `tvl optimize`: one table, one header,
//! one row per value — the long format of [`super::rows`]: the fixed
//! [`COLUMNS`](super::rows::COLUMNS), then one column per swept parameter or
//! `choose`. No comment lines, every row as many cells as the header, fields
//! quoted as RFC 4180 says where they need it, so `pandas.read_csv` and a
//! spreadsheet open it as it is (docs/outputs.md, "CSV and Excel").
//!
//! Every number is written to full precision ([`number::exact`]), so it reads
//! back as the same `f64`; a number that is not finite is an empty field, as
//! it is `null` in the JSON.

use std::io::{self, Write};

use clap::ValueEnum;

use super::rows::{self, Parameters, Row, Value, COLUMNS};
use super::Solved;
use crate::number;
use crate::optimize::Outcome;

/// The node quantity of the narrow-band rows.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Quantity {
    Disp,
    Vel,
    Acc,
}

/// `tvl solve --format csv` (with `bands_only`, `--bands`: no per-frequency rows).
pub fn solve(w: &mut dyn Write, s: &Solved, what: rows::SolveRows) -> io::Result<()> {
    write(w, |sink| rows::solve(s, what, sink))
}

/// `tvl optimize --format csv`.
pub fn optimize(w: &mut dyn Write, outcome: &Outcome) -> io::Result<()> {
    write(w, |sink| rows::optimize(outcome, sink))
}

/// The header and every row that `each` visits (it is run twice: once for
/// the parameter columns, once to write).
pub fn write<'a>(
    w: &mut dyn Write,
    mut each: impl FnMut(&mut dyn FnMut(&Row<'a>) -> io::Result<()>) -> io::Result<()>,
) -> io::Result<()> {
    let params = rows::parameter_columns(&mut each)?;
    let header: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).chain(params.iter().map(|p| field(p))).collect();
    writeln!(w, "{}", header.join(","))?;
    let mut line = String::new();
    each(&mut |r: &Row| {
        line.clear();
        format_row(&mut line, r, &params);
        line.push('\n');
        w.write_all(line.as_bytes())
    })
}

/// One row's cells, comma-separated, without the line end.
fn format_row(out: &mut String, r: &Row, params: &[String]) {
    let opt_f = |v: Option<f64>| v.map_or(String::new(), real);
    let opt_i = |v: Option<usize>| v.map_or(String::new(), |i| i.to_string());
    let (value, im) = match r.value {
        Value::Real(x) => (real(x), String::new()),
        Value::Complex(z) => (complex(z.re), complex(z.im)),
        Value::Flag(b) => (if b { "1" } else { "0" }.to_string(), String::new()),
    };
    let cells = [
        field(r.table.name()),
        field(r.track),
        field(r.reference),
        field(r.node),
        field(r.load),
        field(r.transfer),
        field(r.transfer_method),
        opt_f(r.frequency_hz),
        opt_f(r.band_hz),
        opt_i(r.sweep_point),
        opt_i(r.design),
        field(r.quantity),
        value,
        im,
        field(r.unit),
        field(r.receiver),
    ];
    debug_assert_eq!(cells.len(), COLUMNS.len());
    out.push_str(&cells.join(","));
    for p in params {
        out.push(',');
        match r.parameters {
            Parameters::None => {}
            Parameters::Swept(names, values) => {
                if let Some(i) = names.iter().position(|n| rows::column_name(n) == *p) {
                    out.push_str(&real(values[i]));
                }
            }
            Parameters::Chosen(choices) => {
                if let Some((_, v)) = choices.iter().find(|(n, _)| rows::column_name(n) == *p) {
                    out.push_str(&field(v));
                }
            }
        }
    }
}

/// A real number to the last digit; not finite: empty (JSON's `null`).
fn real(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x == 0.0 || (1e-4..1e16).contains(&x.abs()) {
        number::exact(x)
    } else {
        number::exact_sci(x)
    }
}

/// A part of a complex amplitude, in exponent notation (they span decades).
fn complex(x: f64) -> String {
    if x.is_finite() {
        number::exact_sci(x)
    } else {
        String::new()
    }
}

/// A text field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.starts_with(' ') || s.ends_with(' ') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_only_where_needed() {
        assert_eq!(field("with_mat"), "with_mat");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("layer x file=\"p.csv\""), "\"layer x file=\"\"p.csv\"\"\"");
        assert_eq!(field("two\nlines"), "\"two\nlines\"");
    }

    #[test]
    fn numbers_read_back_to_the_last_digit() {
        for x in [0.0, -0.0, 1.0, 62.071_234_567_890_12, 1e-300, 5e-324, -3.3e-7, 1.234e17, 0.1 + 0.2, f64::MAX] {
            assert_eq!(real(x).parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x}");
            assert_eq!(complex(x).parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x}");
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(real(x), "");
            assert_eq!(complex(x), "");
        }
    }
}
