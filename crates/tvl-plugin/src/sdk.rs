//! The safe Rust SDK for plugin authors: implement [`ComponentKind`] for a type
//! per kind, then call [`export_plugin!`](crate::export_plugin) once in a
//! `cdylib` crate.
//!
//! ```
//! use tvl_plugin::{ComponentKind, Complex, Dimension, DynamicStiffness, KindError, Param};
//!
//! /// A spring with hysteretic damping: K = k(1 + 2iξ)·[[1, −1], [−1, 1]].
//! pub struct DampedSpring;
//!
//! impl ComponentKind for DampedSpring {
//!     const NAME: &'static str = "damped_spring";
//!     const DOC: &'static str = "massless spring with hysteretic damping";
//!     const PARAMS: &'static [Param] = &[
//!         Param::required("k", Dimension::STIFFNESS, "static stiffness").greater_than(0.0),
//!         Param::optional("damp", Dimension::DIMENSIONLESS, 0.0, "damping ratio")
//!             .at_least(0.0)
//!             .less_than(1.0),
//!     ];
//!     fn stiffness(values: &[f64], _omega: f64, _area: f64, _depth: f64)
//!         -> Result<DynamicStiffness, KindError> {
//!         let &[k, damp] = values else { return Err(KindError::internal("expected 2 values")) };
//!         Ok(DynamicStiffness::spring(Complex::new(k, 2.0 * k * damp)))
//!     }
//! }
//!
//! tvl_plugin::export_plugin! {
//!     name: "damped-spring",
//!     version: "0.1.0",
//!     kinds: [DampedSpring],
//! }
//! # fn main() {}
//! ```
//!
//! The generated `tvl_plugin_entry` builds the descriptor once and runs every
//! call — the entry itself and each `stiffness` — under
//! [`std::panic::catch_unwind`]: a panic becomes status
//! [`STATUS_PANIC`](crate::abi::STATUS_PANIC) with the panic message, never an
//! unwind into the host. (Do not build plugins with `panic = "abort"`: then a
//! panic aborts the host.)

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::abi::{self, Dimension, STATUS_INTERNAL_ERROR, STATUS_INVALID_PARAMETERS, STATUS_OUT_OF_RANGE};

/// A complex number, `re + i·im`, laid out as two doubles.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl Complex {
    pub const ZERO: Complex = Complex::new(0.0, 0.0);
    pub const ONE: Complex = Complex::new(1.0, 0.0);
    pub const I: Complex = Complex::new(0.0, 1.0);

    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }
    pub const fn real(re: f64) -> Self {
        Complex { re, im: 0.0 }
    }
    /// r·e^{iθ}
    pub fn from_polar(r: f64, theta: f64) -> Self {
        Complex::new(r * theta.cos(), r * theta.sin())
    }
    /// |z|, without overflow for large parts.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// The argument in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
    pub fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }
    /// The principal power z^p (0^p = 0 for p > 0).
    pub fn powf(self, p: f64) -> Self {
        if self == Complex::ZERO {
            return if p == 0.0 { Complex::ONE } else { Complex::ZERO };
        }
        Complex::from_polar(self.abs().powf(p), self.arg() * p)
    }
    /// The principal square root (Re ≥ 0).
    pub fn sqrt(self) -> Self {
        self.powf(0.5)
    }
    pub fn exp(self) -> Self {
        Complex::from_polar(self.re.exp(), self.im)
    }
    pub fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

impl From<f64> for Complex {
    fn from(re: f64) -> Self {
        Complex::real(re)
    }
}

