//! The checked model: tracks, their statements and the file-level studies.

use std::fmt;
use std::sync::Arc;

use crate::component::Component;
use crate::grid::{Bands, Grid};
use crate::ComponentKind;

/// Opaque handle to the place in the source a statement came from. Only the front
/// end that produced the model can turn it back into a span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceId(pub u32);

/// A whole checked file.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub tracks: Vec<Track>,
    pub comparisons: Vec<Comparison>,
    /// The `sweep` grids, one per track that has `sweep` statements.
    pub sweeps: Vec<Sweep>,
    /// The `transfer` statements: floor velocity level → room sound level.
    pub transfers: Vec<Transfer>,
    /// The `limit` statements, one per receiver, in file order: every track
    /// is assessed against each, and must meet all of them.
    pub limits: Vec<Limit>,
    /// The `spectrum` and `roughness` statements, at most one per track.
    pub excitations: Vec<Excitation>,
    /// The `cost` statements of every track.
    pub costs: Vec<Cost>,
    /// The `choose` statements of every track: the design space of `tvl optimize`.
    pub choices: Vec<Choice>,
    /// The `require` statements of every track: engineering constraints on
    /// the track itself, checked by `tvl solve` and per design by `tvl optimize`.
    pub requirements: Vec<Requirement>,
}

/// `require QUANTITY(NODE[, FROM..TO]) <= | >= VALUE` or `… in LO..HI`: a
/// constraint on the track itself (docs/language.md, `require`; the physics
/// of each quantity in docs/model.md, "Requirements").
#[derive(Debug, Clone, PartialEq)]
pub struct Requirement {
    /// Index of the track in [`Model::tracks`].
    pub track: usize,
    /// The node it is about, by name (a design of `tvl optimize` may number
    /// its nodes differently; the name stays).
    pub node: String,
    pub quantity: Required,
    pub bound: RequiredBound,
    /// The statement as written, without `require ` (for outputs).
    pub text: String,
    pub source: SourceId,
}

/// What a [`Requirement`] bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Required {
    /// `deflection(NODE)`: the static deflection of the node, m, under the
    /// static load `load` (N), or, when `None`, under the weight of the
    /// lumped masses at and above the node (the vehicle's masses above a rail).
    Deflection { load: Option<f64> },
    /// `stiffness(NODE)`: the static stiffness of the chain below the node,
    /// N/m; with `band` (Hz, inclusive), the magnitude |K(f)| of its dynamic
    /// stiffness at the grid frequencies in that range (the smallest for
    /// `>=`, the largest for `<=`, both for `in`).
    Stiffness { band: Option<(f64, f64)> },
    /// `resonance(NODE)`: the grid frequency, Hz, at which the force into the
    /// rock per unit force at the node (the loaded node) peaks.
    Resonance,
    /// `height(NODE)`: the construction height, m: the sum of the
    /// thicknesses of the components below the node down to the rock.
    Height,
}

impl Required {
    /// The word of the statement: `deflection`, `stiffness`, `resonance`, `height`.
    pub fn word(&self) -> &'static str {
        match self {
            Required::Deflection { .. } => "deflection",
            Required::Stiffness { .. } => "stiffness",
            Required::Resonance => "resonance",
            Required::Height => "height",
        }
    }

    /// The SI unit of the quantity, as outputs print it.
    pub fn unit(&self) -> &'static str {
        match self {
            Required::Deflection { .. } | Required::Height => "m",
            Required::Stiffness { .. } => "N/m",
            Required::Resonance => "Hz",
        }
    }
}

/// The bound of a [`Requirement`], in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RequiredBound {
    AtMost(f64),
    AtLeast(f64),
    /// Both inclusive, `lo <= hi`.
    Between(f64, f64),
}

impl RequiredBound {
    /// Whether `lo..=hi` (the quantity's smallest and largest value: equal
    /// for a single value) meets the bound. NaN never does.
    pub fn holds(&self, lo: f64, hi: f64) -> bool {
        match *self {
            RequiredBound::AtMost(b) => hi <= b,
            RequiredBound::AtLeast(b) => lo >= b,
            RequiredBound::Between(a, b) => lo >= a && hi <= b,
        }
    }

    /// The value to report of `lo..=hi` against this bound: the one that
    /// decides (the largest for `<=`, the smallest for `>=`; for a range,
    /// the one outside it, else the one nearer an end relative to the range).
    pub fn decisive(&self, lo: f64, hi: f64) -> f64 {
        match *self {
            RequiredBound::AtMost(_) => hi,
            RequiredBound::AtLeast(_) => lo,
            RequiredBound::Between(a, b) => {
                if lo < a || lo.is_nan() {
                    lo
                } else if hi > b || hi.is_nan() {
                    hi
                } else if lo - a <= b - hi {
                    lo
                } else {
                    hi
                }
            }
        }
    }

