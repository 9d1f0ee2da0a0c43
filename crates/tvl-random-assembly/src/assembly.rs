//! The randomised spring–mass–spring assembly of the paper's §3.2 (Fig. 4(b)):
//! a granular layer as `n` parallel load paths, each two springs in series
//! around a mass (eq. (1)), with stiffnesses and masses drawn at random.
//!
//! ```text
//!   top node  ──┬──────────┬── … ──┬──
//!               k₁         k₂      kₙ        each subsystem i, eq. (1):
//!               m₁         m₂      mₙ          Kᵢ = kᵢ*/(2kᵢ* − mᵢω²) ·
//!               k₁         k₂      kₙ               [[kᵢ* − mᵢω², −kᵢ*], [−kᵢ*, kᵢ* − mᵢω²]]
//!   bottom node ┴──────────┴── … ──┴──        kᵢ* = kᵢ (1 + 2iξ)
//!
//!   the layer:  K = Σᵢ Kᵢ   (elements in parallel between the same two nodes)
//! ```
//!
//! The random factors are a pure function of `(seed, n, cov)` ([`factors`]):
//! the same arguments give the same subsystems, bit for bit, on every call and
//! every thread.

use tvl_plugin::{Complex, DynamicStiffness};

use crate::prng::{lognormal_factor, SplitMix64};

/// One load path: two equal springs of stiffness `k` (N/m each) in series
/// around a mass `m` (kg), both springs with the hysteretic damping ratio
/// `damp`, k* = k(1 + 2iξ). Its static stiffness is k/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subsystem {
    /// The stiffness of each of the two springs, N/m.
    pub k: f64,
    /// The mass between them, kg.
    pub m: f64,
    /// The damping ratio ξ of the springs.
    pub damp: f64,
}

impl Subsystem {
    /// The mean subsystem of a layer of Young's modulus `e`, density `rho`,
    /// thickness `thickness` and loaded area `area`, split into `n` equal
    /// load paths: the layer's static stiffness E·A/h and mass ρ·h·A shared
    /// equally, so each path has springs kᵢ = 2·E·A/(h·n) (two in series give
    /// E·A/(h·n)) and mass mᵢ = ρ·h·A/n.
    pub fn mean_of_layer(e: f64, rho: f64, thickness: f64, area: f64, n: usize, damp: f64) -> Subsystem {
        let n = n as f64;
        Subsystem { k: 2.0 * e * area / (thickness * n), m: rho * thickness * area / n, damp }
    }

    /// The static stiffness k/2 of the two springs in series, N/m.
    pub fn static_stiffness(&self) -> f64 {
        0.5 * self.k
    }

    /// The blocked resonance √(2k/m), rad/s: the mass between its two springs
    /// with both ends held — where the load path carries most force (the
    /// pole of eq. (1)). Infinite for a massless path.
    pub fn blocked_resonance(&self) -> f64 {
        (2.0 * self.k / self.m).sqrt()
    }

    /// Eq. (1): `k*/(2k* − mω²) · [[k* − mω², −k*], [−k*, k* − mω²]]`.
    /// Not finite only for `damp = 0` exactly at the blocked resonance.
    pub fn stiffness(&self, omega: f64) -> DynamicStiffness {
        let (k11, k12) = self.entries(omega);
        DynamicStiffness::symmetric(k11, k12, k11)
    }

    /// (K11 = K22, K12 = K21) of eq. (1).
    #[inline]
    fn entries(&self, omega: f64) -> (Complex, Complex) {
        let ks = Complex::new(self.k, 2.0 * self.k * self.damp);
        let mw2 = self.m * omega * omega;
        let a = ks / (ks * 2.0 - mw2);
        (a * (ks - mw2), -(a * ks))
    }
}

