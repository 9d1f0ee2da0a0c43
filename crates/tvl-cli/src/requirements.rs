//! The `require` statements of a file, evaluated: on the tracks as written
//! (`tvl solve`) and per design (`tvl optimize`). The quantities are the
//! solver's ([`tvl_solver::requirements`]; docs/model.md, "Requirements").
//!
//! A design search evaluates each requirement from a table made once before
//! the search: a requirement's value depends only on the choices of the
//! components below its node (and, through the load spreading, between the
//! `spread` and the node), and the default static load only on those at and
//! above it, so each table has one entry per combination of those choices,
//! not per design. The resonance is read from the floor spectra the search
//! already computed for the design.

use rayon::prelude::*;
use serde::Serialize;
use tvl_parser::ir::{Model, Required, Requirement, Track};
use tvl_solver::requirements::{self as req, Evaluation};
use tvl_solver::search::Space;
use tvl_solver::{Floor, SolveError};

/// One requirement evaluated on one track or design.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Met {
    /// The statement as written, without `require `.
    pub requirement: String,
    /// `deflection`, `stiffness` (static), `dynamic_stiffness` (over a
    /// frequency range), `resonance` or `height`.
    pub quantity: &'static str,
    pub node: String,
    /// The unit of `value`, `lower` and `upper` (SI).
    pub unit: &'static str,
    /// The value that decides the bound (for a dynamic stiffness: the
    /// smallest |K| in the range for `>=`, the largest for `<=`).
    pub value: f64,
    /// The bounds, null where there is none.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub pass: bool,
}

/// The quantity name outputs give a requirement.
pub fn quantity(r: &Requirement) -> &'static str {
    match r.quantity {
        Required::Deflection { .. } => "deflection",
        Required::Stiffness { band: None } => "stiffness",
        Required::Stiffness { band: Some(_) } => "dynamic_stiffness",
        Required::Resonance => "resonance",
        Required::Height => "height",
    }
}

/// `r` with its evaluation, for outputs.
pub fn met(r: &Requirement, e: &Evaluation) -> Met {
    let (lower, upper) = r.bound.limits();
    Met {
        requirement: r.text.clone(),
        quantity: quantity(r),
        node: r.node.clone(),
        unit: r.quantity.unit(),
        value: e.value,
        lower,
        upper,
        pass: e.pass,
    }
}

/// Every requirement of track `ti` of `model` on its track as written.
pub fn of_track(model: &Model, ti: usize) -> Result<Vec<Met>, SolveError> {
    let t = &model.tracks[ti];
    model.requirements.iter().filter(|r| r.track == ti).map(|r| Ok(met(r, &req::evaluate(t, r, None)?))).collect()
}

/// The requirements of every track of `model` as written: (track index, its results).
pub fn of_model(model: &Model) -> Result<Vec<(usize, Vec<Met>)>, SolveError> {
    (0..model.tracks.len())
        .filter(|&ti| model.requirements.iter().any(|r| r.track == ti))
        .map(|ti| Ok((ti, of_track(model, ti)?)))
        .collect()
}

/// The quantities of some requirements on a design's track: per
/// requirement its (smallest, largest) value.
type Quantities<'a> = dyn Fn(&Track) -> Result<Vec<(f64, f64)>, SolveError> + Sync + 'a;

/// Values of some quantities indexed by the picks of some slots: one
/// design's track built (and one plan stamped) per combination of those
/// slots' alternatives, whatever the number of quantities.
#[derive(Debug, Clone)]
struct Table {
    /// (index among the given slots, stride) of each slot the values depend on.
    keys: Vec<(usize, usize)>,
    /// Quantities per combination.
    width: usize,
    /// (smallest, largest) per combination and quantity.
    values: Vec<(f64, f64)>,
}

impl Table {
    fn at(&self, picks: &[usize], k: usize) -> (f64, f64) {
        let i: usize = self.keys.iter().map(|&(s, stride)| picks[s] * stride).sum();
        self.values[i * self.width + k]
    }

