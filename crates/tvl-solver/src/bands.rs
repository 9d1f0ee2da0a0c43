//! Third-octave band values (docs/model.md, "Third-octave bands"): the mean
//! energy of a spectrum over each band, (1/(f_u − f_l))·∫|x|² df, estimated on
//! the grid with every point weighted by its share of the frequency axis, and
//! levels in dB.
//!
//! A grid point's *cell* runs from the midpoint with its lower neighbour to the
//! midpoint with its upper neighbour; the first cell starts at the grid's first
//! frequency and the last ends at its last. The cells tile the grid's span
//! without gap or overlap, whatever the spacing, so a finer grid of any kind
//! converges to the same band integral. A point's weight in a band is the
//! length of its cell inside the band, divided by the length of the band the
//! grid covers (the whole band, unless the grid starts or ends inside it: then
//! the value is the mean over the covered part).

use std::ops::Range;

use num_complex::Complex64;
use tvl_ir::Bands;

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

/// The cell of grid point `i` of an ascending grid of `len` points given by
/// `f`: from the midpoint with point i − 1 (or f(0)) to the midpoint with
/// point i + 1 (or f(len − 1)), Hz.
pub fn cell(f: impl Fn(usize) -> f64, len: usize, i: usize) -> (f64, f64) {
    let fi = f(i);
    let a = if i == 0 { fi } else { 0.5 * (f(i - 1) + fi) };
    let b = if i + 1 >= len { fi } else { 0.5 * (fi + f(i + 1)) };
    (a, b)
}

/// The length of `cell` inside the band `(lo, hi)`, Hz (0 when apart).
pub fn share(cell: (f64, f64), lo: f64, hi: f64) -> f64 {
    (cell.1.min(hi) - cell.0.max(lo)).max(0.0)
}

/// The part of band `n` the grid from `first` to `last` Hz covers, `(lo, hi)`
/// (`lo ≥ hi` when the grid misses the band).
pub fn covered(n: i32, first: f64, last: f64) -> (f64, f64) {
    let (lo, hi) = Bands::edges(n);
    (lo.max(first), hi.min(last))
}

/// One band on a grid: the points whose cells reach into it and their weights.
#[derive(Debug, Clone, PartialEq)]
pub struct BandCells {
    /// The grid points whose cells overlap the band (a contiguous range: the
    /// points inside it and at most one neighbour on either side).
    pub points: Range<usize>,
    /// The part of the band the grid covers, Hz.
    pub covered: (f64, f64),
}

impl BandCells {
    /// The cells of band `n` on an ascending grid of `len` points given by `f`;
    /// `inside` are the band's own points (lower ≤ f < upper), not empty.
    fn new(f: &impl Fn(usize) -> f64, len: usize, n: i32, inside: Range<usize>) -> BandCells {
        let (lo, hi) = Bands::edges(n);
        let mut start = inside.start;
        if start > 0 && cell(f, len, start - 1).1 > lo {
            start -= 1;
        }
        let mut end = inside.end;
        if end < len && cell(f, len, end).0 < hi {
            end += 1;
        }
        BandCells { points: start..end, covered: covered(n, f(0), f(len - 1)) }
    }

    /// The weight of grid point `i` (in [`BandCells::points`]): its cell's
    /// length inside the covered band over the covered length. On a degenerate
    /// grid (a single point, no length) every point weighs the same.
    pub fn weight(&self, f: impl Fn(usize) -> f64, len: usize, i: usize) -> f64 {
        let (lo, hi) = self.covered;
        if hi > lo {
            share(cell(f, len, i), lo, hi) / (hi - lo)
        } else {
            1.0 / self.points.len() as f64
        }
    }
}

/// Band numbers, their nominal labels and the grid points in each.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLayout {
    /// Band numbers n (exact centre 10^(n/10) Hz).
    pub number: Vec<i32>,
    /// Nominal labels (20, 25, 31.5, …), Hz.
    pub nominal_hz: Vec<f64>,
    /// Indices of the grid points inside each band (lower ≤ f < upper).
    pub points: Vec<Range<usize>>,
    /// The cells that make each band's value.
    pub cells: Vec<BandCells>,
    /// The weight of each point of each band's [`BandCells::points`], in
    /// order; the weights of a band sum to 1. Empty in a layout made by
    /// [`BandLayout::lean`].
    pub weights: Vec<Vec<f64>>,
}

