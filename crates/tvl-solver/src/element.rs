//! Element dynamic stiffnesses (the paper's eqs. 1–3; docs/model.md).
//!
//! Every two-node component becomes an [`Element`] whose constants (damped
//! stiffness k*, modulus E*, wave speed C*, area) are prepared once; its
//! [`Element::stiffness`] at an angular frequency ω is the symmetric 2×2 matrix
//!
//! ```text
//! [Q1]   [K11 K12] [U1]
//! [Q2] = [K21 K22] [U2]
//! ```
//!
//! joining its top node (1) and its bottom node (2). A `mass` is not an element:
//! it adds −mω² to the diagonal of its node. The kernels here are the only place
//! each formula is written; the scalar path and the block sweep call the same
//! functions. Every kind reaches them in one way: its module in
//! [`crate::kinds`] stamps [`Element`]s (and node masses, and the floor) into
//! the plan's [`Stamps`](crate::plan::Stamps), and both paths read only what
//! was stamped. A kind whose stiffness is any function of ω stamps an
//! [`Element::Function`].

use std::fmt;
use std::sync::Arc;

use num_complex::Complex64;
use tvl_ir::ExternalStiffness;

/// A symmetric 2×2 complex dynamic stiffness, `[[K11, K12], [K21, K22]]`, N/m.
pub type DynamicStiffness = [[Complex64; 2]; 2];

/// Hysteretic damping: `x (1 + 2iξ)` for a stiffness or a modulus.
#[inline]
pub fn damped(x: f64, xi: f64) -> Complex64 {
    Complex64::new(x, 2.0 * xi * x)
}

/// 1/z, computed as conj(z)/|z|² with one real division; rescaled when |z|²
/// would under- or overflow. A zero or non-finite z gives a non-finite result.
#[inline]
pub(crate) fn recip(z: Complex64) -> Complex64 {
    let s = z.re * z.re + z.im * z.im;
    if s.is_normal() {
        let r = 1.0 / s;
        Complex64::new(z.re * r, -z.im * r)
    } else {
        recip_scaled(z)
    }
}

#[cold]
fn recip_scaled(z: Complex64) -> Complex64 {
    let m = z.re.abs().max(z.im.abs());
    if m == 0.0 || !m.is_finite() {
        return Complex64::new(1.0 / z.re, f64::NAN);
    }
    let (a, b) = (z.re / m, z.im / m);
    let r = 1.0 / ((a * a + b * b) * m);
    Complex64::new(a * r, -b * r)
}

/// `mass_spring` (eq. 2): `[[k* − mω², −k*], [−k*, k*]]`.
#[inline]
pub fn mass_spring_stiffness(k: Complex64, mass: f64, omega: f64) -> DynamicStiffness {
    [[k - mass * (omega * omega), -k], [-k, k]]
}

/// `spring`: `[[k*, −k*], [−k*, k*]]`.
#[inline]
pub fn spring_stiffness(k: Complex64) -> DynamicStiffness {
    [[k, -k], [-k, k]]
}

/// `mat` (eq. 1), two springs kᵢ with the mass m between them:
/// `kᵢ/(2kᵢ − mω²) · [[kᵢ − mω², −kᵢ], [−kᵢ, kᵢ − mω²]]`. Returns (K11 = K22, K12).
#[inline]
pub fn mat_stiffness(ki: Complex64, mass: f64, omega: f64) -> (Complex64, Complex64) {
    mat_kernel(ki, Complex64::new(mass * (omega * omega), 0.0))
}

/// [`mat_stiffness`] for kᵢ and mω² given (in any complex arithmetic).
#[inline(always)]
pub(crate) fn mat_kernel<T: Arith>(ki: T, mw2: T) -> (T, T) {
    let inv = (ki * 2.0 - mw2).recip();
    let k12 = -(ki * ki * inv);
    let k11 = ki * (ki - mw2) * inv;
    (k11, k12)
}

/// The complex arithmetic the kernels are written in: [`Complex64`] for one
/// frequency, and a block of lanes for the sweep.
pub(crate) trait Arith:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Mul<f64, Output = Self>
    + std::ops::Add<f64, Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// i·self.
    fn mul_i(self) -> Self;
    /// 1/self.
    fn recip(self) -> Self;
}

impl Arith for Complex64 {
    #[inline(always)]
    fn mul_i(self) -> Self {
        Complex64::new(-self.im, self.re)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        recip(self)
    }
}

/// Below this |κh| the layer uses the Taylor series of x·cot x and x·csc x.
pub const ROD_SERIES_BELOW: f64 = 0.05;

