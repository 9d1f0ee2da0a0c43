//! Continuous choices (`choose fill.thickness 0.4m..2.0m tol=1mm`): the
//! cheapest compliant value of a range, for every design of the track's
//! discrete choices (docs/optimize.md, "Continuous choices").
//!
//! Every trial value is evaluated the way a discrete design is: the file's
//! text with the value written in, checked, assembled and solved by the
//! shared search (or as its own text where the shared search does not
//! apply), its compliance the one [`super::prepare`]'s search gives. A trial
//! is a small design space of its own (a [`tvl_parser::ir::Model`] whose
//! choices hold the trial's values), so whatever the discrete search checks
//! a design against, a trial value is checked against too.
//!
//! One range: the range is sampled at [`SAMPLES`] values for every discrete
//! design at once (one shared search). Along the samples the level and the
//! cost are tested for monotonicity, per design. From each design's
//! cheapest compliant sample, a neighbouring sample that is cheaper (to the
//! cent) but fails brackets the answer, which is bisected on compliance down
//! to the tolerance; the answer is the compliant end of the final bracket.
//! Where the level and the cost are monotone in the parameter, the compliant
//! values form one interval at one end of the range and this is the
//! cheapest compliant value to the tolerance. Where a design's samples are
//! not monotone, the answer is still an evaluated compliant value but not
//! guaranteed the cheapest: the outcome says so (a warning).
//!
//! Several ranges: a coarse grid (5 values per range for two ranges, 3 for
//! more) and, from each design's cheapest compliant grid point, moves to a
//! cheaper compliant neighbour and bisections toward a cheaper failing one,
//! along each range in turn, twice over. That finds a local optimum of the
//! grid's neighbourhood; it guarantees no global one.
//!
//! Batching: the trials of one bisection round that share a value are
//! searched together, as the space of the discrete values their designs use
//! (one shared search), or one design at a time, whichever the work estimate
//! ([`super::shared_work`] and the checks) says is less.

use std::collections::HashMap;

use rayon::prelude::*;

use tvl_parser::ir::{ChoiceRange, Model};

use super::{
    indices, prepare, shared_search, shared_work, text_search, Failure, Keep, Mode, Prepared, Rec, Seen, Sink,
    CHECK_SECONDS, NOT_SEEN, SEARCH_SPEED_PER_CORE,
};
use super::{Sensitivity, SensitivityValue};
use crate::files::Source;

/// Values a single range is sampled at before bisecting.
pub const SAMPLES: usize = 9;

/// Values per range of the first grid when a track has `n` ranges.
fn grid_points(n: usize) -> usize {
    match n {
        0 | 1 => SAMPLES,
        2 => 5,
        _ => 3,
    }
}

/// Rounds of moves and bisections along each range (several ranges).
const SWEEPS: usize = 2;

/// Whether track `ti` has a continuous choice.
pub fn has_range(model: &Model, ti: usize) -> bool {
    model.choices.iter().any(|c| c.track == ti && c.range.is_some())
}

/// What the outputs say of one track's continuous search.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Continuous {
    pub track: String,
    /// `COMPONENT.PARAM` of each range, file order.
    pub choices: Vec<String>,
    /// Each range as written (`0.4m..2m`) and its tolerance (`1mm`).
    pub ranges: Vec<String>,
    pub tolerances: Vec<String>,
    /// `bisection` (one range) or `grid-and-bisection` (several).
    pub method: &'static str,
    /// Discrete designs (1 when the track has no discrete choice).
    pub designs: u64,
    /// Trial values evaluated (design × value).
    pub evaluations: u64,
    /// One range: the discrete designs whose sampled level or cost is not
    /// monotone in the parameter (their answers are not guaranteed).
    pub not_monotone: u64,
    /// The discrete designs with no compliant value found.
    pub none_compliant: u64,
    /// The track's cheapest compliant design: its values, level and cost,
    /// and per range the final bracket (failing end, compliant end), null
    /// for a range whose answer was not bisected (an end of the range or a
    /// sample).
    pub answer: Option<Answer>,
    /// What the engineer should know of the result (non-monotone designs).
    pub warning: Option<String>,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct Answer {
    pub values: Vec<String>,
    pub total_dba: f64,
    pub cost_per_m: Option<f64>,
    pub brackets: Vec<Option<[String; 2]>>,
}

