//! The fast path over a frequency grid: frequencies are processed in blocks of
//! [`LANES`], every per-node quantity stored as a structure of arrays over the
//! block's frequencies, so that assembly, the pivoted elimination (branch-free:
//! both candidate rows are formed and one is selected per lane) and the back
//! substitution run as independent chains the CPU overlaps and the compiler
//! vectorises. On a uniformly spaced block a layer's phasor e^{−iωa} costs one
//! complex multiplication per frequency: e^{−iω_b a} · e^{−i l Δω a}, with the
//! second factor tabulated once per sweep and the first advanced from block to
//! block by one more product, recomputed directly every [`RESEED_BLOCKS`] blocks.
//!
//! Any block with an anomaly (a zero or tiny pivot, a non-finite value, a plugin
//! error) is redone frequency by frequency with [`Plan::solve_at`], which is the
//! reference path and names the error at the lowest frequency.

mod lanes;

use std::f64::consts::TAU;

use num_complex::Complex64;

use lanes::{in_mode, lanes, mask, Cx, Fused, Mode, Plain, Re};

use crate::cache::StampCache;
use crate::element::{mat_kernel, phasor, x_cot_csc_phasor, x_cot_csc_series_kernel, Element, ROD_SERIES_BELOW};
use crate::error::SolveError;
use crate::plan::{Coupling, Floor, FrequencyResult, Plan};

/// The instruction set a block runs in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Isa {
    /// The target's baseline (SSE2 on x86-64).
    Baseline,
    /// AVX2 (256-bit vectors) with FMA, x86-64 only.
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Isa {
    /// The best this CPU has, decided once per process. `TVL_NO_AVX2` set in
    /// the environment forces the baseline, for comparison.
    pub(crate) fn detect() -> Isa {
        static ISA: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *ISA.get_or_init(|| {
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx2")
                && std::is_x86_feature_detected!("fma")
                && std::env::var_os("TVL_NO_AVX2").is_none()
            {
                return Isa::Avx2;
            }
            Isa::Baseline
        })
    }
}

/// The instruction set the solver's blocks run in on this machine
/// (`"avx2+fma"` or `"baseline"`), for benchmark reports.
pub fn instruction_set() -> &'static str {
    match Isa::detect() {
        Isa::Baseline => "baseline",
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => "avx2+fma",
    }
}

/// Rows between two checks of the carried load for negligible lanes.
const FLUSH_EVERY: usize = 4;

/// Frequencies solved together in one block.
pub const LANES: usize = 8;

/// On a uniform grid, a block's base phasor e^{−iω_b a} is the previous block's
/// times e^{−i LANES Δω a} for this many blocks, then computed afresh (so the
/// rounding of at most this many products stays below 1e-14 relative). Seeds
/// fall on block indices that are multiples of it, so that a grid split into
/// chunks of [`RESEED_POINTS`] gives bit-identical results.
const RESEED_BLOCKS: usize = 16;

/// Frequencies between two direct computations of the phasors.
pub(crate) const RESEED_POINTS: usize = RESEED_BLOCKS * LANES;

/// How a block gets its layers' phasors z = e^{−iωa}.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phasors {
    /// Directly at every lane (the block is not uniformly spaced).
    PerLane,
    /// z_l = e^{−iω_b a} · e^{−i l Δω a}, the first factor computed directly.
    Seed,
    /// As `Seed`, the first factor advanced from the previous block's.
    Advance,
}

