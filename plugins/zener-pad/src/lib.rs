//! Example tvl plugin: `zener_pad`, a frequency-dependent rail pad or
//! under-sleeper pad modelled as a (fractional) Zener solid — the standard
//! linear solid — acting as a massless two-node spring:
//!
//! ```text
//! K(ω) = k∞ − (k∞ − k0) / (1 + (iωτ)^α)          · (1 + 2iξ)
//!      = (k0 + k∞ (iωτ)^α) / (1 + (iωτ)^α)       · (1 + 2iξ)
//! element stiffness = K(ω) · [[1, −1], [−1, 1]]
//! ```
//!
//! k0 is the static stiffness (ω → 0), k∞ the high-frequency stiffness
//! (ω → ∞), τ the relaxation time, α ∈ (0, 1] the order of the fractional
//! derivative (α = 1: the classical three-parameter solid, a spring k0 in
//! parallel with a Maxwell arm of stiffness k∞ − k0 and dashpot (k∞ − k0)τ),
//! ξ an optional frequency-independent (hysteretic) damping ratio on top.
//! The loss factor peaks where (ωτ)^α = √(k0/k∞). See README.md.
//!
//! It depends only on the `tvl-plugin` SDK; it knows nothing of the rest of tvl.

use std::f64::consts::FRAC_PI_2;

use tvl_plugin::{Complex, ComponentKind, Dimension, DynamicStiffness, KindError, Param};

/// The `zener_pad` kind.
pub struct ZenerPad;

impl ComponentKind for ZenerPad {
    const NAME: &'static str = "zener_pad";
    const DOC: &'static str =
        "frequency-dependent pad (fractional Zener solid): stiffness k0 at rest, kinf at high frequency";
    const PARAMS: &'static [Param] = &[
        Param::required("k0", Dimension::STIFFNESS, "static stiffness (ω → 0)").greater_than(0.0),
        Param::required("kinf", Dimension::STIFFNESS, "high-frequency stiffness (ω → ∞), at least k0")
            .greater_than(0.0),
        Param::required("tau", Dimension::TIME, "relaxation time τ").greater_than(0.0),
        Param::optional(
            "alpha",
            Dimension::DIMENSIONLESS,
            1.0,
            "order of the fractional derivative (1: classical standard linear solid)",
        )
        .greater_than(0.0)
        .at_most(1.0),
        Param::optional("damp", Dimension::DIMENSIONLESS, 0.0, "extra hysteretic damping ratio ξ, K·(1 + 2iξ)")
            .at_least(0.0)
            .less_than(1.0),
    ];

    fn stiffness(values: &[f64], omega: f64, _area: f64, _depth: f64) -> Result<DynamicStiffness, KindError> {
        let &[k0, kinf, tau, alpha, damp] = values else {
            return Err(KindError::internal(format!("expected 5 parameter values, got {}", values.len())));
        };
        if kinf < k0 {
            return Err(KindError::invalid_parameters(format!(
                "kinf ({kinf:e} N/m) must be at least k0 ({k0:e} N/m): a Zener pad stiffens \
                 with frequency (kinf < k0 would give negative damping)"
            )));
        }
        if !omega.is_finite() {
            return Err(KindError::out_of_range(format!("angular frequency {omega} is not finite")));
        }
        Ok(DynamicStiffness::spring(zener(k0, kinf, tau, alpha, omega) * Complex::new(1.0, 2.0 * damp)))
    }
}

/// K(ω) = k∞ − (k∞ − k0)/(1 + (iωτ)^α), with (iωτ)^α on the principal branch
/// and K(−ω) = conj K(ω). This form tends to k0 and k∞ without cancellation.
pub fn zener(k0: f64, kinf: f64, tau: f64, alpha: f64, omega: f64) -> Complex {
    let x = (omega.abs() * tau).powf(alpha);
    let phase = alpha * FRAC_PI_2 * omega.signum();
    let z = Complex::from_polar(x, phase);
    Complex::real(kinf) - Complex::real(kinf - k0) / (z + 1.0)
}