/// One track's continuous search, what [`super::search_with`] keeps of it.
pub struct Cont {
    /// Indices into `model.choices` of the track's choices (file order, as
    /// [`super::prepare`] lists them).
    choices: Vec<usize>,
    /// Positions (into `choices`) of the ranges, and the ranges.
    conts: Vec<usize>,
    ranges: Vec<ChoiceRange>,
    /// Per position: the value count of a discrete choice, 1 for a range.
    counts: Vec<usize>,
    /// Per range: every value evaluated, ascending (the values of the
    /// outputs' design indices).
    pub values: Vec<Vec<f64>>,
}

#[derive(Debug, Clone)]
struct Eval {
    cost: Option<f64>,
    /// The governing receiver's level, dB(A).
    level: f64,
    pass: bool,
    /// As [`Rec`] has them: the governing exceedance, and the resonance (NaN
    /// unless a requirement needs it).
    exceed: f64,
    resonance: f64,
    /// Every receiver's verdict (file order).
    seen: std::sync::Arc<[Seen]>,
}

/// A trial: the discrete value indices (per position; a range's entry is
/// unused) and the ranges' values.
type Key = (Vec<usize>, Vec<u64>);

fn key(idx: &[usize], xs: &[f64]) -> Key {
    (idx.to_vec(), xs.iter().map(|x| x.to_bits()).collect())
}

/// Everything evaluated, by trial.
struct Trials<'a> {
    src: &'a Source,
    model: &'a Model,
    ti: usize,
    c: &'a Cont,
    done: HashMap<Key, Eval>,
    tick: &'a (dyn Fn(u64) + Sync),
}

impl Cont {
    fn new(model: &Model, ti: usize) -> Cont {
        let choices: Vec<usize> = (0..model.choices.len()).filter(|&i| model.choices[i].track == ti).collect();
        let conts: Vec<usize> = (0..choices.len()).filter(|&j| model.choices[choices[j]].range.is_some()).collect();
        let ranges = conts.iter().map(|&j| model.choices[choices[j]].range.clone().expect("a range")).collect();
        let counts = choices
            .iter()
            .map(|&ci| if model.choices[ci].range.is_some() { 1 } else { model.choices[ci].values.len().max(1) })
            .collect();
        let values = conts.iter().map(|_| Vec::new()).collect();
        Cont { choices, conts, ranges, counts, values }
    }

    fn discrete_designs(&self) -> u64 {
        self.counts.iter().fold(1u64, |a, &n| a.saturating_mul(n as u64))
    }

    /// The model whose track `ti` has, per discrete choice, the values
    /// `keep[j]` (indices) and per range `xs[q]` (SI) as its values.
    fn derive(&self, model: &Model, keep: &[Vec<usize>], xs: &[Vec<f64>]) -> Model {
        let mut m = model.clone();
        for (j, &ci) in self.choices.iter().enumerate() {
            let ch = &mut m.choices[ci];
            if let Some(q) = self.conts.iter().position(|&p| p == j) {
                let r = &self.ranges[q];
                ch.values = xs[q].clone();
                ch.values_text = xs[q].iter().map(|&x| r.text(x)).collect();
                if let Some(p) = &mut ch.prices {
                    p.costs = vec![p.costs[0].clone(); xs[q].len()];
                }
                continue;
            }
            ch.values_text = keep[j].iter().map(|&k| ch.values_text[k].clone()).collect();
            ch.values = keep[j].iter().map(|&k| ch.values[k]).collect();
            if let Some(p) = &mut ch.prices {
                p.costs = keep[j].iter().map(|&k| p.costs[k].clone()).collect();
            }
            if let Some(a) = &mut ch.alternatives {
                a.costs = keep[j].iter().map(|&k| a.costs[k].clone()).collect();
            }
        }
        m
    }

