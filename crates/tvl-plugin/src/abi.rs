//! The plugin ABI, version 1: the `#[repr(C)]` types a plugin exports and the
//! host reads. `include/tvl_plugin.h` is the same ABI in C; a test compiles it
//! and compares every size and offset with the ones below.
//!
//! # Layout rules
//!
//! - The library exports one symbol, [`ENTRY_SYMBOL`] (`tvl_plugin_entry`), an
//!   [`EntryFn`] returning a pointer to a [`TvlPluginDescriptor`] that lives as
//!   long as the library (a static).
//! - Every struct starts with `uint32_t struct_size` (the descriptor with
//!   `uint32_t abi_version` before it). A host reads the version and size
//!   *before anything else*, and accepts a `struct_size` at least as large as
//!   its own definition (a later minor revision may append fields, which an
//!   older host ignores).
//! - The kinds and the parameters of a kind are contiguous arrays whose stride
//!   is the `struct_size` of their first element; every element of one array has
//!   the same `struct_size`, a multiple of 8.
//! - Strings are NUL-terminated UTF-8; names are identifiers
//!   (`[A-Za-z_][A-Za-z0-9_]*`). Docs may be null (read as empty).
//! - Every pointer stays valid, and everything it points at unchanged, for as
//!   long as the library is loaded (the host never unloads it).
//! - A `stiffness` function may be called from several threads at once.

use std::ffi::{c_char, c_void};
use std::fmt;

/// The ABI version this crate speaks (`TVL_PLUGIN_ABI_VERSION`).
pub const ABI_VERSION: u32 = 1;

/// The name of the one symbol a plugin exports, NUL-terminated.
pub const ENTRY_SYMBOL: &[u8] = b"tvl_plugin_entry\0";

/// `tvl_plugin_entry`: returns the plugin's static descriptor.
pub type EntryFn = unsafe extern "C" fn() -> *const TvlPluginDescriptor;

/// Status: the stiffness was written to `out`.
pub const STATUS_OK: i32 = 0;
/// Status: the parameter values are invalid together (a combination the
/// declared ranges cannot express, such as `kinf < k0`).
pub const STATUS_INVALID_PARAMETERS: i32 = 1;
/// Status: ω, area or depth is outside what the kind can evaluate.
pub const STATUS_OUT_OF_RANGE: i32 = 2;
/// Status: the plugin failed for a reason of its own.
pub const STATUS_INTERNAL_ERROR: i32 = 3;
/// Status: a Rust plugin panicked (caught by the SDK; never unwinds into the host).
pub const STATUS_PANIC: i32 = 4;

/// A short name for a status code, for messages.
pub fn status_name(code: i32) -> &'static str {
    match code {
        STATUS_OK => "ok",
        STATUS_INVALID_PARAMETERS => "invalid parameters",
        STATUS_OUT_OF_RANGE => "out of range",
        STATUS_INTERNAL_ERROR => "internal error",
        STATUS_PANIC => "panic",
        _ => "unknown status",
    }
}

/// [`TvlKind::flags`]: the kind has a thickness. It must declare a parameter
/// named `thickness` of dimension length; depth (and load spreading) advance
/// through it, and `area` and `depth` are taken at its mid-thickness.
pub const KIND_HAS_THICKNESS: u32 = 1 << 0;
/// Every kind flag this host understands; any other bit is rejected.
pub const KIND_KNOWN_FLAGS: u32 = KIND_HAS_THICKNESS;

/// [`TvlParam::flags`]: the parameter must be given (`default_value` is ignored).
pub const PARAM_REQUIRED: u32 = 1 << 0;
/// [`TvlParam::flags`]: the value must be strictly greater than `min`.
pub const PARAM_MIN_EXCLUSIVE: u32 = 1 << 1;
/// [`TvlParam::flags`]: the value must be strictly less than `max`.
pub const PARAM_MAX_EXCLUSIVE: u32 = 1 << 2;
/// [`TvlParam::flags`]: the value must be an integer (a count).
pub const PARAM_INTEGER: u32 = 1 << 3;
/// [`TvlParam::flags`] (ABI 1.1): the parameter has a typical range,
/// `typical_min` … `typical_max` (the struct must then be of this revision's
/// size). Without the flag those fields are ignored, so a zero-initialised 1.1
/// struct, or a 1.0 one, has none; a host older than 1.1 rejects the flag.
pub const PARAM_TYPICAL: u32 = 1 << 4;
/// Every parameter flag this host understands; any other bit is rejected.
pub const PARAM_KNOWN_FLAGS: u32 =
    PARAM_REQUIRED | PARAM_MIN_EXCLUSIVE | PARAM_MAX_EXCLUSIVE | PARAM_INTEGER | PARAM_TYPICAL;

