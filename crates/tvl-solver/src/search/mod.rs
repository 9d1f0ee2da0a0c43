//! Design search with shared elimination: every combination of alternative
//! components of one track, solved for the floor response at every frequency
//! of a grid, without solving each design from scratch.
//!
//! The chain is split at the chosen components into segments (a segment is a
//! chosen component and the fixed components below it, down to the next
//! chosen one). The designs form a tree, one level per chosen component in
//! chain order, walked depth first: all designs below a tree node share the
//! chain above it, so they share its forward elimination (the pivoted
//! elimination of [`crate::tridiagonal`], carried down the chain per
//! frequency, one state of four complex numbers per frequency and level).
//! A segment's stamped rows depend only on its own alternative and on the
//! depth of its top (the load spreading), so they are computed once per
//! distinct (segment, alternative, depth) and cached. The last segment (the
//! last chosen component and the fixed chain below it down to the floor) is
//! shared from below as well: its rows under its top are condensed onto its
//! top row once per alternative and depth ([`Condensed`]), so a design costs
//! one elimination step per frequency and its scoring. The cost of a search
//! thus grows with the distinct parts, not with designs × elements. Subtrees
//! are searched in parallel on rayon's pool; nothing is allocated per design.
//!
//! [`direct`] solves one design through the ordinary [`Plan`]: the
//! design-by-design path that the shared one is tested against.
//!
//! The engine knows nothing of text or of prices: it gives each design's
//! floor spectra to a visitor ([`Scorer`] turns them into room levels).

mod score;

use std::collections::HashMap;
use std::f64::consts::TAU;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use num_complex::Complex64;
use rayon::prelude::*;
use tvl_ir::{Component, Track};

use crate::cone::ConeFloor;
use crate::element::recip;
use crate::error::SolveError;
use crate::kinds::{self, KindExt};
use crate::plan::{Coupling, Floor, Plan, Stamps};
use crate::spreading::Geometry;
use crate::tridiagonal;

pub use score::{Criterion, Scorer, ScorerError, Verdict};

const ZERO: Complex64 = Complex64 { re: 0.0, im: 0.0 };
const I: Complex64 = Complex64 { re: 0.0, im: 1.0 };

/// One chosen component: its index in the track and its alternatives (the
/// first is usually the component as written). Each alternative is a checked
/// component; it may add a different number of nodes than the others.
#[derive(Debug, Clone)]
pub struct Slot {
    pub component: usize,
    pub alternatives: Vec<Component>,
}

/// A design space: a track and its chosen components. A design is one pick
/// (an index into [`Slot::alternatives`]) per slot, in the order the slots
/// were given.
#[derive(Debug, Clone)]
pub struct Space {
    base: Track,
    /// The slots in chain order, with a fixed first slot at component 0 when
    /// no choice is there (the segment above every choice).
    slots: Vec<Slot>,
    /// For each slot in chain order, its index among the given slots (`None`
    /// for the fixed first one).
    given: Vec<Option<usize>>,
    count: u128,
}

/// A design that did not solve: its picks (in the given slot order) and why.
#[derive(Debug, Clone)]
pub struct DesignError {
    pub picks: Vec<usize>,
    pub error: SolveError,
}

impl Space {
    /// The space of `slots` over `base`. Errors: a slot outside the chain,
    /// two slots on one component, a slot without alternatives.
    pub fn new(base: Track, slots: Vec<Slot>) -> Result<Space, String> {
        let n = base.components.len();
        let mut order: Vec<usize> = (0..slots.len()).collect();
        order.sort_by_key(|&i| slots[i].component);
        for w in order.windows(2) {
            if slots[w[0]].component == slots[w[1]].component {
                return Err(format!(
                    "two choices of component {}: give one slot its combinations",
                    slots[w[0]].component
                ));
            }
        }
        for s in &slots {
            if s.component >= n {
                return Err(format!("component {} is not in the chain of {n}", s.component));
            }
            if s.alternatives.is_empty() {
                return Err(format!("component {} has no alternatives", s.component));
            }
        }
        let count = slots.iter().fold(1u128, |a, s| a.saturating_mul(s.alternatives.len() as u128));
        let mut sorted = Vec::with_capacity(slots.len() + 1);
        let mut given = Vec::with_capacity(slots.len() + 1);
        if order.first().is_none_or(|&i| slots[i].component != 0) {
            sorted.push(Slot { component: 0, alternatives: vec![base.components[0].clone()] });
            given.push(None);
        }
        for &i in &order {
            sorted.push(slots[i].clone());
            given.push(Some(i));
        }
        Ok(Space { base, slots: sorted, given, count })
    }