    /// The bound as a text, in the quantity's SI unit: `<= 0.002`, `in 8..20`.
    pub fn describe(&self) -> String {
        match *self {
            RequiredBound::AtMost(b) => format!("<= {b}"),
            RequiredBound::AtLeast(b) => format!(">= {b}"),
            RequiredBound::Between(a, b) => format!("in {a}..{b}"),
        }
    }

    /// (lower, upper) bound, `None` where there is none.
    pub fn limits(&self) -> (Option<f64>, Option<f64>) {
        match *self {
            RequiredBound::AtMost(b) => (None, Some(b)),
            RequiredBound::AtLeast(b) => (Some(b), None),
            RequiredBound::Between(a, b) => (Some(a), Some(b)),
        }
    }
}

/// `choose COMPONENT.PARAM V1 V2 …`: alternative values of one parameter. The
/// track as written is one design; `tvl optimize` rewrites the statement's
/// parameter to each value (as written, so every variant is checked like a
/// written file).
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// Index of the track in [`Model::tracks`].
    pub track: usize,
    /// `COMPONENT.PARAM`.
    pub parameter: String,
    /// The values as written (`0.8m`), and in SI.
    pub values_text: Vec<String>,
    pub values: Vec<f64>,
    /// The `key=value` option to replace in the component statement, or (when
    /// the parameter is not written there) the empty place at the statement's
    /// end where `key=value` is added.
    pub target: SourceId,
    /// Whether `target` is an existing option (replace) or an insertion point.
    pub replace: bool,
    /// The `choose` statement itself (removed from every variant).
    pub source: SourceId,
    /// For whole-component alternatives (`choose NAME as KIND …`): `parameter`
    /// is the component's name, `values_text` the statements written in place
    /// of the component statement `target` (the first is the one written),
    /// `values` their indices; this has the rest.
    pub alternatives: Option<Alternatives>,
    /// For a parameter choice whose values carry their own prices
    /// (`choose mat.s 10MN/m3 per_m=180 …`): the `cost` statement written
    /// with each value.
    pub prices: Option<Prices>,
    /// For a continuous choice (`choose fill.thickness 0.4m..2.0m tol=1mm`):
    /// the range searched; `values` and `values_text` then hold its two ends
    /// (and `prices`, when the range carries a price, that price per end).
    pub range: Option<ChoiceRange>,
}

/// The range of a continuous choice, in SI, and how a value in it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct ChoiceRange {
    pub lo: f64,
    pub hi: f64,
    /// The tolerance of the answer (`tol=…`, by default a thousandth of the
    /// range), in SI: the search brackets the answer this closely.
    pub tol: f64,
    /// The tolerance as written (`1mm`), or the default's text.
    pub tol_text: String,
    /// The unit a value is written in (the lower end's, e.g. `m`; empty for a
    /// bare number) and its size in SI (1 for `m`, 1e-3 for `mm`).
    pub unit: String,
    pub unit_si: f64,
    /// Decimals a value is written with in `unit`: one more than the tolerance
    /// needs, so that a written value is within a twentieth of `tol` of the
    /// one meant.
    pub decimals: usize,
}

impl ChoiceRange {
    /// `x` (SI) as the range writes it: rounded to [`Self::decimals`] in its
    /// unit, without trailing zeros (`1.2345m`, `0.4m`).
    pub fn text(&self, x: f64) -> String {
        let mut s = format!("{:.*}", self.decimals, x / self.unit_si);
        if s.contains('.') {
            while s.ends_with('0') {
                s.pop();
            }
            if s.ends_with('.') {
                s.pop();
            }
        }
        if s == "-0" {
            s = "0".into();
        }
        format!("{s}{}", self.unit)
    }

    /// `x` (SI) rounded the way [`Self::text`] writes it, in SI.
    pub fn rounded(&self, x: f64) -> f64 {
        let scale = 10f64.powi(self.decimals as i32);
        (x / self.unit_si * scale).round() / scale * self.unit_si
    }
}

/// The `cost` statement each value of a parameter choice writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Prices {
    /// Per value, the `cost NAME …` statement to write (`None`: keep the
    /// component's `cost` as written).
    pub costs: Vec<Option<String>>,
    /// The component's `cost` statement (replaced) or, when it has none, the
    /// end of the component statement (a `cost` line is added there).
    pub cost_target: SourceId,
    pub cost_replace: bool,
}