impl Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}
impl Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}
impl Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}
impl Div for Complex {
    type Output = Complex;
    /// Smith's algorithm: no overflow or underflow from squaring the divisor.
    fn div(self, o: Complex) -> Complex {
        let (a, b, c, d) = (self.re, self.im, o.re, o.im);
        if c.abs() >= d.abs() {
            let r = d / c;
            let den = c + d * r;
            Complex::new((a + b * r) / den, (b - a * r) / den)
        } else {
            let r = c / d;
            let den = c * r + d;
            Complex::new((a * r + b) / den, (b * r - a) / den)
        }
    }
}
impl Neg for Complex {
    type Output = Complex;
    fn neg(self) -> Complex {
        Complex::new(-self.re, -self.im)
    }
}
impl Add<f64> for Complex {
    type Output = Complex;
    fn add(self, o: f64) -> Complex {
        Complex::new(self.re + o, self.im)
    }
}
impl Sub<f64> for Complex {
    type Output = Complex;
    fn sub(self, o: f64) -> Complex {
        Complex::new(self.re - o, self.im)
    }
}
impl Mul<f64> for Complex {
    type Output = Complex;
    fn mul(self, o: f64) -> Complex {
        Complex::new(self.re * o, self.im * o)
    }
}
impl Div<f64> for Complex {
    type Output = Complex;
    fn div(self, o: f64) -> Complex {
        Complex::new(self.re / o, self.im / o)
    }
}
impl Mul<Complex> for f64 {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        o * self
    }
}

/// The 2×2 dynamic stiffness of a two-node component,
/// `[Q1, Q2] = [[k11, k12], [k21, k22]]·[U1, U2]`; symmetric (`k12 == k21`).
/// Laid out as the ABI's `out[8]`: K11, K12, K21, K22 as (re, im).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicStiffness {
    pub k11: Complex,
    pub k12: Complex,
    pub k21: Complex,
    pub k22: Complex,
}

impl DynamicStiffness {
    /// A symmetric stiffness from its diagonal and off-diagonal entries.
    pub fn symmetric(k11: Complex, k12: Complex, k22: Complex) -> Self {
        DynamicStiffness { k11, k12, k21: k12, k22 }
    }
    /// A massless spring of complex stiffness k between the two nodes:
    /// `k·[[1, −1], [−1, 1]]`.
    pub fn spring(k: Complex) -> Self {
        DynamicStiffness::symmetric(k, -k, k)
    }
    /// K11, K12, K21, K22 as (re, im) pairs, the host's form.
    #[inline]
    pub fn to_pairs(self) -> [(f64, f64); 4] {
        [self.k11, self.k12, self.k21, self.k22].map(|z| (z.re, z.im))
    }
}

/// Why a stiffness could not be computed: a status code and a message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KindError {
    status: i32,
    message: String,
}

impl KindError {
    /// The parameter values are invalid together (status 1).
    pub fn invalid_parameters(message: impl Into<String>) -> Self {
        KindError { status: STATUS_INVALID_PARAMETERS, message: message.into() }
    }
    /// ω, area or depth is outside what the kind can evaluate (status 2).
    pub fn out_of_range(message: impl Into<String>) -> Self {
        KindError { status: STATUS_OUT_OF_RANGE, message: message.into() }
    }
    /// Any other failure (status 3).
    pub fn internal(message: impl Into<String>) -> Self {
        KindError { status: STATUS_INTERNAL_ERROR, message: message.into() }
    }
    /// The status code (never 0).
    pub fn status(&self) -> i32 {
        self.status
    }
    pub fn message(&self) -> &str {
        &self.message
    }
}

/// A bare message is "invalid parameters" (status 1), the usual failure.
impl From<String> for KindError {
    fn from(message: String) -> Self {
        KindError::invalid_parameters(message)
    }
}
impl From<&str> for KindError {
    fn from(message: &str) -> Self {
        KindError::invalid_parameters(message)
    }
}

impl fmt::Display for KindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (status {}): {}", abi::status_name(self.status), self.status, self.message)
    }
}

impl std::error::Error for KindError {}

/// The declaration of one parameter of a kind, built in `const` context:
///
/// ```
/// # use tvl_plugin::{Dimension, Param};
/// const K: Param = Param::required("k", Dimension::STIFFNESS, "static stiffness").greater_than(0.0);
/// const N: Param = Param::optional("modes", Dimension::DIMENSIONLESS, 4.0, "mode count")
///     .at_least(1.0)
///     .integer();
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    pub name: &'static str,
    pub doc: &'static str,
    pub dimension: Dimension,
    /// `None`: required.
    pub default: Option<f64>,
    pub min: f64,
    pub max: f64,
    pub min_exclusive: bool,
    pub max_exclusive: bool,
    pub integer: bool,
    /// The typical range in SI, its display unit and its source (see
    /// [`Param::typical`]).
    pub typical: Option<(f64, f64, &'static str, &'static str)>,
}