/// One slice of a geolayer (eq. 3): a 1-D wave-equation rod of thickness h,
/// modulus E* and density ρ, prepared as E*/h and the transit slowness
/// a = h/C* (so κh = ωa). Its stiffness per unit area is
/// `(E*/h) · [[x cot x, −x csc x], [−x csc x, x cot x]]` with x = κh, which is
/// the paper's `(ω E* / C*) [[cot κh, −csc κh], …]` rewritten so that it tends to
/// the static spring E*/h as x → 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rod {
    /// E*/h, Pa/m.
    pub e_over_h: Complex64,
    /// a = h / C*, s: κh = ω a.
    pub slowness: Complex64,
}

impl Rod {
    /// A rod of thickness `h`, density `rho`, Young's modulus `e`, damping ratio `xi`,
    /// with C* = √(E*/ρ) (principal root, so Im C* ≥ 0 and waves decay downward).
    pub fn new(h: f64, rho: f64, e: f64, xi: f64) -> Rod {
        let e_star = damped(e, xi);
        let c_star = (e_star / rho).sqrt();
        Rod { e_over_h: e_star / h, slowness: h / c_star }
    }

    /// C* = h/a, m/s.
    pub fn wave_speed(&self, h: f64) -> Complex64 {
        h / self.slowness
    }

    /// (K11 = K22, K12) per unit area at angular frequency ω.
    #[inline]
    pub fn stiffness_per_area(&self, omega: f64) -> (Complex64, Complex64) {
        let (xcot, xcsc) = x_cot_csc(omega * self.slowness);
        (self.e_over_h * xcot, -(self.e_over_h * xcsc))
    }
}

/// (x·cot x, x·csc x) for a complex x with Im x ≤ 0 (a damped rod), evaluated
/// stably: the Taylor series for |x| < [`ROD_SERIES_BELOW`], else through
/// z = e^{−ix} (|z| ≤ 1): cot x = i(1 + z²)/(1 − z²), csc x = 2iz/(1 − z²), so a
/// thick, damped layer gives z → 0, x cot x → ix, x csc x → 0 without overflow.
#[inline]
pub fn x_cot_csc(x: Complex64) -> (Complex64, Complex64) {
    if x.norm_sqr() < ROD_SERIES_BELOW * ROD_SERIES_BELOW {
        x_cot_csc_series(x)
    } else {
        x_cot_csc_phasor(x, phasor(x))
    }
}

/// z = e^{−ix} = e^{Im x}(cos Re x − i sin Re x), flushed to 0 before it would
/// turn subnormal.
#[inline]
pub(crate) fn phasor(x: Complex64) -> Complex64 {
    if x.im < -700.0 {
        return Complex64::new(0.0, 0.0);
    }
    let m = x.im.exp();
    let (s, c) = x.re.sin_cos();
    Complex64::new(m * c, -m * s)
}

/// The exponential form of [`x_cot_csc`] given z = e^{−ix}.
#[inline(always)]
pub(crate) fn x_cot_csc_phasor<T: Arith>(x: T, z: T) -> (T, T) {
    let w = z * z;
    let q = (-w + 1.0).recip();
    let ix = x.mul_i();
    let xcot = ix * ((w + 1.0) * q);
    let xcsc = ix * (z * q) * 2.0;
    (xcot, xcsc)
}

/// The Taylor series of x·cot x and x·csc x in y = x², through y⁴ (truncation
/// below 1e-17 relative for |x| < 0.05).
#[inline]
pub fn x_cot_csc_series(x: Complex64) -> (Complex64, Complex64) {
    x_cot_csc_series_kernel(x)
}

#[inline(always)]
pub(crate) fn x_cot_csc_series_kernel<T: Arith>(x: T) -> (T, T) {
    let y = x * x;
    let xcot = -(y * ((((y * (1.0 / 4725.0)) + 2.0 / 945.0) * y + 1.0 / 45.0) * y + 1.0 / 3.0)) + 1.0;
    let xcsc = y * ((((y * (127.0 / 604800.0)) + 31.0 / 15120.0) * y + 7.0 / 360.0) * y + 1.0 / 6.0) + 1.0;
    (xcot, xcsc)
}

/// The geometry of a frustum slice of a cone: the areas A₁ = π r₁², A₂ = π r₂²
/// at its top and bottom, and the static terms E*·π r tanθ there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    /// A₁, m².
    pub top_area: f64,
    /// A₂, m².
    pub bottom_area: f64,
    /// √(A₁A₂) = π r₁ r₂, m² (exactly A₁ when θ = 0).
    pub mean_area: f64,
    /// E*·A₁/z₁ = E*·π r₁ tanθ, N/m (z₁ the top's distance from the apex).
    pub top_term: Complex64,
    /// E*·A₂/z₂ = E*·π r₂ tanθ, N/m.
    pub bottom_term: Complex64,
}