/// The `n` random factors (stiffness factor, mass factor) of subsystems
/// `0..n`, a pure function of `(seed, n, cov)`.
///
/// Subsystem i takes the i-th pair of standard normals (z_k, z_m) of the
/// Box–Muller stream of [`SplitMix64::new(seed)`](SplitMix64) and turns each
/// into a lognormal factor of mean 1 and coefficient of variation `cov`
/// (independent stiffness and mass, always > 0). The factors of each column
/// are then divided by their sample mean, so that the assembly keeps the
/// layer's static stiffness and mass *exactly* and the randomness only
/// redistributes them among the load paths. Consequences: `cov = 0` gives
/// factors of exactly 1, `n = 1` gives the mean subsystem whatever `cov`, and
/// the sample coefficient of variation is a little below `cov` for small `n`.
pub fn factors(n: usize, cov: f64, seed: u64) -> Vec<(f64, f64)> {
    let mut g = SplitMix64::new(seed);
    let mut out: Vec<(f64, f64)> = (0..n)
        .map(|_| {
            let (zk, zm) = g.next_normal_pair();
            (lognormal_factor(zk, cov), lognormal_factor(zm, cov))
        })
        .collect();
    let (sk, sm) = out.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mk, mm) = (sk / n as f64, sm / n as f64);
    for (x, y) in &mut out {
        *x /= mk;
        *y /= mm;
    }
    out
}

/// `n` subsystems scattered around `mean`: the stiffness and mass of
/// subsystem i are `mean.k · fₖ,ᵢ` and `mean.m · fₘ,ᵢ` with the [`factors`]
/// of `(seed, n, cov)`; all share `mean.damp`.
pub fn assemble(mean: Subsystem, n: usize, cov: f64, seed: u64) -> Vec<Subsystem> {
    factors(n, cov, seed)
        .into_iter()
        .map(|(fk, fm)| Subsystem { k: mean.k * fk, m: mean.m * fm, damp: mean.damp })
        .collect()
}

/// The dynamic stiffness of subsystems in parallel between the same two
/// nodes: the sum of their eq. (1) matrices. Symmetric by construction
/// (K21 = K12 and K22 = K11 exactly).
pub fn stiffness(subsystems: &[Subsystem], omega: f64) -> DynamicStiffness {
    stiffness_of(subsystems.iter().copied(), omega)
}

/// [`stiffness`] of any sequence of subsystems.
pub fn stiffness_of(subsystems: impl IntoIterator<Item = Subsystem>, omega: f64) -> DynamicStiffness {
    let (k11, k12) = subsystems.into_iter().fold((Complex::ZERO, Complex::ZERO), |(a, b), s| {
        let (k11, k12) = s.entries(omega);
        (a + k11, b + k12)
    });
    DynamicStiffness::symmetric(k11, k12, k11)
}

/// The single subsystem of the totals: springs Σkᵢ, mass Σmᵢ (the damping of
/// the first). For identical subsystems its stiffness equals their sum.
pub fn total(subsystems: &[Subsystem]) -> Subsystem {
    let (k, m) = subsystems.iter().fold((0.0, 0.0), |(k, m), s| (k + s.k, m + s.m));
    Subsystem { k, m, damp: subsystems.first().map_or(0.0, |s| s.damp) }
}

/// The mean subsystem (Σkᵢ/n, Σmᵢ/n, the damping of the first).
pub fn mean(subsystems: &[Subsystem]) -> Subsystem {
    let t = total(subsystems);
    let n = subsystems.len().max(1) as f64;
    Subsystem { k: t.k / n, m: t.m / n, damp: t.damp }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_are_normalised_and_exact_for_zero_cov() {
        for (i, &(a, b)) in factors(50, 0.0, 9).iter().enumerate() {
            assert!(a == 1.0 && b == 1.0, "{i}: {a} {b}");
        }
        assert_eq!(factors(1, 0.4, 3), vec![(1.0, 1.0)]);
        let f = factors(1000, 0.3, 5);
        let (sk, sm) = f.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
        assert!((sk - 1000.0).abs() < 1e-9 && (sm - 1000.0).abs() < 1e-9);
        // the first subsystems do not depend on n (before normalising)
        let a = factors(10, 0.3, 5);
        let b = factors(20, 0.3, 5);
        let ratio = a[0].0 / b[0].0;
        for i in 0..10 {
            assert!((a[i].0 / b[i].0 - ratio).abs() < 1e-12);
        }
    }

    #[test]
    fn a_massless_subsystem_is_the_two_springs_in_series() {
        let s = Subsystem { k: 2e8, m: 0.0, damp: 0.1 };
        let k = s.stiffness(1234.0);
        let half = Complex::new(1e8, 2e7);
        assert!((k.k11 - half).abs() < 1e-6 && (k.k12 + half).abs() < 1e-6, "{k:?}");
    }
}