/// The size of the message buffer the host passes to `stiffness`.
pub const MESSAGE_CAPACITY: usize = 1024;

/// `TvlStiffnessFn`: fill the dynamic stiffness of one component.
///
/// - `user_data`: the kind's [`TvlKind::user_data`], passed through unchanged;
/// - `values`, `n_values`: the parameter values in SI, in declaration order
///   (defaults filled in), `n_values == param_count`;
/// - `omega`: angular frequency ω = 2πf in rad/s;
/// - `area`, `depth`: the loaded area (m²) and depth (m) at the component
///   (at its mid-thickness if it has one), NaN above any `spread`;
/// - `out`: 8 doubles, K11, K12, K21, K22 as (re, im) pairs;
/// - `message`, `message_len`: a buffer for an optional NUL-terminated UTF-8
///   message (say why, on a non-zero status); write at most `message_len`
///   bytes including the NUL.
///
/// Returns a `STATUS_*` code; 0 means `out` holds the stiffness.
pub type TvlStiffnessFn = unsafe extern "C" fn(
    user_data: *const c_void,
    values: *const f64,
    n_values: usize,
    omega: f64,
    area: f64,
    depth: f64,
    out: *mut f64,
    message: *mut c_char,
    message_len: usize,
) -> i32;

/// `TvlDimension`: an SI dimension as integer exponents of mass (kg), length (m)
/// and time (s). A stiffness N/m is `{1, 0, -2}`, a pressure `{1, -1, -2}`; ratios
/// and angles are dimensionless `{0, 0, 0}`. `reserved` must be 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Dimension {
    pub mass: i8,
    pub length: i8,
    pub time: i8,
    pub reserved: i8,
}

impl Dimension {
    pub const fn new(mass: i8, length: i8, time: i8) -> Self {
        Dimension { mass, length, time, reserved: 0 }
    }
    /// A ratio, an angle, a count.
    pub const DIMENSIONLESS: Dimension = Dimension::new(0, 0, 0);
    /// kg
    pub const MASS: Dimension = Dimension::new(1, 0, 0);
    /// m
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0);
    /// m²
    pub const AREA: Dimension = Dimension::new(0, 2, 0);
    /// s
    pub const TIME: Dimension = Dimension::new(0, 0, 1);
    /// Hz = 1/s
    pub const FREQUENCY: Dimension = Dimension::new(0, 0, -1);
    /// m/s
    pub const VELOCITY: Dimension = Dimension::new(0, 1, -1);
    /// N = kg·m/s²
    pub const FORCE: Dimension = Dimension::new(1, 1, -2);
    /// N/m = kg/s²
    pub const STIFFNESS: Dimension = Dimension::new(1, 0, -2);
    /// N·s/m = kg/s (a dashpot)
    pub const DAMPING: Dimension = Dimension::new(1, 0, -1);
    /// Pa = N/m²
    pub const PRESSURE: Dimension = Dimension::new(1, -1, -2);
    /// N/m³, a bed modulus
    pub const BED_MODULUS: Dimension = Dimension::new(1, -2, -2);
    /// kg/m³
    pub const DENSITY: Dimension = Dimension::new(1, -3, 0);
}

impl fmt::Display for Dimension {
    /// `kg·m^-1·s^-2`, or `1` when dimensionless.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (unit, exp) in [("kg", self.mass), ("m", self.length), ("s", self.time)] {
            if exp == 0 {
                continue;
            }
            if !first {
                f.write_str("·")?;
            }
            first = false;
            f.write_str(unit)?;
            if exp != 1 {
                write!(f, "^{exp}")?;
            }
        }
        if first {
            f.write_str("1")?;
        }
        Ok(())
    }
}

