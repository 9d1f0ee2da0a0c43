//! The schema vocabulary of component kinds: parameters, their dimensions,
//! defaults, ranges, alternatives and typical values, and what a kind's
//! lowering may reject. The front end validates text against these schemas;
//! the solver's kind table writes them (one module per kind), and a plugin
//! kind is described by the same vocabulary.

use std::sync::Arc;

use crate::component::ExternalStiffness;
use crate::dimension::Dimension;

/// What values a parameter takes.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamType {
    /// A quantity of this dimension, stored in SI.
    Quantity(Dimension),
    /// A whole number (no unit).
    Integer,
    /// One of a set of words (`coupling=rigid`).
    Choice(Vec<String>),
    /// A CSV table read from `NAME="file.csv"`: a header line naming the
    /// columns, then rows of quantities with their units (a [`DataTable`]).
    Table,
}

/// One cell of a [`DataTable`]: its value in SI and the dimension of its
/// unit, `None` for a bare number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    pub value: f64,
    pub dim: Option<Dimension>,
}

/// A row of a [`DataTable`], with its line in the file (1-based).
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    pub line: usize,
    pub cells: Vec<Cell>,
}

/// A table parameter's value as the front end read it: the file's name as
/// written, its header's column names (trimmed, as written) and its rows,
/// each with as many cells as the header has columns. A kind's lowering
/// checks what the columns mean and rejects what does not fit.
#[derive(Debug, Clone, PartialEq)]
pub struct DataTable {
    pub file: String,
    /// The line of the header (1-based).
    pub header_line: usize,
    pub columns: Vec<String>,
    pub rows: Vec<TableRow>,
}

/// A bound of an allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    pub value: f64,
    pub inclusive: bool,
}

impl Bound {
    pub const fn incl(value: f64) -> Option<Bound> {
        Some(Bound { value, inclusive: true })
    }
    pub const fn excl(value: f64) -> Option<Bound> {
        Some(Bound { value, inclusive: false })
    }
}

/// Which warning a [`Caution`] raises (the front end maps it to its code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CautionCode {
    /// A damping ratio beyond what track materials show.
    HighDamping,
    /// A density so low that the component is nearly massless.
    NearlyMassless,
}

/// A warning that a value is legal but suspicious.
#[derive(Debug, Clone, PartialEq)]
pub struct Caution {
    pub above: Option<f64>,
    pub below: Option<f64>,
    pub code: CautionCode,
    pub message: String,
}

/// The range a value of a parameter usually lies in, and where that range
/// comes from. A value outside it is legal but gets a
/// `tvl::warning::implausible` (docs/language.md lists every range).
#[derive(Debug, Clone, PartialEq)]
pub struct Typical {
    /// Bounds in SI, inclusive.
    pub lo: f64,
    pub hi: f64,
    /// The unit the parameter is usually written in, for messages (`MN/m3`,
    /// `%`, `deg`); empty for a plain number.
    pub unit: String,
    /// The SI value of one `unit` (1e6 for `MN/m3`). The front end's tests
    /// check every factor against its unit parser.
    pub factor: f64,
    /// Where the range comes from: the paper's tables, a datasheet, a textbook.
    pub source: String,
}

impl Typical {
    /// A range written in `unit`, one of which is `factor` in SI
    /// (`Typical::new(2.0, 500.0, "MN/m3", 1e6, …)`).
    pub fn new(lo: f64, hi: f64, unit: &str, factor: f64, source: &str) -> Typical {
        Typical { lo: lo * factor, hi: hi * factor, unit: unit.into(), factor, source: source.into() }
    }

    pub fn contains(&self, v: f64) -> bool {
        v >= self.lo && v <= self.hi
    }

    /// "2–500 MN/m3", "0–50 %", "0–45°", "0.1–0.45".
    pub fn range_text(&self) -> String {
        let (lo, hi) = (fmt_typical(self.lo / self.factor), fmt_typical(self.hi / self.factor));
        match self.unit.as_str() {
            "" => format!("{lo}–{hi}"),
            "deg" => format!("{lo}–{hi}°"),
            u => format!("{lo}–{hi} {u}"),
        }
    }

