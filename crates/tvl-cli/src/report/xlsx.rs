//! `--format xlsx` of `tvl solve` and `tvl optimize`: an Excel workbook with
//! one sheet per table of [`super::rows`] (`bands`, `il_bands`, `limit`,
//! `sweeps`, `narrow_band`, `designs`, …, in that order, only those that have
//! rows) and an `input` sheet with the model's text and tvl's version.
//!
//! A sheet is the long rows of its table turned wide: one row per set of
//! labels (track, reference, node, load, frequency or band, sweep point or
//! design, and the parameter columns), one column per quantity, its unit in
//! the header (`floor_velocity_db (dB re 1e-9 m/s)`); a complex amplitude
//! takes two columns, `… re (m)` and `… im (m)`. A label column that no row of
//! the sheet uses is left out. Numbers are numbers (full precision), yes/no
//! answers are TRUE/FALSE, a number that is not finite is an empty cell (JSON's
//! `null`); the header row is frozen and bold, the columns as wide as their
//! contents. Each sheet goes through a temporary file as its rows come
//! (rust_xlsxwriter's constant-memory mode); the finished workbook is bytes
//! that the caller writes whole ([`crate::output::write_atomic`]).

use std::io;

use rust_xlsxwriter::{Format, Workbook, Worksheet, XlsxError};

use super::rows::{self, Parameters, Row, Table, Value};
use super::Solved;
use crate::optimize::Outcome;

/// The most rows of an Excel sheet (the header included).
pub const MAX_ROWS: usize = 1_048_576;
/// The most columns of an Excel sheet.
const MAX_COLUMNS: usize = 16_384;
/// The most characters of one cell.
const MAX_CELL: usize = 32_767;

/// What the `input` sheet shows.
pub struct Input<'a> {
    /// The file's name as the user gave it.
    pub name: &'a str,
    /// The model's text as written.
    pub text: &'a str,
    /// The command line's command (`solve`, `optimize`).
    pub command: &'a str,
}

/// The label columns of a sheet, in order (those of [`rows::COLUMNS`] but
/// `table`, `quantity`, `value`, `value_im` and `unit`).
const LABELS: [&str; 11] = [
    "track",
    "reference",
    "node",
    "load",
    "transfer",
    "transfer_method",
    "receiver",
    "frequency_hz",
    "band_hz",
    "sweep_point",
    "design",
];

/// The labels of a row as a key: its sheet row.
type Key<'a> = (
    &'a str,
    &'a str,
    &'a str,
    &'a str,
    &'a str,
    &'a str,
    &'a str,
    Option<u64>,
    Option<u64>,
    Option<usize>,
    Option<usize>,
);

fn key<'a>(r: &Row<'a>) -> Key<'a> {
    (
        r.track,
        r.reference,
        r.node,
        r.load,
        r.transfer,
        r.transfer_method,
        r.receiver,
        r.frequency_hz.map(f64::to_bits),
        r.band_hz.map(f64::to_bits),
        r.sweep_point,
        r.design,
    )
}

/// The workbook of `tvl solve --format xlsx`, as bytes.
pub fn solve(s: &Solved, what: rows::SolveRows, input: &Input) -> Result<Vec<u8>, String> {
    build(|sink| rows::solve(s, what, sink), input, &|p| parameter_unit(s, p))
}

/// The SI unit of a swept parameter, from the unit its `sweep` statement
/// wrote (`""` for a bare number or a ratio).
fn parameter_unit(s: &Solved, column: &str) -> String {
    for sw in s.sweeps {
        if let Some(i) = sw.parameters.iter().position(|p| rows::column_name(p) == column) {
            let written = super::table::written_units(s.tree, &s.model.tracks[sw.track].name);
            return written
                .get(i)
                .cloned()
                .flatten()
                .and_then(|(u, _)| tvl_parser::units::parse_unit(&u).ok())
                .map(|u| u.dim.si_unit())
                .unwrap_or_default();
        }
    }
    String::new()
}

/// The workbook of `tvl optimize --format xlsx`, as bytes.
pub fn optimize(outcome: &Outcome, input: &Input) -> Result<Vec<u8>, String> {
    build(|sink| rows::optimize(outcome, sink), input, &|_| String::new())
}

