//! `measured NAME file="pad.csv" [thickness=…] [stiffness=storage|magnitude]`:
//! a resilient pad or mat whose dynamic stiffness is given per frequency (a
//! datasheet, an EN 16730 or DIN 45673-1 laboratory test). A massless element
//! between two nodes like `spring`, `[[k*, −k*], [−k*, k*]]`, with k*(f)
//! interpolated in the table: log–log in k′ against f, the loss factor η
//! linear in log f, exact at the rows. The grid must lie inside the table's
//! frequencies ([`Limits::frequencies`]).

use std::f64::consts::TAU;
use std::sync::Arc;

use num_complex::Complex64;
use tvl_ir::schema::{
    Cell, DataTable, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Params, Rejection, RejectionKind,
};
use tvl_ir::{Dimension, Track};

use super::{sig, sources, units, Kind, Limits, Site, Static, RANGE_SLACK};
use crate::element::{DynamicStiffness, Element, ElementError, FrequencyFunction};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

/// What the stiffness column of a `frequency,stiffness,loss` table is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convention {
    /// The storage stiffness k′: k* = k′(1 + iη), as the built-in `spring`.
    Storage,
    /// The magnitude |k*|: k* = |k|(1 + iη)/√(1 + η²).
    Magnitude,
}

/// The checked table of a `measured` component: per row, in SI, the
/// frequency, the storage stiffness k′ (N/m, or N/m³ per area) and the loss
/// factor η.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub frequencies: Vec<f64>,
    pub storage: Vec<f64>,
    pub loss: Vec<f64>,
    /// The stiffness is a bed modulus, multiplied by the spread's area.
    pub per_area: bool,
    /// Construction height, m.
    pub thickness: f64,
    pub convention: Convention,
}

impl Measured {
    /// (k′, η) at `f` Hz: log–log in k′, η linear in log f between the
    /// neighbouring rows; exact at the rows. `None` outside the table.
    pub fn at(&self, f: f64) -> Option<(f64, f64)> {
        let (fs, n) = (&self.frequencies, self.frequencies.len());
        let (lo, hi) = (fs[0], fs[n - 1]);
        if !(f >= lo * (1.0 - RANGE_SLACK) && f <= hi * (1.0 + RANGE_SLACK)) {
            return None;
        }
        let f = f.clamp(lo, hi);
        let j = fs.partition_point(|&x| x < f);
        if j < n && fs[j] == f {
            return Some((self.storage[j], self.loss[j]));
        }
        let (a, b) = (j - 1, j);
        let t = (f / fs[a]).ln() / (fs[b] / fs[a]).ln();
        let k = (self.storage[a].ln() + t * (self.storage[b] / self.storage[a]).ln()).exp();
        let eta = self.loss[a] + t * (self.loss[b] - self.loss[a]);
        Some((k, eta))
    }

    fn range(&self) -> (f64, f64) {
        (self.frequencies[0], *self.frequencies.last().unwrap_or(&self.frequencies[0]))
    }
}

/// The function element of a `measured` component: the table and the area
/// its bed modulus is multiplied by (1 for a total stiffness).
#[derive(Debug, Clone)]
pub struct MeasuredElement {
    pub table: Arc<Measured>,
    pub area: f64,
}

impl FrequencyFunction for MeasuredElement {
    fn stiffness(&self, omega: f64) -> Result<DynamicStiffness, ElementError> {
        let f = omega / TAU;
        let Some((k, eta)) = self.table.at(f) else {
            let (lo, hi) = self.table.range();
            return Err(ElementError::OutOfRange { frequency: f, lo, hi });
        };
        let k = Complex64::new(k * self.area, k * self.area * eta);
        Ok([[k, -k], [-k, k]])
    }
    fn origin(&self) -> (String, String) {
        ("built-in".into(), "measured".into())
    }
}

pub struct MeasuredKind;

const LAYOUTS: &str = "`frequency,stiffness,loss` or `frequency,real,imag`";

