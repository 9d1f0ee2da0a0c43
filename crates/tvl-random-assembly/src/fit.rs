//! The apparent damping of a response: the damping ratio of the single
//! degree-of-freedom (SDOF) system whose resonance looks the same (the
//! paper's Fig. 4(d)).
//!
//! The reference is the hysteretic SDOF transfer function
//!
//! ```text
//!   H(ω) = a / (b − ω²),   b = ω₀² (1 + iη),   η = 2ξ
//! ```
//!
//! which is exactly the transfer stiffness K12 of one eq. (1) subsystem
//! (a = −k*²/m, b = 2k*/m). Two estimators, both exact for that H:
//!
//! - [`half_power`]: from the magnitude alone. |H|⁻² is a parabola in ω²
//!   with its vertex at ω₀² and the half-power points at ω₀²(1 ± η), so
//!   η = (ω₊² − ω₋²)/(ω₊² + ω₋²); when there is no lower half-power point
//!   (η ≥ 1, or a broad response) η = ω₊²/ω₀² − 1 from the upper one.
//! - [`least_squares`]: a complex curve fit of a and b to the samples, by
//!   Levy's linearisation H·(b − ω²) = a refined with Sanathanan–Koerner
//!   iterations (weights 1/|b − ω²|², the previous b), which converge to the
//!   output-error fit min Σ|H − a/(b − ω²)|².
//!
//! [`apparent_damping`] applies both to the transfer stiffness K12 of an
//! assembly of subsystems.

use std::fmt;

use tvl_plugin::Complex;

use crate::assembly::{self, Subsystem};

/// An equivalent SDOF system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdofFit {
    /// The apparent damping ratio ξ = η/2.
    pub damping: f64,
    /// The resonance ω₀, rad/s.
    pub resonance: f64,
}

/// Why a response could not be fitted.
#[derive(Debug, Clone, PartialEq)]
pub enum FitError {
    /// Fewer than three samples, or `omega` and the response of different lengths.
    TooFewSamples,
    /// A sample is not finite, or a frequency not positive and increasing.
    BadSample { index: usize },
    /// The largest magnitude is at an end of the grid: no resonance inside it.
    PeakAtEdge,
    /// The response never falls to half power above its peak.
    NoHalfPowerPoint,
    /// The least-squares system is singular, or gave no resonance (Re b ≤ 0).
    Degenerate,
    /// The assembly is empty or massless: it has no resonance.
    NoResonance,
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitError::TooFewSamples => write!(f, "need at least three samples, as many frequencies as values"),
            FitError::BadSample { index } => {
                write!(f, "sample {index} is not finite, or its frequency is not positive and increasing")
            }
            FitError::PeakAtEdge => write!(f, "the peak is at an end of the frequency grid: widen the grid"),
            FitError::NoHalfPowerPoint => write!(f, "the response does not fall to half power above its peak"),
            FitError::Degenerate => write!(f, "the least-squares fit is degenerate"),
            FitError::NoResonance => write!(f, "the assembly has no resonance (no subsystems, or no mass)"),
        }
    }
}

impl std::error::Error for FitError {}

fn check_grid(omega: &[f64], len: usize) -> Result<(), FitError> {
    if omega.len() != len || len < 3 {
        return Err(FitError::TooFewSamples);
    }
    for (i, w) in omega.iter().enumerate() {
        if !(w.is_finite() && *w > 0.0) || (i > 0 && *w <= omega[i - 1]) {
            return Err(FitError::BadSample { index: i });
        }
    }
    Ok(())
}

/// The vertex (x, y) of the parabola through three points, if it opens upward.
fn vertex(p: [(f64, f64); 3]) -> Option<(f64, f64)> {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let d1 = (y1 - y0) / (x1 - x0);
    let d2 = ((y2 - y1) / (x2 - x1) - d1) / (x2 - x0);
    if d2.is_nan() || d2 <= 0.0 {
        return None;
    }
    // y = y0 + d1 (x − x0) + d2 (x − x0)(x − x1); y' = 0
    let x = 0.5 * (x0 + x1 - d1 / d2);
    let y = y0 + d1 * (x - x0) + d2 * (x - x0) * (x - x1);
    Some((x, y))
}

