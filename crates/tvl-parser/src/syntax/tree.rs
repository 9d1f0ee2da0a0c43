//! The syntax tree: statements and track blocks with the byte spans of their
//! parts, as [`parse`](super::parse) makes them.

use crate::diagnostic::Span;
use crate::statements::Statement;

/// A name with its place.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Ident {
    pub text: String,
    pub span: Span,
}

/// A number glued to an optional unit: `200MPa`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Quantity {
    pub number: String,
    pub number_span: Span,
    pub unit: Option<Ident>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Value {
    Quantity(Quantity),
    Name(Ident),
    Str(Ident),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Quantity(q) => q.span,
            Value::Name(i) | Value::Str(i) => i.span,
        }
    }
}

/// `key=value`, or a bare flag such as `log`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Opt {
    pub key: Ident,
    pub value: Option<Value>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RangeAst {
    pub from: Quantity,
    pub to: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StmtKind {
    Version {
        number: Ident,
    },
    Frequency {
        range: RangeAst,
        options: Vec<Opt>,
    },
    Bands {
        kind: Ident,
        range: RangeAst,
    },
    Plugin {
        path: Ident,
    },
    Spread {
        options: Vec<Opt>,
    },
    Load {
        target: Ident,
        amplitude: Quantity,
        options: Vec<Opt>,
    },
    Compare {
        tracks: Vec<Ident>,
        reference: Ident,
    },
    Sweep {
        component: Ident,
        param: Ident,
        range: RangeAst,
        options: Vec<Opt>,
    },
    Component {
        kind: Ident,
        name: Ident,
        params: Vec<Opt>,
    },
    Transfer {
        name: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    /// `limit [RECEIVER] [LEVEL] [BAND=LEVEL …] transfer=NAME [margin=…]`.
    Limit {
        name: Option<Ident>,
        level: Option<Quantity>,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    Spectrum {
        target: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    Roughness {
        target: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
    Cost {
        target: Ident,
        options: Vec<Opt>,
    },
    /// `choose COMPONENT.PARAM V1 [price…] V2 [price…] …`: `prices[i]` are
    /// the `cost` options written after value i (empty: none); `stray` the
    /// options written before the first value (an error); `range` the
    /// continuous form.
    Choose {
        component: Ident,
        param: Ident,
        values: Vec<Value>,
        prices: Vec<Vec<Opt>>,
        stray: Vec<Opt>,
        /// The range form `choose COMPONENT.PARAM FROM..TO [tol=…] [price…]`
        /// (then `values`, `prices` and `stray` are empty): the range and the
        /// options written after it.
        range: Option<(RangeAst, Vec<Opt>)>,
    },
    /// `choose COMPONENT as KIND key=value … [cost key=value …]`: a
    /// whole-component alternative (and its own cost, if given).
    ChooseAs {
        component: Ident,
        kind: Ident,
        params: Vec<Opt>,
        cost: Option<Vec<Opt>>,
    },
    /// `require QUANTITY(NODE[, FROM..TO]) <= VALUE | >= VALUE | in LO..HI
    /// [key=value …]`: a constraint on the track.
    Require {
        quantity: Ident,
        node: Ident,
        /// The frequency range inside the parentheses, if any (boxed, as
        /// the bound: they would make every statement as big as this one).
        band: Option<Box<RangeAst>>,
        bound: Box<BoundAst>,
        options: Vec<Opt>,
    },
    /// `profile NAME table 0m=120MPa …` or `profile NAME law E_ref=… …`: Young's
    /// modulus against depth, for a layer's `E=NAME`.
    Profile {
        name: Ident,
        values: Vec<BandValue>,
        options: Vec<Opt>,
    },
}

impl StmtKind {
    /// The statement of the table this is, `None` for a component (its first
    /// word is its kind, not a keyword).
    pub fn statement(&self) -> Option<Statement> {
        Some(match self {
            StmtKind::Version { .. } => Statement::Version,
            StmtKind::Frequency { .. } => Statement::Frequency,
            StmtKind::Bands { .. } => Statement::Bands,
            StmtKind::Plugin { .. } => Statement::Plugin,
            StmtKind::Spread { .. } => Statement::Spread,
            StmtKind::Load { .. } => Statement::Load,
            StmtKind::Compare { .. } => Statement::Compare,
            StmtKind::Sweep { .. } => Statement::Sweep,
            StmtKind::Component { .. } => return None,
            StmtKind::Transfer { .. } => Statement::Transfer,
            StmtKind::Limit { .. } => Statement::Limit,
            StmtKind::Spectrum { .. } => Statement::Spectrum,
            StmtKind::Roughness { .. } => Statement::Roughness,
            StmtKind::Cost { .. } => Statement::Cost,
            StmtKind::Choose { .. } | StmtKind::ChooseAs { .. } => Statement::Choose,
            StmtKind::Profile { .. } => Statement::Profile,
            StmtKind::Require { .. } => Statement::Require,
        })
    }
}

/// The bound of a `require`: `<= VALUE`, `>= VALUE` or `in LO..HI`; `op`
/// is the operator's span.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BoundAst {
    AtMost { op: Span, value: Quantity },
    AtLeast { op: Span, value: Quantity },
    In { op: Span, range: RangeAst },
}

/// `20Hz=-5dB`: a value for the third-octave band of that nominal centre.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BandValue {
    pub band: Quantity,
    pub value: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stmt {
    pub kind: StmtKind,
    /// The whole statement, without trailing comment.
    pub span: Span,
}

/// `track NAME { … }`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrackBlock {
    /// `None` when the header line did not parse (the block is still kept so
    /// its body is checked and its `}` matched).
    pub name: Option<Ident>,
    pub header: Span,
    pub body: Vec<Item>,
    pub close: Option<Span>,
    /// The lines of the block (its header included) that did not parse. Checks
    /// of what is missing (no component, no rock, no load, no `spread` before a
    /// component) are skipped where a broken line may hold the missing piece:
    /// its syntax error says enough.
    pub broken: Vec<Span>,
    /// The names broken component lines seem to give (their second word), so
    /// that a `load` on one is not also an unknown name.
    pub broken_names: Vec<String>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
#[allow(clippy::large_enum_variant)] // statements dominate; boxing them buys nothing here
pub enum Item {
    Stmt(Stmt),
    Track(TrackBlock),
}

/// A comment, kept for the formatter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    pub span: Span,
    /// Whether code stands before it on the same line.
    pub trailing: bool,
}

#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SyntaxTree {
    pub items: Vec<Item>,
    pub comments: Vec<Comment>,
    /// The names broken top-level `transfer` lines seem to give, so that a
    /// `limit` naming one is not also an unknown name.
    pub broken_transfers: Vec<String>,
}
