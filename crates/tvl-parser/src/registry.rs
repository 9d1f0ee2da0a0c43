//! The registry of component kinds: one schema per kind.
//!
//! A schema lists the parameters of a kind (name, dimension, default or
//! required, range, doc) and the alternatives among them (`k | f0`, `E | cp`,
//! `damp | loss`, …). Validation (`check`) is driven by these schemas alone, so
//! a plugin kind described by the same kind of schema gets the same checks and
//! the same diagnostics as a built-in one.

use std::collections::BTreeMap;

use crate::units::Dimension;

pub use tvl_ir::schema::{
    Alternative, Bound, Caution, CautionCode, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Typical,
};

use crate::diagnostic::Code;

/// The SI factor of a unit's text (`""` is a plain number).
pub fn unit_factor(unit: &str) -> Option<f64> {
    if unit.is_empty() {
        return Some(1.0);
    }
    crate::units::parse_unit(unit).ok().map(|u| u.to_si(1.0))
}

/// The diagnostic code of a schema's caution.
pub fn caution_code(c: CautionCode) -> Code {
    match c {
        CautionCode::HighDamping => Code::WarnHighDamping,
        CautionCode::NearlyMassless => Code::WarnNearlyMassless,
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

/// The sources of the typical ranges of the statements that are not
/// component kinds (the kinds' own are in their modules of the kind table).
mod src {
    pub const CONTACT: &str = "Thompson, Railway Noise and Vibration (Hertzian contact about 1–1.5 GN/m)";
    pub const GRID: &str = "tvl's own advice: a grid fine enough to resolve 15 % damped resonances";
}

impl Default for Registry {
    fn default() -> Self {
        Self::builtin()
    }
}

/// The names of the built-in kinds, from the kind table (a plugin kind may
/// not take one).
pub fn builtin_kinds() -> Vec<&'static str> {
    tvl_solver::kinds::builtin_names()
}

impl Registry {
    /// The built-in kinds (docs/language.md, "Built-in component kinds"),
    /// each from its module of the kind table, and the schemas of the
    /// statements that are validated like components.
    pub fn builtin() -> Self {
        use Dimension as D;
        let kinds: BTreeMap<String, KindSchema> =
            tvl_solver::kinds::builtin_schemas().into_iter().map(|k| (k.name.clone(), k)).collect();
        let spread = KindSchema {
            name: "spread".into(),
            doc: "the load spreading below this point: A(z) = (L + 2z tanθ)(B + 2z tanθ)".into(),
            reference: Some("§2.1, Fig. 1(b)".into()),
            params: vec![
                ParamSchema::q("angle", D::ANGLE, "spreading angle θ from the vertical")
                    .default(0.0)
                    .non_negative()
                    .max(Bound::excl(std::f64::consts::FRAC_PI_2))
                    .typical(0.0, 45.0, "deg", std::f64::consts::PI / 180.0, "the paper's §2.1 (one spreading angle θ) and Esveld, Modern Railway Track (a 2:1 load spread is 26.6°)"),
                ParamSchema::q("length", D::LENGTH, "footprint length L at the top (e.g. the sleeper length)")
                    .positive()
                    .typical(0.2, 30.0, "m", 1.0, "the paper's §2.1 (the sleeper's geometry) and Esveld, Modern Railway Track (sleepers about 2.6 m long)"),
                ParamSchema::q("width", D::LENGTH, "footprint width B at the top (e.g. the sleeper width)")
                    .positive()
                    .typical(0.1, 10.0, "m", 1.0, "the paper's §2.1 (the sleeper's geometry) and Esveld, Modern Railway Track (sleepers about 0.3 m wide)"),
                ParamSchema::q("area", D::AREA, "footprint area at the top, a square of that area")
                    .positive()
                    .typical(0.05, 100.0, "m2", 1.0, "Esveld, Modern Railway Track (a sleeper's bearing area, about 0.5–1 m2)"),
                ParamSchema::new(
                    "shape",
                    ParamType::Choice(vec!["prism".into(), "cone".into()]),
                    "`prism` (the paper's rectangle, default) or `cone` (the equivalent circle, exact frustum layers)",
                )
                .default(0.0),
            ],
            alternatives: vec![Alternative::of(&[&["length", "width"], &["area"]], true)],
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
                std::f64::consts::PI / 180.0,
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
                ParamSchema::q("step", D::FREQUENCY, "grid step").positive().typical(0.01, 50.0, "Hz", 1.0, src::GRID),
                ParamSchema {
                    min: Bound::incl(2.0),
                    ..ParamSchema::new("points", ParamType::Integer, "number of points").typical(
                        10.0,
                        100_000.0,
                        "",
                        1.0,
                        src::GRID,
                    )
                },
            ],
            alternatives: vec![Alternative::of(&[&["step"], &["points"]], false)],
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
        alternatives: vec![Alternative::of(&[&["per_m"], &["per_m3", "width"]], true)],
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
                .typical(100.0, 3000.0, "kg", 1.0, "the paper's Tables 1 and 2 (1200–1500 kg unsprung) and Thompson"),
            ParamSchema::q("contact", Dimension::STIFFNESS, "wheel/rail contact stiffness k_H: α_contact = 1/k_H")
                .positive()
                .typical(0.3, 5.0, "GN/m", 1e9, src::CONTACT),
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
        for k in builtin_kinds() {
            let s = r.get(k).unwrap();
            for a in &s.alternatives {
                for set in &a.sets {
                    for p in set {
                        assert!(s.param(p).is_some(), "{k}: {p}");
                    }
                }
            }
        }
        assert_eq!(r.kinds().count(), builtin_kinds().len());
    }

    /// Every typical range gives its unit's SI factor explicitly (the kind
    /// table knows no unit parser); each must be the unit parser's.
    #[test]
    fn every_typical_factor_is_the_unit_parsers() {
        let r = Registry::builtin();
        let statements = [r.spread_schema(), r.load_schema(), r.frequency_schema()];
        let others = [transfer_schema(), cost_schema(), roughness_schema()];
        let mut n = 0;
        for s in r.kinds().chain(statements).chain(others.iter()) {
            for p in &s.params {
                if let Some(t) = &p.typical {
                    let f = unit_factor(&t.unit).unwrap_or_else(|| panic!("{}.{}: unit `{}`", s.name, p.name, t.unit));
                    assert_eq!(t.factor, f, "{}.{}: the factor of `{}`", s.name, p.name, t.unit);
                    if let Some(d) = p.dimension() {
                        let dim = crate::units::parse_unit(&t.unit).map_or(Dimension::NONE, |u| u.dim);
                        assert!(t.unit.is_empty() || dim == d, "{}.{}: `{}` is not {d}", s.name, p.name, t.unit);
                    }
                    n += 1;
                }
            }
        }
        assert!(n > 30, "only {n} typical ranges");
    }

    #[test]
    fn range_text() {
        let r = Registry::builtin();
        assert_eq!(r.get("layer").unwrap().param("damp").unwrap().range_text(), "[0, 1)");
        assert_eq!(r.get("layer").unwrap().param("E").unwrap().range_text(), "(0, ∞)");
    }
}