/// Work space of a sweep: the block's assembled system, its factors and its
/// solution. Allocate once per plan (and per thread) with [`Plan::sweep_work`].
#[derive(Debug, Clone)]
pub struct SweepWork {
    omega: Re,
    hz: Re,
    diag: Vec<Cx>,
    off: Vec<Cx>,
    inv_d: Vec<Cx>,
    du: Vec<Cx>,
    du2: Vec<Cx>,
    x: Vec<Cx>,
    /// Whether any lane interchanged rows k and k+1 (so `du2[k]` is in use).
    swapped: Vec<bool>,
    floor: [Cx; 3],
    /// Per layer group: e^{−i l Δω a} for l = 0 … LANES−1.
    steps: Vec<Cx>,
    /// The Δω the `steps` were computed for.
    step_omega: f64,
    /// Per layer group: e^{−iω_b a} of the current block and e^{−i LANES Δω a}.
    base: Vec<Complex64>,
    jump: Vec<Complex64>,
    /// Blocks since `base` was last computed directly, and that block's ω_b.
    base_age: usize,
    base_omega: f64,
    scalar: crate::plan::Work,
    scratch: Vec<Complex64>,
    /// The instruction set of the blocks.
    isa: Isa,
    /// Blocks redone frequency by frequency on the scalar path.
    fallbacks: usize,
    /// Per layer group: its stiffnesses per area read from, or recorded
    /// for, a [`crate::cache::StampCache`] (see [`LayerSlot`]).
    pub(crate) slots: Vec<LayerSlot>,
    /// The index of the block being solved in the swept slice.
    block: usize,
    /// No block of this sweep has fallen back to the scalar path so far: the
    /// phasor chain is the one a clean sweep of the slice has, so recorded
    /// values of this block are the values it would compute.
    clean: bool,
    /// A block index made to fall back (tests of the fallback's effects).
    fail_block: usize,
    /// The elimination's state entering a row, read from or recorded for a
    /// [`crate::cache::StampCache`] (floor-only sweeps; see [`Prefix`]).
    pub(crate) prefix: Prefix,
}

/// The forward elimination's carried state (pivot candidate, its
/// super-diagonal, its load) entering row `row` of every block of one swept
/// slice, as a clean floor-only sweep computed it: `states[b]` for block b.
/// The state entering row k depends only on rows 0 … k of the system (and
/// on m only through k + 1 < m), so a chain whose rows 0 … `row` are those
/// of the recorded one starts its elimination there.
#[derive(Debug, Clone, Default)]
pub(crate) struct PrefixStates {
    pub(crate) row: usize,
    pub(crate) states: Vec<[Cx; 3]>,
}

impl PrefixStates {
    pub(crate) fn bytes(&self) -> usize {
        self.states.len() * std::mem::size_of::<[Cx; 3]>()
    }
}

/// How a floor-only sweep uses recorded elimination states.
#[derive(Debug, Clone, Default)]
pub(crate) enum Prefix {
    #[default]
    None,
    /// Record every block's state entering row `PrefixStates::row` (≥ 1).
    Record(PrefixStates),
    /// Start every clean block's elimination at the recorded row from its
    /// recorded state.
    Read(std::sync::Arc<PrefixStates>),
}

/// A layer group's per-area stiffnesses p = E*/h·x cot x and
/// q = −E*/h·x csc x, and its phasor base e^{−iω_b a}, for every block of
/// one swept slice, as the block computes them.
#[derive(Debug, Clone, Default)]
pub(crate) struct LayerValues {
    pub(crate) base: Vec<Complex64>,
    pub(crate) p: Vec<Cx>,
    pub(crate) q: Vec<Cx>,
}

impl LayerValues {
    pub(crate) fn with_blocks(blocks: usize) -> LayerValues {
        LayerValues { base: Vec::with_capacity(blocks), p: Vec::with_capacity(blocks), q: Vec::with_capacity(blocks) }
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        self.base.len() * std::mem::size_of::<Complex64>() + (self.p.len() + self.q.len()) * std::mem::size_of::<Cx>()
    }
}

/// How a block gets one layer group's stiffnesses.
#[derive(Debug, Clone, Default)]
pub(crate) enum LayerSlot {
    /// Computed, not kept.
    #[default]
    Compute,
    /// Computed and kept (block by block, in order).
    Record(LayerValues),
    /// Read from a recording of the same slice, rod, step and instruction
    /// set while the sweep is clean; computed otherwise.
    Read(std::sync::Arc<LayerValues>),
}

