//! The quantities a `require` statement bounds (docs/model.md,
//! "Requirements"): the static deflection of a node, the static or dynamic
//! stiffness of the chain below it, the track's resonance frequency and the
//! construction height below a node.
//!
//! Static quantities come from each element's stiffness at ω = 0 (its real
//! part: the undamped static spring; a layer slice E·A/h with the area of its
//! mid-depth, a cone frustum E·π r₁ r₂/h), condensed from the rock up to the
//! node with the rock fixed. The dynamic stiffness below a node is the same
//! condensation of the complex element stiffnesses at each frequency, ending
//! on the floor's own coupling (rigid, dashpot or cone). Nothing here knows
//! about text.

use std::f64::consts::TAU;

use num_complex::Complex64;
use tvl_ir::{Required, Requirement, Track};

use crate::element::Element;
use crate::error::SolveError;
use crate::kinds::mass::Mass;
use crate::kinds::mass_spring::MassSpring;
use crate::kinds::KindExt;
use crate::plan::{Coupling, Plan};
use crate::rail_track::{RailPlan, GRAVITY};

/// One requirement evaluated on one track: the value that decides it (in
/// SI), the smallest and largest value over its frequency range (equal
/// without one), and whether the bound holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub value: f64,
    pub lo: f64,
    pub hi: f64,
    pub pass: bool,
}

impl Evaluation {
    /// The evaluation of `lo..=hi` against the requirement's bound.
    pub fn of(req: &Requirement, lo: f64, hi: f64) -> Evaluation {
        Evaluation { value: req.bound.decisive(lo, hi), lo, hi, pass: req.bound.holds(lo, hi) }
    }
}

/// Evaluates `req` on `track` (a design of `tvl optimize`, or the track as
/// written). `floor_force`, when given, is |F_floor| at each frequency of the
/// track's grid under its loads (what a design search has already), used for
/// the resonance instead of solving the track again.
pub fn evaluate(track: &Track, req: &Requirement, floor_force: Option<&[f64]>) -> Result<Evaluation, SolveError> {
    let node = node_index(track, &req.node)?;
    let (lo, hi) = match req.quantity {
        Required::Deflection { load } => {
            let p = load.unwrap_or_else(|| static_load(track, node));
            let d = deflection(track, node, p)?;
            (d, d)
        }
        Required::Stiffness { band: None } => {
            let k = static_stiffness(track, node)?;
            (k, k)
        }
        Required::Stiffness { band: Some((a, b)) } => {
            let hz: Vec<f64> = track.grid.frequencies().into_iter().filter(|f| *f >= a && *f <= b).collect();
            let k = dynamic_stiffness(track, node, &hz)?;
            let mags = k.iter().map(|k| k.norm());
            (mags.clone().fold(f64::INFINITY, f64::min), mags.fold(f64::NEG_INFINITY, f64::max))
        }
        Required::Resonance => {
            let f = match floor_force {
                Some(f) => resonance(&track.grid.frequencies(), f),
                None => {
                    let sol = crate::solution::solve_track_floor(track, crate::SolveOptions::default())?;
                    let mags: Vec<f64> = sol.floor.force.iter().map(|f| f.norm()).collect();
                    resonance(&sol.frequency_hz, &mags)
                }
            };
            (f, f)
        }
        Required::Height => {
            let h = height(track, node);
            (h, h)
        }
    };
    Ok(Evaluation::of(req, lo, hi))
}

/// The index of the node named `name`.
pub fn node_index(track: &Track, name: &str) -> Result<usize, SolveError> {
    track.nodes.iter().position(|n| n == name).ok_or_else(|| SolveError::InvalidModel {
        track: track.name.clone(),
        message: format!("a requirement names the node `{name}`, which the track does not have"),
    })
}

/// The frequency of the largest of `magnitude` (the first of equal ones);
/// NaN for an empty spectrum.
pub fn resonance(hz: &[f64], magnitude: &[f64]) -> f64 {
    let mut best = (f64::NAN, f64::NEG_INFINITY);
    for (&f, &m) in hz.iter().zip(magnitude) {
        if m > best.1 {
            best = (f, m);
        }
    }
    best.0
}

/// The construction height below node `node`: the thicknesses of the
/// components (and the slices of a sliced layer) from the node down to the
/// rock, m.
pub fn height(track: &Track, node: usize) -> f64 {
    let depth = node_depths(track);
    depth[depth.len() - 1] - depth[node.min(depth.len() - 1)]
}