    /// Number of designs (the product of the alternatives' counts).
    pub fn designs(&self) -> u128 {
        self.count
    }

    /// The track as written.
    pub fn base(&self) -> &Track {
        &self.base
    }

    /// The number of slots as given.
    pub fn slots(&self) -> usize {
        self.given.iter().flatten().count()
    }

    /// The same space with, per given slot, only the alternatives `keep[i]`
    /// (indices into its alternatives, in the order listed): its designs'
    /// picks are positions in those lists.
    pub fn restricted(&self, keep: &[Vec<usize>]) -> Result<Space, String> {
        let mut slots = vec![None; keep.len()];
        for (s, g) in self.slots.iter().zip(&self.given) {
            if let Some(i) = *g {
                let alternatives = keep[i].iter().map(|&k| s.alternatives[k].clone()).collect();
                slots[i] = Some(Slot { component: s.component, alternatives });
            }
        }
        Space::new(self.base.clone(), slots.into_iter().map(|s| s.expect("one list per slot")).collect())
    }

    /// The design with `picks` (one per slot, in the given order) as a whole track.
    pub fn track(&self, picks: &[usize]) -> Track {
        let mut sorted = vec![0; self.slots.len()];
        for (k, g) in self.given.iter().enumerate() {
            if let Some(i) = g {
                sorted[k] = picks[*i];
            }
        }
        self.track_sorted(&sorted, self.slots.len())
    }

    /// The track with the first `upto` sorted slots at `picks` and the others
    /// at their first alternative; nodes renumbered.
    fn track_sorted(&self, picks: &[usize], upto: usize) -> Track {
        let mut t = self.base.clone();
        for (k, s) in self.slots.iter().enumerate() {
            let p = if k < upto { picks[k] } else { 0 };
            t.components[s.component] = s.alternatives[p].clone();
        }
        renumber(&mut t, &self.base);
        t
    }

    /// How much work a search is, in element-frequencies (each a stamped row
    /// and an elimination step at one frequency): the rows of each level's
    /// segment times the tree nodes at that level, times `frequencies`. The
    /// stamps shared by the cache are counted as if recomputed (an upper bound).
    pub fn work(&self, frequencies: usize) -> f64 {
        let mut nodes = 1.0;
        let mut total = 0.0;
        for (j, s) in self.slots.iter().enumerate() {
            nodes *= s.alternatives.len() as f64;
            let end = self.slots.get(j + 1).map_or(self.base.components.len(), |n| n.component);
            let rows: usize = if j + 1 == self.slots.len() {
                // The last segment is condensed once per alternative (and
                // depth): per design, one row (an upper bound: a segment whose
                // rows below its top are singular alone is eliminated row by row).
                1
            } else {
                (s.component..end)
                    .map(|c| {
                        if c == s.component {
                            s.alternatives.iter().map(|a| a.kind.added_nodes()).max().unwrap_or(0)
                        } else {
                            self.base.components[c].kind.added_nodes()
                        }
                    })
                    .sum::<usize>()
                    .max(1)
            };
            total += nodes * rows as f64;
        }
        // Scoring a design reads every frequency once more.
        total += nodes;
        total * frequencies as f64
    }
}

/// Node numbers after components changed their node counts.
fn renumber(t: &mut Track, base: &Track) {
    let mut node = 0;
    let mut first = Vec::with_capacity(t.components.len());
    for c in t.components.iter_mut() {
        c.node = node;
        first.push(node);
        node += c.kind.added_nodes();
    }
    let n = node + 1;
    if n != base.nodes.len() || t.components.iter().zip(&base.components).any(|(a, b)| a.node != b.node) {
        let mut names = Vec::with_capacity(n);
        for (ci, c) in t.components.iter().enumerate() {
            let added = c.kind.added_nodes();
            if names.len() <= c.node {
                names.push(c.name.clone());
            }
            for k in 1..added {
                names.push(format!("{}_{k}", c.name));
            }
            if added > 0 && ci + 1 == t.components.len() {
                names.push(format!("{}_bottom", c.name));
            }
        }
        names.resize_with(n, || "bottom".into());
        t.nodes = names;
    }
    for l in t.loads.iter_mut() {
        l.node = first[l.component];
    }
}

