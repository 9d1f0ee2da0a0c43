//! Band values read from `file="…"`: CSV rows `band,value`, read only from
//! the folder of the .tvl file (or one allowed), bounded in size, each bad
//! row a diagnostic that names the file and line.

use super::Cx;
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::schema::{Cell, DataTable, TableRow};
use crate::syntax::{BandValue, Ident, Quantity, Value};

/// The band values of a statement that may read them from `file="…"`: the
/// inline `BAND=VALUE` pairs, then those of the CSV file, each with the file's
/// name and the line it came from.
pub(super) struct Banded {
    pub(super) values: Vec<(BandValue, Option<(String, usize)>)>,
    /// The options other than `file`.
    pub(super) rest: Vec<crate::syntax::Opt>,
    /// False when the `file=` option or the file itself had an error.
    pub(super) ok: bool,
    /// Errors of rows that are not values, by line: pushed in line order
    /// among those of the values (see [`from_file`]).
    pub(super) pending: Vec<(usize, Diagnostic)>,
}

/// Split off the `file="…"` option of `options` and read its CSV rows
/// (`band,value`, `#` comments, an optional header line) relative to the
/// folder of the .tvl file. Every problem of the file is a diagnostic at the
/// `file=` value.
pub(super) fn banded(inline: &[BandValue], options: &[crate::syntax::Opt], owner: &str, cx: &mut Cx) -> Banded {
    let mut out = Banded {
        values: inline.iter().map(|b| (b.clone(), None)).collect(),
        rest: Vec::new(),
        ok: true,
        pending: Vec::new(),
    };
    let mut given: Option<Span> = None;
    for o in options {
        if o.key.text != "file" {
            out.rest.push(o.clone());
            continue;
        }
        if let Some(first) = given {
            cx.push(
                Diagnostic::new(Code::DuplicateParam, o.key.span, "`file` is given twice")
                    .with_label("again here")
                    .with_related(first, "first given here")
                    .with_help("read the band values from one file"),
            );
            out.ok = false;
            continue;
        }
        given = Some(o.span);
        let Some(Value::Str(path)) = &o.value else {
            let span = o.value.as_ref().map_or(o.span, Value::span);
            cx.push(
                Diagnostic::new(Code::Syntax, span, "`file` takes a quoted path")
                    .with_label("expected a string")
                    .with_help("write e.g. `file=\"values.csv\"` (relative to the .tvl file's folder)"),
            );
            out.ok = false;
            continue;
        };
        let span = path.span;
        let Some(text) = read_text(path, owner, "write the bands inline", cx) else {
            out.ok = false;
            continue;
        };
        let mut data_lines = 0usize;
        let mut rows = 0usize;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            data_lines += 1;
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parsed = match fields[..] {
                // A field longer than any band or value is a bad row, shown
                // only by a short excerpt (not echoed whole in messages).
                [b, v] if b.len().max(v.len()) <= MAX_FIELD => split_quantity(b, span).zip(split_quantity(v, span)),
                _ => None,
            };
            let Some((mut band, value)) = parsed else {
                // The first line may be a header such as `band,value`.
                let header = data_lines == 1 && !line.starts_with(|c: char| c.is_ascii_digit() || ".+-".contains(c));
                if !header {
                    out.pending.push((
                        i + 1,
                        Diagnostic::new(
                            Code::Syntax,
                            span,
                            format!(
                                "`{}` line {}: expected `band,value`, found `{}`",
                                path.text,
                                i + 1,
                                short_text(line)
                            ),
                        )
                        .with_label(format!("bad row in line {}", i + 1))
                        .with_help("each row is a nominal band centre and its value, e.g. `31.5,-38.2dB`"),
                    ));
                    out.ok = false;
                }
                continue;
            };
            if band.unit.is_none() {
                band.unit = Some(Ident { text: "Hz".into(), span });
            }
            rows += 1;
            out.values.push((BandValue { band, value, span }, Some((path.text.clone(), i + 1))));
        }
        if rows == 0 && out.ok {
            cx.push(
                Diagnostic::new(Code::MissingParam, span, format!("`{}` has no `band,value` rows", path.text))
                    .with_label("empty")
                    .with_help("give one row per band, e.g. `31.5,-38.2dB`"),
            );
            out.ok = false;
        }
    }
    out
}