/// The depth of every node below node 0, m, from the components' thicknesses.
pub fn node_depths(track: &Track) -> Vec<f64> {
    let n = track.nodes.len();
    let mut z = vec![0.0; n];
    let mut at = 0.0;
    for (i, c) in track.components.iter().enumerate() {
        let next = track.components.get(i + 1).map_or(n - 1, |d| d.node);
        let t = c.kind.thickness();
        let span = next.saturating_sub(c.node);
        for k in 0..span {
            z[c.node + k] = at + t * k as f64 / span as f64;
        }
        at += t;
        if span > 0 || i + 1 == track.components.len() {
            z[next.min(n - 1)] = at;
        }
    }
    z
}

/// The static load when a requirement gives none, N: the weight of the
/// lumped masses (`mass`, and the mass of a `mass_spring`) at and above
/// node `node`; on a track with a rail, those above the rail (the vehicle).
pub fn static_load(track: &Track, node: usize) -> f64 {
    let rail = crate::rail_track::of(track).map(|(ri, _)| ri);
    let mut m = 0.0;
    for (i, c) in track.components.iter().enumerate() {
        let above = match rail {
            Some(ri) => i < ri,
            None => c.node <= node,
        };
        if !above {
            continue;
        }
        if let Some(x) = c.kind.get::<Mass>() {
            m += x.mass;
        } else if let Some(x) = c.kind.get::<MassSpring>() {
            m += x.mass;
        }
    }
    m * GRAVITY
}

/// The static deflection of node `node` under the static load `load` (N)
/// acting at or above it, m: the load over the static stiffness below the
/// node. On a track with a rail: at the rail's node, the rail's static
/// deflection under the wheel on supports of their static stiffness; below
/// it, the share of the load the sleeper under the wheel takes over the
/// static stiffness below the node.
pub fn deflection(track: &Track, node: usize, load: f64) -> Result<f64, SolveError> {
    if let Some(rp) = RailPlan::new(track)? {
        let r = rp.rail_node;
        if node < r {
            return Err(above_rail(track, node));
        }
        let support = rp.support();
        let ks = static_below(support, 0, &track.grid)?;
        let mut work = rp.work()?;
        let st =
            work.rail_static(ks).map_err(|m| SolveError::InvalidModel { track: track.name.clone(), message: m })?;
        if node == r {
            return Ok(st.deflection * load);
        }
        let k = static_below(support, node - r, &track.grid)?;
        return Ok(st.sleeper_share * load / k);
    }
    let plan = Plan::new(track)?;
    Ok(load / static_below(&plan, node, &track.grid)?)
}

/// The static stiffness of the chain below node `node` (the rock fixed), N/m.
pub fn static_stiffness(track: &Track, node: usize) -> Result<f64, SolveError> {
    if let Some(rp) = RailPlan::new(track)? {
        if node <= rp.rail_node {
            return Err(above_rail(track, node));
        }
        return static_below(rp.support(), node - rp.rail_node, &track.grid);
    }
    static_below(&Plan::new(track)?, node, &track.grid)
}

/// The dynamic stiffness K(f) of the chain below node `node` at each of
/// `hz`, N/m: the force at the node per unit displacement of it, with
/// nothing above it and the floor's coupling at the bottom.
pub fn dynamic_stiffness(track: &Track, node: usize, hz: &[f64]) -> Result<Vec<Complex64>, SolveError> {
    let (plan, at) = match RailPlan::new(track)? {
        Some(rp) => {
            if node <= rp.rail_node {
                return Err(above_rail(track, node));
            }
            (rp.support().clone(), node - rp.rail_node)
        }
        None => (Plan::new(track)?, node),
    };
    hz.iter().map(|&f| dynamic_below(&plan, at, TAU * f, f)).collect()
}

fn above_rail(track: &Track, node: usize) -> SolveError {
    SolveError::InvalidModel {
        track: track.name.clone(),
        message: format!(
            "node `{}` is above the rail or on it: its stiffness is the rail's, not a chain's",
            track.nodes.get(node).map_or("?", |s| s.as_str())
        ),
    }
}