/// The edits of whole-component alternatives besides the component statement.
#[derive(Debug, Clone, PartialEq)]
pub struct Alternatives {
    /// The further `choose NAME as …` statements (removed from every variant).
    pub also: Vec<SourceId>,
    /// Per alternative, the `cost NAME …` statement to write (`None`: keep the
    /// component's `cost` as written).
    pub costs: Vec<Option<String>>,
    /// The component's `cost` statement (replaced) or, when it has none, the
    /// end of the component statement (a `cost` line is added there).
    pub cost_target: SourceId,
    pub cost_replace: bool,
}

/// `cost COMPONENT per_m=…` or `per_m3=… width=…`: what a component costs per
/// metre of track, in the file's currency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Index of the track in [`Model::tracks`].
    pub track: usize,
    /// Index of the component in the track.
    pub component: usize,
    /// Cost per metre of track (per_m, or per_m3 × thickness × width).
    pub per_metre: f64,
    pub source: SourceId,
}

impl Model {
    /// The cost per metre of track `t`: the sum of its `cost` statements, or
    /// `None` when it has none.
    pub fn track_cost(&self, t: usize) -> Option<f64> {
        let mut costs = self.costs.iter().filter(|c| c.track == t).peekable();
        costs.peek()?;
        Some(costs.map(|c| c.per_metre).sum())
    }
}

/// What drives a track's level predictions instead of its loads as given.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Index of the track in [`Model::tracks`].
    pub track: usize,
    /// `name=…` (a train type or speed), else the keyword (`spectrum` or
    /// `roughness`); unique within the track.
    pub name: String,
    /// Index of the track's one load, at the node the excitation acts on.
    pub load: usize,
    pub kind: ExcitationKind,
    pub source: SourceId,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExcitationKind {
    /// `spectrum NAME 20Hz=1.2kN …`: the RMS dynamic force per band, N
    /// (band number, force), ascending.
    Force(Vec<(i32, f64)>),
    /// `roughness NAME wheel_mass=… contact=… 20Hz=10dB …`: the combined
    /// wheel/rail roughness per band as an RMS amplitude in metres, turned into
    /// a contact force by the moving-irregularity model.
    Roughness {
        bands: Vec<(i32, f64)>,
        /// Unsprung wheel mass, kg: α_wheel = −1/(m ω²).
        wheel_mass: f64,
        /// Contact (Hertz) stiffness k_H, N/m: α_contact = 1/k_H.
        contact: f64,
    },
}

impl ExcitationKind {
    pub fn bands(&self) -> &[(i32, f64)] {
        match self {
            ExcitationKind::Force(b) | ExcitationKind::Roughness { bands: b, .. } => b,
        }
    }
    /// The value in band `n`.
    pub fn at(&self, n: i32) -> Option<f64> {
        self.bands().iter().find(|(b, _)| *b == n).map(|(_, v)| *v)
    }
}

/// How a transfer's values were obtained, as the file says (reported with
/// every assessment).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TransferMethod {
    /// Measured on site (floor to room), e.g. by simultaneous recordings.
    Measured,
    /// From an empirical or simplified prediction model.
    Empirical,
}

impl TransferMethod {
    pub fn as_str(self) -> &'static str {
        match self {
            TransferMethod::Measured => "measured",
            TransferMethod::Empirical => "empirical",
        }
    }
}

/// `transfer NAME method=… 20Hz=…dB …`: per third-octave band, the room sound
/// pressure level (dB re 20 µPa) minus the tunnel-floor velocity level (dB re
/// 1e-9 m/s): L_p = L_v + transfer.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    pub name: String,
    pub method: TransferMethod,
    /// (band number n, centre 10^(n/10) Hz; dB), ascending in n.
    pub bands: Vec<(i32, f64)>,
    pub source: SourceId,
}

impl Transfer {
    /// The transfer in band `n`, dB.
    pub fn at(&self, n: i32) -> Option<f64> {
        self.bands.iter().find(|(b, _)| *b == n).map(|(_, v)| *v)
    }
}

