//! Axes with exactly the ticks a figure asks for: a log frequency axis, a
//! log and a linear value axis (ticks at 1, 2, 5 × 10^k), and the clipping of
//! curves to an axis' range. Tick labels are written by the `tick_*` styles
//! of [`crate::number`].

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// An axis in plot coordinates (log10 for log axes): its range, labelled ticks
/// and light grid lines.
#[derive(Clone, Debug)]
pub struct Axis {
    pub range: (f64, f64),
    pub ticks: Vec<f64>,
    pub light: Vec<f64>,
}

/// A linear coordinate with exactly our ticks (labels come from the mesh's
/// formatters).
impl Ranged for Axis {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let (a, b) = self.range;
        let t = (value - a) / (b - a);
        limit.0 + ((limit.1 - limit.0) as f64 * t).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.0..self.range.1
    }
}

/// The log frequency axis over `[lo, hi]` Hz: ticks at 1, 2, 5 × 10^k, light
/// lines at every integer × 10^k.
pub fn frequency_axis(lo: f64, hi: f64) -> Axis {
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo / 1.5, lo * 1.5) };
    let inside = |f: f64| f >= lo * (1.0 - 1e-9) && f <= hi * (1.0 + 1e-9);
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mut ticks = vec![];
    let mut light = vec![];
    for k in k0..=k1 {
        let d = 10f64.powi(k);
        for m in 1..10 {
            let f = m as f64 * d;
            if inside(f) {
                light.push(f);
                if matches!(m, 1 | 2 | 5) {
                    ticks.push(f);
                }
            }
        }
    }
    if ticks.len() < 3 {
        ticks = light.clone();
    }
    if ticks.len() < 2 {
        ticks = vec![lo, hi];
    }
    Axis {
        range: (lo.log10(), hi.log10()),
        ticks: ticks.iter().map(|f| f.log10()).collect(),
        light: light.iter().map(|f| f.log10()).collect(),
    }
}

/// Room left above and below the data, as a fraction of its span.
pub const PAD: f64 = 0.03;

/// A log y axis over `[lo, hi]` (positive, at most 12 decades below `hi`),
/// padded a little: ticks at the decades inside (every other past eight), or
/// at 1, 2, 5 × 10^k when fewer than two decades fall inside.
pub fn log_axis(lo: f64, hi: f64) -> Axis {
    let (l, h) = (lo.log10().max(hi.log10() - 12.0), hi.log10());
    let (l, h) = if h - l > 0.05 { (l, h) } else { (l - 0.5, h + 0.5) };
    let pad = PAD * (h - l);
    let (l, h) = (l - pad, h + pad);
    let decades: Vec<i32> = (l.ceil() as i32..=h.floor() as i32).collect();
    let every = if decades.len() > 9 { 2 } else { 1 };
    let top = decades.last().copied().unwrap_or(0);
    let mut ticks: Vec<f64> = decades.iter().filter(|&&k| (top - k) % every == 0).map(|&k| k as f64).collect();
    let mut light = vec![];
    for k in (l.floor() as i32)..=(h.ceil() as i32) {
        for m in 1..10 {
            let e = k as f64 + (m as f64).log10();
            if e >= l && e <= h {
                if decades.len() < 2 && matches!(m, 1 | 2 | 5) && !ticks.contains(&e) {
                    ticks.push(e);
                }
                if decades.len() <= 3 && m > 1 {
                    light.push(e);
                }
            }
        }
    }
    if ticks.len() < 2 {
        ticks = light.clone();
    }
    ticks.sort_by(f64::total_cmp);
    Axis { range: (l, h), ticks, light }
}

/// A linear axis over `[lo, hi]`, padded a little, with ticks every
/// 1, 2, 5 × 10^k and light lines halfway.
pub fn linear_axis(lo: f64, hi: f64) -> Axis {
    let (lo, hi) = if hi - lo > 1e-9 { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
    let pad = PAD * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    // The finest 1, 2, 5 × 10^k step that gives at most eleven ticks.
    let raw = (hi - lo) / 11.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|&s| s >= raw).unwrap_or(10.0 * mag);
    let (a, b) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    let ticks: Vec<f64> = (a..=b).map(|i| i as f64 * step).collect();
    let light = if ticks.len() <= 7 {
        (a - 1..=b).map(|i| (i as f64 + 0.5) * step).filter(|v| (lo..=hi).contains(v)).collect()
    } else {
        vec![]
    };
    Axis { range: (lo, hi), ticks, light }
}

/// Split a polyline (plot coordinates) into the pieces inside `y ∈ [lo, hi]`,
/// breaking at non-finite points and cutting where it leaves the range.
pub fn clip_polyline(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let mut pieces = vec![];
    let mut cur: Vec<(f64, f64)> = vec![];
    let inside = |y: f64| (lo..=hi).contains(&y);
    let mut prev: Option<(f64, f64)> = None;
    for &(x, y) in points {
        if !(x.is_finite() && y.is_finite()) {
            if cur.len() > 1 {
                pieces.push(std::mem::take(&mut cur));
            }
            cur.clear();
            prev = None;
            continue;
        }
        if let Some((px, py)) = prev {
            let cross = |yb: f64| (px + (x - px) * (yb - py) / (y - py), yb);
            match (inside(py), inside(y)) {
                (true, true) => cur.push((x, y)),
                (true, false) => {
                    cur.push(cross(if y > hi { hi } else { lo }));
                    if cur.len() > 1 {
                        pieces.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                }
                (false, true) => {
                    cur.push(cross(if py > hi { hi } else { lo }));
                    cur.push((x, y));
                }
                (false, false) => {
                    // Crossing the whole range from one side to the other.
                    if (py < lo && y > hi) || (py > hi && y < lo) {
                        let (a, b) = if py < lo { (lo, hi) } else { (hi, lo) };
                        pieces.push(vec![cross(a), cross(b)]);
                    }
                }
            }
        } else if inside(y) {
            cur.push((x, y));
        }
        prev = Some((x, y));
    }
    if cur.len() > 1 {
        pieces.push(cur);
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::number::tick_frequency;

    #[test]
    fn frequency_ticks_are_1_2_5() {
        let a = frequency_axis(10.0, 500.0);
        let labels: Vec<String> = a.ticks.iter().map(|&t| tick_frequency(t)).collect();
        assert_eq!(labels, ["10", "20", "50", "100", "200", "500"]);
        let a = frequency_axis(1.0, 500.0);
        assert_eq!(tick_frequency(a.ticks[0]), "1");
        assert_eq!(a.ticks.len(), 9);
    }

    #[test]
    fn clipping_cuts_at_the_range() {
        let pieces =
            clip_polyline(&[(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, f64::NAN), (4.0, 0.5), (5.0, 0.5)], -1.0, 1.0);
        assert_eq!(pieces.len(), 3);
        assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0)]);
        assert_eq!(pieces[2], vec![(4.0, 0.5), (5.0, 0.5)]);
    }

    #[test]
    fn linear_axis_steps() {
        let a = linear_axis(-9.6, 39.5);
        assert!(a.range.0 < -9.6 && a.range.1 > 39.5);
        assert_eq!(a.ticks, [-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]);
        let a = log_axis(2e-5, 1.2);
        assert_eq!(a.ticks, [-4.0, -3.0, -2.0, -1.0, 0.0]);
        let a = log_axis(0.3, 0.9);
        assert!(a.ticks.len() >= 2, "{:?}", a.ticks);
    }
}