impl Param {
    /// A parameter the user must give, unbounded until narrowed.
    pub const fn required(name: &'static str, dimension: Dimension, doc: &'static str) -> Self {
        Param {
            name,
            doc,
            dimension,
            default: None,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            min_exclusive: false,
            max_exclusive: false,
            integer: false,
            typical: None,
        }
    }
    /// A parameter with a default value (in SI).
    pub const fn optional(name: &'static str, dimension: Dimension, default: f64, doc: &'static str) -> Self {
        let mut p = Param::required(name, dimension, doc);
        p.default = Some(default);
        p
    }
    /// value ≥ min
    pub const fn at_least(mut self, min: f64) -> Self {
        self.min = min;
        self.min_exclusive = false;
        self
    }
    /// value > min
    pub const fn greater_than(mut self, min: f64) -> Self {
        self.min = min;
        self.min_exclusive = true;
        self
    }
    /// value ≤ max
    pub const fn at_most(mut self, max: f64) -> Self {
        self.max = max;
        self.max_exclusive = false;
        self
    }
    /// value < max
    pub const fn less_than(mut self, max: f64) -> Self {
        self.max = max;
        self.max_exclusive = true;
        self
    }
    /// The value must be an integer.
    pub const fn integer(mut self) -> Self {
        self.integer = true;
        self
    }
    /// The range values usually lie in, in SI (`lo ≤ v ≤ hi`), shown in `unit`
    /// (a unit tvl reads, e.g. `"MN/m"`; `""` for SI), from `source`: a value
    /// outside it gets `tvl::warning::implausible`, as built-in parameters do.
    pub const fn typical(mut self, lo: f64, hi: f64, unit: &'static str, source: &'static str) -> Self {
        self.typical = Some((lo, hi, unit, source));
        self
    }
    fn flags(&self) -> u32 {
        let mut flags = 0;
        if self.default.is_none() {
            flags |= abi::PARAM_REQUIRED;
        }
        if self.min_exclusive {
            flags |= abi::PARAM_MIN_EXCLUSIVE;
        }
        if self.max_exclusive {
            flags |= abi::PARAM_MAX_EXCLUSIVE;
        }
        if self.integer {
            flags |= abi::PARAM_INTEGER;
        }
        if self.typical.is_some() {
            flags |= abi::PARAM_TYPICAL;
        }
        flags
    }
}

/// One component kind of a plugin. Implement it on a unit struct and list the
/// struct in [`export_plugin!`](crate::export_plugin).
pub trait ComponentKind {
    /// The kind's name, the first word of its component statement; an
    /// identifier, not a built-in kind or keyword.
    const NAME: &'static str;
    /// One line for `tvl` help and hovers.
    const DOC: &'static str;
    /// The parameters; `stiffness` receives their values in this order.
    const PARAMS: &'static [Param];
    /// Whether the component has a thickness: then `PARAMS` must contain
    /// `thickness` (a length, min ≥ 0), and depth and load spreading advance
    /// through it.
    const HAS_THICKNESS: bool = false;

    /// The dynamic stiffness for parameter `values` in SI (declaration order,
    /// defaults filled in, ranges already checked by the host), angular
    /// frequency `omega` (rad/s), and the `area` (m²) and `depth` (m) at the
    /// component (NaN above any `spread`). Called from many threads at once.
    fn stiffness(values: &[f64], omega: f64, area: f64, depth: f64) -> Result<DynamicStiffness, KindError>;
}

/// Builds `tvl_plugin_entry` for the listed kinds:
///
/// ```ignore
/// tvl_plugin::export_plugin! {
///     name: "zener-pad",
///     version: env!("CARGO_PKG_VERSION"),
///     kinds: [ZenerPad],
/// }
/// ```
///
/// Use it once per library (it defines an unmangled symbol).
#[macro_export]
macro_rules! export_plugin {
    (name: $name:expr, version: $version:expr, kinds: [$($kind:ty),* $(,)?] $(,)?) => {
        /// The tvl plugin entry point (ABI v1), generated by `tvl_plugin::export_plugin!`.
        #[unsafe(no_mangle)]
        pub extern "C" fn tvl_plugin_entry() -> *const $crate::abi::TvlPluginDescriptor {
            static DESCRIPTOR: $crate::sdk::__private::DescriptorCell =
                $crate::sdk::__private::DescriptorCell::new();
            $crate::sdk::__private::entry(&DESCRIPTOR, $name, $version, || {
                ::std::vec![$($crate::sdk::__private::KindSpec::of::<$kind>()),*]
            })
        }
    };
}

