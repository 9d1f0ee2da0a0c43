//! Every read of the checked model's internals (its tracks, components,
//! kinds and parameters) that the Python package makes is in this one file,
//! so that a change of the IR is adapted here alone. It turns a checked model
//! into plain values: names, and parameters in SI under the names a `.tvl`
//! file writes them with.

use tvl_parser::ir::{ComponentKind, Coupling, MatMass, Model, Stiffness};
use tvl_parser::Registry;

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
fn describe(kind: &ComponentKind, registry: &Registry) -> (String, Vec<(String, Value)>) {
    use Value::Number as N;
    let p = |name: &str, v: Value| (name.to_string(), v);
    let stiffness = |s: &Stiffness| match *s {
        Stiffness::Total(k) => p("k", N(k)),
        Stiffness::PerArea(s) => p("s", N(s)),
    };
    match kind {
        ComponentKind::Mass { mass } => ("mass".into(), vec![p("mass", N(*mass))]),
        ComponentKind::Spring { stiffness: s, damping } => {
            ("spring".into(), vec![stiffness(s), p("damp", N(*damping))])
        }
        ComponentKind::MassSpring { mass, k, damping } => {
            ("mass_spring".into(), vec![p("mass", N(*mass)), p("k", N(*k)), p("damp", N(*damping))])
        }
        ComponentKind::Mat { thickness, stiffness: s, mass, damping } => {
            let m = match *mass {
                MatMass::Density(rho) => p("rho", N(rho)),
                MatMass::Total(m) => p("mass", N(m)),
            };
            ("mat".into(), vec![p("thickness", N(*thickness)), stiffness(s), m, p("damp", N(*damping))])
        }
        ComponentKind::Layer { thickness, rho, e, damping, sublayers, slice_e } => {
            let mut v = vec![
                p("thickness", N(*thickness)),
                p("rho", N(*rho)),
                p("E", N(*e)),
                p("damp", N(*damping)),
                p("sublayers", Value::Integer(i64::from(*sublayers))),
            ];
            if let Some(es) = slice_e {
                v.push(p("E_slices", Value::List(es.clone())));
            }
            ("layer".into(), v)
        }
        ComponentKind::Rock { rho, cp, coupling } => {
            let mut v = vec![p("rho", N(*rho)), p("cp", N(*cp))];
            match coupling {
                Coupling::Rigid => v.push(p("coupling", Value::Word("rigid".into()))),
                Coupling::Dashpot => v.push(p("coupling", Value::Word("dashpot".into()))),
                Coupling::Cone { nu } => {
                    v.push(p("coupling", Value::Word("cone".into())));
                    v.push(p("nu", N(*nu)));
                }
            }
            ("rock".into(), v)
        }
        ComponentKind::External(x) => {
            let name = x.kind.kind_name().to_string();
            let names: Vec<String> =
                registry.get(&name).map(|k| k.params.iter().map(|p| p.name.clone()).collect()).unwrap_or_default();
            let v = x
                .values
                .iter()
                .enumerate()
                .map(|(i, &v)| (names.get(i).cloned().unwrap_or_else(|| format!("p{i}")), N(v)))
                .collect();
            (name, v)
        }
    }
}
