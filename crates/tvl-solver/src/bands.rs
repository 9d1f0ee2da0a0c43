//! Third-octave band values (docs/model.md, "Third-octave bands"): the RMS of a spectrum's magnitude over
//! the grid points inside each band, and levels in dB.

use std::ops::Range;

use num_complex::Complex64;
use tvl_parser::ir::Bands;

/// Reference of force levels, N.
pub const FORCE_REFERENCE: f64 = 1.0;
/// Reference of velocity levels, m/s.
pub const VELOCITY_REFERENCE: f64 = 1e-9;

/// 20 lg(x / reference).
pub fn level_db(x: f64, reference: f64) -> f64 {
    20.0 * (x / reference).log10()
}

/// The indices of the grid points of band `n` (lower ≤ f < upper, edges from
/// [`Bands::edges`]). `frequencies` ascending (every grid is) makes this a
/// binary search; otherwise the points must be contiguous.
pub fn band_range(frequencies: &[f64], n: i32) -> Option<Range<usize>> {
    band_range_in(frequencies, frequencies.is_sorted(), n)
}

fn band_range_in(frequencies: &[f64], sorted: bool, n: i32) -> Option<Range<usize>> {
    let (lo, hi) = Bands::edges(n);
    let range = if sorted {
        frequencies.partition_point(|&f| f < lo)..frequencies.partition_point(|&f| f < hi)
    } else {
        let first = frequencies.iter().position(|&f| lo <= f && f < hi)?;
        let last = frequencies.iter().rposition(|&f| lo <= f && f < hi)?;
        if frequencies[first..=last].iter().any(|&f| !(lo <= f && f < hi)) {
            return None;
        }
        first..last + 1
    };
    (!range.is_empty()).then_some(range)
}

/// The RMS of |x| over `range`: √(mean |x|²).
pub fn rms(values: &[Complex64], range: Range<usize>) -> f64 {
    let v = &values[range];
    (v.iter().map(|x| x.norm_sqr()).sum::<f64>() / v.len() as f64).sqrt()
}

/// Band numbers, their nominal labels and the grid points in each.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLayout {
    /// Band numbers n (exact centre 10^(n/10) Hz).
    pub number: Vec<i32>,
    /// Nominal labels (20, 25, 31.5, …), Hz.
    pub nominal_hz: Vec<f64>,
    /// Indices of the grid points inside each band.
    pub points: Vec<Range<usize>>,
}

impl BandLayout {
    /// The layout of `bands` on the grid; `Err(n)` names the first band holding
    /// no grid point.
    pub fn new(bands: &Bands, frequencies: &[f64]) -> Result<BandLayout, i32> {
        let mut layout = BandLayout { number: vec![], nominal_hz: vec![], points: vec![] };
        let sorted = frequencies.is_sorted();
        for n in bands.numbers() {
            layout.points.push(band_range_in(frequencies, sorted, n).ok_or(n)?);
            layout.number.push(n);
            layout.nominal_hz.push(Bands::nominal(n));
        }
        Ok(layout)
    }

    /// The band RMS of a spectrum on this layout.
    pub fn rms(&self, values: &[Complex64]) -> Vec<f64> {
        self.points.iter().map(|r| rms(values, r.clone())).collect()
    }
}
