//! The layer stiffnesses of a family of models, kept between solves.
//!
//! Models that differ in a few parameters (the variants a user's own sweep
//! or optimiser makes from one file) share most of their layers. A layer's
//! per-area stiffnesses p = E*/h·x cot x and q = −E*/h·x csc x at every
//! frequency of a grid — a complex phasor and a division per frequency, the
//! most expensive part of assembling a block — depend only on its rod (E*/h
//! and h/C*), the grid and the instruction set of the block, not on its area
//! or on the rest of the chain. A [`StampCache`] keeps them per rod and grid
//! as a sweep computed them, so that a variant's solve recomputes only the
//! layers whose values changed and reads the others.
//!
//! It also keeps, for floor-only sweeps (the band values), the forward
//! elimination's state entering each row of every block: the state entering
//! row k depends only on rows 0 … k of the system, so a variant that changed
//! a component low in the chain starts its elimination at the first row it
//! changed (row definitions — every term the block adds into a row, in its
//! order — are compared exactly; a chain with plugin elements is not
//! matched). The state is kept at one row: a family's chain is noted, and
//! the next chain that shares its first rows records the state entering the
//! last row they share (where the family's variants start to differ); at
//! most eight chains are noted or recorded per grid.
//!
//! A family's first solve of a grid only notes it (and is solved as without
//! a cache); the second records, the later ones read. A model solved once
//! therefore costs what it costs without a cache and leaves nothing behind.
//!
//! The values read are the ones the block would compute, bit for bit: they
//! were recorded by a sweep of the same frequencies with the same step and
//! instruction set, and they are read only while the sweep has the phasor
//! chain of a clean sweep (no block fallen back to the scalar path so far;
//! after a fallback the chain is reseeded, so the rest of that sweep
//! computes its own). A sweep that fell back records nothing. The results of
//! a solve are therefore the same with and without a cache, whatever was
//! solved before; only the time differs.
//!
//! Memory is bounded: slices of more than [`StampCache::MAX_POINTS`]
//! frequencies are not kept, and the cache is emptied when what it holds
//! would pass [`StampCache::MAX_BYTES`].

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use tvl_ir::{Bands, Grid};

use crate::bands::BandLayout;
use crate::plan::{Coupling, Plan};

/// The most band layouts held (each is looked up by a scan).
const MAX_LAYOUTS: usize = 64;
use crate::sweep::{LayerSlot, LayerValues, Prefix, PrefixStates, SweepWork};

/// Per-frequency layer stiffnesses shared by the solves of a family of
/// models (see the module's documentation). Cheap to create; share one
/// behind an `Arc` among the models derived from one file. Thread safe.
#[derive(Debug, Default)]
pub struct StampCache {
    inner: Mutex<Inner>,
    /// Layer groups handed to sweeps to read.
    reads: AtomicUsize,
}

#[derive(Debug, Default)]
struct Inner {
    /// The swept slices seen, as the bits of their frequencies.
    grids: Vec<Vec<u64>>,
    values: HashMap<Key, Arc<LayerValues>>,
    /// Band layouts and weights by grid and bands.
    bands: Vec<(BandKey, Option<Arc<BandWeights>>)>,
    /// Recorded elimination states.
    prefixes: Vec<PrefixEntry>,
    bytes: usize,
}

/// What a track's band weights depend on: its grid (the bits of its
/// numbers), the bands summed and the track's own bands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct BandKey {
    grid: [u64; 5],
    numbers: Vec<i32>,
    own: (i32, i32),
}

impl BandKey {
    pub(crate) fn new(grid: &Grid, numbers: &[i32], own: Bands) -> BandKey {
        let grid = match *grid {
            Grid::Step { start, stop, step } => [0, start.to_bits(), stop.to_bits(), step.to_bits(), 0],
            Grid::Points { start, stop, n, log } => [1, start.to_bits(), stop.to_bits(), n as u64, log as u64],
        };
        BandKey { grid, numbers: numbers.to_vec(), own: (own.first, own.last) }
    }
}

