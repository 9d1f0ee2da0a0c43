//! Frequency grids and third-octave bands.

/// The frequency grid of a track, Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Grid {
    /// From `start` in equal steps up to and including `stop` (within a relative 1e-9).
    Step { start: f64, stop: f64, step: f64 },
    /// `n` points including both bounds, equally or geometrically (`log`) spaced.
    Points { start: f64, stop: f64, n: usize, log: bool },
}

impl Default for Grid {
    /// The default grid: 10 Hz to 500 Hz in 1 Hz steps.
    fn default() -> Self {
        Grid::Step { start: 10.0, stop: 500.0, step: 1.0 }
    }
}

impl Grid {
    /// Number of points of a step grid, or `None` if it is absurdly large.
    pub fn step_count(start: f64, stop: f64, step: f64) -> Option<usize> {
        let n = ((stop - start) / step * (1.0 + 1e-9)).floor() + 1.0;
        (1.0..1e15).contains(&n).then_some(n as usize)
    }

    pub fn len(&self) -> usize {
        match *self {
            Grid::Step { start, stop, step } => Self::step_count(start, stop, step).unwrap_or(0),
            Grid::Points { n, .. } => n,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The i-th frequency in Hz.
    pub fn frequency(&self, i: usize) -> f64 {
        match *self {
            Grid::Step { start, step, .. } => start + i as f64 * step,
            Grid::Points { start, stop, n, log } => {
                if i + 1 == n {
                    stop
                } else if log {
                    start * (stop / start).powf(i as f64 / (n - 1) as f64)
                } else {
                    start + (stop - start) * i as f64 / (n - 1) as f64
                }
            }
        }
    }

    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.len()).map(|i| self.frequency(i)).collect()
    }

    /// Whether two grids hold the same frequencies (to a relative 1e-9), however
    /// they are written (`step=4Hz` and `points=73` may be one grid).
    pub fn same_points(&self, other: &Grid) -> bool {
        self == other
            || (self.len() == other.len()
                && (0..self.len()).all(|i| {
                    let (a, b) = (self.frequency(i), other.frequency(i));
                    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
                }))
    }
}

/// A range of third-octave bands, by band number n (exact centre 10^(n/10) Hz).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bands {
    pub first: i32,
    pub last: i32,
}

impl Default for Bands {
    /// 20 Hz … 315 Hz, the paper's range.
    fn default() -> Self {
        Bands { first: 13, last: 25 }
    }
}

/// Nominal third-octave labels for one decade (IEC 61260 / ISO 266 preferred numbers).
const NOMINAL_DECADE: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

impl Bands {
    /// Band numbers that may be named: 1 Hz (n = 0) … 20 kHz (n = 43).
    pub const MIN_BAND: i32 = 0;
    pub const MAX_BAND: i32 = 43;

    pub fn numbers(&self) -> impl Iterator<Item = i32> {
        self.first..=self.last
    }

    pub fn len(&self) -> usize {
        (self.last - self.first + 1).max(0) as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Exact centre frequency 10^(n/10) Hz.
    pub fn centre(n: i32) -> f64 {
        10f64.powf(n as f64 / 10.0)
    }

    /// Band edges centre·10^(∓1/20): a grid point f belongs to the band when
    /// lower ≤ f < upper.
    pub fn edges(n: i32) -> (f64, f64) {
        let c = Self::centre(n);
        (c * 10f64.powf(-0.05), c * 10f64.powf(0.05))
    }

    /// The nominal label (10, 12.5, 16, …, 31.5, …).
    pub fn nominal(n: i32) -> f64 {
        let decade = n.div_euclid(10);
        let idx = n.rem_euclid(10) as usize;
        NOMINAL_DECADE[idx] * 10f64.powi(decade)
    }

    /// The band whose nominal label or exact centre is `f` (within 2 %).
    pub fn from_frequency(f: f64) -> Option<i32> {
        if !(f.is_finite() && f > 0.0) {
            return None;
        }
        let n = (10.0 * f.log10()).round() as i32;
        if !(Self::MIN_BAND..=Self::MAX_BAND).contains(&n) {
            return None;
        }
        let close = |x: f64| ((f - x) / x).abs() < 0.02;
        (close(Self::nominal(n)) || close(Self::centre(n))).then_some(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_grid_has_491_points() {
        let g = Grid::default();
        assert_eq!(g.len(), 491);
        assert_eq!(g.frequency(0), 10.0);
        assert_eq!(g.frequency(490), 500.0);
    }

    #[test]
    fn step_grid_includes_upper_bound_within_tolerance() {
        assert_eq!(Grid::Step { start: 0.1, stop: 0.3, step: 0.1 }.len(), 3);
        assert_eq!(Grid::Step { start: 10.0, stop: 15.5, step: 1.0 }.len(), 6);
    }

    #[test]
    fn log_grid_is_geometric_and_ends_exactly() {
        let g = Grid::Points { start: 10.0, stop: 1000.0, n: 3, log: true };
        let f = g.frequencies();
        assert!((f[1] - 100.0).abs() < 1e-9);
        assert_eq!(f[2], 1000.0);
    }

    #[test]
    fn band_labels() {
        let labels: Vec<f64> = (10..=27).map(Bands::nominal).collect();
        assert_eq!(
            labels,
            [
                10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0,
                400.0, 500.0
            ]
        );
        assert_eq!(Bands::from_frequency(315.0), Some(25));
        assert_eq!(Bands::from_frequency(31.5), Some(15));
        assert_eq!(Bands::from_frequency(30.0), None);
        let (lo, hi) = Bands::edges(20);
        assert!((lo - 89.125).abs() < 1e-3 && (hi - 112.20).abs() < 1e-2);
    }
}
