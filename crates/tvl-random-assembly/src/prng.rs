//! A small, documented, seedable pseudo-random generator: SplitMix64 for the
//! bits, Box–Muller for normal deviates, and a mean-one lognormal factor with a
//! given coefficient of variation.
//!
//! Everything here is a pure function of its seed: no global state, no
//! thread-local state, no dependence on the platform (only IEEE-754 double
//! arithmetic and the `ln`, `sqrt`, `sin`, `cos`, `exp` of the Rust standard
//! library, which are the platform's libm — the same machine and build give the
//! same bits on every call and thread).

use std::f64::consts::TAU;

/// SplitMix64 (G. L. Steele, D. Lea, C. H. Flood, *Fast splittable
/// pseudorandom number generators*, OOPSLA 2014; the constants of S. Vigna's
/// reference `splitmix64.c`): a 64-bit state advanced by the golden-ratio
/// increment 0x9E3779B97F4A7C15 and passed through a variant of the MurmurHash3
/// finaliser. Period 2⁶⁴, every state (including 0) is a valid seed, and it
/// passes BigCrush — ample for drawing a few thousand subsystem properties.
///
/// ```
/// use tvl_random_assembly::prng::SplitMix64;
/// let mut g = SplitMix64::new(1234567);
/// assert_eq!(g.next_u64(), 6457827717110365317); // the published reference values
/// assert_eq!(g.next_u64(), 3203168211198807973);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub const fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform deviate in (0, 1]: the top 53 bits, plus one, times 2⁻⁵³.
    /// Never 0, so its logarithm is finite.
    pub fn next_open_unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Two independent standard normal deviates (Box–Muller: r = √(−2 ln u₁),
    /// θ = 2π u₂, (r cos θ, r sin θ)).
    pub fn next_normal_pair(&mut self) -> (f64, f64) {
        let u1 = self.next_open_unit();
        let u2 = self.next_open_unit();
        let r = (-2.0 * u1.ln()).sqrt();
        let theta = TAU * u2;
        (r * theta.cos(), r * theta.sin())
    }
}

/// The parameters (μ, σ) of ln X for a lognormal X with mean 1 and
/// coefficient of variation `cov`: σ² = ln(1 + cov²), μ = −σ²/2.
pub fn lognormal_params(cov: f64) -> (f64, f64) {
    let s2 = (cov * cov).ln_1p();
    (-0.5 * s2, s2.sqrt())
}

/// The lognormal factor exp(μ + σ z) of a standard normal deviate `z`: mean 1,
/// coefficient of variation `cov`, always > 0; exactly 1 for `cov = 0`.
pub fn lognormal_factor(z: f64, cov: f64) -> f64 {
    let (mu, sigma) = lognormal_params(cov);
    sigma.mul_add(z, mu).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_vector() {
        // seed 1234567, the first five outputs of the reference implementation
        let mut g = SplitMix64::new(1234567);
        let want =
            [6457827717110365317, 3203168211198807973, 9817491932198370423, 4593380528125082431, 16408922859458223821];
        for w in want {
            assert_eq!(g.next_u64(), w);
        }
    }

    #[test]
    fn uniforms_are_in_the_half_open_unit_interval() {
        let mut g = SplitMix64::new(0);
        for _ in 0..100_000 {
            let u = g.next_open_unit();
            assert!(u > 0.0 && u <= 1.0);
        }
    }

    #[test]
    fn normals_have_mean_0_and_variance_1() {
        let mut g = SplitMix64::new(42);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n / 2 {
            let (a, b) = g.next_normal_pair();
            s1 += a + b;
            s2 += a * a + b * b;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        // standard errors: 1/√n ≈ 0.0022 and √(2/n) ≈ 0.0032
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
    }

    #[test]
    fn lognormal_factors_have_mean_1_and_the_requested_cov() {
        assert_eq!(lognormal_factor(1.7, 0.0), 1.0);
        for cov in [0.05, 0.2, 0.5] {
            let mut g = SplitMix64::new(7);
            let n = 200_000;
            let (mut s1, mut s2) = (0.0, 0.0);
            for _ in 0..n / 2 {
                let (a, b) = g.next_normal_pair();
                for x in [lognormal_factor(a, cov), lognormal_factor(b, cov)] {
                    assert!(x > 0.0);
                    s1 += x;
                    s2 += x * x;
                }
            }
            let mean = s1 / n as f64;
            let c = (s2 / n as f64 - mean * mean).sqrt() / mean;
            assert!((mean - 1.0).abs() < 0.005, "cov {cov}: mean {mean}");
            assert!((c - cov).abs() < 0.03 * cov, "cov {cov}: sample cov {c}");
        }
    }
}