tvl_plugin::export_plugin! {
    name: "zener-pad",
    version: env!("CARGO_PKG_VERSION"),
    kinds: [ZenerPad],
}

#[cfg(test)]
mod tests {
    use super::*;

    const K0: f64 = 500e6;
    const KINF: f64 = 1500e6;
    const TAU: f64 = 0.2e-3;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    fn loss(k: Complex) -> f64 {
        k.im / k.re
    }

    #[test]
    fn limits_are_the_static_and_high_frequency_stiffness() {
        for alpha in [0.3, 0.7, 1.0] {
            let k = zener(K0, KINF, TAU, alpha, 0.0);
            assert_eq!(k, Complex::real(K0));
            let k = zener(K0, KINF, TAU, alpha, 1e30);
            assert!(close(k.re, KINF, 1e-6) && k.im.abs() < 1e-6 * KINF, "{k:?}");
        }
    }

    #[test]
    fn classical_solid_matches_its_closed_form() {
        // α = 1: K = (k0 + k∞ x² + i x (k∞ − k0)) / (1 + x²), x = ωτ.
        for x in [0.01, 0.3, 1.0, 3.0, 100.0] {
            let k = zener(K0, KINF, TAU, 1.0, x / TAU);
            let re = (K0 + KINF * x * x) / (1.0 + x * x);
            let im = x * (KINF - K0) / (1.0 + x * x);
            assert!(close(k.re, re, 1e-12) && close(k.im, im, 1e-12), "x={x}: {k:?}");
        }
    }

    #[test]
    fn loss_factor_peaks_where_and_as_high_as_theory_says() {
        for alpha in [0.4, 0.8, 1.0] {
            let phi = alpha * FRAC_PI_2;
            let eta_max = (KINF - K0) * phi.sin() / (2.0 * (K0 * KINF).sqrt() + (K0 + KINF) * phi.cos());
            let x_peak = (K0 / KINF).sqrt().powf(1.0 / alpha);
            // a fine log grid around the peak
            let (mut best_x, mut best) = (0.0, 0.0);
            for i in 0..=20000 {
                let x = x_peak * 10f64.powf(-2.0 + 4.0 * i as f64 / 20000.0);
                let eta = loss(zener(K0, KINF, TAU, alpha, x / TAU));
                if eta > best {
                    (best_x, best) = (x, eta);
                }
            }
            assert!(close(best, eta_max, 1e-6), "α={alpha}: {best} vs {eta_max}");
            assert!(close(best_x, x_peak, 1e-3), "α={alpha}: {best_x} vs {x_peak}");
        }
    }

    #[test]
    fn stiffness_is_a_symmetric_spring_with_extra_damping() {
        let omega = 2.0 * std::f64::consts::PI * 200.0;
        let k = ZenerPad::stiffness(&[K0, KINF, TAU, 1.0, 0.1], omega, f64::NAN, f64::NAN).unwrap();
        let expect = zener(K0, KINF, TAU, 1.0, omega) * Complex::new(1.0, 0.2);
        assert_eq!(k.k11, expect);
        assert_eq!(k.k22, expect);
        assert_eq!(k.k12, -expect);
        assert_eq!(k.k21, k.k12);
        // stiffer and lossier than static
        assert!(k.k11.re > K0 && k.k11.im > 0.2 * K0);
    }

    #[test]
    fn negative_frequency_gives_the_conjugate() {
        let a = zener(K0, KINF, TAU, 0.6, 3000.0);
        let b = zener(K0, KINF, TAU, 0.6, -3000.0);
        assert!(close(a.re, b.re, 1e-15) && close(a.im, -b.im, 1e-15));
    }

    #[test]
    fn rejects_kinf_below_k0() {
        let e = ZenerPad::stiffness(&[K0, 0.5 * K0, TAU, 1.0, 0.0], 100.0, 1.0, 0.0).unwrap_err();
        assert_eq!(e.status(), tvl_plugin::abi::STATUS_INVALID_PARAMETERS);
        assert!(e.message().contains("kinf"), "{e}");
    }
}
