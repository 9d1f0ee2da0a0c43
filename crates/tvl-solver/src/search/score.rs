//! Room levels of a design from its floor spectra, as [`crate::levels`]
//! computes them for a solved track: the band RMS of the floor velocity (each
//! grid point weighted by its cell's share of the band), scaled by a force
//! spectrum when the track has one, re 1e-9 m/s, plus the transfer and the
//! A-weighting per band, energy-summed to dB(A).

use tvl_ir::{Bands, Excitation, ExcitationKind, Track, Transfer};

use crate::bands::{level_db, BandLayout, VELOCITY_REFERENCE};
use crate::levels::a_weighting_db;
use crate::plan::Floor;

/// The band weights and constants of one track, receiver and excitation.
#[derive(Debug, Clone)]
pub struct Scorer {
    /// Per band: the first grid point and the weights of its points.
    bands: Vec<(usize, Vec<f64>)>,
    /// Per band: the factor on the band RMS velocity (F_b / |F_load| under a
    /// force spectrum, else 1).
    scale: Vec<f64>,
    /// Per band: transfer + A-weighting, dB.
    offset: Vec<f64>,
    /// Per band: the transfer, dB (room L_p = L_v + transfer).
    transfer: Vec<f64>,
    /// Per band: the A-weighting, dB.
    a: Vec<f64>,
    numbers: Vec<i32>,
}

/// One receiver's limit as a design is judged against it (see
/// [`crate::levels::judge`]): the dB(A) limit, the per-band limits on the
/// unweighted room level aligned with [`Scorer::bands`] (empty: none), and
/// the safety margin, all dB.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    pub dba: Option<f64>,
    pub bands: Vec<f64>,
    pub margin: f64,
}

impl Criterion {
    /// The criterion of `limit` over the bands `numbers`; `None` if the
    /// limit has per-band levels but lacks one of the bands.
    pub fn new(limit: &tvl_ir::Limit, numbers: &[i32]) -> Option<Criterion> {
        let bands = if limit.bands.is_empty() {
            Vec::new()
        } else {
            numbers.iter().map(|&n| limit.band(n)).collect::<Option<_>>()?
        };
        Some(Criterion { dba: limit.level_dba, bands, margin: limit.margin_db })
    }
}

/// A design's levels against one [`Criterion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// The A-weighted total, dB(A).
    pub total_dba: f64,
    /// limit − level of the criterion nearest to failing (the dB(A) total or
    /// a band), dB, before the safety margin.
    pub margin_db: f64,
    /// Every criterion holds: L ≤ limit − margin.
    pub pass: bool,
}

/// Why a track cannot be scored this way.
#[derive(Debug, Clone, PartialEq)]
pub enum ScorerError {
    /// A band holds no grid point.
    EmptyBand(i32),
    /// The transfer or the spectrum lacks a band.
    MissingBand(i32),
    /// A roughness excitation needs the track's receptance at the wheel: not
    /// a floor quantity.
    Roughness,
}

impl Scorer {
    /// The scorer of `track`'s bands through `transfer`, under `excitation`
    /// (a `spectrum`; `None` for the loads as given).
    pub fn new(track: &Track, transfer: &Transfer, excitation: Option<&Excitation>) -> Result<Scorer, ScorerError> {
        let len = track.grid.len();
        let f = |i: usize| track.grid.frequency(i);
        let layout = BandLayout::lean(&track.bands, f, len, true).map_err(ScorerError::EmptyBand)?;
        let bands = layout
            .cells
            .iter()
            .map(|c| (c.points.start, c.points.clone().map(|i| c.weight(f, len, i)).collect()))
            .collect();
        let mut scale = vec![1.0; layout.number.len()];
        if let Some(e) = excitation {
            match &e.kind {
                ExcitationKind::Force(_) => {
                    let load = &track.loads[e.load];
                    let (re, im) = load.complex();
                    let norm = re.hypot(im);
                    for (s, &n) in scale.iter_mut().zip(&layout.number) {
                        *s = e.kind.at(n).ok_or(ScorerError::MissingBand(n))? / norm;
                    }
                }
                ExcitationKind::Roughness { .. } => return Err(ScorerError::Roughness),
            }
        }
        let transfer: Vec<f64> = layout
            .number
            .iter()
            .map(|&n| transfer.at(n).ok_or(ScorerError::MissingBand(n)))
            .collect::<Result<_, _>>()?;
        let a: Vec<f64> = layout.number.iter().map(|&n| a_weighting_db(Bands::centre(n))).collect();
        let offset = transfer.iter().zip(&a).map(|(t, a)| t + a).collect();
        Ok(Scorer { bands, scale, offset, transfer, a, numbers: layout.number })
    }

    /// The band numbers, ascending.
    pub fn bands(&self) -> &[i32] {
        &self.numbers
    }

    /// The room level per band in dB(A) into `out` (one per band), and their
    /// energy sum, dB(A).
    pub fn levels(&self, floor: &[Floor], out: &mut [f64]) -> f64 {
        let mut sum = 0.0;
        for (((first, w), (&s, &o)), l) in self.bands.iter().zip(self.scale.iter().zip(&self.offset)).zip(out) {
            let e: f64 = w.iter().zip(&floor[*first..]).map(|(w, x)| w * x.velocity.norm_sqr()).sum();
            let v = e.sqrt() * s;
            *l = level_db(v, VELOCITY_REFERENCE) + o;
            sum += 10f64.powf(*l / 10.0);
        }
        10.0 * sum.log10()
    }

    /// The design's levels against `c`, with the room level per band in
    /// dB(A) into `out` (one per band). The unweighted band level is L_v +
    /// transfer, the weighted one that plus the A-weighting, as
    /// [`crate::levels::room_levels_of`] computes them.
    pub fn verdict(&self, floor: &[Floor], c: &Criterion, out: &mut [f64]) -> Verdict {
        let mut sum = 0.0;
        let mut margin = f64::INFINITY;
        let mut pass = true;
        for (k, ((first, w), l)) in self.bands.iter().zip(out.iter_mut()).enumerate() {
            let e: f64 = w.iter().zip(&floor[*first..]).map(|(w, x)| w * x.velocity.norm_sqr()).sum();
            let lp = level_db(e.sqrt() * self.scale[k], VELOCITY_REFERENCE) + self.transfer[k];
            *l = lp + self.a[k];
            sum += 10f64.powf(*l / 10.0);
            if let Some(&b) = c.bands.get(k) {
                pass &= lp <= b - c.margin;
                margin = margin.min(b - lp);
            }
        }
        let total_dba = 10.0 * sum.log10();
        if let Some(l) = c.dba {
            pass &= total_dba <= l - c.margin;
            margin = margin.min(l - total_dba);
        }
        Verdict { total_dba, margin_db: margin, pass }
    }
}