/// `limit [RECEIVER] [LEVEL] [BAND=LEVEL …] transfer=NAME [margin=…]`: what
/// the room of one receiver may hear. A track complies when, under each of its
/// excitations, the A-weighted total is at most `level_dba − margin_db` and
/// the room level of every band is at most its `bands` value − `margin_db`
/// (docs/model.md, "Receivers, limits and the safety margin").
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    /// The receiver's name: the statement's name, else its transfer's.
    pub name: String,
    /// The limit on the A-weighted total, dB(A) re 20 µPa, if given.
    pub level_dba: Option<f64>,
    /// Per third-octave band, the limit on the unweighted room sound pressure
    /// level L_p, dB re 20 µPa: (band number, level), ascending; empty when
    /// the limit has none. A checked model has a value for every band of
    /// every track.
    pub bands: Vec<(i32, f64)>,
    /// The safety margin, dB (≥ 0): subtracted from every limit for pass/fail.
    pub margin_db: f64,
    /// Index in [`Model::transfers`].
    pub transfer: usize,
    pub source: SourceId,
}

impl Limit {
    /// The per-band limit in band `n`, dB, if the limit has one there.
    pub fn band(&self, n: i32) -> Option<f64> {
        self.bands.iter().find(|(b, _)| *b == n).map(|(_, v)| *v)
    }
}

/// The `sweep COMPONENT.PARAM FROM..TO steps=N [log]` statements of one track,
/// combined into their full grid. The grid is kept as its axes, not as its
/// points: point `i` (its values, [`Sweep::point`]; its track,
/// [`Sweep::variant`]) is made when it is needed, so that checking a sweep of
/// 100 000 points holds no more than its statements. Every point was checked
/// like any written value when the model was built.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Index of the swept track in [`Model::tracks`].
    pub track: usize,
    /// `COMPONENT.PARAM` of each sweep statement, in statement order.
    pub parameters: Vec<String>,
    /// The values of each parameter, one axis per statement (the first
    /// statement varies slowest).
    pub axes: Vec<SweepAxis>,
    /// The components the sweep changes: indices into the track's components,
    /// ascending.
    pub components: Vec<usize>,
    /// How each of [`Sweep::components`] is made at a point.
    pub kinds: Vec<SweptKind>,
    pub source: SourceId,
}

impl Sweep {
    /// Number of grid points: the product of the axes' steps.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.steps).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index on each axis of point `i` (mixed radix: the first axis
    /// varies slowest).
    fn picks(&self, i: usize) -> Vec<usize> {
        let mut pick = vec![0; self.axes.len()];
        let mut rem = i;
        for (k, a) in self.axes.iter().enumerate().rev() {
            pick[k] = rem % a.steps.max(1);
            rem /= a.steps.max(1);
        }
        pick
    }

    /// The value of each parameter at point `i`, in SI, in statement order.
    pub fn point(&self, i: usize) -> Vec<f64> {
        self.axes.iter().zip(self.picks(i)).map(|(a, k)| a.value(k)).collect()
    }

    /// Every point's values, in order (`len()` vectors: for results, not for
    /// checking).
    pub fn points(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
        (0..self.len()).map(|i| self.point(i))
    }

    /// Point `i` as a whole track: `track` (the swept track as written) with
    /// the point's components. `None` when `i` is not a point of the grid.
    pub fn variant(&self, track: &Track, i: usize) -> Option<Track> {
        if i >= self.len() {
            return None;
        }
        let values = self.point(i);
        let mut t = track.clone();
        for (&ci, kind) in self.components.iter().zip(&self.kinds) {
            let own: Vec<f64> = kind.axes.iter().map(|&a| values[a]).collect();
            t.components.get_mut(ci)?.kind = kind.make(&own)?;
        }
        Some(t)
    }
}

/// The values of one swept parameter: `steps` values from `from` to `to`
/// (both included), evenly spaced, or evenly spaced in logarithm when `log`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepAxis {
    pub from: f64,
    pub to: f64,
    /// At least 2.
    pub steps: usize,
    pub log: bool,
}

impl SweepAxis {
    /// Value `k` of the axis (`0 ≤ k < steps`); the last is exactly `to`.
    pub fn value(&self, k: usize) -> f64 {
        let n = self.steps;
        let t = k as f64 / (n - 1) as f64;
        if k + 1 == n {
            self.to
        } else if self.log {
            self.from * (self.to / self.from).powf(t)
        } else {
            self.from + (self.to - self.from) * t
        }
    }
}

/// How a swept component is made at a sweep point: the front end's lowering
/// of its kind, with the swept parameters set to the point's values.
#[derive(Clone)]
pub struct SweptKind {
    /// The axes (indices into [`Sweep::axes`]) that change this component,
    /// ascending.
    pub axes: Vec<usize>,
    /// The component as written, and the index in its kind's parameters of
    /// what each of `axes` sets: with the kind, what the lowering depends on.
    pub written: ComponentKind,
    pub params: Vec<usize>,
    make: Arc<MakeKind>,
}

