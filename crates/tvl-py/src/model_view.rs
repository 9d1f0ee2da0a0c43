//! Every read of the checked model's internals (its tracks, components,
//! kinds and parameters) that the Python package makes is in this one file,
//! so that a change of the IR is adapted here alone. It turns a checked model
//! into plain values: names, and parameters in SI under the names a `.tvl`
//! file writes them with.

use tvl_parser::ir::{ComponentKind, External, Model};
use tvl_parser::Registry;
use tvl_solver::kinds::{
    self,
    layer::Layer,
    mat::{Mat, MatMass},
    rock::{Coupling, Rock},
    spring::Stiffness,
};

/// A parameter's value: a number in SI, a whole number, a word, or a list
/// (the Young's modulus of each slice of a layer with `E=PROFILE`).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(f64),
    Integer(i64),
    Word(String),
    List(Vec<f64>),
}

/// One component as checked.
#[derive(Debug, Clone)]
pub struct ComponentView {
    pub name: String,
    /// The kind as a file writes it (`mat`, `layer`, a plugin kind's name).
    pub kind: String,
    /// Index of the node it sits on or starts at.
    pub node: usize,
    /// `(name, value)` in SI, in the order of the kind's schema.
    pub parameters: Vec<(String, Value)>,
}

/// One track as checked.
#[derive(Debug, Clone)]
pub struct TrackView {
    pub name: String,
    pub nodes: Vec<String>,
    pub components: Vec<ComponentView>,
    /// The loads: (component name, amplitude N, phase rad).
    pub loads: Vec<(String, f64, f64)>,
    /// The frequency grid, Hz.
    pub frequencies: Vec<f64>,
    /// The cost per metre, when the track has `cost` statements.
    pub cost_per_m: Option<f64>,
}

/// The tracks of a checked model.
pub fn tracks(model: &Model, registry: &Registry) -> Vec<TrackView> {
    model
        .tracks
        .iter()
        .enumerate()
        .map(|(ti, t)| TrackView {
            name: t.name.clone(),
            nodes: t.nodes.clone(),
            components: t
                .components
                .iter()
                .map(|c| {
                    let (kind, parameters) = describe(&c.kind, registry);
                    ComponentView { name: c.name.clone(), kind, node: c.node, parameters }
                })
                .collect(),
            loads: t.loads.iter().map(|l| (t.components[l.component].name.clone(), l.amplitude, l.phase)).collect(),
            frequencies: t.grid.frequencies(),
            cost_per_m: model.track_cost(ti),
        })
        .collect()
}

/// The number of frequencies of every track together (for the caller's
/// choice of a streaming solve).
pub fn frequency_count(model: &Model) -> usize {
    model.tracks.iter().map(|t| t.grid.len()).sum()
}

/// The element-frequencies of a solve of every track: nodes × frequencies.
pub fn work(model: &Model) -> f64 {
    model.tracks.iter().map(|t| t.nodes.len() as f64 * t.grid.len() as f64).sum()
}

/// Whether a track of the model is driven by a `roughness` (which needs the
/// full spectra).
pub fn has_roughness(model: &Model) -> bool {
    model.excitations.iter().any(|e| matches!(e.kind, tvl_parser::ir::ExcitationKind::Roughness { .. }))
}

/// A kind's name and its parameters under the names of docs/language.md.
/// A damping given as a `loss` factor is stored as its damping ratio, `damp`.
/// Every kind gives its checked numbers through the kind table
/// ([`kinds::values_si`]); what a number cannot say — the stiffness given per
/// area (`s`) or in total (`k`), a mat's density or total mass, the words of a
/// rock's coupling, a layer's whole number of sublayers and its slices'
/// moduli — is read from the few kinds that have it.
fn describe(kind: &ComponentKind, registry: &Registry) -> (String, Vec<(String, Value)>) {
    use Value::Number as N;
    let p = |name: &str, v: Value| (name.to_string(), v);
    if let Some(x) = kind.get::<External>() {
        let name = x.kind.kind_name().to_string();
        let names: Vec<String> =
            registry.get(&name).map(|k| k.params.iter().map(|p| p.name.clone()).collect()).unwrap_or_default();
        let v = x
            .values
            .iter()
            .enumerate()
            .map(|(i, &v)| (names.get(i).cloned().unwrap_or_else(|| format!("p{i}")), N(v)))
            .collect();
        return (name, v);
    }
    let name = kinds::entry_of(kind).and_then(|e| e.schema()).map_or_else(|| "?".to_string(), |s| s.name);
    let stiffness = |s: &Stiffness| match *s {
        Stiffness::Total(k) => p("k", N(k)),
        Stiffness::PerArea(s) => p("s", N(s)),
    };
    if let Some(m) = kind.get::<Mat>() {
        let mass = match m.mass {
            MatMass::Density(rho) => p("rho", N(rho)),
            MatMass::Total(m) => p("mass", N(m)),
        };
        return (name, vec![p("thickness", N(m.thickness)), stiffness(&m.stiffness), mass, p("damp", N(m.damping))]);
    }
    if let Some(sp) = kind.get::<kinds::spring::Spring>() {
        return (name, vec![stiffness(&sp.stiffness), p("damp", N(sp.damping))]);
    }
    if let Some(l) = kind.get::<Layer>() {
        let mut v = vec![
            p("thickness", N(l.thickness)),
            p("rho", N(l.rho)),
            p("E", N(l.e)),
            p("damp", N(l.damping)),
            p("sublayers", Value::Integer(i64::from(l.sublayers))),
        ];
        if let Some(es) = &l.slice_e {
            v.push(p("E_slices", Value::List(es.clone())));
        }
        return (name, v);
    }
    if let Some(r) = kind.get::<Rock>() {
        let mut v = vec![p("rho", N(r.rho)), p("cp", N(r.cp))];
        match r.coupling {
            Coupling::Rigid => v.push(p("coupling", Value::Word("rigid".into()))),
            Coupling::Dashpot => v.push(p("coupling", Value::Word("dashpot".into()))),
            Coupling::Cone { nu } => {
                v.push(p("coupling", Value::Word("cone".into())));
                v.push(p("nu", N(nu)));
            }
        }
        return (name, v);
    }
    (name, kinds::values_si(kind).into_iter().map(|(k, v)| (k, N(v))).collect())
}