    /// The table of `f` (`width` quantities) over the slots `keys` of
    /// `space` (the other slots at their first alternative), in parallel.
    fn build(
        space: &Space,
        counts: &[usize],
        keys: Vec<usize>,
        width: usize,
        f: &Quantities<'_>,
    ) -> Result<Table, SolveError> {
        let mut strides = vec![1usize; keys.len()];
        for k in (0..keys.len().saturating_sub(1)).rev() {
            strides[k] = strides[k + 1] * counts[keys[k + 1]];
        }
        let total: usize = keys.iter().map(|&s| counts[s]).product();
        let rows = (0..total)
            .into_par_iter()
            .map(|i| {
                let mut picks = vec![0; counts.len()];
                for (k, &s) in keys.iter().enumerate() {
                    picks[s] = (i / strides[k]) % counts[s];
                }
                f(&space.track(&picks))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Table { keys: keys.into_iter().zip(strides).collect(), width, values: rows.into_iter().flatten().collect() })
    }
}

#[derive(Debug, Clone)]
enum Lookup {
    /// The value is quantity `k` of table `t`.
    Value { t: usize, k: usize },
    /// A deflection: the load (a fixed one, or quantity `k` of table `t`)
    /// times the deflection per newton (quantity `k` of table `t`).
    Deflection { load: Result<f64, (usize, usize)>, t: usize, k: usize },
    /// The resonance: from the design's floor spectra.
    Resonance,
}

/// The requirements of one track's design space, ready to evaluate per design.
#[derive(Debug, Clone)]
pub struct Tables {
    requirements: Vec<(Requirement, Lookup)>,
    tables: Vec<Table>,
    hz: Vec<f64>,
}

/// One table to build: the slots it depends on, and per quantity the node
/// (by name) and what it computes there.
type Group = (Vec<usize>, Vec<(String, Of)>);

/// What a table computes for one requirement on a design's track.
#[derive(Debug, Clone)]
enum Of {
    Height,
    Static,
    Dynamic(Vec<f64>),
    PerNewton,
    Load,
}

impl Tables {
    /// The tables of the requirements of track `ti` of `model` over
    /// `space`, whose given slots sit at `components` (indices into the
    /// track's components) with `counts` alternatives each. `None` when
    /// the track has no requirement. The requirements that depend on the
    /// same slots share one table.
    pub fn new(
        model: &Model,
        ti: usize,
        space: &Space,
        components: &[usize],
        counts: &[usize],
        hz: &[f64],
    ) -> Result<Option<Tables>, SolveError> {
        let reqs: Vec<&Requirement> = model.requirements.iter().filter(|r| r.track == ti).collect();
        if reqs.is_empty() {
            return Ok(None);
        }
        let base = space.base();
        let rail = tvl_solver::rail_track::of(base).map(|(ri, _)| ri);
        // Per table: its slots and what it computes (node name, quantity).
        let mut groups: Vec<Group> = Vec::new();
        let mut place = |keys: Vec<usize>, node: &str, of: Of| -> (usize, usize) {
            let t = match groups.iter().position(|g| g.0 == keys) {
                Some(t) => t,
                None => {
                    groups.push((keys, Vec::new()));
                    groups.len() - 1
                }
            };
            groups[t].1.push((node.to_string(), of));
            (t, groups[t].1.len() - 1)
        };
        let mut lookups = Vec::new();
        for r in &reqs {
            let node = req::node_index(base, &r.node)?;
            // The first component of the chain below the node (the layer a
            // slice node lies in), and the top of what its value depends on.
            let below = base.components.iter().rposition(|c| c.node <= node).unwrap_or(0);
            let mut from = below;
            if let Some(s) = &base.spread {
                from = from.min(s.before_component);
            }
            if let Some(ri) = rail {
                from = from.min(ri);
            }
            let lower: Vec<usize> = (0..components.len()).filter(|&s| components[s] >= from).collect();
            let upper: Vec<usize> = (0..components.len())
                .filter(|&s| match rail {
                    Some(ri) => components[s] < ri,
                    None => components[s] <= below,
                })
                .collect();
            let lookup = match r.quantity {
                Required::Resonance => Lookup::Resonance,
                Required::Height => {
                    let (t, k) = place(lower, &r.node, Of::Height);
                    Lookup::Value { t, k }
                }
                Required::Stiffness { band: None } => {
                    let (t, k) = place(lower, &r.node, Of::Static);
                    Lookup::Value { t, k }
                }
                Required::Stiffness { band: Some((a, b)) } => {
                    let band: Vec<f64> = hz.iter().copied().filter(|f| *f >= a && *f <= b).collect();
                    let (t, k) = place(lower, &r.node, Of::Dynamic(band));
                    Lookup::Value { t, k }
                }
                Required::Deflection { load } => {
                    let load = match load {
                        Some(p) => Ok(p),
                        None => Err(place(upper, &r.node, Of::Load)),
                    };
                    let (t, k) = place(lower, &r.node, Of::PerNewton);
                    Lookup::Deflection { load, t, k }
                }
            };
            lookups.push(lookup);
        }
        let mut tables = Vec::with_capacity(groups.len());
        for (keys, what) in groups {
            let width = what.len();
            tables.push(Table::build(space, counts, keys, width, &|t: &Track| {
                // One plan per design's track, for every quantity of the
                // table (a track with a rail is cut by the solver's own path).
                let plan = if rail.is_none() { Some(tvl_solver::Plan::new(t)?) } else { None };
                what.iter()
                    .map(|(name, of)| {
                        let node = req::node_index(t, name)?;
                        let v = match (of, &plan) {
                            (Of::Height, _) => req::height(t, node),
                            (Of::Load, _) => req::static_load(t, node),
                            (Of::Static, Some(p)) => req::static_below(p, node, &t.grid)?,
                            (Of::PerNewton, Some(p)) => 1.0 / req::static_below(p, node, &t.grid)?,
                            (Of::Static, None) => req::static_stiffness(t, node)?,
                            (Of::PerNewton, None) => req::deflection(t, node, 1.0)?,
                            (Of::Dynamic(band), plan) => {
                                let k = match plan {
                                    Some(p) => band
                                        .iter()
                                        .map(|&f| req::dynamic_below(p, node, std::f64::consts::TAU * f, f))
                                        .collect::<Result<Vec<_>, _>>()?,
                                    None => req::dynamic_stiffness(t, node, band)?,
                                };
                                let m = k.iter().map(|k| k.norm());
                                return Ok((
                                    m.clone().fold(f64::INFINITY, f64::min),
                                    m.fold(f64::NEG_INFINITY, f64::max),
                                ));
                            }
                        };
                        Ok((v, v))
                    })
                    .collect()
            })?);
        }
        let requirements = reqs.into_iter().cloned().zip(lookups).collect();
        Ok(Some(Tables { requirements, tables, hz: hz.to_vec() }))
    }