/// What the first pass over the rows learns of one table's sheet.
struct Plan<'a> {
    table: Table,
    /// Per label column: whether a row uses it, and its widest text.
    labels: [(bool, usize); 11],
    /// The parameter columns its rows have (in the order of all of them), with their widest text.
    params: Vec<(String, usize)>,
    /// Per quantity column: name, unit, whether complex.
    quantities: Vec<(&'static str, &'static str, bool)>,
    /// Sheet rows (the header not counted).
    rows: usize,
    last: Option<Key<'a>>,
    /// While writing: the sheet's index and its current row.
    sheet: usize,
    row: u32,
}

impl Plan<'_> {
    /// The columns of the sheet: label indices, then parameters, then quantities.
    fn columns(&self) -> (Vec<usize>, usize) {
        let labels: Vec<usize> = (0..LABELS.len()).filter(|&i| self.labels[i].0).collect();
        let start = labels.len() + self.params.len();
        (labels, start)
    }

    /// The column of quantity `q` (its first, for a complex one).
    fn quantity_column(&self, q: usize) -> usize {
        let (_, start) = self.columns();
        start + self.quantities[..q].iter().map(|&(_, _, c)| if c { 2 } else { 1 }).sum::<usize>()
    }
}

/// The text of label `i` of a row, or its number.
fn label<'a>(r: &Row<'a>, i: usize) -> Result<&'a str, Option<f64>> {
    match i {
        0 => Ok(r.track),
        1 => Ok(r.reference),
        2 => Ok(r.node),
        3 => Ok(r.load),
        4 => Ok(r.transfer),
        5 => Ok(r.transfer_method),
        6 => Ok(r.receiver),
        7 => Err(r.frequency_hz),
        8 => Err(r.band_hz),
        9 => Err(r.sweep_point.map(|p| p as f64)),
        _ => Err(r.design.map(|d| d as f64)),
    }
}

/// A row's parameter values as (column name, number or text).
fn parameters<'a>(r: &Row<'a>) -> Vec<(String, Result<f64, &'a str>)> {
    match r.parameters {
        Parameters::None => Vec::new(),
        Parameters::Swept(names, values) => {
            names.iter().zip(values).map(|(n, &v)| (rows::column_name(n), Ok(v))).collect()
        }
        Parameters::Chosen(choices) => choices.iter().map(|(n, v)| (rows::column_name(n), Err(clip(v)))).collect(),
    }
}

