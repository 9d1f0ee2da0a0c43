//! The registry of component kinds: one schema per kind.
//!
//! A schema lists the parameters of a kind (name, dimension, default or
//! required, range, doc) and the alternatives among them (`k | f0`, `E | cp`,
//! `damp | loss`, …). Validation (`check`) is driven by these schemas alone, so
//! a plugin kind described by the same kind of schema gets the same checks and
//! the same diagnostics as a built-in one.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::ir::ExternalStiffness;
use crate::units::Dimension;

/// What values a parameter takes.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamType {
    /// A quantity of this dimension, stored in SI.
    Quantity(Dimension),
    /// A whole number (no unit).
    Integer,
    /// One of a set of words (`coupling=rigid`).
    Choice(Vec<String>),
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

/// A warning that a value is legal but suspicious.
#[derive(Debug, Clone, PartialEq)]
pub struct Caution {
    pub above: Option<f64>,
    pub below: Option<f64>,
    pub code: crate::diagnostic::Code,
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
    /// Where the range comes from: the paper's tables, a datasheet, a textbook.
    pub source: String,
}

impl Typical {
    /// A range written in `unit` (`Typical::new(2.0, 500.0, "MN/m3", …)`).
    /// Panics on a unit the unit parser does not read: the ranges are
    /// constants of this crate (and a plugin's unit is checked when loaded).
    pub fn new(lo: f64, hi: f64, unit: &str, source: &str) -> Typical {
        let f = unit_factor(unit).unwrap_or_else(|| panic!("typical range in unknown unit `{unit}`"));
        Typical { lo: lo * f, hi: hi * f, unit: unit.into(), source: source.into() }
    }

    pub fn contains(&self, v: f64) -> bool {
        v >= self.lo && v <= self.hi
    }

    /// "2–500 MN/m3", "0–50 %", "0–45°", "0.1–0.45".
    pub fn range_text(&self) -> String {
        let f = unit_factor(&self.unit).unwrap_or(1.0);
        let (lo, hi) = (fmt_typical(self.lo / f), fmt_typical(self.hi / f));
        match self.unit.as_str() {
            "" => format!("{lo}–{hi}"),
            "deg" => format!("{lo}–{hi}°"),
            u => format!("{lo}–{hi} {u}"),
        }
    }

    /// A value in the usual unit: "0.02 MN/m3".
    pub fn in_unit(&self, v: f64) -> String {
        let f = unit_factor(&self.unit).unwrap_or(1.0);
        let n = fmt_typical(v / f);
        match self.unit.as_str() {
            "" => n,
            "deg" => format!("{n}°"),
            u => format!("{n} {u}"),
        }
    }
}