/// Where the parabola through three points (or, failing that, the chord from
/// `a` to `b`) takes the value `level`, for `level` between the values at
/// `a` and `b` (two of the three points, adjacent).
fn crossing(p: [(f64, f64); 3], a: usize, b: usize, level: f64) -> f64 {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let (xa, ya, xb, yb) = (p[a].0, p[a].1, p[b].0, p[b].1);
    let linear = xa + (level - ya) * (xb - xa) / (yb - ya);
    let d1 = (y1 - y0) / (x1 - x0);
    let d2 = ((y2 - y1) / (x2 - x1) - d1) / (x2 - x0);
    // y0 − level + d1 t + d2 t (t − (x1 − x0)) = 0 with t = x − x0
    let (qa, qb, qc) = (d2, d1 - d2 * (x1 - x0), y0 - level);
    if qa == 0.0 {
        return linear;
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return linear;
    }
    let (lo, hi) = (xa.min(xb), xa.max(xb));
    let s = disc.sqrt();
    // the numerically stable pair of roots
    let q = -0.5 * (qb + qb.signum() * s);
    let roots = [q / qa, if q != 0.0 { qc / q } else { f64::NAN }];
    let slack = 1e-12 * (hi - lo);
    roots.into_iter().map(|t| x0 + t).find(|x| *x >= lo - slack && *x <= hi + slack).unwrap_or(linear)
}

/// The equivalent SDOF damping from the half-power bandwidth of a sampled
/// magnitude |H(ω)| (ω in rad/s, increasing; any positive scale of |H|).
///
/// The peak is the largest sample, refined by the parabola of |H|⁻² in ω²
/// through it and its neighbours; each half-power point by the parabola
/// through the three samples around the crossing. For the hysteretic SDOF
/// system both parabolas are exact, so its damping comes back to rounding.
pub fn half_power(omega: &[f64], magnitude: &[f64]) -> Result<SdofFit, FitError> {
    check_grid(omega, magnitude.len())?;
    if let Some(i) = magnitude.iter().position(|m| !(m.is_finite() && *m > 0.0)) {
        return Err(FitError::BadSample { index: i });
    }
    let x: Vec<f64> = omega.iter().map(|w| w * w).collect();
    let g: Vec<f64> = magnitude.iter().map(|m| 1.0 / (m * m)).collect();
    let pt = |i: usize| (x[i], g[i]);
    let p = (0..g.len()).fold(0, |best, i| if g[i] < g[best] { i } else { best });
    if p == 0 || p == g.len() - 1 {
        return Err(FitError::PeakAtEdge);
    }
    let (x0, g0) = vertex([pt(p - 1), pt(p), pt(p + 1)]).unwrap_or((x[p], g[p]));
    let level = 2.0 * g0;
    // the three points around the crossing between i and i + 1 (within the grid)
    let around = |i: usize| -> ([(f64, f64); 3], usize, usize) {
        if i + 2 < g.len() {
            ([pt(i), pt(i + 1), pt(i + 2)], 0, 1)
        } else {
            ([pt(i - 1), pt(i), pt(i + 1)], 1, 2)
        }
    };
    let upper = (p..g.len() - 1).find(|&i| g[i] < level && g[i + 1] >= level).map(|i| {
        let (pts, a, b) = around(i);
        crossing(pts, a, b, level)
    });
    let lower = (1..=p).rev().find(|&i| g[i] < level && g[i - 1] >= level).map(|i| {
        let (pts, a, b) = around(i - 1);
        crossing(pts, a, b, level)
    });
    let eta = match (lower, upper) {
        (Some(lo), Some(hi)) => (hi - lo) / (hi + lo),
        (None, Some(hi)) => hi / x0 - 1.0,
        (_, None) => return Err(FitError::NoHalfPowerPoint),
    };
    Ok(SdofFit { damping: 0.5 * eta, resonance: x0.sqrt() })
}

/// The equivalent SDOF damping from a complex least-squares fit of
/// H(ω) ≈ a/(b − ω²) to samples of a transfer function (ω in rad/s).
pub fn least_squares(omega: &[f64], h: &[Complex]) -> Result<SdofFit, FitError> {
    check_grid(omega, h.len())?;
    if let Some(i) = h.iter().position(|z| !z.is_finite()) {
        return Err(FitError::BadSample { index: i });
    }
    // Levy: minimise Σ w |H b − a − H ω²|² over (b, a); then reweight.
    let mut b_prev: Option<Complex> = None;
    let mut b = Complex::ZERO;
    for _ in 0..50 {
        let (mut a11, mut a12, mut a22) = (0.0, Complex::ZERO, 0.0);
        let (mut r1, mut r2) = (Complex::ZERO, Complex::ZERO);
        for (&w, &hj) in omega.iter().zip(h) {
            let x = w * w;
            let wt = match b_prev {
                None => 1.0,
                Some(bp) => {
                    let d = bp - x;
                    1.0 / (d.re * d.re + d.im * d.im)
                }
            };
            let y = hj * x;
            a11 += wt * (hj.re * hj.re + hj.im * hj.im);
            a12 = a12 - hj.conj() * wt;
            a22 += wt;
            r1 = r1 + hj.conj() * y * wt;
            r2 = r2 - y * wt;
        }
        // [[a11, a12], [conj a12, a22]] [b, a] = [r1, r2]
        let a21 = a12.conj();
        let det = Complex::real(a11 * a22) - a12 * a21;
        if det.abs() == 0.0 || !det.is_finite() {
            return Err(FitError::Degenerate);
        }
        b = (r1 * a22 - a12 * r2) / det;
        if !b.is_finite() {
            return Err(FitError::Degenerate);
        }
        let done = b_prev.is_some_and(|bp| (b - bp).abs() <= 1e-14 * b.abs());
        b_prev = Some(b);
        if done {
            break;
        }
    }
    if b.re.is_nan() || b.re <= 0.0 {
        return Err(FitError::Degenerate);
    }
    Ok(SdofFit { damping: 0.5 * b.im / b.re, resonance: b.re.sqrt() })
}