#[doc(hidden)]
pub mod __private {
    //! Used by `export_plugin!`; not part of the stable API.

    use std::any::Any;
    use std::ffi::{c_char, c_void, CString};
    use std::panic::{catch_unwind, AssertUnwindSafe};
    use std::sync::OnceLock;

    use super::{ComponentKind, KindError, Param};
    use crate::abi::{
        self, TvlKind, TvlParam, TvlPluginDescriptor, TvlStiffnessFn, STATUS_INTERNAL_ERROR, STATUS_OK, STATUS_PANIC,
    };

    /// Where the entry keeps the descriptor it built.
    pub type DescriptorCell = OnceLock<&'static TvlPluginDescriptor>;

    /// A kind as the entry sees it: its declaration and its trampoline.
    pub struct KindSpec {
        name: &'static str,
        doc: &'static str,
        has_thickness: bool,
        params: &'static [Param],
        stiffness: TvlStiffnessFn,
    }

    impl KindSpec {
        pub fn of<K: ComponentKind>() -> Self {
            KindSpec {
                name: K::NAME,
                doc: K::DOC,
                has_thickness: K::HAS_THICKNESS,
                params: K::PARAMS,
                stiffness: trampoline::<K>,
            }
        }
    }

    /// The body of `tvl_plugin_entry`: build once, return the descriptor, or
    /// null if building panicked (a name with a NUL byte).
    pub fn entry(
        cell: &'static DescriptorCell,
        name: &'static str,
        version: &'static str,
        kinds: fn() -> Vec<KindSpec>,
    ) -> *const TvlPluginDescriptor {
        match catch_unwind(|| *cell.get_or_init(|| build(name, version, kinds()))) {
            Ok(descriptor) => descriptor,
            Err(payload) => {
                drop_payload(payload);
                std::ptr::null()
            }
        }
    }

    /// A leaked NUL-terminated copy: the descriptor lives as long as the library.
    fn leak_c_str(s: &str, what: &str) -> *const c_char {
        CString::new(s).unwrap_or_else(|_| panic!("tvl plugin: {what} {s:?} contains a NUL byte")).into_raw()
    }