/// The SI factor of a unit's text (`""` is a plain number).
pub fn unit_factor(unit: &str) -> Option<f64> {
    if unit.is_empty() {
        return Some(1.0);
    }
    crate::units::parse_unit(unit).ok().map(|u| u.to_si(1.0))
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
    fn new(name: &str, ty: ParamType, doc: &str) -> Self {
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
    fn q(name: &str, dim: Dimension, doc: &str) -> Self {
        Self::new(name, ParamType::Quantity(dim), doc)
    }
    fn default(mut self, v: f64) -> Self {
        self.default = Some(v);
        self
    }
    fn positive(mut self) -> Self {
        self.min = Bound::excl(0.0);
        self
    }
    fn non_negative(mut self) -> Self {
        self.min = Bound::incl(0.0);
        self
    }
    fn max(mut self, b: Option<Bound>) -> Self {
        self.max = b;
        self
    }
    fn caution(mut self, c: Caution) -> Self {
        self.caution = Some(c);
        self
    }
    /// The typical range, in `unit`, and its source.
    fn typical(mut self, lo: f64, hi: f64, unit: &str, source: &str) -> Self {
        self.typical = Some(Typical::new(lo, hi, unit, source));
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

/// All kinds known to a check: the built-ins plus any plugin kinds.
#[derive(Debug, Clone)]
pub struct Registry {
    kinds: BTreeMap<String, KindSchema>,
    /// The `spread` statement's own schema (validated like a component).
    spread: KindSchema,
    load: KindSchema,
    frequency: KindSchema,
}

/// The sources of the typical ranges (docs/language.md names them beside
/// each parameter).
mod src {
    pub const T1_T2: &str = "the paper's Tables 1 and 2";
    pub const DAMPING: &str = "the paper's §3.2 (2–5 % elastic, at least 15 % for a granular layer)";
    pub const MATS: &str =
        "the paper's Tables 1 and 2 (40 mm, 85 mm; 20, 24 MN/m3) and ballast-mat datasheets (static bed modulus 0.01–0.3 N/mm3)";
    pub const PADS: &str = "Thompson, Railway Noise and Vibration (rail pads about 50–1000 MN/m)";
    pub const ESVELD: &str = "Esveld, Modern Railway Track (sleepers, ballast and subgrade)";
    pub const ROCK: &str =
        "Thompson, Railway Noise and Vibration (rock and stiff soil; hard rock about 2700 kg/m3, 5000 m/s)";
    pub const CONTACT: &str = "Thompson, Railway Noise and Vibration (Hertzian contact about 1–1.5 GN/m)";
    pub const GRID: &str = "tvl's own advice: a grid fine enough to resolve 15 % damped resonances";
}

fn alt(sets: &[&[&str]], required: bool) -> Alternative {
    Alternative { sets: sets.iter().map(|s| s.iter().map(|p| p.to_string()).collect()).collect(), required }
}

fn damping() -> [ParamSchema; 2] {
    [
        ParamSchema::q("damp", Dimension::RATIO, "damping ratio ξ (hysteretic: k* = k(1 + 2iξ))")
            .default(0.0)
            .non_negative()
            .max(Bound::excl(1.0))
            .caution(Caution {
                above: Some(0.5),
                below: None,
                code: crate::diagnostic::Code::WarnHighDamping,
                message: "a damping ratio above 50 % is unusually high for track materials".into(),
            })
            .typical(0.0, 50.0, "%", src::DAMPING),
        ParamSchema::q("loss", Dimension::RATIO, "loss factor η = 2ξ")
            .default(0.0)
            .non_negative()
            .max(Bound::excl(2.0))
            .typical(0.0, 1.0, "", src::DAMPING),
    ]
}

impl Default for Registry {
    fn default() -> Self {
        Self::builtin()
    }
}

/// Names that are built-in kinds.
pub const BUILTIN_KINDS: [&str; 6] = ["mass", "spring", "mass_spring", "mat", "layer", "rock"];

impl Registry {
    /// The built-in kinds (docs/language.md, "Built-in component kinds").
    pub fn builtin() -> Self {
        use Dimension as D;
        let mut kinds = BTreeMap::new();
        let mut add = |k: KindSchema| {
            kinds.insert(k.name.clone(), k);
        };
        let damp = damping();
        add(KindSchema {
            name: "mass".into(),
            doc: "a lumped mass on the current node (a sleeper, a rail); adds no node".into(),
            reference: None,
            params: vec![ParamSchema::q("mass", D::MASS, "mass").non_negative().typical(
                10.0,
                10_000.0,
                "kg",
                src::ESVELD,
            )],
            alternatives: vec![],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        });
        add(KindSchema {
            name: "spring".into(),
            doc: "a massless spring–damper between two nodes".into(),
            reference: None,
            params: vec![
                ParamSchema::q("k", D::STIFFNESS, "stiffness").positive().typical(1.0, 10_000.0, "MN/m", src::PADS),
                ParamSchema::q("s", D::BED_MODULUS, "bed modulus, multiplied by the area at the spring's depth")
                    .positive()
                    .typical(2.0, 1000.0, "MN/m3", src::MATS),
                damp[0].clone(),
                damp[1].clone(),
            ],
            alternatives: vec![alt(&[&["k"], &["s"]], true), alt(&[&["damp"], &["loss"]], false)],
            has_thickness: false,
            needs_spread: NeedsSpread::When(vec!["s".into()]),
            origin: Origin::Builtin,
        });
        add(KindSchema {
            name: "mass_spring".into(),
            doc: "a mass on the upper node on a spring to the next node: a wagon on its suspension, an axle on its rail pad".into(),
            reference: Some("eq. (2), Fig. 2(b)".into()),
            params: vec![
                ParamSchema::q("mass", D::MASS, "mass on the upper node")
                    .non_negative()
                    .typical(10.0, 100_000.0, "kg", src::T1_T2),
                ParamSchema::q("k", D::STIFFNESS, "spring stiffness").positive().typical(
                    0.1,
                    1_000_000.0,
                    "MN/m",
                    "the paper's Table 1 (8 MN/m, 395 GN/m) and Thompson, Railway Noise and Vibration",
                ),
                ParamSchema::q("f0", D::FREQUENCY, "natural frequency of the mass on the spring: k = m(2πf0)²")
                    .positive()
                    .typical(0.5, 500.0, "Hz", "the paper's §4 (3 Hz wagon) and Thompson, Railway Noise and Vibration"),
                damp[0].clone(),
                damp[1].clone(),
            ],
            alternatives: vec![alt(&[&["k"], &["f0"]], true), alt(&[&["damp"], &["loss"]], false)],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        });
        add(KindSchema {
            name: "mat".into(),
            doc: "a resilient (ballast) mat: spring–mass–spring with its mass at mid-thickness".into(),
            reference: Some("eq. (1), Fig. 2(a)".into()),
            params: vec![
                ParamSchema::q("thickness", D::LENGTH, "mat thickness").positive().typical(5.0, 200.0, "mm", src::MATS),
                ParamSchema::q("s", D::BED_MODULUS, "bed modulus (static stiffness per area)").positive().typical(
                    2.0,
                    500.0,
                    "MN/m3",
                    src::MATS,
                ),
                ParamSchema::q("k", D::STIFFNESS, "total static stiffness").positive().typical(
                    1.0,
                    10_000.0,
                    "MN/m",
                    src::MATS,
                ),
                ParamSchema::q("rho", D::DENSITY, "mass density").positive().typical(
                    5.0,
                    2000.0,
                    "kg/m3",
                    "the paper's Table 1 (10 kg/m3) and elastomer datasheets (300–1200 kg/m3)",
                ),
                ParamSchema::q("mass", D::MASS, "total mass").default(0.0).non_negative().typical(
                    0.0,
                    1000.0,
                    "kg",
                    src::MATS,
                ),
                damp[0].clone(),
                damp[1].clone(),
            ],
            alternatives: vec![
                alt(&[&["s"], &["k"]], true),
                alt(&[&["rho"], &["mass"]], false),
                alt(&[&["damp"], &["loss"]], false),
            ],
            has_thickness: true,
            needs_spread: NeedsSpread::When(vec!["s".into(), "rho".into()]),
            origin: Origin::Builtin,
        });
        add(KindSchema {
            name: "layer".into(),
            doc: "a geolayer (ballast, fill, LECA, levelling) as a 1-D wave-equation rod".into(),
            reference: Some("eq. (3), Fig. 2(c)".into()),
            params: vec![
                ParamSchema::q("thickness", D::LENGTH, "layer thickness").positive().typical(
                    0.02,
                    5.0,
                    "m",
                    "the paper's Tables 1 and 2 (0.1–1.6 m) and Esveld, Modern Railway Track",
                ),
                ParamSchema::q("rho", D::DENSITY, "mass density")
                    .positive()
                    .caution(Caution {
                        above: None,
                        below: Some(1.0),
                        code: crate::diagnostic::Code::WarnNearlyMassless,
                        message: "a density below 1 kg/m3 makes the layer nearly massless (a spring)".into(),
                    })
                    .typical(
                        10.0,
                        3000.0,
                        "kg/m3",
                        "the paper's Table 1 (2100 kg/m3) and Esveld, Modern Railway Track (LECA, fills, concrete)",
                    ),
                ParamSchema::q("E", D::PRESSURE, "Young's modulus").positive().typical(
                    1.0,
                    50_000.0,
                    "MPa",
                    "the paper's Table 1 (160, 200 MPa) and Esveld, Modern Railway Track (soils to concrete)",
                ),
                ParamSchema::q("cp", D::VELOCITY, "compressional wave speed: E = ρ cp²").positive().typical(
                    50.0,
                    5000.0,
                    "m/s",
                    src::ESVELD,
                ),
                damp[0].clone(),
                damp[1].clone(),
                ParamSchema {
                    min: Bound::incl(1.0),
                    max: Bound::incl(10000.0),
                    ..ParamSchema::new(
                        "sublayers",
                        ParamType::Integer,
                        "number of equal slices, each with its own area",
                    )
                    .default(1.0)
                    .typical(
                        1.0,
                        200.0,
                        "",
                        "tvl's own advice: slices thinner than a tenth of a wavelength",
                    )
                },
            ],
            alternatives: vec![alt(&[&["E"], &["cp"]], true), alt(&[&["damp"], &["loss"]], false)],
            has_thickness: true,
            needs_spread: NeedsSpread::Always,
            origin: Origin::Builtin,
        });
        add(KindSchema {
            name: "rock".into(),
            doc: "the tunnel floor that ends the chain (impedance ρ C A over the footprint)".into(),
            reference: Some("eq. (7)".into()),
            params: vec![
                ParamSchema::q("rho", D::DENSITY, "mass density of the rock")
                    .positive()
                    .typical(1500.0, 3500.0, "kg/m3", src::ROCK),
                ParamSchema::q("cp", D::VELOCITY, "compressional wave speed of the rock")
                    .positive()
                    .typical(1000.0, 7000.0, "m/s", src::ROCK),
                ParamSchema::q("E", D::PRESSURE, "Young's modulus of the rock: cp = √(E/ρ)")
                    .positive()
                    .typical(1.0, 150.0, "GPa", src::ROCK),
                ParamSchema::new(
                    "coupling",
                    ParamType::Choice(vec!["rigid".into(), "dashpot".into(), "cone".into()]),
                    "how the chain meets the rock: `rigid` (the paper's, U_N = 0), `dashpot` (iωρCA at node N) or `cone` (Wolf's cone model of the footprint on a half-space)",
                )
                .default(0.0),
                ParamSchema::q("nu", D::RATIO, "Poisson's ratio of the rock, with `coupling=cone`")
                    .non_negative()
                    .max(Bound::excl(0.5))
                    .typical(0.1, 0.45, "", src::ROCK),
                ParamSchema::q("cs", D::VELOCITY, "shear wave speed of the rock, with `coupling=cone` (ν from cp/cs)")
                    .positive()
                    .typical(500.0, 4000.0, "m/s", src::ROCK),
            ],
            alternatives: vec![alt(&[&["cp"], &["E"]], true), alt(&[&["nu"], &["cs"]], false)],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        });

        let spread = KindSchema {
            name: "spread".into(),
            doc: "the load spreading below this point: A(z) = (L + 2z tanθ)(B + 2z tanθ)".into(),
            reference: Some("§2.1, Fig. 1(b)".into()),
            params: vec![
                ParamSchema::q("angle", D::ANGLE, "spreading angle θ from the vertical")
                    .default(0.0)
                    .non_negative()
                    .max(Bound::excl(std::f64::consts::FRAC_PI_2))
                    .typical(0.0, 45.0, "deg", "the paper's §2.1 (one spreading angle θ) and Esveld, Modern Railway Track (a 2:1 load spread is 26.6°)"),
                ParamSchema::q("length", D::LENGTH, "footprint length L at the top (e.g. the sleeper length)")
                    .positive()
                    .typical(0.2, 30.0, "m", "the paper's §2.1 (the sleeper's geometry) and Esveld, Modern Railway Track (sleepers about 2.6 m long)"),
                ParamSchema::q("width", D::LENGTH, "footprint width B at the top (e.g. the sleeper width)")
                    .positive()
                    .typical(0.1, 10.0, "m", "the paper's §2.1 (the sleeper's geometry) and Esveld, Modern Railway Track (sleepers about 0.3 m wide)"),
                ParamSchema::q("area", D::AREA, "footprint area at the top, a square of that area")
                    .positive()
                    .typical(0.05, 100.0, "m2", "Esveld, Modern Railway Track (a sleeper's bearing area, about 0.5–1 m2)"),
                ParamSchema::new(
                    "shape",
                    ParamType::Choice(vec!["prism".into(), "cone".into()]),
                    "`prism` (the paper's rectangle, default) or `cone` (the equivalent circle, exact frustum layers)",
                )
                .default(0.0),
            ],
            alternatives: vec![alt(&[&["length", "width"], &["area"]], true)],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        };
        let load = KindSchema {
            name: "load".into(),
            doc: "a harmonic force on a node, downward positive".into(),
            reference: None,
            params: vec![ParamSchema::q("phase", D::ANGLE, "phase of the force").default(0.0).typical(
                -360.0,
                360.0,
                "deg",
                "one turn either way (a phase beyond is the same force)",
            )],
            alternatives: vec![],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        };
        let frequency = KindSchema {
            name: "frequency".into(),
            doc: "the frequency grid".into(),
            reference: None,
            params: vec![
                ParamSchema::q("step", D::FREQUENCY, "grid step").positive().typical(0.01, 50.0, "Hz", src::GRID),
                ParamSchema {
                    min: Bound::incl(2.0),
                    ..ParamSchema::new("points", ParamType::Integer, "number of points").typical(
                        10.0,
                        100_000.0,
                        "",
                        src::GRID,
                    )
                },
            ],
            alternatives: vec![alt(&[&["step"], &["points"]], false)],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        };
        Registry { kinds, spread, load, frequency }
    }

    pub fn get(&self, kind: &str) -> Option<&KindSchema> {
        self.kinds.get(kind)
    }

    pub fn kinds(&self) -> impl Iterator<Item = &KindSchema> {
        self.kinds.values()
    }

    pub fn kind_names(&self) -> impl Iterator<Item = &str> {
        self.kinds.keys().map(String::as_str)
    }

    pub fn spread_schema(&self) -> &KindSchema {
        &self.spread
    }

    pub fn load_schema(&self) -> &KindSchema {
        &self.load
    }

    pub fn frequency_schema(&self) -> &KindSchema {
        &self.frequency
    }

    /// Add a kind from a plugin. Fails with a message if the name is taken.
    pub fn add(&mut self, kind: KindSchema) -> Result<(), String> {
        if self.kinds.get(&kind.name).is_some_and(KindSchema::is_builtin) {
            return Err(format!("kind `{}` clashes with the built-in kind of that name", kind.name));
        }
        if crate::syntax::KEYWORDS.contains(&kind.name.as_str()) {
            return Err(format!("kind `{}` is a statement keyword", kind.name));
        }
        if self.kinds.contains_key(&kind.name) {
            return Err(format!("kind `{}` is defined by two plugins", kind.name));
        }
        self.kinds.insert(kind.name.clone(), kind);
        Ok(())
    }
}

/// The words a parameter named `key` takes, when some built-in schema has a
/// word parameter of that name (`coupling` → rigid, dashpot, cone): for the
/// help of an empty `coupling=`, which the parser sees before any schema.
pub fn choice_words(key: &str) -> Option<Vec<String>> {
    let r = Registry::builtin();
    let transfer = transfer_schema();
    let schemas = r.kinds().chain([r.spread_schema(), r.load_schema(), r.frequency_schema(), &transfer]);
    let mut words: Vec<String> = Vec::new();
    for s in schemas {
        if let Some(ParamSchema { ty: ParamType::Choice(w), .. }) = s.param(key) {
            for x in w {
                if !words.contains(x) {
                    words.push(x.clone());
                }
            }
        }
    }
    (!words.is_empty()).then_some(words)
}

/// The schema of the `transfer NAME …` statement's `key=value` options (its
/// `BAND=LEVEL` values are checked apart).
pub fn transfer_schema() -> KindSchema {
    let words = vec!["measured".to_string(), "empirical".to_string()];
    KindSchema {
        name: "transfer".into(),
        doc: "per-band transfer from floor velocity level to room sound pressure level".into(),
        reference: None,
        params: vec![ParamSchema::new(
            "method",
            ParamType::Choice(words),
            "how the transfer was obtained: measured on site or from an empirical model",
        )],
        alternatives: vec![],
        has_thickness: false,
        needs_spread: NeedsSpread::Never,
        origin: Origin::Builtin,
    }
}

/// The schema of the `cost COMPONENT …` statement: a price per metre of track,
/// or per cubic metre with the component's cross-section width.
pub fn cost_schema() -> KindSchema {
    KindSchema {
        name: "cost".into(),
        doc: "what a component costs per metre of track".into(),
        reference: None,
        params: vec![
            ParamSchema::q("per_m", Dimension::NONE, "cost per metre of track (a plain number in the file's currency)")
                .non_negative(),
            ParamSchema::q("per_m3", Dimension::NONE, "cost per cubic metre (a plain number in the file's currency)")
                .non_negative(),
            ParamSchema::q("width", Dimension::LENGTH, "cross-section width: volume per metre = thickness × width")
                .positive(),
        ],
        alternatives: vec![alt(&[&["per_m"], &["per_m3", "width"]], true)],
        has_thickness: false,
        needs_spread: NeedsSpread::Never,
        origin: Origin::Builtin,
    }
}

/// The schema of the `roughness COMPONENT …` statement's options.
pub fn roughness_schema() -> KindSchema {
    KindSchema {
        name: "roughness".into(),
        doc: "combined wheel/rail roughness turned into a contact force (moving irregularity)".into(),
        reference: None,
        params: vec![
            ParamSchema::q("wheel_mass", Dimension::MASS, "unsprung wheel mass: α_wheel = −1/(m ω²)")
                .positive()
                .typical(100.0, 3000.0, "kg", "the paper's Tables 1 and 2 (1200–1500 kg unsprung) and Thompson"),
            ParamSchema::q("contact", Dimension::STIFFNESS, "wheel/rail contact stiffness k_H: α_contact = 1/k_H")
                .positive()
                .typical(0.3, 5.0, "GN/m", src::CONTACT),
        ],
        alternatives: vec![],
        has_thickness: false,
        needs_spread: NeedsSpread::Never,
        origin: Origin::Builtin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_kind_is_registered_and_alternatives_name_real_params() {
        let r = Registry::builtin();
        for k in BUILTIN_KINDS {
            let s = r.get(k).unwrap();
            for a in &s.alternatives {
                for set in &a.sets {
                    for p in set {
                        assert!(s.param(p).is_some(), "{k}: {p}");
                    }
                }
            }
        }
        assert_eq!(r.kinds().count(), BUILTIN_KINDS.len());
    }

    #[test]
    fn range_text() {
        let r = Registry::builtin();
        assert_eq!(r.get("layer").unwrap().param("damp").unwrap().range_text(), "[0, 1)");
        assert_eq!(r.get("layer").unwrap().param("E").unwrap().range_text(), "(0, ∞)");
    }
}