    /// The model whose track has every discrete value and, per range, the
    /// values evaluated ([`Cont::values`]): the model the outputs' design
    /// indices refer to, for checking one of those designs as its own text.
    pub(super) fn evaluated(&self, model: &Model) -> Model {
        let keep: Vec<Vec<usize>> = self.counts.iter().map(|&n| (0..n).collect()).collect();
        self.derive(model, &keep, &self.values)
    }

    /// A range's grid of `n` values, the ends as written, each rounded as written.
    fn grid(&self, q: usize, n: usize) -> Vec<f64> {
        let r = &self.ranges[q];
        let mut v: Vec<f64> = (0..n)
            .map(|k| match k {
                0 => r.lo,
                k if k + 1 == n => r.hi,
                k => r.rounded(r.lo + (r.hi - r.lo) * k as f64 / (n - 1) as f64),
            })
            .collect();
        v.dedup();
        v
    }
}

/// Seconds of estimated work of the search of a derived model.
fn seconds(model: &Model, ti: usize, checks: usize, threads: usize) -> f64 {
    shared_work(model, ti) / (SEARCH_SPEED_PER_CORE * threads as f64) + checks as f64 * CHECK_SECONDS
}

impl Trials<'_> {
    /// Evaluates the product of `keep` (discrete values per position) and `xs`
    /// (values per range) in one search; every trial is remembered.
    fn product(&mut self, keep: &[Vec<usize>], xs: &[Vec<f64>]) -> Result<(), Failure> {
        let found = self.search(keep, xs)?;
        self.remember(vec![found]);
        Ok(())
    }

    /// The trials of the product of `keep` and `xs`, searched as one space.
    fn search(&self, keep: &[Vec<usize>], xs: &[Vec<f64>]) -> Result<Vec<(Key, Eval)>, Failure> {
        let c = self.c;
        let m = c.derive(self.model, keep, xs);
        let p = prepare(self.src, &m, self.ti)?;
        let bands = self.model.tracks[self.ti].bands.numbers().count();
        let want = Keep { top: 0, all: true };
        let noop = |_: u64| {};
        let sink = match &p.mode {
            Mode::Shared(s) => shared_search(self.src, &m, &p, s, want, u64::MAX, bands, 0, &noop)?,
            Mode::Texts => text_search(self.src, &m, &p, want, u64::MAX, 0, &noop)?,
        };
        let receivers = m.limits.len();
        let all = sink.all.clone().unwrap_or_default();
        let mut out = Vec::with_capacity(all.len());
        for r in all {
            let idx = indices(&p, r.index);
            let mut orig = vec![0; c.choices.len()];
            let mut at = vec![0.0; c.conts.len()];
            for j in 0..c.choices.len() {
                match c.conts.iter().position(|&p| p == j) {
                    Some(q) => at[q] = xs[q][idx[j]],
                    None => orig[j] = keep[j][idx[j]],
                }
            }
            let seen: std::sync::Arc<[Seen]> =
                if r.seen == NOT_SEEN { Vec::new().into() } else { sink.seen[r.seen..r.seen + receivers].into() };
            out.push((
                key(&orig, &at),
                Eval { cost: r.cost, level: r.level, pass: r.pass, exceed: r.exceed, resonance: r.resonance, seen },
            ));
        }
        Ok(out)
    }

    fn remember(&mut self, found: Vec<Vec<(Key, Eval)>>) {
        let before = self.done.len();
        self.done.extend(found.into_iter().flatten());
        if self.done.len() > before {
            (self.tick)(self.done.len() as u64);
        }
    }

    /// Evaluates the trials not evaluated yet: those that share their values
    /// together (the space of the discrete values they use) or one by one,
    /// whichever is estimated less work; the searches in parallel.
    fn points(&mut self, points: &[(Vec<usize>, Vec<f64>)]) -> Result<(), Failure> {
        let c = self.c;
        let threads = rayon::current_num_threads().max(1);
        // Per value (its bits): the values and the designs that try them.
        let mut at: HashMap<Vec<u64>, usize> = HashMap::new();
        let mut groups: Vec<(Vec<f64>, Vec<Vec<usize>>)> = Vec::new();
        let mut seen: std::collections::HashSet<Key> = std::collections::HashSet::new();
        for (idx, xs) in points {
            let k = key(idx, xs);
            if self.done.contains_key(&k) || !seen.insert(k.clone()) {
                continue;
            }
            match at.get(&k.1) {
                Some(&g) => groups[g].1.push(idx.clone()),
                None => {
                    at.insert(k.1, groups.len());
                    groups.push((xs.clone(), vec![idx.clone()]));
                }
            }
        }
        let single = |d: &[usize]| d.iter().map(|&v| vec![v]).collect::<Vec<Vec<usize>>>();
        // One search each: the discrete values per position and the ranges' values.
        type Job = (Vec<Vec<usize>>, Vec<Vec<f64>>);
        let mut jobs: Vec<Job> = Vec::new();
        for (xs, designs) in groups {
            let one: Vec<Vec<f64>> = xs.iter().map(|&x| vec![x]).collect();
            if designs.len() == 1 {
                jobs.push((single(&designs[0]), one));
                continue;
            }
            let mut union: Vec<Vec<usize>> = vec![Vec::new(); c.choices.len()];
            for d in &designs {
                for (j, &v) in d.iter().enumerate() {
                    if !union[j].contains(&v) {
                        union[j].push(v);
                    }
                }
            }
            for u in &mut union {
                u.sort_unstable();
            }
            let alternatives: usize = union.iter().map(Vec::len).sum();
            let together = seconds(&c.derive(self.model, &union, &one), self.ti, alternatives, threads);
            let alone =
                designs.len() as f64 * seconds(&c.derive(self.model, &single(&designs[0]), &one), self.ti, 1, threads);
            if together <= alone {
                jobs.push((union, one));
            } else {
                jobs.extend(designs.iter().map(|d| (single(d), one.clone())));
            }
        }
        let found = {
            let this = &*self;
            jobs.par_iter().map(|(k, x)| this.search(k, x)).collect::<Result<Vec<_>, Failure>>()?
        };
        self.remember(found);
        Ok(())
    }

    fn get(&self, idx: &[usize], xs: &[f64]) -> Eval {
        self.done[&key(idx, xs)].clone()
    }
}