/// The first 8 bytes of every descriptor of every ABI version: all a host
/// may read before it knows the version and size.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TvlAbiHeader {
    pub abi_version: u32,
    pub struct_size: u32,
}

/// `TvlPluginDescriptor`, what `tvl_plugin_entry` returns.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TvlPluginDescriptor {
    /// [`ABI_VERSION`] (1).
    pub abi_version: u32,
    /// `sizeof(TvlPluginDescriptor)` as the plugin was built.
    pub struct_size: u32,
    /// The plugin's name (non-null).
    pub name: *const c_char,
    /// The plugin's version, e.g. `"0.1.0"` (non-null).
    pub version: *const c_char,
    /// `kind_count` kinds (non-null when `kind_count > 0`).
    pub kinds: *const TvlKind,
    pub kind_count: usize,
}

/// `TvlKind`: one component kind.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TvlKind {
    /// `sizeof(TvlKind)`, also the stride of the kinds array.
    pub struct_size: u32,
    /// `KIND_*` bits.
    pub flags: u32,
    /// The kind's name, the first word of a component statement (non-null).
    pub name: *const c_char,
    /// A one-line description (may be null).
    pub doc: *const c_char,
    /// `param_count` parameters (non-null when `param_count > 0`).
    pub params: *const TvlParam,
    pub param_count: usize,
    /// The stiffness function (non-null).
    pub stiffness: Option<TvlStiffnessFn>,
    /// Passed unchanged to `stiffness`; may be null. Must point at data that
    /// is immutable (or synchronised) since `stiffness` runs on many threads.
    pub user_data: *const c_void,
}

/// `TvlParam`: one parameter of a kind.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TvlParam {
    /// `sizeof(TvlParam)`, also the stride of the parameter array.
    pub struct_size: u32,
    /// `PARAM_*` bits.
    pub flags: u32,
    /// The key in `key=value` (non-null, an identifier).
    pub name: *const c_char,
    /// A one-line description (may be null).
    pub doc: *const c_char,
    /// The value when the parameter is omitted; ignored if `PARAM_REQUIRED`.
    pub default_value: f64,
    /// Lower bound, `-INFINITY` for none (inclusive unless `PARAM_MIN_EXCLUSIVE`).
    pub min: f64,
    /// Upper bound, `INFINITY` for none (inclusive unless `PARAM_MAX_EXCLUSIVE`).
    pub max: f64,
    /// The SI dimension of the value.
    pub dimension: Dimension,
    // ---- appended in ABI 1.1, read only with [`PARAM_TYPICAL`] (a 1.0
    // struct of [`PARAM_V1_0_SIZE`] bytes has no typical range). ----
    /// The typical range, in SI, inclusive: a value outside it is legal but
    /// gets `tvl::warning::implausible`.
    pub typical_min: f64,
    pub typical_max: f64,
    /// The unit the range is shown in (`"MN/m3"`), a unit tvl reads of the
    /// parameter's dimension; null for the SI unit.
    pub typical_unit: *const c_char,
    /// Where the range comes from (a datasheet, a textbook); may be null.
    pub typical_source: *const c_char,
}

/// `sizeof(TvlParam)` of ABI 1.0, before the typical range was appended: a
/// host accepts parameter arrays of this stride (their typical range is
/// absent).
pub const PARAM_V1_0_SIZE: u32 = std::mem::offset_of!(TvlParam, typical_min) as u32;

// SAFETY: the ABI contract makes everything a descriptor points at immutable
// and alive for as long as the library is loaded (forever, since the host never
// unloads), and `user_data` must be thread-safe; so sharing or sending these
// plain-old-data structs between threads cannot race. This is also what lets a
// plugin keep its descriptor in a `static`.
unsafe impl Sync for TvlPluginDescriptor {}
// SAFETY: as for `Sync` above.
unsafe impl Send for TvlPluginDescriptor {}
// SAFETY: as for `TvlPluginDescriptor`.
unsafe impl Sync for TvlKind {}
// SAFETY: as for `TvlPluginDescriptor`.
unsafe impl Send for TvlKind {}
// SAFETY: as for `TvlPluginDescriptor`.
unsafe impl Sync for TvlParam {}
// SAFETY: as for `TvlPluginDescriptor`.
unsafe impl Send for TvlParam {}