/// A swept component's lowering: the values of its axes → its kind.
type MakeKind = dyn Fn(&[f64]) -> Option<ComponentKind> + Send + Sync;

impl SweptKind {
    /// `make` takes the values of `axes`, in that order, and gives the
    /// component's kind (`None` for values it cannot lower; a checked model's
    /// sweep has none).
    pub fn new(
        axes: Vec<usize>,
        written: ComponentKind,
        params: Vec<usize>,
        make: impl Fn(&[f64]) -> Option<ComponentKind> + Send + Sync + 'static,
    ) -> Self {
        SweptKind { axes, written, params, make: Arc::new(make) }
    }

    /// The component's kind for the values of its axes.
    pub fn make(&self, values: &[f64]) -> Option<ComponentKind> {
        (self.make)(values)
    }
}

impl fmt::Debug for SweptKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SweptKind")
            .field("axes", &self.axes)
            .field("written", &self.written)
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

/// Two are equal when they sweep the same parameters of the same component
/// as written (the lowering is then the same: the kind's).
impl PartialEq for SweptKind {
    fn eq(&self, other: &Self) -> bool {
        self.axes == other.axes && self.written == other.written && self.params == other.params
    }
}

/// One `track NAME { … }` block: a chain of components from node 0 (top) to the
/// rock floor (node N).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub name: String,
    pub source: SourceId,
    pub grid: Grid,
    pub bands: Bands,
    /// The load spreading, if the track has a `spread` statement.
    pub spread: Option<Spread>,
    /// Components top to bottom; the last one is always a [`ComponentKind::Rock`].
    pub components: Vec<Component>,
    /// Node names, index 0 (top) … N (the rock floor). Slices of a layer with
    /// `sublayers=n` add nodes named `NAME_1` … `NAME_{n-1}`.
    pub nodes: Vec<String>,
    pub loads: Vec<Load>,
}

/// `spread angle=… length=… width=…` (or `area=…`, a square of that area).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Spreading angle θ in radians, in [0, π/2).
    pub angle: f64,
    /// Footprint length L at depth 0, metres.
    pub length: f64,
    /// Footprint width B at depth 0, metres.
    pub width: f64,
    /// The statement stands just before `components[before_component]`: depth 0
    /// is the node that is current there (the top node of that component).
    pub before_component: usize,
    /// `shape=prism` (the paper's, default) or `shape=cone`.
    pub shape: SpreadShape,
    pub source: SourceId,
}

/// How the loaded area grows with depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SpreadShape {
    /// A(z) = (L + 2 z tanθ)(B + 2 z tanθ), the paper's; each layer slice is a
    /// prism with the area at its mid-depth.
    #[default]
    Prism,
    /// The equivalent circle r₀ = √(L·B/π) growing as r(z) = r₀ + z tanθ,
    /// A(z) = π r(z)²; each layer slice is an exact frustum of a cone.
    Cone,
}

impl Spread {
    /// The area at `depth`: A(z) = (L + 2 z tanθ)(B + 2 z tanθ) for a prism
    /// (the paper's §2.1, docs/model.md), π (r₀ + z tanθ)² for a cone.
    pub fn area_at(&self, depth: f64) -> f64 {
        match self.shape {
            SpreadShape::Prism => {
                let g = 2.0 * depth * self.angle.tan();
                (self.length + g) * (self.width + g)
            }
            SpreadShape::Cone => {
                let r = self.radius_at(depth);
                std::f64::consts::PI * r * r
            }
        }
    }

    /// For a cone: the radius r(z) = r₀ + z tanθ, r₀ = √(L·B/π).
    pub fn radius_at(&self, depth: f64) -> f64 {
        (self.length * self.width / std::f64::consts::PI).sqrt() + depth * self.angle.tan()
    }
}

/// `load NAME AMPLITUDE [phase=…]`, resolved to its node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Index of the component named in the statement.
    pub component: usize,
    /// The node the force acts on (the node the component sits on or starts at).
    pub node: usize,
    /// Amplitude in newtons, downward positive.
    pub amplitude: f64,
    /// Phase in radians: the force is amplitude · e^{i phase}.
    pub phase: f64,
    pub source: SourceId,
}

impl Load {
    /// The complex force (re, im).
    pub fn complex(&self) -> (f64, f64) {
        (self.amplitude * self.phase.cos(), self.amplitude * self.phase.sin())
    }
}

/// `compare T against R`, one entry per compared track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    pub track: usize,
    pub reference: usize,
    pub source: SourceId,
}