/// The element of `plan` below each node (by its top node).
fn by_top(plan: &Plan) -> Vec<Option<&Element>> {
    let mut out = vec![None; plan.len()];
    for e in plan.elements() {
        if let Some(slot) = out.get_mut(e.top) {
            *slot = Some(&e.element);
        }
    }
    out
}

/// The static stiffness matrix of an element: the real part of its
/// stiffness at ω = 0, or, for a function element that has none there (a
/// table that starts above 0 Hz), at the grid's lowest frequency.
fn static_matrix(e: &Element, grid: &tvl_ir::Grid) -> Result<[[f64; 2]; 2], SolveError> {
    let k = match e.stiffness(0.0) {
        Ok(k) => k,
        Err(_) => e.stiffness(TAU * grid.frequency(0)).map_err(|err| SolveError::InvalidModel {
            track: String::new(),
            message: format!("an element has no static stiffness: {err}"),
        })?,
    };
    Ok([[k[0][0].re, k[0][1].re], [k[1][0].re, k[1][1].re]])
}

/// The static stiffness below node `node` of a plan: its elements' static
/// matrices condensed from the fixed rock up to the node.
pub fn static_below(plan: &Plan, node: usize, grid: &tvl_ir::Grid) -> Result<f64, SolveError> {
    let elements = by_top(plan);
    let n = plan.len();
    let mut acc = f64::INFINITY;
    for j in (node..n.saturating_sub(1)).rev() {
        let Some(e) = elements[j] else {
            // No element joins j and j + 1: nothing holds node j.
            acc = 0.0;
            continue;
        };
        let [[a, b], [_, d]] = static_matrix(e, grid)?;
        acc = if acc.is_infinite() { a } else { a - b * b / (d + acc) };
    }
    if !(acc.is_finite() && acc > 0.0) {
        return Err(SolveError::InvalidModel {
            track: plan.track_name().to_string(),
            message: format!(
                "the chain below node `{}` has no positive static stiffness ({acc} N/m)",
                plan.node_names().get(node).map_or("?", |s| s.as_str())
            ),
        });
    }
    Ok(acc)
}

/// K(ω) below node `node` of a plan: the complex element stiffnesses (and
/// the node masses below the node) condensed from the floor up.
pub fn dynamic_below(plan: &Plan, node: usize, omega: f64, hz: f64) -> Result<Complex64, SolveError> {
    let elements = by_top(plan);
    let masses = plan.node_masses();
    let n = plan.len();
    let last = n - 1;
    // The floor's stiffness at the rock's node (None: rigid, U_N = 0).
    let mut acc: Option<Complex64> = match plan.coupling() {
        Coupling::Rigid => None,
        Coupling::Dashpot => Some(Complex64::new(0.0, omega * plan.rock_impedance())),
        Coupling::Cone { .. } => plan.cone_floor_model().map(|c| c.at(omega)),
    };
    if let Some(a) = acc.as_mut() {
        *a -= masses[last] * omega * omega;
    }
    for j in (node..last).rev() {
        let Some(e) = elements[j] else {
            acc = Some(Complex64::new(0.0, 0.0));
            continue;
        };
        let k = e.stiffness(omega).map_err(|err| SolveError::InvalidModel {
            track: plan.track_name().to_string(),
            message: format!("at {hz} Hz: {err}"),
        })?;
        let (a, b, d) = (k[0][0], k[0][1], k[1][1]);
        let kj = match acc {
            None => a,
            Some(s) => a - b * b / (d + s),
        };
        // Node j's own mass belongs below it only when j is not the node asked for.
        acc = Some(if j > node { kj - masses[j] * omega * omega } else { kj });
    }
    let k = acc.unwrap_or(Complex64::new(f64::INFINITY, 0.0));
    if !(k.re.is_finite() && k.im.is_finite()) {
        return Err(SolveError::InvalidModel {
            track: plan.track_name().to_string(),
            message: format!("the dynamic stiffness below a node is not finite at {hz} Hz"),
        });
    }
    Ok(k)
}

/// Every requirement of track `ti` of a model, evaluated on `track`.
pub fn evaluate_all(
    requirements: &[Requirement],
    ti: usize,
    track: &Track,
    floor_force: Option<&[f64]>,
) -> Result<Vec<Evaluation>, SolveError> {
    requirements.iter().filter(|r| r.track == ti).map(|r| evaluate(track, r, floor_force)).collect()
}
