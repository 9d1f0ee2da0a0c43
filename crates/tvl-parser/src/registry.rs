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
    /// What it is, e.g. "Young's modulus".
    pub doc: String,
}

impl ParamSchema {
    fn new(name: &str, ty: ParamType, doc: &str) -> Self {
        ParamSchema { name: name.into(), ty, default: None, min: None, max: None, caution: None, doc: doc.into() }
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
            }),
        ParamSchema::q("loss", Dimension::RATIO, "loss factor η = 2ξ")
            .default(0.0)
            .non_negative()
            .max(Bound::excl(2.0)),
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
            params: vec![ParamSchema::q("mass", D::MASS, "mass").non_negative()],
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
                ParamSchema::q("k", D::STIFFNESS, "stiffness").positive(),
                ParamSchema::q("s", D::BED_MODULUS, "bed modulus, multiplied by the area at the spring's depth")
                    .positive(),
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
                ParamSchema::q("mass", D::MASS, "mass on the upper node").non_negative(),
                ParamSchema::q("k", D::STIFFNESS, "spring stiffness").positive(),
                ParamSchema::q("f0", D::FREQUENCY, "natural frequency of the mass on the spring: k = m(2πf0)²").positive(),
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
                ParamSchema::q("thickness", D::LENGTH, "mat thickness").positive(),
                ParamSchema::q("s", D::BED_MODULUS, "bed modulus (static stiffness per area)").positive(),
                ParamSchema::q("k", D::STIFFNESS, "total static stiffness").positive(),
                ParamSchema::q("rho", D::DENSITY, "mass density").positive(),
                ParamSchema::q("mass", D::MASS, "total mass").default(0.0).non_negative(),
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
                ParamSchema::q("thickness", D::LENGTH, "layer thickness").positive(),
                ParamSchema::q("rho", D::DENSITY, "mass density").positive().caution(Caution {
                    above: None,
                    below: Some(1.0),
                    code: crate::diagnostic::Code::WarnNearlyMassless,
                    message: "a density below 1 kg/m3 makes the layer nearly massless (a spring)".into(),
                }),
                ParamSchema::q("E", D::PRESSURE, "Young's modulus").positive(),
                ParamSchema::q("cp", D::VELOCITY, "compressional wave speed: E = ρ cp²").positive(),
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
                ParamSchema::q("rho", D::DENSITY, "mass density of the rock").positive(),
                ParamSchema::q("cp", D::VELOCITY, "compressional wave speed of the rock").positive(),
                ParamSchema::q("E", D::PRESSURE, "Young's modulus of the rock: cp = √(E/ρ)").positive(),
                ParamSchema::new(
                    "coupling",
                    ParamType::Choice(vec!["rigid".into(), "dashpot".into(), "cone".into()]),
                    "how the chain meets the rock: `rigid` (the paper's, U_N = 0), `dashpot` (iωρCA at node N) or `cone` (Wolf's cone model of the footprint on a half-space)",
                )
                .default(0.0),
                ParamSchema::q("nu", D::RATIO, "Poisson's ratio of the rock, with `coupling=cone`")
                    .non_negative()
                    .max(Bound::excl(0.5)),
                ParamSchema::q("cs", D::VELOCITY, "shear wave speed of the rock, with `coupling=cone` (ν from cp/cs)")
                    .positive(),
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
                    .max(Bound::excl(std::f64::consts::FRAC_PI_2)),
                ParamSchema::q("length", D::LENGTH, "footprint length L at the top (e.g. the sleeper length)")
                    .positive(),
                ParamSchema::q("width", D::LENGTH, "footprint width B at the top (e.g. the sleeper width)").positive(),
                ParamSchema::q("area", D::AREA, "footprint area at the top, a square of that area").positive(),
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
            params: vec![ParamSchema::q("phase", D::ANGLE, "phase of the force").default(0.0)],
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
                ParamSchema::q("step", D::FREQUENCY, "grid step").positive(),
                ParamSchema {
                    min: Bound::incl(2.0),
                    ..ParamSchema::new("points", ParamType::Integer, "number of points")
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
            ParamSchema::q("wheel_mass", Dimension::MASS, "unsprung wheel mass: α_wheel = −1/(m ω²)").positive(),
            ParamSchema::q("contact", Dimension::STIFFNESS, "wheel/rail contact stiffness k_H: α_contact = 1/k_H")
                .positive(),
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
