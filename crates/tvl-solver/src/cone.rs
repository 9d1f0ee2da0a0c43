//! Wolf's cone model of the floor (`rock … coupling=cone`): a rigid disk of the
//! footprint's area on a homogeneous half-space, loaded vertically. The
//! half-space under the disk is a truncated cone of apex height z₀ whose
//! dynamic stiffness is the spring–dashpot–mass
//!
//! ```text
//! S(ω) = K + iωC − ω²ΔM,   K = ρc²A₀/z₀,   C = ρcA₀,
//! z₀/r₀ = (π/4)(1 − ν)(c/c_s)²,   r₀ = √(A₀/π),
//! ```
//!
//! with c = c_p and ΔM = 0 for ν ≤ 1/3, and c = 2c_s and a trapped mass
//! ΔM = 2.4(ν − 1/3)ρA₀r₀ for 1/3 < ν < 1/2 (J. P. Wolf, *Foundation Vibration
//! Analysis Using Simple Physical Models*, 1994, Table 3-1). In both ranges
//! K = 4Gr₀/(1 − ν), the exact static stiffness of a rigid disk on a half-space.

use num_complex::Complex64;

/// The floor's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeFloor {
    /// K = ρc²A₀/z₀, N/m.
    pub stiffness: f64,
    /// C = ρcA₀, N·s/m.
    pub damping: f64,
    /// ΔM, kg.
    pub added_mass: f64,
    /// z₀, m: the apex height of the cone.
    pub apex_height: f64,
}

impl ConeFloor {
    /// The cone under a disk of area `area` on rock of density `rho`, P-wave
    /// speed `cp` and Poisson's ratio `nu` ∈ [0, 1/2).
    pub fn new(rho: f64, cp: f64, nu: f64, area: f64) -> ConeFloor {
        let cs = Self::shear_speed(cp, nu);
        let r0 = (area / std::f64::consts::PI).sqrt();
        let (c, added_mass) =
            if nu <= 1.0 / 3.0 { (cp, 0.0) } else { (2.0 * cs, 2.4 * (nu - 1.0 / 3.0) * rho * area * r0) };
        let apex_height = r0 * std::f64::consts::FRAC_PI_4 * (1.0 - nu) * (c / cs).powi(2);
        ConeFloor { stiffness: rho * c * c * area / apex_height, damping: rho * c * area, added_mass, apex_height }
    }

    /// c_s = c_p √((1 − 2ν) / (2(1 − ν))).
    pub fn shear_speed(cp: f64, nu: f64) -> f64 {
        cp * ((1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))).sqrt()
    }

    /// S(ω) = K − ω²ΔM + iωC, N/m.
    #[inline]
    pub fn at(&self, omega: f64) -> Complex64 {
        Complex64::new(self.stiffness - omega * omega * self.added_mass, omega * self.damping)
    }
}