    fn build(name: &str, version: &str, specs: Vec<KindSpec>) -> &'static TvlPluginDescriptor {
        let kinds: Vec<TvlKind> = specs
            .iter()
            .map(|spec| {
                let params: Vec<TvlParam> = spec
                    .params
                    .iter()
                    .map(|p| TvlParam {
                        struct_size: size_of::<TvlParam>() as u32,
                        flags: p.flags(),
                        name: leak_c_str(p.name, "parameter name"),
                        doc: leak_c_str(p.doc, "parameter doc"),
                        default_value: p.default.unwrap_or(0.0),
                        min: p.min,
                        max: p.max,
                        dimension: p.dimension,
                        typical_min: p.typical.map_or(0.0, |t| t.0),
                        typical_max: p.typical.map_or(0.0, |t| t.1),
                        typical_unit: match p.typical {
                            Some((_, _, u, _)) if !u.is_empty() => leak_c_str(u, "typical unit"),
                            _ => std::ptr::null(),
                        },
                        typical_source: match p.typical {
                            Some((_, _, _, s)) if !s.is_empty() => leak_c_str(s, "typical source"),
                            _ => std::ptr::null(),
                        },
                    })
                    .collect();
                let params: &'static [TvlParam] = Box::leak(params.into_boxed_slice());
                TvlKind {
                    struct_size: size_of::<TvlKind>() as u32,
                    flags: if spec.has_thickness { abi::KIND_HAS_THICKNESS } else { 0 },
                    name: leak_c_str(spec.name, "kind name"),
                    doc: leak_c_str(spec.doc, "kind doc"),
                    params: params.as_ptr(),
                    param_count: params.len(),
                    stiffness: Some(spec.stiffness),
                    user_data: std::ptr::null(),
                }
            })
            .collect();
        let kinds: &'static [TvlKind] = Box::leak(kinds.into_boxed_slice());
        Box::leak(Box::new(TvlPluginDescriptor {
            abi_version: abi::ABI_VERSION,
            struct_size: size_of::<TvlPluginDescriptor>() as u32,
            name: leak_c_str(name, "plugin name"),
            version: leak_c_str(version, "plugin version"),
            kinds: kinds.as_ptr(),
            kind_count: kinds.len(),
        }))
    }

    /// The text of a panic payload (`panic!` gives a `&str` or a `String`).
    fn panic_message(payload: &(dyn Any + Send)) -> String {
        if let Some(s) = payload.downcast_ref::<&str>() {
            format!("panicked: {s}")
        } else if let Some(s) = payload.downcast_ref::<String>() {
            format!("panicked: {s}")
        } else {
            "panicked (no message)".to_owned()
        }
    }

    /// Drop a panic payload without letting a panicking `Drop` escape.
    fn drop_payload(payload: Box<dyn Any + Send>) {
        if let Err(again) = catch_unwind(AssertUnwindSafe(|| drop(payload))) {
            std::mem::forget(again);
        }
    }

    /// Copy `text` into the host's buffer, truncated at a char boundary,
    /// NUL-terminated.
    ///
    /// # Safety
    /// `buf` is null or valid for writes of `len` bytes.
    unsafe fn write_message(buf: *mut c_char, len: usize, text: &str) {
        if buf.is_null() || len == 0 {
            return;
        }
        let mut n = text.len().min(len - 1);
        while !text.is_char_boundary(n) {
            n -= 1;
        }
        // SAFETY: n + 1 ≤ len bytes are written, and the caller guarantees `buf`
        // is valid for `len` bytes; source and destination cannot overlap (the
        // source is our own string).
        unsafe {
            std::ptr::copy_nonoverlapping(text.as_ptr(), buf.cast::<u8>(), n);
            buf.add(n).write(0);
        }
    }

    /// The `TvlStiffnessFn` of kind `K`: checks the pointers, calls
    /// `K::stiffness` under `catch_unwind`, writes `out` or a message.
    ///
    /// # Safety
    /// The host's side of the ABI: `values` valid for `n_values` reads, `out`
    /// for 8 writes, `message` for `message_len` writes (or null).
    unsafe extern "C" fn trampoline<K: ComponentKind>(
        _user_data: *const c_void,
        values: *const f64,
        n_values: usize,
        omega: f64,
        area: f64,
        depth: f64,
        out: *mut f64,
        message: *mut c_char,
        message_len: usize,
    ) -> i32 {
        let result = catch_unwind(AssertUnwindSafe(|| {
            if out.is_null() {
                return Err(KindError::internal("the host passed a null output buffer"));
            }
            let values: &[f64] = if n_values == 0 {
                &[]
            } else if values.is_null() {
                return Err(KindError::internal("the host passed null parameter values"));
            } else {
                // SAFETY: non-null, and the host guarantees `n_values` readable,
                // initialised doubles that stay put for the duration of the call.
                unsafe { std::slice::from_raw_parts(values, n_values) }
            };
            K::stiffness(values, omega, area, depth)
        }));
        let (status, text) = match result {
            Ok(Ok(k)) => {
                for (i, z) in [k.k11, k.k12, k.k21, k.k22].into_iter().enumerate() {
                    // SAFETY: `out` is non-null (checked above, inside the closure
                    // that returned Ok) and valid for 8 doubles by the ABI; i < 4.
                    unsafe {
                        out.add(2 * i).write(z.re);
                        out.add(2 * i + 1).write(z.im);
                    }
                }
                return STATUS_OK;
            }
            Ok(Err(e)) => {
                let status = if e.status == STATUS_OK { STATUS_INTERNAL_ERROR } else { e.status };
                (status, e.message)
            }
            Err(payload) => {
                let text = panic_message(&*payload);
                drop_payload(payload);
                (STATUS_PANIC, text)
            }
        };
        // SAFETY: the ABI makes `message` null or valid for `message_len` bytes.
        unsafe { write_message(message, message_len, &text) };
        status
    }
}