fn reject(error: RejectionKind, message: String, label: &str, help: &str) -> Rejection {
    Rejection { parameter: Some("file"), error, message, label: label.into(), help: help.into(), found: None }
}

/// The table's name and line for a message.
fn at(t: &DataTable, line: usize) -> String {
    format!("`{}` line {line}", t.file)
}

/// A frequency cell in Hz (a bare number is Hz).
fn frequency(t: &DataTable, line: usize, c: Cell) -> Result<f64, Rejection> {
    match c.dim {
        None => Ok(c.value),
        Some(d) if d == Dimension::FREQUENCY => Ok(c.value),
        Some(d) => Err(reject(
            RejectionKind::Unit,
            format!("{}: the frequency must be in Hz, found {}", at(t, line), d.describe()),
            "not a frequency",
            "write the frequency bare (Hz) or with `Hz`, e.g. `31.5Hz`",
        )),
    }
}

/// A stiffness cell: the value and whether it is per area.
fn stiffness(t: &DataTable, line: usize, c: Cell, column: &str) -> Result<(f64, bool), Rejection> {
    match c.dim {
        Some(d) if d == Dimension::STIFFNESS => Ok((c.value, false)),
        Some(d) if d == Dimension::BED_MODULUS => Ok((c.value, true)),
        None => Err(reject(
            RejectionKind::Unit,
            format!("{}: the {column} has no unit", at(t, line)),
            "bare number",
            "a bare number is ambiguous: write a stiffness (`80MN/m`, `80kN/mm`) or a bed modulus per area \
             (`0.1N/mm3`, `100MN/m3`)",
        )),
        Some(d) => Err(reject(
            RejectionKind::Unit,
            format!("{}: the {column} must be a stiffness or a bed modulus, found {}", at(t, line), d.describe()),
            "wrong unit",
            "write a stiffness (`80MN/m`) or a bed modulus per area (`0.1N/mm3`)",
        )),
    }
}

fn loss(t: &DataTable, line: usize, c: Cell) -> Result<f64, Rejection> {
    match c.dim {
        None => Ok(c.value),
        Some(d) if d == Dimension::RATIO => Ok(c.value),
        Some(d) => Err(reject(
            RejectionKind::Unit,
            format!("{}: the loss factor is a plain number, found {}", at(t, line), d.describe()),
            "not a loss factor",
            "write the loss factor η as a plain number, e.g. `0.2`",
        )),
    }
}

/// The rows of a table, checked: frequencies > 0 and strictly increasing,
/// stiffnesses of one dimension with a positive storage part, η ≥ 0.
fn rows(t: &DataTable, real_imag: bool, magnitude: bool) -> Result<(Measured, bool), Rejection> {
    let mut m = Measured {
        frequencies: Vec::new(),
        storage: Vec::new(),
        loss: Vec::new(),
        per_area: false,
        thickness: 0.0,
        convention: if magnitude { Convention::Magnitude } else { Convention::Storage },
    };
    let mut dim: Option<(bool, usize)> = None;
    for r in &t.rows {
        let line = r.line;
        let f = frequency(t, line, r.cells[0])?;
        if f.is_nan() || f <= 0.0 {
            return Err(reject(
                RejectionKind::Range,
                format!("{}: the frequency must be above 0 Hz", at(t, line)),
                "not above 0 Hz",
                "a table starts at a positive frequency (interpolation is in log f)",
            ));
        }
        if let Some(&prev) = m.frequencies.last() {
            if f <= prev {
                return Err(reject(
                    RejectionKind::Range,
                    format!("{}: frequencies must increase, {} Hz follows {} Hz", at(t, line), sig(f), sig(prev)),
                    "not increasing",
                    "sort the rows by frequency, each frequency once",
                ));
            }
        }
        let first = if real_imag { "real part" } else { "stiffness" };
        let (k1, per_area) = stiffness(t, line, r.cells[1], first)?;
        let (k, eta) = if real_imag {
            let (k2, per_area2) = stiffness(t, line, r.cells[2], "imaginary part")?;
            if per_area2 != per_area {
                return Err(mixed(t, line));
            }
            if k1.is_nan() || k1 <= 0.0 {
                return Err(reject(
                    RejectionKind::Range,
                    format!("{}: the real part (storage stiffness) must be above 0", at(t, line)),
                    "not above 0",
                    "a pad's storage stiffness is positive",
                ));
            }
            (k1, k2 / k1)
        } else {
            (k1, loss(t, line, r.cells[2])?)
        };
        if k.is_nan() || k <= 0.0 {
            return Err(reject(
                RejectionKind::Range,
                format!("{}: the stiffness must be above 0", at(t, line)),
                "not above 0",
                "a pad's stiffness is positive",
            ));
        }
        if eta.is_nan() || eta < 0.0 {
            return Err(reject(
                RejectionKind::Range,
                format!("{}: the loss factor must be 0 or more, found {}", at(t, line), sig(eta)),
                "negative loss",
                "a negative loss factor (or imaginary part) is an active material, which a pad is not",
            ));
        }
        match dim {
            None => dim = Some((per_area, line)),
            Some((d, _)) if d != per_area => return Err(mixed(t, line)),
            Some(_) => {}
        }
        let k = if magnitude { k / (1.0 + eta * eta).sqrt() } else { k };
        m.frequencies.push(f);
        m.storage.push(k);
        m.loss.push(eta);
    }
    let per_area = dim.is_some_and(|d| d.0);
    m.per_area = per_area;
    Ok((m, per_area))
}