/// The text of the data file `path` names, read relative to the folder of
/// the .tvl file (or an allowed one), bounded in size; every problem is a
/// diagnostic at the path. `inline` is the help when there is no folder.
fn read_text(path: &Ident, owner: &str, inline: &str, cx: &mut Cx) -> Option<String> {
    let span = path.span;
    let Some(dir) = cx.dir.clone() else {
        cx.push(
            Diagnostic::new(Code::Structure, span, format!("{owner}: `file` cannot be read here"))
                .with_label("not read")
                .with_help(format!("the folder of this text is not known (it is not a saved file): {inline}")),
        );
        return None;
    };
    let full = match data_path(&dir, &path.text, &cx.allowed) {
        Ok(full) => full,
        Err(why) => {
            cx.push(
                Diagnostic::new(Code::UnknownName, span, format!("cannot read `{}`: {why}", path.text))
                    .with_label("outside the file's folder")
                    .with_help(
                        "data files are read from the folder of the .tvl file and below; to read another \
                         folder, give `--allow-path DIR` (e.g. `tvl solve --allow-path ../data model.tvl`)",
                    ),
            );
            return None;
        }
    };
    let text = match read_data_file(&full) {
        Ok(bytes) => match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(_) => {
                cx.push(
                    Diagnostic::new(Code::Syntax, span, format!("`{}` is not valid UTF-8", path.text))
                        .with_label("not text")
                        .with_help("save the CSV file as UTF-8 text"),
                );
                return None;
            }
        },
        Err(e) => {
            let reason = match e.kind() {
                std::io::ErrorKind::InvalidInput | std::io::ErrorKind::FileTooLarge => e.to_string(),
                std::io::ErrorKind::NotFound => "no such file".to_string(),
                std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
                _ => e.to_string(),
            };
            cx.push(
                Diagnostic::new(Code::UnknownName, span, format!("cannot read `{}`: {reason}", path.text))
                    .with_label("cannot read")
                    .with_help("the path is relative to the folder of the .tvl file: check its name and place"),
            );
            return None;
        }
    };
    Some(text)
}

/// The table of a [`ParamType::Table`](crate::registry::ParamType::Table)
/// parameter from `NAME="file.csv"`: the first line that is not blank or a
/// `#` comment names the columns, each further line is a row of as many
/// quantities (a number and its unit, e.g. `80MN/m`, `31.5Hz`, `0.2`), given
/// to the kind in SI with their units' dimensions. Every problem is a
/// diagnostic at the path that names the line; what the columns mean is the
/// kind's to check.
pub(super) fn table(value: &Value, pname: &str, owner: &str, cx: &mut Cx) -> Option<DataTable> {
    let Value::Str(path) = value else {
        cx.push(super::values::table_takes_path(pname, value.span()));
        return None;
    };
    let text = read_text(path, owner, "a table is read from a saved file only", cx)?;
    let span = path.span;
    let file = short_text(&path.text);
    let mut header: Option<(usize, Vec<String>)> = None;
    let mut rows = Vec::new();
    let mut ok = true;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some((_, columns)) = &header else {
            header = Some((i + 1, fields.iter().map(|f| short_text(f)).collect()));
            continue;
        };
        if fields.len() != columns.len() {
            cx.push(
                Diagnostic::new(
                    Code::Syntax,
                    span,
                    format!(
                        "`{file}` line {}: expected {} values ({}), found {}: `{}`",
                        i + 1,
                        columns.len(),
                        columns.join(","),
                        fields.len(),
                        short_text(line)
                    ),
                )
                .with_label(format!("bad row in line {}", i + 1))
                .with_help("each row has one value per column of the header, separated by commas"),
            );
            ok = false;
            continue;
        }
        let mut cells = Vec::with_capacity(fields.len());
        for f in fields {
            match cell(f, span) {
                Ok(c) => cells.push(c),
                Err((code, why, help)) => {
                    cx.push(
                        Diagnostic::new(code, span, format!("`{file}` line {}: {why}", i + 1))
                            .with_label(format!("bad value in line {}", i + 1))
                            .with_help(help),
                    );
                    ok = false;
                    break;
                }
            }
        }
        if cells.len() == columns.len() {
            rows.push(TableRow { line: i + 1, cells });
        }
    }
    let Some((header_line, columns)) = header else {
        cx.push(
            Diagnostic::new(Code::MissingParam, span, format!("`{file}` has no header and no rows"))
                .with_label("empty")
                .with_help("start with a header line naming the columns, then one row per line"),
        );
        return None;
    };
    ok.then_some(DataTable { file, header_line, columns, rows })
}

/// One cell of a table: a finite number and its unit, in SI.
fn cell(text: &str, span: Span) -> Result<Cell, (Code, String, String)> {
    let q = (text.len() <= MAX_FIELD).then(|| split_quantity(text, span)).flatten();
    let Some(q) = q else {
        return Err((
            Code::Syntax,
            format!("expected a number with its unit, found `{}`", short_text(text)),
            "write a number and its unit with no space, e.g. `31.5Hz`, `80MN/m`, `0.2`".into(),
        ));
    };
    let n: f64 = match q.number.parse() {
        Ok(n) if f64::is_finite(n) => n,
        _ => {
            return Err((
                Code::Range,
                format!("`{}` is not a finite number", short_text(&q.number)),
                "numbers must be finite 64-bit values".into(),
            ))
        }
    };
    let Some(u) = q.unit else { return Ok(Cell { value: n, dim: None }) };
    match crate::units::parse_unit(&u.text) {
        Ok(unit) if (n * unit.factor).is_finite() => Ok(Cell { value: n * unit.factor, dim: Some(unit.dim) }),
        Ok(_) => Err((
            Code::Range,
            format!("`{}` is too large to represent", short_text(text)),
            "numbers must be finite 64-bit values".into(),
        )),
        Err(_) => Err((
            Code::Unit,
            format!("unknown unit `{}` in `{}`", short_text(&u.text), short_text(text)),
            "write a unit tvl knows, e.g. `Hz`, `MN/m`, `kN/mm`, `N/mm3`, `MN/m3`".into(),
        )),
    }
}