/// A track's grid and bands laid out once for a family's solves: the
/// frequencies, the cells of every band summed, and per grid point the
/// bands its cell reaches into with its weight in each, in band order (the
/// weights and the order of the streaming path's cursor, so its sums are
/// the same to the bit); and the layout of the track's own bands.
#[derive(Debug)]
pub(crate) struct BandWeights {
    pub(crate) hz: Vec<f64>,
    /// Point i's entries are `entries[offsets[i]..offsets[i + 1]]`.
    pub(crate) offsets: Vec<u32>,
    /// (band index in the summed numbers, weight).
    pub(crate) entries: Vec<(u32, f64)>,
    pub(crate) layout: BandLayout,
}

impl BandWeights {
    fn bytes(&self) -> usize {
        self.hz.len() * 8 + self.offsets.len() * 4 + self.entries.len() * 16 + self.layout.cells.len() * 64
    }
}

/// What a layer group's values depend on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Key {
    /// Index into `Inner::grids`.
    grid: usize,
    /// The bits of the grid's angular step (the phasor tables).
    d_omega: u64,
    /// The block's instruction set (`SweepWork::isa_code`).
    isa: u8,
    /// The bits of the rod's E*/h and h/C*.
    rod: [u64; 4],
}

/// Where a sweep's values go once it has run: the grid and step they were
/// looked up for.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lookup {
    grid: usize,
    d_omega: u64,
    isa: u8,
}

/// The elimination states of one floor-only sweep ([`PrefixStates`]) and what
/// they depend on: the slice, step and instruction set, the chain's
/// negligible load, its number of unknowns m and every row's definition.
/// A chain's row definitions noted (`states: None`) or recorded with its
/// states at one row.
#[derive(Debug)]
struct PrefixEntry {
    key: (usize, u64, u8, u64),
    m: usize,
    rows: Vec<Vec<u64>>,
    states: Option<Arc<PrefixStates>>,
}

/// Noted and recorded chains held per slice at most.
const MAX_PREFIXES: usize = 8;

/// The unknowns of the plan's elimination (the rigid floor's node is not one).
fn unknowns(plan: &Plan) -> usize {
    match plan.coupling {
        Coupling::Rigid => plan.len() - 1,
        Coupling::Dashpot | Coupling::Cone { .. } => plan.len(),
    }
}

/// Everything that goes into row j of the assembled system — the diagonal
/// entry j, the off-diagonal entry j (rows j and j + 1) and the load j — in
/// the order the block applies it: the frequency-independent and mass
/// terms, each layer group's slices (rod, areas), each mat (kᵢ, mass), and
/// the floor's terms. Two chains whose rows 0 … k have equal definitions
/// assemble those rows to the same numbers at every frequency, and so carry
/// the same state into row k. `None` for a chain with function elements
/// (plugins): their values are not known here.
fn row_definitions(plan: &Plan) -> Option<Vec<Vec<u64>>> {
    if !plan.functions.is_empty() {
        return None;
    }
    let n = plan.len();
    let c = |z: num_complex::Complex64| [z.re.to_bits(), z.im.to_bits()];
    let mut rows: Vec<Vec<u64>> = (0..n)
        .map(|j| {
            let mut r = Vec::with_capacity(16);
            r.extend(c(plan.diag0[j]));
            r.push(plan.diag2[j].to_bits());
            r.extend(c(plan.loads[j]));
            r.extend(plan.off0.get(j).map_or([u64::MAX; 2], |&o| c(o)));
            r
        })
        .collect();
    for g in &plan.layers {
        let rod = [g.rod.e_over_h.re, g.rod.e_over_h.im, g.rod.slowness.re, g.rod.slowness.im].map(f64::to_bits);
        for (i, a) in g.node_area.iter().enumerate() {
            let r = &mut rows[g.top + i];
            r.push(1);
            r.extend(rod);
            r.push(a.to_bits());
            r.push(g.slice_area.get(i).map_or(u64::MAX, |s| s.to_bits()));
        }
    }
    for m in &plan.mats {
        for (j, tag) in [(m.top, 2), (m.top + 1, 3)] {
            let r = &mut rows[j];
            r.push(tag);
            r.extend(c(m.ki));
            r.push(m.mass.to_bits());
        }
    }
    let last = &mut rows[n - 1];
    match plan.coupling {
        Coupling::Rigid => last.push(10),
        Coupling::Dashpot => last.extend([11, plan.rock_impedance.to_bits()]),
        Coupling::Cone { nu } => last.extend([12, nu.to_bits(), plan.rock_impedance.to_bits()]),
    }
    if let Some(cone) = plan.cone {
        last.extend([cone.stiffness.to_bits(), cone.added_mass.to_bits(), cone.damping.to_bits()]);
    }
    Some(rows)
}