    /// A value in the usual unit: "0.02 MN/m3".
    pub fn in_unit(&self, v: f64) -> String {
        let n = fmt_typical(v / self.factor);
        match self.unit.as_str() {
            "" => n,
            "deg" => format!("{n}°"),
            u => format!("{n} {u}"),
        }
    }
}

/// A number for a range: up to 4 significant digits, no trailing zeros.
fn fmt_typical(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e7).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
    }
}

/// One parameter of a kind or a statement.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSchema {
    pub name: String,
    pub ty: ParamType,
    /// Default in SI (or the index of the default word for a choice); `None`
    /// means required unless the parameter belongs to an alternative.
    pub default: Option<f64>,
    pub min: Option<Bound>,
    pub max: Option<Bound>,
    pub caution: Option<Caution>,
    /// The range the value usually lies in (`None`: any allowed value is
    /// usual, e.g. a word, or a cost in the file's currency).
    pub typical: Option<Typical>,
    /// What it is, e.g. "Young's modulus".
    pub doc: String,
}

impl ParamSchema {
    /// A required parameter of type `ty`, no range.
    pub fn new(name: &str, ty: ParamType, doc: &str) -> Self {
        ParamSchema {
            name: name.into(),
            ty,
            default: None,
            min: None,
            max: None,
            caution: None,
            typical: None,
            doc: doc.into(),
        }
    }
    /// A quantity of dimension `dim`.
    pub fn q(name: &str, dim: Dimension, doc: &str) -> Self {
        Self::new(name, ParamType::Quantity(dim), doc)
    }
    pub fn default(mut self, v: f64) -> Self {
        self.default = Some(v);
        self
    }
    pub fn positive(mut self) -> Self {
        self.min = Bound::excl(0.0);
        self
    }
    pub fn non_negative(mut self) -> Self {
        self.min = Bound::incl(0.0);
        self
    }
    pub fn min(mut self, b: Option<Bound>) -> Self {
        self.min = b;
        self
    }
    pub fn max(mut self, b: Option<Bound>) -> Self {
        self.max = b;
        self
    }
    pub fn caution(mut self, c: Caution) -> Self {
        self.caution = Some(c);
        self
    }
    /// The typical range, in `unit` (one of which is `factor` in SI), and its source.
    pub fn typical(mut self, lo: f64, hi: f64, unit: &str, factor: f64, source: &str) -> Self {
        self.typical = Some(Typical::new(lo, hi, unit, factor, source));
        self
    }
    pub fn dimension(&self) -> Option<Dimension> {
        match &self.ty {
            ParamType::Quantity(d) => Some(*d),
            _ => None,
        }
    }
    /// The allowed range as text, e.g. "(0, ∞)" or "[0, 1)".
    pub fn range_text(&self) -> String {
        let lo = match self.min {
            Some(b) => format!("{}{}", if b.inclusive { "[" } else { "(" }, fmt_num(b.value)),
            None => "(−∞".into(),
        };
        let hi = match self.max {
            Some(b) => format!("{}{}", fmt_num(b.value), if b.inclusive { "]" } else { ")" }),
            None => "∞)".into(),
        };
        format!("{lo}, {hi}")
    }
}