impl Frustum {
    /// The slice of a cone of half-angle θ (tanθ = `tan`) from radius `r1` to
    /// `r2`, of modulus E* (`e_star`).
    pub fn new(r1: f64, r2: f64, tan: f64, e_star: Complex64) -> Frustum {
        let pi = std::f64::consts::PI;
        let (a1, a2) = (pi * r1 * r1, pi * r2 * r2);
        let mean_area = if r1 == r2 { a1 } else { pi * r1 * r2 };
        Frustum {
            top_area: a1,
            bottom_area: a2,
            mean_area,
            top_term: e_star * (pi * r1 * tan),
            bottom_term: e_star * (pi * r2 * tan),
        }
    }
}

/// The exact dynamic stiffness of a frustum of the 1-D wave equation in a cone
/// (area A(z) = π tan²θ z², z from the apex): with x = κh,
///
/// ```text
/// K = (E*/h)·[[A₁ x cot x, −√(A₁A₂) x csc x], [−√(A₁A₂) x csc x, A₂ x cot x]]
///     + diag(E*A₁/z₁, −E*A₂/z₂)
/// ```
///
/// (docs/model.md derives it). It tends to the static E*π r₁ r₂/h as x → 0 and
/// to the rod as θ → 0 (then both extra terms vanish exactly).
#[inline]
pub fn frustum_stiffness(rod: &Rod, f: &Frustum, omega: f64) -> DynamicStiffness {
    let (xcot, xcsc) = x_cot_csc(omega * rod.slowness);
    let p = rod.e_over_h * xcot;
    let k12 = -(rod.e_over_h * xcsc) * f.mean_area;
    [[p * f.top_area + f.top_term, k12], [k12, p * f.bottom_area - f.bottom_term]]
}

/// A stiffness computed per frequency by a function: a plugin kind, a
/// measured table. Used by the scalar path, the streamed solve and the block
/// sweep alike (one call per frequency).
pub trait FrequencyFunction: Send + Sync + fmt::Debug {
    /// The 2×2 dynamic stiffness at angular frequency ω, checked (finite,
    /// symmetric).
    fn stiffness(&self, omega: f64) -> Result<DynamicStiffness, ElementError>;
    /// (plugin, kind) for the error of a failed call.
    fn origin(&self) -> (String, String);
}

/// A component of a plugin kind, with what it is called with.
#[derive(Clone)]
pub struct ExternalElement {
    pub kind: Arc<dyn ExternalStiffness>,
    pub values: Vec<f64>,
    /// Area at the component's mid-depth (NaN above the `spread`).
    pub area: f64,
    /// Depth of the component's middle (its top plus half its thickness; NaN above
    /// the `spread`).
    pub depth: f64,
}

impl fmt::Debug for ExternalElement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ExternalElement")
            .field("plugin", &self.kind.plugin_name())
            .field("kind", &self.kind.kind_name())
            .field("values", &self.values)
            .field("area", &self.area)
            .field("depth", &self.depth)
            .finish()
    }
}

/// Relative asymmetry |K12 − K21| / max|K| above which a plugin result is rejected.
pub const PLUGIN_SYMMETRY_TOLERANCE: f64 = 1e-9;

impl FrequencyFunction for ExternalElement {
    fn stiffness(&self, omega: f64) -> Result<DynamicStiffness, ElementError> {
        ExternalElement::stiffness(self, omega)
    }
    fn origin(&self) -> (String, String) {
        (self.kind.plugin_name().to_string(), self.kind.kind_name().to_string())
    }
}

impl ExternalElement {
    /// Calls the plugin and checks its result: an error, a non-finite entry or an
    /// asymmetric matrix is an [`ElementError`]. The accepted matrix is
    /// symmetrised (K12 = K21 = their mean).
    pub fn stiffness(&self, omega: f64) -> Result<DynamicStiffness, ElementError> {
        let raw = self.kind.stiffness(&self.values, omega, self.area, self.depth).map_err(ElementError::Plugin)?;
        if raw.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ElementError::NonFinite);
        }
        let [k11, k12, k21, k22] = raw.map(|[re, im]| Complex64::new(re, im));
        // Exactly symmetric, the usual case, costs one comparison (no norms).
        if k12 == k21 {
            return Ok([[k11, k12], [k12, k22]]);
        }
        let max = [k11, k12, k21, k22].iter().fold(0.0f64, |m, k| m.max(k.norm()));
        let asym = (k12 - k21).norm();
        if asym > PLUGIN_SYMMETRY_TOLERANCE * max {
            return Err(ElementError::Asymmetric { relative: asym / max });
        }
        let k = 0.5 * (k12 + k21);
        Ok([[k11, k], [k, k22]])
    }
}