/// One segment's stamped rows at every frequency: rows `s … s + rows − 1` of
/// the design and the part of row `s + rows` that the segment's components give.
#[derive(Debug)]
struct SegValues {
    rows: usize,
    /// Per frequency, `rows + 1` partial diagonal entries.
    diag: Vec<Complex64>,
    /// Per frequency, `rows` off-diagonal entries (off[r] joins r and r + 1).
    off: Vec<Complex64>,
    /// The loads on the segment's rows.
    loads: Vec<Complex64>,
    /// The floor, for the last segment.
    floor: Option<FloorData>,
    /// For the last segment, the chain below its top row condensed onto it,
    /// per frequency: what every design ending in this segment shares.
    condensed: Option<Vec<Condensed>>,
    bytes: usize,
}

/// The last segment below its top row, condensed onto that row at one
/// frequency. With the rows below the top as `B` (the floor term included;
/// without the rock row on a rigid floor), the coupling `o` between the top
/// row and the next, the loads `f` below the top and `e` the first unit
/// vector: the top row's equation becomes `(carry + z) u₀ = g` (plus the
/// coupling above), where `z = d₀ − o² (B⁻¹e)₀` and `g = load₀ − o (B⁻¹f)₀`,
/// and the floor's unknown (the rock row's displacement, or on a rigid floor
/// the row above the rock) is `a + b u₀`, with `a = (B⁻¹f)_last` and
/// `b = −o (B⁻¹e)_last`.
#[derive(Debug, Clone, Copy)]
struct Condensed {
    z: Complex64,
    g: Complex64,
    a: Complex64,
    b: Complex64,
}

#[derive(Debug, Clone, Copy)]
struct FloorData {
    coupling: Coupling,
    rock_impedance: f64,
    cone: Option<ConeFloor>,
    /// The load on the rock node (a rigid floor's force adds it).
    rock_load: Complex64,
}

impl FloorData {
    /// The floor quantities at `w` from the floor's unknown `u` (the rock
    /// row's displacement; on a rigid floor the row above the rock, joined
    /// to it by `rock_off`). `None` where they are not finite.
    fn at(&self, u: Complex64, rock_off: Complex64, w: f64) -> Option<Floor> {
        let f = match self.coupling {
            Coupling::Rigid => {
                let force = self.rock_load - rock_off * u;
                let velocity = force / self.rock_impedance;
                Floor { force, velocity, acceleration: I * w * velocity }
            }
            Coupling::Dashpot => {
                let velocity = I * w * u;
                Floor { force: self.rock_impedance * velocity, velocity, acceleration: I * w * velocity }
            }
            Coupling::Cone { .. } => {
                let s = self.cone.map_or(ZERO, |c| c.at(w));
                let velocity = I * w * u;
                Floor { force: s * u, velocity, acceleration: I * w * velocity }
            }
        };
        (f.force.re + f.force.im + f.velocity.re + f.velocity.im).is_finite().then_some(f)
    }
}

/// The elimination state at one frequency after the rows above a segment.
#[derive(Debug, Clone, Copy)]
struct State {
    /// The current (not yet eliminated) row: diagonal, superdiagonal, right side.
    cur: (Complex64, Complex64, Complex64),
    /// The original off-diagonal below the current row.
    off: Complex64,
    /// What the segments above put on the next row's diagonal.
    carry: Complex64,
    started: bool,
}

const EMPTY: State = State { cur: (ZERO, ZERO, ZERO), off: ZERO, carry: ZERO, started: false };

/// The segment cache of one worker stops growing at this many bytes (it is
/// emptied and refilled).
const CACHE_BYTES: usize = 192 * 1024 * 1024;

struct Worker<'a> {
    space: &'a Space,
    omega: &'a [f64],
    hz: &'a [f64],
    cache: HashMap<(usize, usize, u64), Arc<SegValues>>,
    cache_bytes: usize,
    /// Per level, the state per frequency before that level's segment.
    states: Vec<Vec<State>>,
    floor: Vec<Floor>,
    picks: Vec<usize>,
    given: Vec<usize>,
}