/// The sheets of every row that `each` visits, and the input sheet. `units`
/// names the SI unit of a parameter column (`mat.s` → `N/m3`).
///
/// Two passes, so that nothing is held but the workbook's own sheets (each
/// written through a temporary file as it goes): the first learns each
/// sheet's columns, widths and size, the second writes. Long rows of one
/// sheet row — the same labels — come one after another ([`rows::solve`]
/// visits them so); they fill the quantity columns of that row.
fn build<'a>(
    mut each: impl FnMut(&mut dyn FnMut(&Row<'a>) -> io::Result<()>) -> io::Result<()>,
    input: &Input,
    units: &dyn Fn(&str) -> String,
) -> Result<Vec<u8>, String> {
    let all_params = rows::parameter_columns(&mut each).map_err(|e| e.to_string())?;
    let mut plans: Vec<Plan<'a>> = Vec::new();
    each(&mut |r: &Row<'a>| {
        let at = match plans.iter().position(|s| s.table == r.table) {
            Some(i) => i,
            None => {
                plans.push(Plan {
                    table: r.table,
                    labels: [(false, 0); 11],
                    params: Vec::new(),
                    quantities: Vec::new(),
                    rows: 0,
                    last: None,
                    sheet: 0,
                    row: 0,
                });
                plans.len() - 1
            }
        };
        let plan = &mut plans[at];
        if !plan.quantities.iter().any(|(n, _, _)| *n == r.quantity) {
            plan.quantities.push((r.quantity, r.unit, matches!(r.value, Value::Complex(_))));
        }
        let k = key(r);
        if plan.last != Some(k) {
            plan.last = Some(k);
            plan.rows += 1;
            for i in 0..LABELS.len() {
                let w = match label(r, i) {
                    Ok(t) if !t.is_empty() => t.chars().count(),
                    Err(Some(_)) => NUMBER_WIDTH,
                    _ => continue,
                };
                plan.labels[i] = (true, plan.labels[i].1.max(w));
            }
            for (name, v) in parameters(r) {
                let w = v.map_or_else(|t| t.chars().count(), |_| NUMBER_WIDTH);
                match plan.params.iter_mut().find(|(n, _)| *n == name) {
                    Some(p) => p.1 = p.1.max(w),
                    None => plan.params.push((name, w)),
                }
            }
        }
        Ok(())
    })
    .map_err(|e| e.to_string())?;
    plans.sort_by_key(|s| s.table);
    for p in &mut plans {
        p.params.sort_by_key(|(n, _)| all_params.iter().position(|a| a == n));
        p.last = None;
        if p.rows + 1 > MAX_ROWS {
            return Err(format!(
                "the `{}` sheet would have {} rows, more than the {MAX_ROWS} of an Excel sheet: \
                 give `--bands` (band values only) or use fewer frequencies",
                p.table.name(),
                p.rows + 1
            ));
        }
    }
    let mut book = Workbook::new();
    let bold = Format::new().set_bold();
    let sheet_error = |t: &str, e: XlsxError| format!("the `{t}` sheet: {e}");
    for (i, p) in plans.iter_mut().enumerate() {
        let ws = book.add_worksheet_with_constant_memory().map_err(|e| sheet_error(p.table.name(), e))?;
        header(ws, p, units, &bold).map_err(|e| sheet_error(p.table.name(), e))?;
        p.sheet = i;
    }
    let mut failed: Option<String> = None;
    each(&mut |r: &Row<'a>| {
        let at = plans.iter().position(|s| s.table == r.table).expect("planned in the first pass");
        let plan = &mut plans[at];
        let ws = match book.worksheet_from_index(plan.sheet) {
            Ok(ws) => ws,
            Err(e) => return Err(io::Error::other(e.to_string())),
        };
        write_row(ws, plan, r).map_err(|e| {
            failed = Some(sheet_error(plan.table.name(), e));
            io::Error::other("")
        })
    })
    .map_err(|e| failed.take().unwrap_or_else(|| e.to_string()))?;
    write_input(book.add_worksheet(), input, &bold).map_err(|e| format!("the `input` sheet: {e}"))?;
    book.save_to_buffer().map_err(|e| format!("cannot build the workbook: {e}"))
}

/// The width, in characters, that a column of cells of these widths gets.
fn width(widest: usize) -> f64 {
    (widest.clamp(6, 60) + 2) as f64
}

/// The width a number takes as Excel's General format shows it (about ten digits).
const NUMBER_WIDTH: usize = 12;

/// The sheet's name, column widths, frozen bold header row.
fn header(ws: &mut Worksheet, p: &Plan, units: &dyn Fn(&str) -> String, bold: &Format) -> Result<(), XlsxError> {
    ws.set_name(p.table.name())?;
    let (labels, _) = p.columns();
    let mut cells: Vec<(String, usize)> = labels
        .iter()
        .map(|&i| {
            let h = match LABELS[i] {
                l @ ("frequency_hz" | "band_hz") => format!("{l} (Hz)"),
                l => l.to_string(),
            };
            (h, p.labels[i].1)
        })
        .collect();
    for (name, w) in &p.params {
        let u = units(name);
        cells.push((if u.is_empty() { name.clone() } else { format!("{name} ({u})") }, *w));
    }
    for &(q, u, complex) in &p.quantities {
        let with = |part: &str| {
            let name = if part.is_empty() { q.to_string() } else { format!("{q} {part}") };
            if u.is_empty() {
                name
            } else {
                format!("{name} ({u})")
            }
        };
        if complex {
            cells.push((with("re"), NUMBER_WIDTH));
            cells.push((with("im"), NUMBER_WIDTH));
        } else {
            cells.push((with(""), NUMBER_WIDTH));
        }
    }
    if cells.len() > MAX_COLUMNS {
        return Err(XlsxError::ParameterError(format!("{} columns, more than Excel's {MAX_COLUMNS}", cells.len())));
    }
    for (c, (h, w)) in cells.iter().enumerate() {
        ws.set_column_width(c as u16, width((*w).max(h.chars().count())))?;
    }
    ws.set_freeze_panes(1, 0)?;
    for (c, (h, _)) in cells.iter().enumerate() {
        ws.write_string_with_format(0, c as u16, h, bold)?;
    }
    Ok(())
}