/// Why an element has no stiffness at a frequency (only plugin kinds fail; a
/// built-in element at an undamped resonance of its own returns non-finite
/// values, which the solver reports as a singular system).
#[derive(Debug, Clone, PartialEq)]
pub enum ElementError {
    /// The plugin returned an error with this message.
    Plugin(String),
    /// The plugin returned a NaN or an infinity.
    NonFinite,
    /// |K12 − K21| exceeded [`PLUGIN_SYMMETRY_TOLERANCE`] · max|K|.
    Asymmetric { relative: f64 },
    /// A tabulated stiffness asked for outside its table (Hz).
    OutOfRange { frequency: f64, lo: f64, hi: f64 },
}

impl fmt::Display for ElementError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ElementError::Plugin(m) => write!(f, "the plugin reported: {m}"),
            ElementError::NonFinite => write!(f, "the plugin returned a non-finite stiffness"),
            ElementError::Asymmetric { relative } => {
                write!(f, "the plugin returned a non-symmetric stiffness (|K12 − K21| = {relative:.3e} · max|K|)")
            }
            ElementError::OutOfRange { frequency, lo, hi } => {
                write!(f, "{frequency} Hz is outside its table ({lo}–{hi} Hz)")
            }
        }
    }
}

/// A two-node component with its constants prepared: the one interface through
/// which every kind gives its dynamic stiffness.
#[derive(Debug, Clone)]
pub enum Element {
    /// `spring`: damped stiffness k*.
    Spring { k: Complex64 },
    /// `mass_spring`: the mass on the top node, on the damped spring k*.
    MassSpring { k: Complex64, mass: f64 },
    /// `mat`: kᵢ = 2·k_static*, the mass between the two springs.
    Mat { ki: Complex64, mass: f64 },
    /// One slice of a `layer`, with the area at its mid-depth.
    Layer { rod: Rod, area: f64 },
    /// One slice of a `layer` under a `spread shape=cone`: the exact frustum of
    /// the 1-D wave equation in a cone (see [`frustum_stiffness`]).
    Frustum { rod: Rod, frustum: Frustum },
    /// A stiffness computed per frequency by a function (a plugin kind, a table).
    Function(Arc<dyn FrequencyFunction>),
}

impl Element {
    /// The dynamic stiffness at angular frequency `omega` (rad/s).
    pub fn stiffness(&self, omega: f64) -> Result<DynamicStiffness, ElementError> {
        Ok(match self {
            Element::Spring { k } => spring_stiffness(*k),
            Element::MassSpring { k, mass } => mass_spring_stiffness(*k, *mass, omega),
            Element::Mat { ki, mass } => {
                let (k11, k12) = mat_stiffness(*ki, *mass, omega);
                [[k11, k12], [k12, k11]]
            }
            Element::Layer { rod, area } => {
                let (k11, k12) = rod.stiffness_per_area(omega);
                let (k11, k12) = (*area * k11, *area * k12);
                [[k11, k12], [k12, k11]]
            }
            Element::Frustum { rod, frustum } => frustum_stiffness(rod, frustum, omega),
            Element::Function(f) => return f.stiffness(omega),
        })
    }

    /// Whether the element dissipates (a non-zero loss factor), so that its
    /// stiffness is finite at every real frequency. A function element says
    /// nothing of its damping: false.
    pub fn is_damped(&self) -> bool {
        match self {
            Element::Spring { k } | Element::MassSpring { k, .. } => k.im != 0.0,
            Element::Mat { ki, .. } => ki.im != 0.0,
            Element::Layer { rod, .. } | Element::Frustum { rod, .. } => rod.e_over_h.im != 0.0,
            Element::Function(_) => false,
        }
    }

    /// For the kinds whose stiffness is K0 + ω²·diag(M): `(K0, [M1, M2])`.
    /// The solver folds these into frequency-independent arrays.
    pub fn polynomial(&self) -> Option<(DynamicStiffness, [f64; 2])> {
        match self {
            Element::Spring { k } => Some((spring_stiffness(*k), [0.0, 0.0])),
            Element::MassSpring { k, mass } => Some((spring_stiffness(*k), [-*mass, 0.0])),
            _ => None,
        }
    }
}