impl BandLayout {
    /// The layout of `bands` on the grid `frequencies` (ascending); `Err(n)`
    /// names the first band holding no grid point.
    pub fn new(bands: &Bands, frequencies: &[f64]) -> Result<BandLayout, i32> {
        let mut layout = Self::lean(bands, |i| frequencies[i], frequencies.len(), frequencies.is_sorted())?;
        let f = |i: usize| frequencies[i];
        layout.weights = layout
            .cells
            .iter()
            .map(|c| c.points.clone().map(|i| c.weight(f, frequencies.len(), i)).collect())
            .collect();
        Ok(layout)
    }

    /// The layout of `bands` on an ascending grid of `len` points given by `f`,
    /// without the per-point weights (for the streaming path, whose memory must
    /// not grow with the grid).
    pub fn lean(bands: &Bands, f: impl Fn(usize) -> f64, len: usize, sorted: bool) -> Result<BandLayout, i32> {
        let mut layout =
            BandLayout { number: vec![], nominal_hz: vec![], points: vec![], cells: vec![], weights: vec![] };
        for n in bands.numbers() {
            let inside = if sorted {
                let (lo, hi) = Bands::edges(n);
                let r = partition(len, |i| f(i) < lo)..partition(len, |i| f(i) < hi);
                (!r.is_empty()).then_some(r)
            } else {
                let all: Vec<f64> = (0..len).map(&f).collect();
                band_range_in(&all, false, n)
            }
            .ok_or(n)?;
            layout.cells.push(BandCells::new(&f, len, n, inside.clone()));
            layout.points.push(inside);
            layout.number.push(n);
            layout.nominal_hz.push(Bands::nominal(n));
        }
        Ok(layout)
    }

    /// The band RMS of a spectrum on this layout: √(Σ wᵢ|xᵢ|²) per band.
    /// A layout made by [`BandLayout::lean`] has no weights: use
    /// [`BandLayout::rms_on`].
    pub fn rms(&self, values: &[Complex64]) -> Vec<f64> {
        self.cells
            .iter()
            .zip(&self.weights)
            .map(|(c, w)| c.points.clone().zip(w).map(|(i, w)| w * values[i].norm_sqr()).sum::<f64>().sqrt())
            .collect()
    }

    /// As [`BandLayout::rms`], computing the weights from the grid
    /// `frequencies` (for a lean layout).
    pub fn rms_on(&self, frequencies: &[f64], values: &[Complex64]) -> Vec<f64> {
        let f = |i: usize| frequencies[i];
        let len = frequencies.len();
        self.cells
            .iter()
            .map(|c| c.points.clone().map(|i| c.weight(f, len, i) * values[i].norm_sqr()).sum::<f64>().sqrt())
            .collect()
    }
}

/// The first index in 0..len where `below` turns false (it is monotone).
pub fn partition(len: usize, below: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if below(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_tile_the_grid() {
        let f = [10.0, 11.0, 13.0, 17.0, 18.0];
        let cells: Vec<(f64, f64)> = (0..5).map(|i| cell(|j| f[j], 5, i)).collect();
        assert_eq!(cells, [(10.0, 10.5), (10.5, 12.0), (12.0, 15.0), (15.0, 17.5), (17.5, 18.0)]);
    }

    #[test]
    fn weights_sum_to_one_and_reach_one_neighbour() {
        let f: Vec<f64> = (0..200).map(|i| 10.0 + i as f64).collect();
        let layout = BandLayout::new(&Bands { first: 13, last: 20 }, &f).unwrap();
        for (c, w) in layout.cells.iter().zip(&layout.weights) {
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(c.points.len() <= layout.points[0].len() + 20);
        }
        // 20 Hz band, 17.78–22.39 Hz on a 1 Hz grid: points 18 … 22, and 17's
        // cell (16.5–17.5) stays out.
        assert_eq!(layout.points[0], 8..13);
        assert_eq!(layout.cells[0].points, 8..13);
        let (lo, hi) = Bands::edges(13);
        assert!((layout.weights[0][0] - (18.5 - lo) / (hi - lo)).abs() < 1e-15);
        assert!((layout.weights[0][4] - (hi - 21.5) / (hi - lo)).abs() < 1e-15);
    }
}