/// One long row into its sheet: a new sheet row when its labels differ from
/// the last one's, then its value in its quantity's column.
fn write_row<'a>(ws: &mut Worksheet, p: &mut Plan<'a>, r: &Row<'a>) -> Result<(), XlsxError> {
    let k = key(r);
    if p.last != Some(k) {
        p.last = Some(k);
        p.row += 1;
        let (labels, _) = p.columns();
        let mut c = 0u16;
        for &i in &labels {
            match label(r, i) {
                Ok(t) if !t.is_empty() => {
                    ws.write_string(p.row, c, t)?;
                }
                Err(v) => number(ws, p.row, c, v)?,
                Ok(_) => {}
            }
            c += 1;
        }
        let values = parameters(r);
        for (name, _) in &p.params {
            match values.iter().find(|(n, _)| n == name) {
                Some((_, Ok(v))) => number(ws, p.row, c, Some(*v))?,
                Some((_, Err(t))) => {
                    ws.write_string(p.row, c, *t)?;
                }
                None => {}
            }
            c += 1;
        }
    }
    let q = p.quantities.iter().position(|(n, _, _)| *n == r.quantity).expect("planned in the first pass");
    let c = p.quantity_column(q) as u16;
    match r.value {
        Value::Real(x) => number(ws, p.row, c, Some(x))?,
        Value::Complex(z) => {
            number(ws, p.row, c, Some(z.re))?;
            number(ws, p.row, c + 1, Some(z.im))?;
        }
        Value::Flag(b) => {
            ws.write_boolean(p.row, c, b)?;
        }
    }
    Ok(())
}

/// A number cell; `None` or not finite: left empty.
fn number(ws: &mut Worksheet, row: u32, c: u16, v: Option<f64>) -> Result<(), XlsxError> {
    if let Some(x) = v.filter(|x| x.is_finite()) {
        ws.write_number(row, c, x)?;
    }
    Ok(())
}

/// Text cut to what one cell holds.
fn clip(t: &str) -> &str {
    match t.char_indices().nth(MAX_CELL) {
        Some((i, _)) => &t[..i],
        None => t,
    }
}

/// The `input` sheet: the file, the command, tvl's version, then the model's
/// text one line per row (column A the line number, B the line).
fn write_input(ws: &mut Worksheet, input: &Input, bold: &Format) -> Result<(), XlsxError> {
    ws.set_name("input")?;
    let facts = [
        ("file", input.name.to_string()),
        ("command", format!("tvl {}", input.command)),
        ("tvl version", env!("CARGO_PKG_VERSION").to_string()),
    ];
    for (i, (k, v)) in facts.iter().enumerate() {
        ws.write_string_with_format(i as u32, 0, *k, bold)?;
        ws.write_string(i as u32, 1, v)?;
    }
    let first = facts.len() as u32 + 1;
    ws.write_string_with_format(first, 0, "line", bold)?;
    ws.write_string_with_format(first, 1, "model text", bold)?;
    let lines: Vec<&str> = input.text.lines().collect();
    if lines.len() + first as usize + 1 > MAX_ROWS {
        return Err(XlsxError::ParameterError(format!("the model has {} lines, more than a sheet holds", lines.len())));
    }
    let mut widest = 10;
    for (i, line) in lines.iter().enumerate() {
        let row = first + 1 + i as u32;
        ws.write_number(row, 0, (i + 1) as f64)?;
        // A line longer than a cell holds goes on in the next columns.
        let chars: Vec<char> = line.chars().collect();
        for (j, piece) in chars.chunks(MAX_CELL).enumerate() {
            ws.write_string(row, 1 + j as u16, piece.iter().collect::<String>())?;
        }
        widest = widest.max(line.chars().count());
    }
    ws.set_column_width(0, 12)?;
    ws.set_column_width(1, width(widest.min(100)).max(40.0))?;
    ws.set_freeze_panes(first + 1, 0)?;
    Ok(())
}