/// One solved block of consecutive frequencies of a sweep.
#[derive(Debug, Clone, Copy)]
pub struct Block<'w> {
    /// Index of the block's first frequency in the swept slice.
    pub first: usize,
    /// Number of frequencies in the block (≤ [`LANES`]).
    pub len: usize,
    work: &'w SweepWork,
    full: bool,
}

impl<'w> Block<'w> {
    /// Angular frequency of lane `l`, rad/s.
    pub fn omega(&self, l: usize) -> f64 {
        self.work.omega[l]
    }

    /// Frequency of lane `l`, Hz.
    pub fn frequency_hz(&self, l: usize) -> f64 {
        self.work.hz[l]
    }

    /// Displacement of `node` at lane `l` (only in a full sweep).
    pub fn displacement(&self, node: usize, l: usize) -> Complex64 {
        assert!(self.full, "a floor-only sweep keeps no displacements");
        self.work.x[node].get(l)
    }

    /// Copies the displacement of `node` over the block's lanes into `out[..len]`.
    pub fn copy_displacement(&self, node: usize, out: &mut [Complex64]) {
        assert!(self.full, "a floor-only sweep keeps no displacements");
        let x = &self.work.x[node];
        for (l, o) in out[..self.len].iter_mut().enumerate() {
            *o = Complex64::new(x.re[l], x.im[l]);
        }
    }

    /// The floor quantities at lane `l`.
    pub fn floor(&self, l: usize) -> Floor {
        let [f, v, a] = &self.work.floor;
        Floor { force: f.get(l), velocity: v.get(l), acceleration: a.get(l) }
    }
}

impl SweepWork {
    /// Blocks this work space has seen redone frequency by frequency on the
    /// scalar path (a pivot too small, a value not finite, a plugin error).
    pub fn fallback_blocks(&self) -> usize {
        self.fallbacks
    }

    /// The instruction set as a number (a key of [`crate::cache::StampCache`]).
    pub(crate) fn isa_code(&self) -> u8 {
        match self.isa {
            Isa::Baseline => 0,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => 1,
        }
    }

    /// Whether the last sweep ran without a block falling back to the scalar path.
    pub(crate) fn clean(&self) -> bool {
        self.clean
    }

    /// Makes block `block` of every later sweep fall back to the scalar path
    /// as an anomaly would (after computing it), for tests of what a
    /// fallback does to the blocks after it.
    #[doc(hidden)]
    pub fn fail_at_block(&mut self, block: usize) {
        self.fail_block = block;
    }

    /// Runs the blocks in the baseline instruction set whatever the CPU has
    /// (for tests and comparisons).
    pub fn use_baseline(&mut self) {
        self.isa = Isa::Baseline;
    }
}

impl Plan {
    /// Work space for [`Plan::sweep_blocks`], [`Plan::sweep`] and [`Plan::sweep_floor`].
    pub fn sweep_work(&self) -> SweepWork {
        let n = self.len();
        SweepWork {
            omega: [0.0; LANES],
            hz: [0.0; LANES],
            diag: vec![Cx::ZERO; n],
            off: vec![Cx::ZERO; n.saturating_sub(1)],
            // The factors and the solution only for a full sweep (see
            // `sweep_with_step`): a floor-only sweep of a long chain then does
            // not pay for megabytes of fresh pages.
            inv_d: Vec::new(),
            du: Vec::new(),
            du2: Vec::new(),
            x: Vec::new(),
            swapped: Vec::new(),
            floor: [Cx::ZERO; 3],
            steps: vec![Cx::ZERO; self.layers.len()],
            step_omega: f64::NAN,
            base: vec![Complex64::new(0.0, 0.0); self.layers.len()],
            jump: vec![Complex64::new(0.0, 0.0); self.layers.len()],
            base_age: usize::MAX,
            base_omega: f64::NAN,
            scalar: self.work(),
            scratch: vec![Complex64::new(0.0, 0.0); n],
            isa: Isa::detect(),
            fallbacks: 0,
            slots: Vec::new(),
            block: 0,
            clean: true,
            fail_block: usize::MAX,
            prefix: Prefix::None,
        }
    }