/// Cost to the cent, then the governing exceedance (for one receiver: the
/// level), as the discrete search ranks: `Less` when `a` ranks before `b`.
fn better(a: &Eval, b: &Eval) -> bool {
    let cost = |e: &Eval| e.cost.unwrap_or(f64::INFINITY);
    crate::cost::cmp(cost(a), cost(b)).then(a.exceed.total_cmp(&b.exceed)).is_lt()
}

/// Whether `v` never rises or never falls (to `eps`).
fn monotone(v: &[f64], eps: f64) -> bool {
    let up = v.windows(2).all(|w| w[1] >= w[0] - eps);
    let down = v.windows(2).all(|w| w[1] <= w[0] + eps);
    up || down
}

/// One discrete design's state: its best compliant trial and the bracket
/// that found it, per range.
struct State {
    idx: Vec<usize>,
    best: Option<Vec<f64>>,
    brackets: Vec<Option<[f64; 2]>>,
}

/// The continuous search of track `ti`: the final [`Prepared`] (its last
/// choice counts are the values evaluated per range), the sink of every
/// trial (the shortlist ranks each discrete design's answer alone), what
/// the sensitivity needs, and the report.
#[allow(clippy::too_many_arguments)]
pub(super) fn search(
    src: &Source,
    model: &Model,
    ti: usize,
    keep: Keep,
    stride: u64,
    order: u64,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<(Prepared, Sink, Continuous), Failure> {
    let mut c = Cont::new(model, ti);
    let n = c.conts.len();
    let k = grid_points(n);
    let grids: Vec<Vec<f64>> = (0..n).map(|q| c.grid(q, k)).collect();
    let mut trials = Trials { src, model, ti, c: &c, done: HashMap::new(), tick };
    // 1. Every discrete design on the grid, in one search.
    let all_values: Vec<Vec<usize>> = c.counts.iter().map(|&m| (0..m).collect()).collect();
    trials.product(&all_values, &grids)?;
    let designs = c.discrete_designs();
    let mut states: Vec<State> = (0..designs)
        .map(|d| {
            let mut idx = vec![0; c.choices.len()];
            let mut rest = d;
            for j in (0..c.choices.len()).rev() {
                idx[j] = (rest % c.counts[j] as u64) as usize;
                rest /= c.counts[j] as u64;
            }
            State { idx, best: None, brackets: vec![None; n] }
        })
        .collect();
    // The grid points of each design, for its best and (one range) the monotonicity.
    let grid_all: Vec<Vec<f64>> = cartesian(&grids);
    let mut not_monotone = 0u64;
    for s in &mut states {
        for xs in &grid_all {
            let e = trials.get(&s.idx, xs);
            if e.pass && s.best.as_ref().is_none_or(|b| better(&e, &trials.get(&s.idx, b))) {
                s.best = Some(xs.clone());
            }
        }
        if n == 1 {
            let line: Vec<Eval> = grids[0].iter().map(|&x| trials.get(&s.idx, &[x])).collect();
            let levels: Vec<f64> = line.iter().map(|e| e.level).collect();
            let costs: Vec<f64> = line.iter().map(|e| e.cost.unwrap_or(0.0)).collect();
            if !monotone(&levels, 1e-9) || !monotone(&costs, 1e-9) {
                not_monotone += 1;
            }
        }
    }
    // 2. Along each range in turn: move to a cheaper compliant neighbour on
    // the grid, then bisect toward a cheaper failing one.
    let sweeps = if n == 1 { 1 } else { SWEEPS };
    for _ in 0..sweeps {
        for q in 0..n {
            // Moves (several ranges only: one range's best is the grid's best already).
            if n > 1 {
                loop {
                    trials.points(&neighbour_asks(&states, &grids[q], q))?;
                    let mut moved = false;
                    for s in &mut states {
                        let Some(b) = s.best.clone() else { continue };
                        let here = trials.get(&s.idx, &b);
                        for x in neighbours(&grids[q], b[q]) {
                            let mut t = b.clone();
                            t[q] = x;
                            let e = trials.get(&s.idx, &t);
                            if e.pass && better(&e, &here) && s.best.as_ref().is_some_and(|bb| bb[q] == b[q]) {
                                s.best = Some(t);
                                s.brackets[q] = None;
                                moved = true;
                            }
                        }
                    }
                    if !moved {
                        break;
                    }
                }
            }
            // Brackets: a failing neighbour cheaper than the best.
            let mut open: Vec<(usize, f64, f64)> = Vec::new(); // (state, failing x, passing x)
            trials.points(&neighbour_asks(&states, &grids[q], q))?;
            for (si, s) in states.iter().enumerate() {
                let Some(b) = &s.best else { continue };
                let here = trials.get(&s.idx, b);
                let mut cheapest: Option<(f64, Eval)> = None;
                for x in neighbours(&grids[q], b[q]) {
                    let mut t = b.clone();
                    t[q] = x;
                    let e = trials.get(&s.idx, &t);
                    if !e.pass
                        && crate::cost::cmp(e.cost.unwrap_or(f64::INFINITY), here.cost.unwrap_or(f64::INFINITY)).is_lt()
                        && cheapest.as_ref().is_none_or(|(_, ce)| better(&e, ce))
                    {
                        cheapest = Some((x, e));
                    }
                }
                if let Some((x, _)) = cheapest {
                    open.push((si, x, b[q]));
                }
            }
            let r = &c.ranges[q];
            loop {
                let mut asks = Vec::new();
                let mut mids = Vec::new();
                for &(si, f, p) in &open {
                    let m = r.rounded(0.5 * (f + p));
                    let mut t = states[si].best.clone().expect("a bracket has a best");
                    t[q] = m;
                    if (p - f).abs() <= r.tol || m == f || m == p {
                        mids.push(None);
                        states[si].brackets[q] = Some([f, p]);
                    } else {
                        asks.push((states[si].idx.clone(), t));
                        mids.push(Some(m));
                    }
                }
                if asks.is_empty() {
                    break;
                }
                trials.points(&asks)?;
                let mut next = Vec::new();
                for (&(si, f, p), m) in open.iter().zip(mids) {
                    let Some(m) = m else { continue };
                    let s = &mut states[si];
                    let mut t = s.best.clone().expect("a bracket has a best");
                    t[q] = m;
                    let e = trials.get(&s.idx, &t);
                    if e.pass {
                        // Toward the cheaper end, even by less than a cent:
                        // the answer is the bracket's compliant end.
                        let here = trials.get(&s.idx, s.best.as_ref().expect("a bracket has a best"));
                        let cost = |e: &Eval| e.cost.unwrap_or(f64::INFINITY);
                        if cost(&e) <= cost(&here) {
                            s.best = Some(t);
                        }
                        next.push((si, f, m));
                    } else {
                        next.push((si, m, p));
                    }
                }
                open = next;
            }
        }
    }
    // 3. Every design's answer: its best compliant trial.
    let evaluations = trials.done.len() as u64;
    let done = std::mem::take(&mut trials.done);
    drop(trials);
    for (q, vals) in c.values.iter_mut().enumerate() {
        let mut v: Vec<f64> = done.keys().map(|k| f64::from_bits(k.1[q])).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        *vals = v;
    }
    // The final space: the discrete values, and per range the values evaluated.
    let mut counts = c.counts.clone();
    for (q, &j) in c.conts.iter().enumerate() {
        counts[j] = c.values[q].len();
    }
    let mut strides = vec![1u64; counts.len()];
    for j in (0..counts.len().saturating_sub(1)).rev() {
        strides[j] = strides[j + 1].saturating_mul(counts[j + 1] as u64);
    }
    let total = counts.iter().fold(1u64, |a, &m| a.saturating_mul(m as u64));
    let index_of = |idx: &[usize], xs: &[u64]| -> u64 {
        let mut i = 0;
        for j in 0..counts.len() {
            let v = match c.conts.iter().position(|&p| p == j) {
                Some(q) => c.values[q].partition_point(|&x| x < f64::from_bits(xs[q])),
                None => idx[j],
            };
            i += strides[j] * v as u64;
        }
        i
    };
    let bands = model.tracks[ti].bands.numbers().count();
    let mut sink = Sink::new(Keep { top: 0, all: keep.all }, stride, bands);
    let mut points: Vec<(&Key, &Eval)> = done.iter().collect();
    points.sort_by_key(|(k, _)| index_of(&k.0, &k.1));
    let mut compliant = 0u64;
    for (k, e) in &points {
        let index = index_of(&k.0, &k.1);
        compliant += u64::from(e.pass);
        sink.cur = e.seen.to_vec();
        sink.offer(Rec {
            track: ti,
            order: order + index,
            index,
            cost: e.cost,
            level: e.level,
            pass: e.pass,
            exceed: e.exceed,
            seen: NOT_SEEN,
            resonance: e.resonance,
        });
    }
    let mut answers = Sink::new(Keep { top: keep.top.max(1), all: false }, u64::MAX, bands);
    let mut none_compliant = 0u64;
    for s in &states {
        let Some(b) = &s.best else {
            none_compliant += 1;
            continue;
        };
        let bits: Vec<u64> = b.iter().map(|x| x.to_bits()).collect();
        let e = done[&(s.idx.clone(), bits.clone())].clone();
        let index = index_of(&s.idx, &bits);
        answers.cur = e.seen.to_vec();
        answers.offer(Rec {
            track: ti,
            order: order + index,
            index,
            cost: e.cost,
            level: e.level,
            pass: e.pass,
            exceed: e.exceed,
            seen: NOT_SEEN,
            resonance: e.resonance,
        });
    }
    let best = answers.shortlist.first().copied();
    let mut shortlist = answers.shortlist.clone();
    shortlist.truncate(keep.top);
    // The answers' verdicts move into this sink's store.
    let receivers = model.limits.len();
    for r in &mut shortlist {
        if r.seen != NOT_SEEN {
            sink.cur = answers.seen[r.seen..r.seen + receivers].to_vec();
            r.seen = NOT_SEEN;
            sink.stash(r);
        }
    }
    sink.shortlist = shortlist;
    sink.compliant = compliant;
    let answer = best.map(|r| {
        let s = states
            .iter()
            .find(|s| {
                s.best
                    .as_ref()
                    .is_some_and(|b| index_of(&s.idx, &b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()) == r.index)
            })
            .expect("the answer is a design's best");
        let b = s.best.as_ref().expect("checked");
        Answer {
            values: b.iter().zip(&c.ranges).map(|(&x, rg)| rg.text(x)).collect(),
            total_dba: r.level,
            cost_per_m: r.cost,
            brackets: s
                .brackets
                .iter()
                .zip(&c.ranges)
                .zip(b)
                .map(|((br, rg), &x)| br.filter(|br| br[1] == x).map(|[f, p]| [rg.text(f), rg.text(p)]))
                .collect(),
        }
    });
    let warning = if n > 1 {
        Some(format!(
            "{n} continuous choices: the answer is the best of a grid of {k} values per range refined along each \
             range in turn, a local optimum, not guaranteed the cheapest"
        ))
    } else if not_monotone > 0 {
        Some(format!(
            "the level or the cost of {not_monotone} of {designs} designs is not monotone in `{}` over the \
             {SAMPLES} sampled values: their answers are the best sample refined by bisection, not guaranteed \
             the cheapest (choose discrete values there, or a narrower range)",
            model.choices[c.choices[c.conts[0]]].parameter
        ))
    } else {
        None
    };
    let report = Continuous {
        track: model.tracks[ti].name.clone(),
        choices: c.conts.iter().map(|&j| model.choices[c.choices[j]].parameter.clone()).collect(),
        ranges: c.ranges.iter().map(|r| format!("{}..{}", r.text(r.lo), r.text(r.hi))).collect(),
        tolerances: c.ranges.iter().map(|r| r.tol_text.clone()).collect(),
        method: if n == 1 { "bisection" } else { "grid-and-bisection" },
        designs,
        evaluations,
        not_monotone,
        none_compliant,
        answer,
        warning,
    };
    let texts = c
        .choices
        .iter()
        .enumerate()
        .map(|(j, _)| {
            c.conts.iter().position(|&p| p == j).map(|q| c.values[q].iter().map(|&x| c.ranges[q].text(x)).collect())
        })
        .collect();
    let prepared = Prepared {
        ti,
        choices: c.choices.clone(),
        counts,
        strides,
        designs: total,
        mode: Mode::Texts,
        texts: Some(texts),
        cont: Some(Box::new(c)),
        excitations: model.excitations.iter().filter(|e| e.track == ti).map(|e| e.name.clone()).collect(),
    };
    Ok((prepared, sink, report))
}

/// The trials of moving each design's best point to its grid neighbours along range `q`.
fn neighbour_asks(states: &[State], grid: &[f64], q: usize) -> Vec<(Vec<usize>, Vec<f64>)> {
    let mut asks = Vec::new();
    for s in states {
        if let Some(b) = &s.best {
            for x in neighbours(grid, b[q]) {
                let mut t = b.clone();
                t[q] = x;
                asks.push((s.idx.clone(), t));
            }
        }
    }
    asks
}

/// The grid values next to `x` (below and above; `x` itself excluded).
fn neighbours(grid: &[f64], x: f64) -> Vec<f64> {
    let mut v = Vec::new();
    if let Some(&b) = grid.iter().rev().find(|&&g| g < x) {
        v.push(b);
    }
    if let Some(&a) = grid.iter().find(|&&g| g > x) {
        v.push(a);
    }
    v
}

fn cartesian(axes: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for a in axes {
        out = out.into_iter().flat_map(|p| a.iter().map(move |&x| [p.clone(), vec![x]].concat())).collect();
    }
    out
}

/// The upper bound of the trials of a track's continuous search: per
/// discrete design, the grid and, per range and sweep, the moves (at most
/// the grid's values) and the bisection (the steps from a grid interval
/// down to the tolerance) — as a count of values of one range, for the work
/// estimate.
pub fn trials_per_design(model: &Model, ti: usize) -> usize {
    let c = Cont::new(model, ti);
    let n = c.conts.len();
    let k = grid_points(n);
    let sweeps = if n == 1 { 1 } else { SWEEPS };
    let mut total = k.pow(n as u32);
    for r in &c.ranges {
        let interval = (r.hi - r.lo) / (k - 1) as f64;
        let steps = (interval / r.tol).log2().ceil().max(0.0) as usize + 1;
        total += sweeps * (steps + 2 + if n > 1 { 2 * k } else { 0 });
    }
    total
}

/// The model to estimate the work of track `ti`'s continuous search on: each
/// range replaced by as many values as the search may try.
pub fn estimate_model(model: &Model, ti: usize) -> Model {
    let c = Cont::new(model, ti);
    let per = trials_per_design(model, ti);
    let keep: Vec<Vec<usize>> = c.counts.iter().map(|&m| (0..m).collect()).collect();
    let xs: Vec<Vec<f64>> =
        c.ranges
            .iter()
            .enumerate()
            .map(|(q, r)| {
                if q == 0 {
                    (0..per).map(|i| r.lo + (r.hi - r.lo) * i as f64 / per as f64).collect()
                } else {
                    vec![r.lo]
                }
            })
            .collect();
    c.derive(model, &keep, &xs)
}

/// The sensitivity of the optimum `at` (its value indices in `p`, whose
/// continuous values are `cont.values`): each discrete choice over its
/// values and each range over [`SENSITIVITY_POINTS`] values across it (and
/// the optimum's), the others at the optimum.
pub(super) fn sensitivity(
    src: &Source,
    model: &Model,
    p: &Prepared,
    at: &[usize],
) -> Result<Vec<Sensitivity>, Failure> {
    let c = p.cont.as_ref().expect("a continuous track");
    let xs: Vec<f64> = c.conts.iter().enumerate().map(|(q, &j)| c.values[q][at[j]]).collect();
    let idx: Vec<usize> = (0..c.choices.len()).map(|j| if c.conts.contains(&j) { 0 } else { at[j] }).collect();
    let mut trials = Trials { src, model, ti: p.ti, c, done: HashMap::new(), tick: &|_| {} };
    let mut out = Vec::new();
    for (j, &ci) in c.choices.iter().enumerate() {
        let ch = &model.choices[ci];
        let rows: Vec<(String, Vec<usize>, Vec<f64>, bool)> = match c.conts.iter().position(|&x| x == j) {
            Some(q) => {
                let mut vals = c.grid(q, SENSITIVITY_POINTS);
                if !vals.contains(&xs[q]) {
                    vals.push(xs[q]);
                    vals.sort_by(f64::total_cmp);
                }
                vals.iter()
                    .map(|&x| {
                        let mut t = xs.clone();
                        t[q] = x;
                        (c.ranges[q].text(x), idx.clone(), t, x == xs[q])
                    })
                    .collect()
            }
            None => (0..c.counts[j])
                .map(|v| {
                    let mut d = idx.clone();
                    d[j] = v;
                    (ch.values_text[v].clone(), d, xs.clone(), v == at[j])
                })
                .collect(),
        };
        let asks: Vec<(Vec<usize>, Vec<f64>)> = rows.iter().map(|r| (r.1.clone(), r.2.clone())).collect();
        trials.points(&asks)?;
        let values: Vec<SensitivityValue> = rows
            .iter()
            .map(|(text, d, t, optimum)| {
                let e = trials.get(d, t);
                SensitivityValue {
                    value: text.clone(),
                    cost_per_m: e.cost,
                    total_dba: e.level,
                    pass: e.pass,
                    optimum: *optimum,
                }
            })
            .collect();
        out.push(Sensitivity::of(&model.tracks[p.ti].name, &ch.parameter, values));
    }
    Ok(out)
}

/// Values across a range in the sensitivity table (besides the optimum's).
pub const SENSITIVITY_POINTS: usize = 5;