/// The apparent damping of an assembly, from both estimators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApparentDamping {
    pub half_power: SdofFit,
    pub least_squares: SdofFit,
}

/// Samples per decade of the grid [`apparent_damping`] evaluates on.
pub const SAMPLES_PER_DECADE: usize = 4000;

/// The apparent damping of subsystems in parallel: both estimators applied to
/// their transfer stiffness K12(ω) — the force they pass to a rigid base per
/// unit displacement of their top, the "load transfer" of the paper — on a
/// geometric grid from 1/20 to 5 times the blocked resonance of the mean
/// subsystem, [`SAMPLES_PER_DECADE`] points per decade.
///
/// For one subsystem (or identical ones) both give back its `damp`.
pub fn apparent_damping(subsystems: &[Subsystem]) -> Result<ApparentDamping, FitError> {
    let mean = assembly::mean(subsystems);
    let w0 = mean.blocked_resonance();
    if subsystems.is_empty() || !(w0.is_finite() && w0 > 0.0) {
        return Err(FitError::NoResonance);
    }
    let (lo, hi) = (w0 / 20.0, w0 * 5.0);
    let count = ((hi / lo).log10() * SAMPLES_PER_DECADE as f64).ceil() as usize + 1;
    let omega: Vec<f64> = (0..count).map(|i| lo * (hi / lo).powf(i as f64 / (count - 1) as f64)).collect();
    let h: Vec<Complex> = omega.iter().map(|&w| assembly::stiffness(subsystems, w).k12).collect();
    let magnitude: Vec<f64> = h.iter().map(|z| z.abs()).collect();
    Ok(ApparentDamping { half_power: half_power(&omega, &magnitude)?, least_squares: least_squares(&omega, &h)? })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sdof(w0: f64, xi: f64, omega: &[f64]) -> Vec<Complex> {
        let b = Complex::new(w0 * w0, 2.0 * xi * w0 * w0);
        omega.iter().map(|w| Complex::new(3.0, -1.0) / (b - w * w)).collect()
    }

    fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect()
    }

    #[test]
    fn both_estimators_are_exact_for_the_hysteretic_sdof_system() {
        for xi in [0.005, 0.02, 0.15, 0.4, 0.6] {
            let omega = grid(10.0, 400.0, 1501);
            let h = sdof(100.0, xi, &omega);
            let mag: Vec<f64> = h.iter().map(|z| z.abs()).collect();
            let hp = half_power(&omega, &mag).unwrap();
            assert!((hp.damping - xi).abs() < 1e-9 * xi.max(0.1), "ξ = {xi}: {hp:?}");
            assert!((hp.resonance - 100.0).abs() < 1e-9, "ξ = {xi}: {hp:?}");
            let ls = least_squares(&omega, &h).unwrap();
            assert!((ls.damping - xi).abs() < 1e-12, "ξ = {xi}: {ls:?}");
            assert!((ls.resonance - 100.0).abs() < 1e-10, "ξ = {xi}: {ls:?}");
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let omega = grid(1.0, 10.0, 5);
        assert_eq!(half_power(&omega[..2], &[1.0, 2.0]), Err(FitError::TooFewSamples));
        assert_eq!(half_power(&omega, &[1.0, 2.0, 3.0, 4.0, 5.0]), Err(FitError::PeakAtEdge));
        assert_eq!(half_power(&omega, &[1.0, 2.0, 3.0, 2.9, 2.8]), Err(FitError::NoHalfPowerPoint));
        assert_eq!(half_power(&omega, &[1.0, f64::NAN, 3.0, 2.9, 2.8]), Err(FitError::BadSample { index: 1 }));
        let back = [1.0, 3.0, 2.0, 4.0, 5.0];
        assert_eq!(half_power(&back, &[1.0; 5]), Err(FitError::BadSample { index: 2 }));
        assert_eq!(apparent_damping(&[]), Err(FitError::NoResonance));
        assert_eq!(apparent_damping(&[Subsystem { k: 1.0, m: 0.0, damp: 0.1 }]), Err(FitError::NoResonance));
    }
}