fn fmt_num(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// Among a kind's parameters: at most one of these sets may be given (each set
/// complete); with `required`, exactly one.
#[derive(Debug, Clone, PartialEq)]
pub struct Alternative {
    pub sets: Vec<Vec<String>>,
    pub required: bool,
}

impl Alternative {
    /// `Alternative::of(&[&["k"], &["s"]], true)`: exactly one of `k` and `s`.
    pub fn of(sets: &[&[&str]], required: bool) -> Alternative {
        Alternative { sets: sets.iter().map(|s| s.iter().map(|p| p.to_string()).collect()).collect(), required }
    }
}

/// When a component needs a `spread` before it.
#[derive(Debug, Clone, PartialEq)]
pub enum NeedsSpread {
    Never,
    Always,
    /// When any of these parameters is given.
    When(Vec<String>),
}

/// Where a kind comes from.
#[derive(Debug, Clone)]
pub enum Origin {
    Builtin,
    Plugin {
        plugin: String,
        stiffness: Arc<dyn ExternalStiffness>,
    },
    /// A plugin kind whose library was not loaded (`--no-plugins`, editors):
    /// its parameters cannot be checked.
    Unloaded,
}

/// A component kind's schema: what the front end validates a statement against.
#[derive(Debug, Clone)]
pub struct KindSchema {
    pub name: String,
    /// One line: what the component is.
    pub doc: String,
    /// The paper's equation, if any.
    pub reference: Option<String>,
    pub params: Vec<ParamSchema>,
    pub alternatives: Vec<Alternative>,
    pub has_thickness: bool,
    pub needs_spread: NeedsSpread,
    pub origin: Origin,
}

impl KindSchema {
    pub fn param(&self, name: &str) -> Option<&ParamSchema> {
        self.params.iter().find(|p| p.name == name)
    }
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }
    /// Whether a parameter is part of an alternative.
    pub fn alternative_of(&self, name: &str) -> Option<&Alternative> {
        self.alternatives.iter().find(|a| a.sets.iter().any(|s| s.iter().any(|p| p == name)))
    }
    pub fn is_builtin(&self) -> bool {
        matches!(self.origin, Origin::Builtin)
    }
}

/// The checked values of one component statement, as a kind's lowering sees
/// them: per parameter of `schema` (in its order), the value in SI (a default
/// filled in) and whether the file wrote it.
#[derive(Debug, Clone, Copy)]
pub struct Params<'a> {
    pub schema: &'a KindSchema,
    pub values: &'a [Option<f64>],
    pub given: &'a [bool],
    /// Per schema parameter, the table read for a [`ParamType::Table`]
    /// parameter (empty, or `None`, for the others).
    pub tables: &'a [Option<Arc<DataTable>>],
}

impl Params<'_> {
    /// The table of parameter `name`, if it was read.
    pub fn table(&self, name: &str) -> Option<&DataTable> {
        self.schema.param_index(name).and_then(|i| self.tables.get(i)).and_then(|t| t.as_deref())
    }
    /// The value of parameter `name` in SI, if it has one.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.schema.param_index(name).and_then(|i| self.values.get(i).copied().flatten())
    }
    /// Whether the file wrote parameter `name`.
    pub fn given(&self, name: &str) -> bool {
        self.schema.param_index(name).is_some_and(|i| self.given.get(i).copied().unwrap_or(false))
    }
    /// The damping ratio ξ from `damp`, or from a loss factor `loss` = 2ξ.
    pub fn damping(&self) -> f64 {
        if self.given("loss") {
            self.get("loss").unwrap_or(0.0) / 2.0
        } else {
            self.get("damp").unwrap_or(0.0)
        }
    }
    /// The value of a parameter the kind needs. Without one (the front end
    /// has already reported the statement's missing or invalid value) it is
    /// an [`RejectionKind::Incomplete`] rejection, which adds no diagnostic.
    pub fn require(&self, name: &str) -> Result<f64, Rejection> {
        self.get(name).ok_or_else(|| Rejection {
            parameter: None,
            error: RejectionKind::Incomplete,
            message: format!("`{name}` has no value"),
            label: String::new(),
            help: String::new(),
            found: None,
        })
    }
}

/// What kind of mistake a [`Rejection`] is (the front end's diagnostic code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RejectionKind {
    /// A value legal on its own, out of range with the others.
    Range,
    /// Parameters that exclude each other.
    ConflictingParams,
    /// A parameter the given ones need.
    MissingParam,
    /// A value of the wrong dimension, or one without its unit.
    Unit,
    /// A value the front end has already reported (missing or invalid): the
    /// component is not made, and no second diagnostic is written.
    Incomplete,
}

/// Why a kind's lowering refused checked values: the front end turns it into
/// a diagnostic at `parameter` (when written) or at the statement.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejection {
    pub parameter: Option<&'static str>,
    pub error: RejectionKind,
    pub message: String,
    pub label: String,
    pub help: String,
    /// A value to append to the message as ", found VALUE" (formatted by the
    /// front end in the unit of this dimension).
    pub found: Option<(f64, Dimension)>,
}