impl StampCache {
    /// Slices of more frequencies than this are solved without the cache
    /// (a 10^6-point grid would hold megabytes per layer for one solve).
    pub const MAX_POINTS: usize = 16_384;
    /// The most the cache holds; it is emptied when a recording would pass it.
    pub const MAX_BYTES: usize = 32 << 20;

    pub fn new() -> StampCache {
        StampCache::default()
    }

    /// Bytes of stiffness values held.
    pub fn bytes(&self) -> usize {
        self.lock().bytes
    }

    /// How many times a sweep was handed a layer group's values to read.
    pub fn reads(&self) -> usize {
        self.reads.load(Ordering::Relaxed)
    }

    /// Layer groups whose values are held.
    pub fn len(&self) -> usize {
        self.lock().values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Empties the cache.
    pub fn clear(&self) {
        *self.lock() = Inner::default();
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        // A panic while holding the lock leaves whole entries only (each is
        // inserted complete): the data stays usable.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The band weights of `key`, made by `make` when not held — from the
    /// second solve of a grid on: the first only notes the grid and gets
    /// `None` (solve without the cache), so that a model solved once (a
    /// family of one) costs no more than without a cache and holds nothing.
    pub(crate) fn band_weights<E>(
        &self,
        key: BandKey,
        make: impl FnOnce() -> Result<BandWeights, E>,
    ) -> Result<Option<Arc<BandWeights>>, E> {
        {
            let mut inner = self.lock();
            match inner.bands.iter().find(|(k, _)| *k == key) {
                Some((_, Some(w))) => return Ok(Some(w.clone())),
                Some((_, None)) => {}
                None => {
                    if inner.bands.len() >= MAX_LAYOUTS {
                        *inner = Inner::default();
                    }
                    inner.bands.push((key, None));
                    return Ok(None);
                }
            }
        }
        let w = Arc::new(make()?);
        let mut inner = self.lock();
        let bytes = w.bytes();
        if inner.bytes + bytes > Self::MAX_BYTES {
            *inner = Inner::default();
        }
        let Inner { bands, bytes: held, .. } = &mut *inner;
        match bands.iter_mut().find(|(k, _)| *k == key) {
            Some((_, slot @ None)) => {
                *held += bytes;
                *slot = Some(w.clone());
            }
            Some((_, Some(_))) => {}
            None => {
                *held += bytes;
                bands.push((key, Some(w.clone())));
            }
        }
        Ok(Some(w))
    }

    fn rod_key(plan: &Plan, group: usize) -> [u64; 4] {
        let r = &plan.layers[group].rod;
        [r.e_over_h.re.to_bits(), r.e_over_h.im.to_bits(), r.slowness.re.to_bits(), r.slowness.im.to_bits()]
    }

    /// Sets `work`'s layer slots for a sweep of `plan` over `hz` with step
    /// `d_omega`: each group's held values to read, or a recording to make.
    /// `None` (and no slots) for a slice too long to keep.
    pub(crate) fn prepare(&self, plan: &Plan, hz: &[f64], d_omega: f64, work: &mut SweepWork) -> Option<Lookup> {
        work.slots.clear();
        work.prefix = Prefix::None;
        if hz.is_empty() || hz.len() > Self::MAX_POINTS {
            return None;
        }
        let mut inner = self.lock();
        let grid = match inner
            .grids
            .iter()
            .position(|g| g.len() == hz.len() && g.iter().zip(hz).all(|(a, b)| *a == b.to_bits()))
        {
            Some(g) => g,
            None => {
                inner.grids.push(hz.iter().map(|f| f.to_bits()).collect());
                inner.bytes += hz.len() * 8;
                inner.grids.len() - 1
            }
        };
        let lookup = Lookup { grid, d_omega: d_omega.to_bits(), isa: work.isa_code() };
        let blocks = hz.len().div_ceil(crate::LANES);
        // The recorded elimination whose first rows are this chain's, longest first.
        let m = unknowns(plan);
        if let Some(rows) = row_definitions(plan).filter(|_| m >= 3) {
            let key = (grid, lookup.d_omega, lookup.isa, plan.negligible_load.to_bits());
            // Read: the recording of the latest row this chain shares.
            // Record: at the last row shared with a chain noted before (the
            // row a family's variants start to differ at).
            let (mut read, mut record): (Option<&Arc<PrefixStates>>, usize) = (None, 0);
            let mut held = 0;
            for e in inner.prefixes.iter().filter(|e| e.key == key) {
                held += 1;
                let same = e.rows.iter().zip(&rows).take_while(|(a, b)| a == b).count();
                match &e.states {
                    // Rows 0 … row equal, and row + 1 < m here too.
                    Some(p) if same > p.row && p.row + 1 < m => {
                        if read.is_none_or(|r| p.row > r.row) {
                            read = Some(p);
                        }
                    }
                    Some(_) => {}
                    None => record = record.max(same.saturating_sub(1).min(e.m - 2).min(m - 2)),
                }
            }
            work.prefix = match read {
                Some(p) => {
                    self.reads.fetch_add(1, Ordering::Relaxed);
                    Prefix::Read(p.clone())
                }
                None if record >= 1 => Prefix::Record(PrefixStates { row: record, states: Vec::with_capacity(blocks) }),
                None => {
                    if held < MAX_PREFIXES {
                        inner.bytes += rows.iter().map(|r| r.len() * 8).sum::<usize>();
                        inner.prefixes.push(PrefixEntry { key, m, rows, states: None });
                    }
                    Prefix::None
                }
            };
        }
        for g in 0..plan.layers.len() {
            let key = Key { grid, d_omega: lookup.d_omega, isa: lookup.isa, rod: Self::rod_key(plan, g) };
            work.slots.push(match inner.values.get(&key) {
                Some(v) => {
                    self.reads.fetch_add(1, Ordering::Relaxed);
                    LayerSlot::Read(v.clone())
                }
                None => LayerSlot::Record(LayerValues::with_blocks(blocks)),
            });
        }
        Some(lookup)
    }

    /// Keeps the recordings of a sweep that `prepare` set up, when it ran
    /// clean to the end, and clears `work`'s slots.
    pub(crate) fn keep(&self, plan: &Plan, lookup: Option<Lookup>, hz_len: usize, work: &mut SweepWork) {
        let slots = std::mem::take(&mut work.slots);
        let prefix = std::mem::take(&mut work.prefix);
        let Some(lookup) = lookup else { return };
        if !work.clean() {
            return;
        }
        let blocks = hz_len.div_ceil(crate::LANES);
        let mut inner = self.lock();
        if let Prefix::Record(states) = prefix {
            let m = unknowns(plan);
            let held = inner.prefixes.iter().filter(|e| e.key.0 == lookup.grid).count();
            if let Some(rows) = row_definitions(plan).filter(|_| states.states.len() == blocks && held < MAX_PREFIXES) {
                let bytes = states.bytes() + rows.iter().map(|r| r.len() * 8).sum::<usize>();
                if inner.bytes + bytes > Self::MAX_BYTES {
                    *inner = Inner::default();
                    return;
                }
                inner.bytes += bytes;
                let key = (lookup.grid, lookup.d_omega, lookup.isa, plan.negligible_load.to_bits());
                inner.prefixes.push(PrefixEntry { key, m, rows, states: Some(Arc::new(states)) });
            }
        }
        for (g, slot) in slots.into_iter().enumerate() {
            let LayerSlot::Record(v) = slot else { continue };
            if v.p.len() != blocks {
                continue;
            }
            let key = Key { grid: lookup.grid, d_omega: lookup.d_omega, isa: lookup.isa, rod: Self::rod_key(plan, g) };
            if inner.values.contains_key(&key) {
                continue;
            }
            let bytes = v.bytes();
            if inner.bytes + bytes > Self::MAX_BYTES {
                // Emptied, grids too: the key's grid index would dangle, so
                // this recording is dropped with the rest.
                *inner = Inner::default();
                return;
            }
            inner.bytes += bytes;
            inner.values.insert(key, Arc::new(v));
        }
    }
}