fn mixed(t: &DataTable, line: usize) -> Rejection {
    reject(
        RejectionKind::Unit,
        format!("{}: stiffness and bed modulus mixed in one table", at(t, line)),
        "mixed dimensions",
        "write every row as a stiffness (`80MN/m`) or every row as a bed modulus (`0.1N/mm3`)",
    )
}

impl Kind for MeasuredKind {
    type Data = Measured;

    fn schema(&self) -> Option<KindSchema> {
        Some(KindSchema {
            name: "measured".into(),
            doc: "a resilient pad or mat whose dynamic stiffness is given per frequency in a CSV table".into(),
            reference: None,
            params: vec![
                ParamSchema::new(
                    "file",
                    ParamType::Table,
                    "CSV table `frequency,stiffness,loss` or `frequency,real,imag`, relative to the .tvl file",
                ),
                ParamSchema::q("thickness", Dimension::LENGTH, "construction height (depth advances through it)")
                    .default(0.0)
                    .non_negative()
                    .typical(0.0, 200.0, "mm", units::MM, sources::MATS),
                ParamSchema::new(
                    "stiffness",
                    ParamType::Choice(vec!["storage".into(), "magnitude".into()]),
                    "what the stiffness column is: the storage stiffness k′ or the magnitude |k*|",
                )
                .default(0.0),
            ],
            alternatives: vec![],
            has_thickness: true,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<Measured, Rejection> {
        let Some(t) = p.table("file") else {
            return Err(Rejection {
                parameter: None,
                error: RejectionKind::Incomplete,
                message: "`file` has no table".into(),
                label: String::new(),
                help: String::new(),
                found: None,
            });
        };
        let cols: Vec<String> = t.columns.iter().map(|c| c.to_ascii_lowercase()).collect();
        let real_imag = match cols.iter().map(String::as_str).collect::<Vec<_>>()[..] {
            ["frequency", "stiffness", "loss"] => false,
            ["frequency", "real", "imag"] => true,
            _ => {
                return Err(reject(
                    RejectionKind::MissingParam,
                    format!("{}: the header must be {LAYOUTS}, found `{}`", at(t, t.header_line), t.columns.join(",")),
                    "bad header",
                    "start the table with a header line naming its columns, e.g. `frequency,stiffness,loss`",
                ))
            }
        };
        let magnitude = p.get("stiffness") == Some(1.0);
        if magnitude && real_imag {
            return Err(Rejection {
                parameter: Some("stiffness"),
                error: RejectionKind::ConflictingParams,
                message: format!(
                    "`stiffness=magnitude` does not apply to the `frequency,real,imag` layout of `{}`",
                    t.file
                ),
                label: "not with real and imaginary parts".into(),
                help: "real and imaginary parts are k′ and k″ already: remove `stiffness=magnitude`".into(),
                found: None,
            });
        }
        if t.rows.len() < 2 {
            return Err(reject(
                RejectionKind::MissingParam,
                format!("`{}` has {} row(s): a table needs at least 2", t.file, t.rows.len()),
                "too few rows",
                "give the stiffness at two frequencies at least (for a constant stiffness, use `spring`)",
            ));
        }
        let (mut m, _) = rows(t, real_imag, magnitude)?;
        m.thickness = p.get("thickness").unwrap_or(0.0);
        Ok(m)
    }

    fn thickness(&self, d: &Measured) -> f64 {
        d.thickness
    }

    fn added_nodes(&self, _: &Measured) -> usize {
        1
    }

    /// A bed modulus is multiplied by the area at the element's mid-thickness.
    fn stamp(&self, d: &Measured, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        let area =
            if d.per_area { site.area_below_top(0.5 * d.thickness).ok_or_else(|| site.needs_spread())? } else { 1.0 };
        plan.element(site.node, Element::Function(Arc::new(MeasuredElement { table: Arc::new(d.clone()), area })));
        Ok(())
    }

    /// The storage stiffness at the table's lowest frequency.
    fn statics(&self, d: &Measured, site: &Site<'_>, _: Option<&Geometry>) -> Static {
        let k = d.storage[0];
        let stiffness = if d.per_area { site.area_below_top(0.5 * d.thickness).map(|a| k * a) } else { Some(k) };
        Static::Spring { stiffness, mass: 0.0 }
    }

    fn facts(&self, d: &Measured, site: &Site<'_>, _: &Track, _: Option<&Geometry>) -> Vec<String> {
        let n = d.frequencies.len() - 1;
        let (unit, scale, what) = if d.per_area { ("MN/m3", 1e6, "bed modulus") } else { ("MN/m", 1e6, "stiffness") };
        let mut f = vec![
            format!("table of {} rows, {}–{} Hz", n + 1, sig(d.frequencies[0]), sig(d.frequencies[n])),
            format!(
                "storage {what} k′ = {} {unit} (η = {}) at {} Hz, {} {unit} (η = {}) at {} Hz",
                sig(d.storage[0] / scale),
                sig(d.loss[0]),
                sig(d.frequencies[0]),
                sig(d.storage[n] / scale),
                sig(d.loss[n]),
                sig(d.frequencies[n])
            ),
        ];
        if d.per_area {
            if let Some(a) = site.area_below_top(0.5 * d.thickness) {
                f.push(format!(
                    "per area, on {} m²: total k′ = {}–{} MN/m",
                    sig(a),
                    sig(d.storage[0] * a / 1e6),
                    sig(d.storage[n] * a / 1e6)
                ));
            }
        } else {
            f.push("total stiffness (not per area)".into());
        }
        f.push(format!("static stiffness: k′ at {} Hz, the table's lowest frequency", sig(d.frequencies[0])));
        f
    }

    fn values_si(&self, d: &Measured) -> Vec<(String, f64)> {
        let n = d.frequencies.len() - 1;
        let k = if d.per_area { "s" } else { "k" };
        vec![
            ("f_min".into(), d.frequencies[0]),
            ("f_max".into(), d.frequencies[n]),
            (format!("{k}_min_f"), d.storage[0]),
            (format!("{k}_max_f"), d.storage[n]),
            ("loss_min_f".into(), d.loss[0]),
            ("loss_max_f".into(), d.loss[n]),
            ("thickness".into(), d.thickness),
        ]
    }

    fn limits(&self, d: &Measured) -> Limits {
        Limits { frequencies: Some(d.range()), needs_spread: d.per_area }
    }
}