    /// Whether the track has a resonance requirement (so that a design's
    /// floor spectra are needed).
    pub fn needs_floor(&self) -> bool {
        self.requirements.iter().any(|(_, l)| matches!(l, Lookup::Resonance))
    }

    /// The resonance of a design from its floor spectra (NaN when no
    /// requirement needs it).
    pub fn resonance(&self, floor: &[Floor]) -> f64 {
        if !self.needs_floor() {
            return f64::NAN;
        }
        let mut best = (f64::NAN, f64::NEG_INFINITY);
        for (f, fl) in self.hz.iter().zip(floor) {
            let m = fl.force.norm();
            if m > best.1 {
                best = (*f, m);
            }
        }
        best.0
    }

    /// Every requirement of the design `picks` (one per given slot) whose
    /// resonance is `resonance`.
    pub fn evaluate<'a>(
        &'a self,
        picks: &'a [usize],
        resonance: f64,
    ) -> impl Iterator<Item = (&'a Requirement, Evaluation)> + 'a {
        self.requirements.iter().map(move |(r, l)| {
            let (lo, hi) = match l {
                Lookup::Value { t, k } => self.tables[*t].at(picks, *k),
                Lookup::Resonance => (resonance, resonance),
                Lookup::Deflection { load, t, k } => {
                    let p = match load {
                        Ok(p) => *p,
                        Err((lt, lk)) => self.tables[*lt].at(picks, *lk).0,
                    };
                    let d = self.tables[*t].at(picks, *k).0 * p;
                    (d, d)
                }
            };
            (r, Evaluation::of(r, lo, hi))
        })
    }

    /// Whether the design `picks` meets every requirement.
    pub fn pass(&self, picks: &[usize], resonance: f64) -> bool {
        self.evaluate(picks, resonance).all(|(_, e)| e.pass)
    }

    /// The requirements of the design `picks`, for outputs.
    pub fn mets(&self, picks: &[usize], resonance: f64) -> Vec<Met> {
        self.evaluate(picks, resonance).map(|(r, e)| met(r, &e)).collect()
    }
}

/// A value of `quantity` in the unit an engineer reads it in: mm for a
/// deflection, m for a height, MN/m for a stiffness, Hz for a resonance.
pub fn show(quantity: &str, v: f64) -> String {
    use tvl_solver::kinds::sig;
    match quantity {
        "deflection" => format!("{} mm", sig(v * 1e3)),
        "height" => format!("{} m", sig(v)),
        "stiffness" | "dynamic_stiffness" => format!("{} MN/m", sig(v / 1e6)),
        _ => format!("{} Hz", sig(v)),
    }
}

/// One line of a table: `deflection(sleeper) <= 2mm: 1.52 mm PASS`.
pub fn line(m: &Met) -> String {
    format!("{}: {} {}", m.requirement, show(m.quantity, m.value), if m.pass { "PASS" } else { "FAIL" })
}