/// `31.5`, `-38.2dB`, `1.2 kN` → a quantity whose spans are all `span`.
fn split_quantity(text: &str, span: Span) -> Option<Quantity> {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits_from = i;
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i == digits_from || !b[digits_from..i].iter().any(u8::is_ascii_digit) {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let number = text[..i].to_string();
    let unit = text[i..].trim();
    if unit.contains(char::is_whitespace) {
        return None;
    }
    let unit = (!unit.is_empty()).then(|| Ident { text: unit.to_string(), span });
    Some(Quantity { number, number_span: span, unit, span })
}

/// Longest field of a `file="…"` row read, bytes (`31.5`, `-38.2dB`).
const MAX_FIELD: usize = 40;

/// A short excerpt of a data file's line for a message: at most 40
/// characters, control characters escaped (`\u{1b}`), so a file cannot write
/// to the terminal through a diagnostic.
fn short_text(s: &str) -> String {
    let cut: String = s.chars().take(40).collect();
    let mut shown: String = cut
        .chars()
        .flat_map(|c| if c.is_control() { c.escape_unicode().collect::<Vec<_>>() } else { vec![c] })
        .collect();
    if s.chars().count() > 40 {
        shown.push('…');
    }
    shown
}

/// Where the data file written `written` in a .tvl file of folder `dir` is,
/// if it may be read: inside `dir` (or one of the `allowed` folders), after
/// following `..` and symbolic links. An absolute path, or one that leads out,
/// is refused with the reason. A file that does not exist is left for the
/// read to report, unless its very path leads out.
fn data_path(
    dir: &std::path::Path,
    written: &str,
    allowed: &[std::path::PathBuf],
) -> Result<std::path::PathBuf, String> {
    use std::path::{Component, Path};
    let p = Path::new(written);
    let full = dir.join(p);
    // An absolute path is read only from an allowed folder, even one that
    // names the file's own folder (a model that moves keeps its data).
    let absolute = p.is_absolute() || p.has_root();
    let inside = |c: &Path| {
        (!absolute)
            .then_some(dir)
            .into_iter()
            .chain(allowed.iter().map(|a| a.as_path()))
            .filter_map(|d| std::fs::canonicalize(d).ok())
            .any(|d| c.starts_with(d))
    };
    // The file after links, or, when it is not there, its folder after links.
    let resolved = std::fs::canonicalize(&full).ok().or_else(|| {
        let name = full.file_name()?;
        std::fs::canonicalize(full.parent()?).ok().map(|d| d.join(name))
    });
    let refused = || {
        if absolute {
            "an absolute path is refused".to_string()
        } else {
            "the path leads out of the folder of the .tvl file".to_string()
        }
    };
    match resolved {
        Some(c) if inside(&c) => Ok(full),
        Some(_) => Err(refused()),
        // Not even its folder is there: a path that stays inside by its very
        // words is read (and reported missing); one that does not is refused.
        None => {
            let lexical_inside =
                !absolute && !p.components().any(|c| matches!(c, Component::ParentDir | Component::Prefix(_)));
            if lexical_inside {
                Ok(full)
            } else {
                Err(refused())
            }
        }
    }
}

/// Name the file and line in the diagnostics pushed since `mark` by a value
/// read from a file, and keep them at the `file=` value. The errors of the
/// file's rows before that line go first, so all are in line order.
pub(super) fn from_file(
    cx: &mut Cx,
    mark: usize,
    at: &Option<(String, usize)>,
    span: Span,
    pending: &mut Vec<(usize, Diagnostic)>,
) {
    let Some((file, line)) = at else { return };
    for d in &mut cx.diags[mark..] {
        d.message = format!("`{file}` line {line}: {}", d.message);
        d.span = span;
        d.related.retain(|r| r.0 != span);
    }
    let before: Vec<Diagnostic> = pending.iter().filter(|p| p.0 < *line).map(|p| p.1.clone()).collect();
    pending.retain(|p| p.0 >= *line);
    cx.diags.splice(mark..mark, before);
}

/// Largest CSV data file read for `file="…"`, bytes (a band table is a few
/// hundred bytes; this bounds what a wrong path, `/dev/zero` say, can cost).
pub(crate) const MAX_DATA_FILE: u64 = 16 << 20;

/// Reads a `file="…"` value: a regular file of at most [`MAX_DATA_FILE`] bytes
/// (a fifo or device is refused rather than waited on or read forever).
fn read_data_file(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    crate::read_limited(path, MAX_DATA_FILE, false)
}