impl<'a> Worker<'a> {
    fn new(space: &'a Space, omega: &'a [f64], hz: &'a [f64]) -> Worker<'a> {
        let levels = space.slots.len();
        let f = omega.len();
        Worker {
            space,
            omega,
            hz,
            cache: HashMap::new(),
            cache_bytes: 0,
            states: vec![vec![EMPTY; f]; levels + 1],
            floor: vec![Floor { force: ZERO, velocity: ZERO, acceleration: ZERO }; f],
            picks: vec![0; levels],
            given: vec![0; space.slots()],
        }
    }

    /// The stamped segment `j` with pick `p` whose top is at `depth`.
    fn segment(&mut self, j: usize, p: usize, depth: Option<f64>) -> Result<Arc<SegValues>, SolveError> {
        let key = (j, p, depth.map_or(u64::MAX, f64::to_bits));
        if let Some(v) = self.cache.get(&key) {
            return Ok(v.clone());
        }
        self.picks[j] = p;
        let track = self.space.track_sorted(&self.picks, j + 1);
        let v = Arc::new(stamp_segment(&track, self.space, j, self.omega, self.hz)?);
        if self.cache_bytes + v.bytes > CACHE_BYTES {
            self.cache.clear();
            self.cache_bytes = 0;
        }
        self.cache_bytes += v.bytes;
        self.cache.insert(key, v.clone());
        Ok(v)
    }

    /// Every design below level `j` whose segment tops at `depth`; the picks of
    /// the levels in `fixed` (a prefix) are given.
    fn walk<F: FnMut(&[usize], &[Floor])>(
        &mut self,
        j: usize,
        depth: Option<f64>,
        fixed: &[usize],
        visit: &mut F,
    ) -> Result<(), (Vec<usize>, Option<Box<SolveError>>)> {
        let levels = self.space.slots.len();
        let range = match fixed.get(j) {
            Some(&p) => p..p + 1,
            None => 0..self.space.slots[j].alternatives.len(),
        };
        for p in range {
            self.picks[j] = p;
            let seg = self.segment(j, p, depth).map_err(|e| (self.picks.clone(), Some(Box::new(e))))?;
            let (before, after) = self.states.split_at_mut(j + 1);
            let last = j + 1 == levels;
            let rigid = seg.floor.is_some_and(|f| f.coupling == Coupling::Rigid);
            let ok = match (&seg.condensed, last) {
                (Some(c), true) => finish_condensed(&before[j], &seg, c, self.omega, &mut self.floor),
                _ => {
                    advance(&before[j], &mut after[0], &seg, rigid)
                        && (!last || finish(&after[0], &seg, self.omega, &mut self.floor))
                }
            };
            if !ok {
                return Err((self.picks.clone(), None));
            }
            if last {
                for (k, g) in self.space.given.iter().enumerate() {
                    if let Some(i) = g {
                        self.given[*i] = self.picks[k];
                    }
                }
                visit(&self.given, &self.floor);
            } else {
                let next = depth_below(self.space, j, p, depth);
                self.walk(j + 1, next, fixed, visit)?;
            }
        }
        Ok(())
    }
}

/// The depth at the top of segment `j + 1`, given segment `j` (pick `p`) tops at `depth`.
fn depth_below(space: &Space, j: usize, p: usize, depth: Option<f64>) -> Option<f64> {
    let s = &space.slots[j];
    let end = space.slots[j + 1].component;
    let spread = space.base.spread.map(|s| s.before_component);
    let mut d = depth;
    for c in s.component..end {
        if spread == Some(c) {
            d = Some(0.0);
        }
        let kind = if c == s.component { &s.alternatives[p].kind } else { &space.base.components[c].kind };
        d = d.map(|z| z + kind.thickness());
    }
    d
}

/// Stamps segment `j` of design track `track` (whose components above and in
/// the segment are final) at every frequency.
fn stamp_segment(track: &Track, space: &Space, j: usize, omega: &[f64], hz: &[f64]) -> Result<SegValues, SolveError> {
    let geometry = Geometry::of(track)?;
    let n = track.nodes.len();
    let c0 = space.slots[j].component;
    let c1 = space.slots.get(j + 1).map_or(track.components.len(), |s| s.component);
    let last = c1 == track.components.len();
    let s = track.components[c0].node;
    let e = if last { n } else { track.components[c1].node };
    let rows = e - s;
    let mut st = Stamps::new(n);
    for ci in c0..c1 {
        st.component = ci;
        st.source = track.components[ci].source;
        kinds::stamp(track, ci, &geometry, &mut st)?;
    }
    let f = omega.len();
    let width = rows + 1;
    let mut diag = vec![ZERO; width * f];
    let mut off = vec![ZERO; rows * f];
    let name = || track.name.clone();
    for (k, &w) in omega.iter().enumerate() {
        let d = &mut diag[k * width..(k + 1) * width];
        let o = &mut off[k * rows..(k + 1) * rows];
        for (r, m) in st.node_mass.iter().enumerate() {
            if *m != 0.0 {
                d[r - s] += Complex64::new(-m * w * w, 0.0);
            }
        }
        for el in &st.elements {
            let kmat = el.element.stiffness(w).map_err(|err| match &el.element {
                crate::element::Element::Function(func) => {
                    let (plugin, kind) = func.origin();
                    SolveError::Plugin {
                        track: name(),
                        plugin,
                        kind,
                        component: el.source,
                        frequency_hz: hz[k],
                        message: err.to_string(),
                    }
                }
                _ => SolveError::Singular { track: name(), frequency_hz: hz[k], source: el.source },
            })?;
            let t = el.top - s;
            d[t] += kmat[0][0];
            d[t + 1] += kmat[1][1];
            o[t] += kmat[0][1];
        }
    }
    let mut loads = vec![ZERO; rows];
    for l in &track.loads {
        if (s..e).contains(&l.node) {
            let (re, im) = l.complex();
            loads[l.node - s] += Complex64::new(re, im);
        }
    }
    let floor = if last {
        let Some(fs) = st.floor else {
            return Err(SolveError::InvalidModel {
                track: name(),
                message: "the chain does not end with a rock".into(),
            });
        };
        let footprint = geometry.footprint.ok_or(SolveError::NoFootprint { track: name(), source: track.source })?;
        let cone = match fs.coupling {
            Coupling::Cone { nu } => Some(ConeFloor::new(fs.rho, fs.cp, nu, footprint)),
            _ => None,
        };
        let rock_impedance = fs.rho * fs.cp * footprint;
        // The floor term on the rock row (a dashpot or a cone).
        for (k, &w) in omega.iter().enumerate() {
            let last_row = &mut diag[k * width + rows - 1];
            match fs.coupling {
                Coupling::Dashpot => *last_row += I * (w * rock_impedance),
                Coupling::Cone { .. } => *last_row += cone.map_or(ZERO, |c| c.at(w)),
                Coupling::Rigid => {}
            }
        }
        Some(FloorData { coupling: fs.coupling, rock_impedance, cone, rock_load: loads[rows - 1] })
    } else {
        None
    };
    let condensed = match floor {
        Some(fl) => condense(&diag, &off, &loads, rows, f, fl.coupling == Coupling::Rigid),
        None => None,
    };
    let check: f64 = diag.iter().chain(off.iter()).map(|k| k.re + k.im).sum();
    if !check.is_finite() {
        return Err(SolveError::Overflow { track: name(), frequency_hz: hz[0], source: track.components[c0].source });
    }
    let bytes = (diag.len() + off.len() + loads.len() + condensed.as_ref().map_or(0, |c| 4 * c.len())) * 16 + 128;
    Ok(SegValues { rows, diag, off, loads, floor, condensed, bytes })
}

/// The last segment's rows below its top condensed onto the top row at each
/// of `f` frequencies ([`Condensed`]), by the pivoted elimination of
/// [`tridiagonal::solve`]. `None` where there is nothing to condense the
/// ordinary way does not do as well (a rigid floor directly under the top
/// row's segment of one row), or where the rows below the top are singular on
/// their own (the design's whole matrix may not be): those designs are
/// eliminated row by row.
fn condense(
    diag: &[Complex64],
    off: &[Complex64],
    loads: &[Complex64],
    rows: usize,
    f: usize,
    rigid: bool,
) -> Option<Vec<Condensed>> {
    // The rows solved for: all, or all but the rock row on a rigid floor.
    let end = if rigid { rows.checked_sub(1)? } else { rows };
    if end == 0 {
        return None;
    }
    let width = rows + 1;
    let nb = end - 1;
    let mut lu = tridiagonal::LuWork::new(nb);
    let mut xf = vec![ZERO; nb];
    let mut xe = vec![ZERO; nb];
    let mut out = Vec::with_capacity(f);
    for k in 0..f {
        let d = &diag[k * width..(k + 1) * width];
        let o = &off[k * rows..(k + 1) * rows];
        if nb == 0 {
            out.push(Condensed { z: d[0], g: loads[0], a: ZERO, b: Complex64::new(1.0, 0.0) });
            continue;
        }
        xf.copy_from_slice(&loads[1..end]);
        tridiagonal::solve(&d[1..end], &o[1..end], &mut xf, &mut lu).ok()?;
        xe.fill(ZERO);
        xe[0] = Complex64::new(1.0, 0.0);
        tridiagonal::solve(&d[1..end], &o[1..end], &mut xe, &mut lu).ok()?;
        let c = Condensed {
            z: d[0] - o[0] * o[0] * xe[0],
            g: loads[0] - o[0] * xf[0],
            a: xf[nb - 1],
            b: -(o[0] * xe[nb - 1]),
        };
        if !(c.z.re + c.z.im + c.g.re + c.g.im + c.a.re + c.a.im + c.b.re + c.b.im).is_finite() {
            return None;
        }
        out.push(c);
    }
    Some(out)
}

/// The floor quantities of a design whose last segment is condensed, from the
/// state above that segment, at every frequency. False on a zero pivot or an
/// overflow.
fn finish_condensed(from: &[State], seg: &SegValues, cond: &[Condensed], omega: &[f64], out: &mut [Floor]) -> bool {
    let Some(fl) = seg.floor else { return false };
    let rows = seg.rows;
    for (k, (((st, c), &w), o)) in from.iter().zip(cond).zip(omega).zip(out.iter_mut()).enumerate() {
        // On a rigid floor, the coupling of the floor's unknown to the rock row.
        let rock_off = if fl.coupling == Coupling::Rigid { seg.off[k * rows + rows - 2] } else { ZERO };
        let diag = st.carry + c.z;
        let u0 = if st.started {
            match tridiagonal::step(0, st.cur, (st.off, diag, ZERO, c.g)) {
                Ok((_, next)) if next.0 != ZERO => next.2 * recip(next.0),
                _ => return false,
            }
        } else if diag != ZERO {
            c.g * recip(diag)
        } else {
            return false;
        };
        match fl.at(c.a + c.b * u0, rock_off, w) {
            Some(f) => *o = f,
            None => return false,
        }
    }
    true
}

/// Eliminates a segment's rows at every frequency: `from` → `to`. On a rigid
/// floor the last segment stops before the rock row. False on a zero pivot.
fn advance(from: &[State], to: &mut [State], seg: &SegValues, stop_before_rock: bool) -> bool {
    let rows = seg.rows;
    let width = rows + 1;
    let solve_rows = if stop_before_rock { rows.saturating_sub(1) } else { rows };
    for (k, (a, b)) in from.iter().zip(to.iter_mut()).enumerate() {
        let mut st = *a;
        let d = &seg.diag[k * width..(k + 1) * width];
        let o = &seg.off[k * rows..(k + 1) * rows];
        for r in 0..solve_rows {
            let diag = if r == 0 { st.carry + d[0] } else { d[r] };
            if !st.started {
                st.cur = (diag, o[r], seg.loads[r]);
                st.started = true;
            } else {
                match tridiagonal::step(0, st.cur, (st.off, diag, o[r], seg.loads[r])) {
                    Ok((_, next)) => st.cur = next,
                    Err(_) => return false,
                }
            }
            st.off = o[r];
        }
        if rows == 0 {
            st.carry += d[0];
        } else if solve_rows == rows {
            st.carry = d[rows];
        } else {
            // The rock row of a rigid floor: its off-diagonal is `st.off`.
            st.carry = ZERO;
        }
        *b = st;
    }
    true
}

/// The floor quantities from the last state at every frequency.
fn finish(states: &[State], seg: &SegValues, omega: &[f64], out: &mut [Floor]) -> bool {
    let Some(fl) = seg.floor else { return false };
    for ((st, &w), o) in states.iter().zip(omega).zip(out.iter_mut()) {
        if !st.started {
            // A rigid floor under nothing: the load goes straight in.
            let velocity = fl.rock_load / fl.rock_impedance;
            *o = Floor { force: fl.rock_load, velocity, acceleration: I * w * velocity };
            continue;
        }
        if st.cur.0 == ZERO {
            return false;
        }
        match fl.at(st.cur.2 * recip(st.cur.0), st.off, w) {
            Some(f) => *o = f,
            None => return false,
        }
    }
    true
}

/// Evaluates every design of `space` on the frequencies `hz` (Hz), giving each
/// design's picks (in the given slot order) and floor spectra to `visit` on a
/// sink made by `init`, one sink per parallel part: the sinks are returned for
/// the caller to merge. `progress` is called with the designs done so far,
/// now and then. A design that does not solve ends the search with its
/// error (the ordinary solver's, from [`direct`]).
pub fn search<S, I, V>(
    space: &Space,
    hz: &[f64],
    init: I,
    visit: V,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<S>, Box<DesignError>>
where
    S: Send,
    I: Fn() -> S + Sync,
    V: Fn(&mut S, &[usize], &[Floor]) + Sync,
{
    let omega: Vec<f64> = hz.iter().map(|f| TAU * f).collect();
    // Parallel parts: the picks of the first levels, enough for the pool.
    let want = 16 * rayon::current_num_threads().max(1);
    let mut depth = 0;
    let mut parts: u128 = 1;
    while depth < space.slots.len() && parts < want as u128 {
        parts *= space.slots[depth].alternatives.len() as u128;
        depth += 1;
    }
    let counts: Vec<usize> = space.slots[..depth].iter().map(|s| s.alternatives.len()).collect();
    let roots: Vec<Vec<usize>> = (0..parts as usize)
        .map(|mut i| {
            let mut pick = vec![0; depth];
            for k in (0..depth).rev() {
                pick[k] = i % counts[k];
                i /= counts[k];
            }
            pick
        })
        .collect();
    let done = AtomicU64::new(0);
    let results: Vec<Result<S, Box<DesignError>>> = roots
        .par_iter()
        .map_init(
            || Worker::new(space, &omega, hz),
            |w, root| {
                let mut sink = init();
                let mut since = 0u64;
                let r = w.walk(0, None, root, &mut |picks, floor| {
                    visit(&mut sink, picks, floor);
                    since += 1;
                    if since == 4096 {
                        progress(done.fetch_add(since, Ordering::Relaxed) + since);
                        since = 0;
                    }
                });
                progress(done.fetch_add(since, Ordering::Relaxed) + since);
                match r {
                    Ok(()) => Ok(sink),
                    Err((sorted, error)) => {
                        let mut picks = vec![0; space.slots()];
                        for (k, g) in space.given.iter().enumerate() {
                            if let Some(i) = g {
                                picks[*i] = sorted.get(k).copied().unwrap_or(0);
                            }
                        }
                        let error = match error {
                            Some(e) => *e,
                            None => match direct(space, &picks, hz) {
                                Err(e) => e,
                                Ok(_) => SolveError::Singular {
                                    track: space.base.name.clone(),
                                    frequency_hz: hz.first().copied().unwrap_or(0.0),
                                    source: space.base.source,
                                },
                            },
                        };
                        Err(Box::new(DesignError { picks, error }))
                    }
                }
            },
        )
        .collect();
    results.into_iter().collect()
}

/// One design solved on its own through the ordinary [`Plan`]
/// ([`Plan::floor_at`] at every frequency): the design-by-design path.
pub fn direct(space: &Space, picks: &[usize], hz: &[f64]) -> Result<Vec<Floor>, SolveError> {
    let track = space.track(picks);
    let plan = Plan::new(&track)?;
    let mut work = plan.work();
    hz.iter().map(|&f| plan.floor_at(TAU * f, &mut work)).collect()
}