    /// Solves at every frequency of `frequencies_hz` (Hz, in the order given;
    /// fastest when ascending and uniformly spaced), handing each solved block to
    /// `sink` in order. Stops at the first error, which is the one at the lowest
    /// index. Does not allocate, except the first time a work space serves a
    /// full sweep (the factors a floor-only sweep does not need).
    pub fn sweep_blocks(
        &self,
        frequencies_hz: &[f64],
        work: &mut SweepWork,
        sink: impl FnMut(&Block<'_>),
    ) -> Result<(), SolveError> {
        self.sweep_impl::<true>(frequencies_hz, work, sink)
    }

    /// As [`Plan::sweep_blocks`], one frequency at a time: `sink(index, result)`.
    pub fn sweep(
        &self,
        frequencies_hz: &[f64],
        work: &mut SweepWork,
        mut sink: impl FnMut(usize, FrequencyResult<'_>),
    ) -> Result<(), SolveError> {
        let mut scratch = std::mem::take(&mut work.scratch);
        let r = self.sweep_impl::<true>(frequencies_hz, work, |b| {
            for l in 0..b.len {
                for (j, s) in scratch.iter_mut().enumerate() {
                    *s = b.displacement(j, l);
                }
                sink(b.first + l, FrequencyResult { displacement: &scratch, floor: b.floor(l) });
            }
        });
        work.scratch = scratch;
        r
    }

    /// As [`Plan::sweep_floor`], reading the layers' stiffnesses from `cache`
    /// where it holds them and keeping those it does not (the same results
    /// bit for bit; see [`StampCache`]).
    pub fn sweep_floor_in(
        &self,
        frequencies_hz: &[f64],
        work: &mut SweepWork,
        cache: &StampCache,
        mut sink: impl FnMut(usize, Floor),
    ) -> Result<(), SolveError> {
        let hz = frequencies_hz;
        let d_omega = if hz.len() > 1 { TAU * (hz[hz.len() - 1] - hz[0]) / (hz.len() - 1) as f64 } else { 0.0 };
        let lookup = cache.prepare(self, hz, d_omega, work);
        let swept = self.sweep_with_step::<false>(hz, d_omega, work, |b| {
            for l in 0..b.len {
                sink(b.first + l, b.floor(l));
            }
        });
        cache.keep(self, lookup, hz.len(), work);
        swept
    }

    /// Only the floor quantities at every frequency: `sink(index, floor)`. Skips
    /// the back substitution.
    pub fn sweep_floor(
        &self,
        frequencies_hz: &[f64],
        work: &mut SweepWork,
        mut sink: impl FnMut(usize, Floor),
    ) -> Result<(), SolveError> {
        self.sweep_impl::<false>(frequencies_hz, work, |b| {
            for l in 0..b.len {
                sink(b.first + l, b.floor(l));
            }
        })
    }

    fn sweep_impl<const FULL: bool>(
        &self,
        hz: &[f64],
        work: &mut SweepWork,
        sink: impl FnMut(&Block<'_>),
    ) -> Result<(), SolveError> {
        // The step of a uniform grid, for the phasor tables.
        let d_omega = if hz.len() > 1 { TAU * (hz[hz.len() - 1] - hz[0]) / (hz.len() - 1) as f64 } else { 0.0 };
        self.sweep_with_step::<FULL>(hz, d_omega, work, sink)
    }

    /// The sweep with the angular step Δω of a uniform grid given (a part of a
    /// grid swept on its own gets the whole grid's step, and so the same results).
    pub(crate) fn sweep_with_step<const FULL: bool>(
        &self,
        hz: &[f64],
        d_omega: f64,
        work: &mut SweepWork,
        mut sink: impl FnMut(&Block<'_>),
    ) -> Result<(), SolveError> {
        if hz.is_empty() {
            return Ok(());
        }
        let n = self.len();
        assert_eq!(work.diag.len(), n, "a SweepWork serves the plan that made it");
        if FULL && work.x.len() != n {
            work.inv_d = vec![Cx::ZERO; n];
            work.du = vec![Cx::ZERO; n];
            work.du2 = vec![Cx::ZERO; n];
            work.x = vec![Cx::ZERO; n];
            work.swapped = vec![false; n];
        }
        if d_omega != work.step_omega {
            for ((g, s), j) in self.layers.iter().zip(work.steps.iter_mut()).zip(work.jump.iter_mut()) {
                for l in 0..LANES {
                    s.set(l, phasor(g.rod.slowness * (l as f64 * d_omega)));
                }
                *j = phasor(g.rod.slowness * (LANES as f64 * d_omega));
            }
            work.step_omega = d_omega;
        }
        work.base_age = usize::MAX;
        work.clean = true;
        for (b, chunk) in hz.chunks(LANES).enumerate() {
            work.block = b;
            let len = chunk.len();
            for l in 0..LANES {
                work.hz[l] = chunk[l.min(len - 1)];
                work.omega[l] = TAU * work.hz[l];
            }
            let w0 = work.omega[0];
            let close = |w: f64, expected: f64| (w - expected).abs() <= 8.0 * f64::EPSILON * w.abs();
            let phasors = if !(1..len).all(|l| close(work.omega[l], w0 + l as f64 * d_omega)) {
                Phasors::PerLane
            } else if b % RESEED_BLOCKS != 0
                && work.base_age < RESEED_BLOCKS
                && close(w0, work.base_omega + LANES as f64 * d_omega)
            {
                work.base_age += 1;
                Phasors::Advance
            } else {
                work.base_age = 0;
                Phasors::Seed
            };
            work.base_omega = w0;
            if !self.block::<FULL>(work, phasors) {
                work.fallbacks += 1;
                work.base_age = usize::MAX;
                work.clean = false;
                self.block_scalar::<FULL>(work, len)?;
            }
            sink(&Block { first: b * LANES, len, work, full: FULL });
        }
        Ok(())
    }

    /// Assembles and solves one block; `false` on any anomaly. On an x86-64
    /// CPU with AVX2 and FMA (checked once per process) the block runs as a
    /// copy of the same code compiled for them: twice the lanes per instruction
    /// of the baseline SSE2, and a product followed by a sum as one fused
    /// multiply–add (one rounding instead of two, so the copies agree to the
    /// last bits, not bit for bit).
    #[inline]
    fn block<const FULL: bool>(&self, work: &mut SweepWork, phasors: Phasors) -> bool {
        let ok = match work.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `work.isa` is private and set only from `Isa::detect`, which
            // gives `Isa::Avx2` only on a CPU with both AVX2 and FMA.
            Isa::Avx2 => unsafe { self.block_avx2::<FULL>(work, phasors) },
            Isa::Baseline => self.block_baseline::<FULL>(work, phasors),
        };
        // Computed, then discarded as an anomaly would be (tests).
        ok && work.block != work.fail_block
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline(never)]
    fn block_avx2<const FULL: bool>(&self, work: &mut SweepWork, phasors: Phasors) -> bool {
        self.block_body::<FULL, Fused>(work, phasors)
    }

    #[inline(never)]
    fn block_baseline<const FULL: bool>(&self, work: &mut SweepWork, phasors: Phasors) -> bool {
        self.block_body::<FULL, Plain>(work, phasors)
    }

    #[inline(always)]
    fn block_body<const FULL: bool, M: Mode>(&self, work: &mut SweepWork, phasors: Phasors) -> bool {
        let omega = work.omega;
        let w2 = lanes(|l| omega[l] * omega[l]);
        let n = self.len();
        let SweepWork { diag, off, inv_d, du, du2, x, swapped, steps, base, jump, slots, block, clean, prefix, .. } =
            work;
        let (block, clean) = (*block, *clean);
        let (diag, off, steps) = (in_mode::<Plain, M>(diag), in_mode::<Plain, M>(off), in_mode::<Plain, M>(steps));
        let (inv_d, du, du2, x) =
            (in_mode::<Plain, M>(inv_d), in_mode::<Plain, M>(du), in_mode::<Plain, M>(du2), in_mode::<Plain, M>(x));
        // Frequency-independent part and masses.
        for ((d, d0), m) in diag.iter_mut().zip(&self.diag0).zip(&self.diag2) {
            // Not fused: k − mω² must cancel to exactly zero at an undamped
            // resonance on the grid, as on the scalar path, to be reported.
            *d = Cx::new(lanes(|l| d0.re + w2[l] * m), [d0.im; LANES]);
        }
        for (o, o0) in off.iter_mut().zip(&self.off0) {
            *o = Cx::splat(*o0);
        }
        // Layers: one x·cot x, x·csc x per layer and lane, scaled per slice.
        for (gi, (((g, step), base), jump)) in
            self.layers.iter().zip(steps.iter()).zip(base.iter_mut()).zip(jump.iter()).enumerate()
        {
            if let Some(LayerSlot::Read(v)) = slots.get(gi) {
                if clean && block < v.p.len() {
                    // The values a clean sweep of this slice computed here.
                    *base = v.base[block];
                    let (p, q) = (v.p[block].to::<M>(), v.q[block].to::<M>());
                    for (o, a) in off[g.top..].iter_mut().zip(&g.slice_area) {
                        *o = q * *a;
                    }
                    for (d, a) in diag[g.top..].iter_mut().zip(&g.node_area) {
                        *d = *d + p * *a;
                    }
                    continue;
                }
            }
            let a = g.rod.slowness;
            let xs: Cx<M> = Cx::new(lanes(|l| omega[l] * a.re), lanes(|l| omega[l] * a.im));
            let z = match phasors {
                Phasors::PerLane => {
                    let mut z = Cx::ZERO;
                    for l in 0..LANES {
                        z.set(l, phasor(xs.get(l)));
                    }
                    z
                }
                Phasors::Seed | Phasors::Advance => {
                    *base = if phasors == Phasors::Seed { phasor(a * omega[0]) } else { *base * *jump };
                    if base.re.abs() + base.im.abs() < 1e-290 {
                        *base = Complex64::new(0.0, 0.0);
                    }
                    step.mul_c(*base)
                }
            };
            let small = mask(|l| xs.re[l] * xs.re[l] + xs.im[l] * xs.im[l] < ROD_SERIES_BELOW * ROD_SERIES_BELOW);
            let (xcot, xcsc) = if small.iter().all(|&s| s) {
                x_cot_csc_series_kernel(xs)
            } else if !small.iter().any(|&s| s) {
                x_cot_csc_phasor(xs, z)
            } else {
                let (pc, ps) = x_cot_csc_phasor(xs, z);
                let (sc, ss) = x_cot_csc_series_kernel(xs);
                (Cx::select(&small, sc, pc), Cx::select(&small, ss, ps))
            };
            let p = xcot.mul_c(g.rod.e_over_h);
            let q = -xcsc.mul_c(g.rod.e_over_h);
            if let Some(LayerSlot::Record(v)) = slots.get_mut(gi) {
                v.base.push(*base);
                v.p.push(p.to());
                v.q.push(q.to());
            }
            for (o, a) in off[g.top..].iter_mut().zip(&g.slice_area) {
                *o = q * *a;
            }
            for (d, a) in diag[g.top..].iter_mut().zip(&g.node_area) {
                *d = *d + p * *a;
            }
        }
        for m in &self.mats {
            let mw2: Cx<M> = Cx::new(lanes(|l| m.mass * w2[l]), [0.0; LANES]);
            let (k11, k12) = mat_kernel(Cx::splat(m.ki), mw2);
            diag[m.top] = diag[m.top] + k11;
            diag[m.top + 1] = diag[m.top + 1] + k11;
            off[m.top] = k12;
        }
        for &i in &self.functions {
            let e = &self.elements[i];
            let Element::Function(f) = &e.element else { unreachable!("functions index function elements") };
            for (l, &w) in omega.iter().enumerate() {
                let Ok(k) = f.stiffness(w) else { return false };
                let (d0, d1, o) = (diag[e.top].get(l), diag[e.top + 1].get(l), off[e.top].get(l));
                diag[e.top].set(l, d0 + k[0][0]);
                diag[e.top + 1].set(l, d1 + k[1][1]);
                off[e.top].set(l, o + k[0][1]);
            }
        }
        let dashpot = self.coupling == Coupling::Dashpot;
        if dashpot {
            let z = self.rock_impedance;
            diag[n - 1].im = lanes(|l| diag[n - 1].im[l] + omega[l] * z);
        }
        // The cone floor's S(ω) = K − ω²ΔM + iωC per lane.
        let cone = self
            .cone
            .map(|c| Cx::<M>::new(lanes(|l| c.stiffness - w2[l] * c.added_mass), lanes(|l| omega[l] * c.damping)));
        if let Some(s) = cone {
            diag[n - 1] = diag[n - 1] + s;
        }
        // No separate finiteness pass over the assembled matrix: every entry the
        // elimination uses flows into the floor values, which are checked below
        // (a non-finite one sends the block to the scalar reference path).

        // LU with partial pivoting, as ?gtsv, branch-free over the lanes.
        let m = if dashpot || cone.is_some() { n } else { n - 1 };
        let mut ok = [true; LANES];
        let mut last = Cx::ZERO;
        if m > 0 {
            let mut cd = diag[0];
            let mut cu = if m > 1 { off[0] } else { Cx::ZERO };
            let mut cb = Cx::splat(self.loads[0]);
            let mut first = 0;
            let mut record = None;
            if !FULL {
                match prefix {
                    Prefix::Read(p) if clean && p.row + 1 < m => {
                        if let Some(s) = p.states.get(block) {
                            [cd, cu, cb] = [s[0].to(), s[1].to(), s[2].to()];
                            first = p.row;
                        }
                    }
                    Prefix::Record(r) if r.row + 1 < m => record = Some(r),
                    _ => {}
                }
            }
            for k in first..m - 1 {
                if let Some(r) = record.as_deref_mut() {
                    if k == r.row {
                        r.states.push([cd.to(), cu.to(), cb.to()]);
                    }
                }
                if k % FLUSH_EVERY == FLUSH_EVERY - 1 {
                    // Down a long damped chain the carried load decays without
                    // bound; below `negligible_load` it is set to zero before it
                    // reaches the subnormal range, where every operation on it
                    // would cost ~100 cycles (a 10^4-layer chain ran 3× slower).
                    cb = cb.zero_below(self.negligible_load);
                }
                let l = off[k];
                let d1 = diag[k + 1];
                let u1 = if k + 2 < m { off[k + 1] } else { Cx::ZERO };
                let b1 = Cx::splat(self.loads[k + 1]);
                let (ad, al) = (cd.cabs1(), l.cabs1());
                let swap = mask(|i| ad[i] < al[i]);
                if !swap.iter().any(|&s| s) {
                    // No lane interchanges rows (the common case).
                    // mult = l/cd. Fused: (l·conj cd)/|cd|², so the product
                    // does not wait for the division; plain: l·(1/cd), the
                    // scalar path's exact operations.
                    let (r, good) = cd.inverse_norm_sqr();
                    let inv = cd.conj().scale(r);
                    let mult = if M::FUSED { l.mul_conj(cd).scale(r) } else { l * inv };
                    ok = mask(|i| ok[i] & good[i]);
                    if FULL {
                        inv_d[k] = inv;
                        du[k] = cu;
                        x[k] = cb;
                        swapped[k] = false;
                    }
                    cd = d1.sub_mul(mult, cu);
                    cu = u1;
                    cb = b1.sub_mul(mult, cb);
                    continue;
                }
                let (inv, good) = Cx::select(&swap, l, cd).recip_checked();
                let mult = Cx::select(&swap, cd, l) * inv;
                let t_u = Cx::select(&swap, d1, cu);
                let t_u2 = Cx::select(&swap, u1, Cx::ZERO);
                let t_b = Cx::select(&swap, b1, cb);
                let b_d = Cx::select(&swap, cu, d1);
                let b_u = Cx::select(&swap, Cx::ZERO, u1);
                let b_b = Cx::select(&swap, cb, b1);
                ok = mask(|i| ok[i] & good[i]);
                if FULL {
                    inv_d[k] = inv;
                    du[k] = t_u;
                    du2[k] = t_u2;
                    x[k] = t_b;
                    swapped[k] = true;
                }
                cd = b_d.sub_mul(mult, t_u);
                cu = b_u.sub_mul(mult, t_u2);
                cb = b_b.sub_mul(mult, t_b);
            }
            let (inv, good) = cd.recip_checked();
            ok = mask(|i| ok[i] & good[i]);
            last = cb * inv;
            if FULL {
                x[m - 1] = last;
                if m > 1 {
                    x[m - 2] = (x[m - 2] - du[m - 2] * x[m - 1]) * inv_d[m - 2];
                }
                for i in (0..m.saturating_sub(2)).rev() {
                    x[i] = if swapped[i] {
                        (x[i] - du[i] * x[i + 1] - du2[i] * x[i + 2]) * inv_d[i]
                    } else {
                        (x[i] - du[i] * x[i + 1]) * inv_d[i]
                    };
                }
            }
        }
        if !ok.iter().take(LANES).all(|&g| g) {
            return false;
        }
        let iw: Cx<M> = Cx::new([0.0; LANES], omega);
        let (force, velocity) = if let Some(s) = cone {
            (s * last, iw * last)
        } else if dashpot {
            let v = iw * last;
            (v * self.rock_impedance, v)
        } else {
            if FULL {
                x[n - 1] = Cx::ZERO;
            }
            let f = if m == 0 { Cx::splat(self.loads[0]) } else { Cx::splat(self.loads[m]) - off[m - 1] * last };
            (f, f * (1.0 / self.rock_impedance))
        };
        work.floor = [force.to(), velocity.to(), (iw * velocity).to()];
        let mut check = force.sum(LANES) + velocity.sum(LANES);
        if FULL {
            check += work.x.iter().map(|u| u.sum(LANES)).sum::<f64>();
        }
        check.is_finite()
    }

    /// The block redone frequency by frequency on the reference path.
    #[cold]
    fn block_scalar<const FULL: bool>(&self, work: &mut SweepWork, len: usize) -> Result<(), SolveError> {
        for l in 0..len {
            let (omega, hz) = (work.omega[l], work.hz[l]);
            let floor = if FULL {
                let r = self.solve_at_hz(omega, hz, &mut work.scalar)?;
                for (x, u) in work.x.iter_mut().zip(r.displacement) {
                    x.set(l, *u);
                }
                r.floor
            } else {
                self.floor_at_hz(omega, hz, &mut work.scalar)?
            };
            work.floor[0].set(l, floor.force);
            work.floor[1].set(l, floor.velocity);
            work.floor[2].set(l, floor.acceleration);
        }
        Ok(())
    }
}
