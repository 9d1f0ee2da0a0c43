//! The host side: load a plugin library, check its descriptor, and call its
//! kinds safely.
//!
//! [`load`] opens the library, finds `tvl_plugin_entry`, and reads the
//! descriptor defensively: the ABI version and struct size first, then every
//! pointer checked for null and alignment, every string for UTF-8 and a
//! bounded length, every declaration for sense. What it keeps is owned
//! (`String`s, `Vec`s) plus the kinds' function pointers, so a [`KindInfo`]
//! is `Send + Sync` and outlives nothing. Libraries are never unloaded.
//!
//! Errors carry no file path: the caller knows which `plugin` statement it was
//! loading and prefixes it (*cannot load plugin `x.so`: …*).

use std::collections::HashSet;
use std::ffi::{c_char, c_void};
use std::fmt;
use std::path::{Path, PathBuf};

use crate::abi::{
    self, Dimension, EntryFn, TvlAbiHeader, TvlKind, TvlParam, TvlPluginDescriptor, TvlStiffnessFn, ABI_VERSION,
    MESSAGE_CAPACITY,
};

/// Longest string (bytes, without the NUL) the host reads from a plugin. A
/// string without a terminator within this length is rejected rather than
/// read on forever.
pub const MAX_STRING_LEN: usize = 64 * 1024;
/// Most kinds one plugin may declare.
pub const MAX_KINDS: usize = 1024;
/// Most parameters one kind may declare.
pub const MAX_PARAMS: usize = 256;
/// Largest `|K12 − K21| / max|Kij|` accepted as symmetric.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// A loaded, checked plugin.
#[derive(Debug, Clone)]
pub struct LoadedPlugin {
    /// The path as given to [`load`].
    pub path: PathBuf,
    pub name: String,
    pub version: String,
    /// In declaration order.
    pub kinds: Vec<KindInfo>,
}

/// One component kind of a loaded plugin: owned copies of its declaration and
/// the function that computes its stiffness.
#[derive(Debug, Clone)]
pub struct KindInfo {
    /// The name of the plugin that provides the kind, for messages.
    pub plugin: String,
    pub name: String,
    /// One line; empty if the plugin gave none.
    pub doc: String,
    /// In declaration order: [`KindInfo::stiffness`] takes values in this order.
    pub params: Vec<ParamInfo>,
    /// The kind has a `thickness` parameter (a length) through which depth
    /// and spreading advance; area and depth are taken at its mid-thickness.
    pub has_thickness: bool,
    stiffness: TvlStiffnessFn,
    /// The kind's `user_data` pointer, kept as an address: the ABI requires
    /// it to be usable from any thread, and the host never dereferences it.
    user_data: usize,
}

/// One parameter of a plugin kind, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamInfo {
    pub name: String,
    /// One line; empty if the plugin gave none.
    pub doc: String,
    pub dimension: Dimension,
    /// `None`: the parameter is required.
    pub default: Option<f64>,
    /// Lower bound; `-inf` for none.
    pub min: f64,
    /// Upper bound; `inf` for none.
    pub max: f64,
    /// The value must be > `min` (else ≥).
    pub min_exclusive: bool,
    /// The value must be < `max` (else ≤).
    pub max_exclusive: bool,
    /// The value must be an integer.
    pub integer: bool,
    /// The typical range, when the plugin declares one (ABI 1.1).
    pub typical: Option<TypicalRange>,
}

/// A parameter's typical range as a plugin declares it: SI bounds, the unit
/// to show it in (empty: SI) and its source (empty: none given).
#[derive(Debug, Clone, PartialEq)]
pub struct TypicalRange {
    pub min: f64,
    pub max: f64,
    pub unit: String,
    pub source: String,
}

impl ParamInfo {
    pub fn required(&self) -> bool {
        self.default.is_none()
    }

    /// Whether `value` is finite, within the bounds, and an integer if it must be.
    pub fn admits(&self, value: f64) -> bool {
        value.is_finite()
            && if self.min_exclusive { value > self.min } else { value >= self.min }
            && if self.max_exclusive { value < self.max } else { value <= self.max }
            && (!self.integer || value.fract() == 0.0)
    }

    /// The allowed range as interval text: `(0, inf)`, `[0, 1)`, `any value`.
    pub fn range_text(&self) -> String {
        if self.min == f64::NEG_INFINITY && self.max == f64::INFINITY {
            return "any value".to_owned();
        }
        if self.max == f64::INFINITY {
            return format!("{} {}", if self.min_exclusive { ">" } else { ">=" }, self.min);
        }
        if self.min == f64::NEG_INFINITY {
            return format!("{} {}", if self.max_exclusive { "<" } else { "<=" }, self.max);
        }
        format!(
            "{}{}, {}{}",
            if self.min_exclusive { "(" } else { "[" },
            self.min,
            self.max,
            if self.max_exclusive { ")" } else { "]" }
        )
    }
}

impl KindInfo {
    /// The dynamic stiffness K11, K12, K21, K22 as (re, im), for parameter
    /// `values` in SI in the order of [`KindInfo::params`], angular frequency
    /// `omega`, and the `area` and `depth` at the component (NaN if undefined).
    ///
    /// A non-zero status, a non-finite entry and an asymmetric result are
    /// distinct errors.
    #[inline]
    pub fn stiffness(
        &self,
        values: &[f64],
        omega: f64,
        area: f64,
        depth: f64,
    ) -> Result<[(f64, f64); 4], StiffnessError> {
        if values.len() != self.params.len() {
            return Err(StiffnessError::WrongValueCount { expected: self.params.len(), found: values.len() });
        }
        // NaN: a plugin that reports success without writing is caught as NonFinite.
        let mut out = [f64::NAN; 8];
        // The message buffer is this thread's, zeroed once and reused: zeroing
        // 1 KiB per call would cost as much as the call. Every byte of it is
        // initialised, and an empty string unless the plugin writes one.
        let status = MESSAGE.with_borrow_mut(|message| {
            message[0] = 0;
            // SAFETY: the function pointer came from a descriptor that passed
            // `read_descriptor`, in a library that is never unloaded, so it is
            // still mapped; the ABI gives it this exact signature. `values` is
            // valid for `values.len()` reads, `out` for 8 writes and `message`
            // for `message.len()` writes, all for the duration of the call, and
            // the plugin may not keep them. `user_data` is passed back unchanged.
            let status = unsafe {
                (self.stiffness)(
                    self.user_data as *const c_void,
                    values.as_ptr(),
                    values.len(),
                    omega,
                    area,
                    depth,
                    out.as_mut_ptr(),
                    message.as_mut_ptr(),
                    message.len(),
                )
            };
            if status == abi::STATUS_OK {
                Ok(())
            } else {
                Err(StiffnessError::Status { code: status, message: message_text(&message[..]) })
            }
        });
        status?;
        let k = [(out[0], out[1]), (out[2], out[3]), (out[4], out[5]), (out[6], out[7])];
        const ENTRIES: [&str; 4] = ["K11", "K12", "K21", "K22"];
        for (entry, &(re, im)) in ENTRIES.iter().zip(&k) {
            if !(re.is_finite() && im.is_finite()) {
                return Err(StiffnessError::NonFinite { entry, value: (re, im) });
            }
        }
        // Exactly symmetric, the usual case, costs one comparison.
        if k[1] != k[2] {
            let abs = |(re, im): (f64, f64)| re.hypot(im);
            let scale = k.iter().copied().map(abs).fold(0.0, f64::max);
            let rel = abs((k[1].0 - k[2].0, k[1].1 - k[2].1)) / scale;
            if rel > SYMMETRY_TOLERANCE {
                return Err(StiffnessError::Asymmetric { rel });
            }
        }
        Ok(k)
    }
}

thread_local! {
    /// The message buffer [`KindInfo::stiffness`] lends to plugins.
    static MESSAGE: std::cell::RefCell<[c_char; MESSAGE_CAPACITY]> =
        const { std::cell::RefCell::new([0; MESSAGE_CAPACITY]) };
}

/// The text a plugin left in the message buffer: up to the first NUL (or the
/// whole buffer if it wrote none), invalid UTF-8 replaced, trimmed.
fn message_text(buf: &[c_char]) -> String {
    let bytes: Vec<u8> = buf.iter().map(|&c| c as u8).take_while(|&b| b != 0).collect();
    String::from_utf8_lossy(&bytes).trim().to_owned()
}

/// Why a call to a plugin kind's stiffness failed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum StiffnessError {
    /// The plugin returned a non-zero status, with its message (maybe empty).
    Status { code: i32, message: String },
    /// An entry of the result is NaN or infinite.
    NonFinite { entry: &'static str, value: (f64, f64) },
    /// K12 and K21 differ by `rel` relative to the largest entry.
    Asymmetric { rel: f64 },
    /// The caller passed the wrong number of values (a host bug).
    WrongValueCount { expected: usize, found: usize },
}

impl fmt::Display for StiffnessError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StiffnessError::Status { code, message } => {
                write!(f, "the plugin returned status {code} ({})", abi::status_name(*code))?;
                if message.is_empty() {
                    write!(f, " without a message")
                } else {
                    write!(f, ": {message}")
                }
            }
            StiffnessError::NonFinite { entry, value: (re, im) } => {
                write!(f, "the plugin returned a non-finite stiffness: {entry} = {re} + {im}i")
            }
            StiffnessError::Asymmetric { rel } => write!(
                f,
                "the plugin returned a non-symmetric stiffness: K12 and K21 differ by {rel:.3e} \
                 of the largest entry (tolerance {SYMMETRY_TOLERANCE:e})"
            ),
            StiffnessError::WrongValueCount { expected, found } => {
                write!(f, "{found} parameter values passed to a kind that declares {expected}")
            }
        }
    }
}

impl std::error::Error for StiffnessError {}

/// Why a plugin could not be loaded. Messages name the descriptor field at
/// fault (`kinds[1].params[0].name`).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum PluginError {
    /// The file could not be opened as a shared library (missing, not a
    /// library, wrong architecture, unresolved dependency).
    Open { message: String },
    /// The library does not export `tvl_plugin_entry`.
    MissingEntry { message: String },
    /// `tvl_plugin_entry` returned null.
    NullDescriptor,
    /// The descriptor speaks another ABI version.
    UnsupportedAbi { found: u32 },
    /// A `struct_size` is smaller than this host's definition of the struct.
    StructTooSmall { field: String, found: u32, required: u32 },
    /// A `struct_size` unusable as an array stride.
    BadStructSize { field: String, found: u32, reason: String },
    /// A pointer that must not be null is.
    NullPointer { field: String },
    /// A pointer is not aligned for what it points at.
    Misaligned { field: String },
    /// A string is not valid UTF-8.
    NotUtf8 { field: String },
    /// A string has no NUL within [`MAX_STRING_LEN`] bytes.
    StringTooLong { field: String },
    /// A count beyond the host's limits.
    CountTooLarge { field: String, count: usize, max: usize },
    /// A name that is not an identifier.
    BadName { field: String, name: String },
    /// Flag bits this host does not know.
    UnknownFlags { field: String, bits: u32 },
    /// Two kinds of the plugin share a name.
    DuplicateKind { kind: String },
    /// A kind named like one of the `reserved` names given to [`load`]: the
    /// built-in kinds and statement keywords (docs/plugins.md lists them).
    ReservedKind { kind: String },
    /// A kind with a thickness declares no `thickness` parameter.
    MissingThickness { kind: String },
    /// A parameter declaration that makes no sense.
    BadParam { kind: String, param: String, reason: String },
}

impl fmt::Display for PluginError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use PluginError::*;
        match self {
            Open { message } => write!(f, "not a loadable shared library: {message}"),
            MissingEntry { message } => write!(
                f,
                "the library does not export the symbol `tvl_plugin_entry` (is it a tvl plugin?): \
                 {message}"
            ),
            NullDescriptor => write!(f, "`tvl_plugin_entry` returned a null descriptor"),
            UnsupportedAbi { found } => {
                write!(f, "abi_version {found} not supported (this host speaks {ABI_VERSION})")
            }
            StructTooSmall { field, found, required } => {
                write!(f, "struct_size too small in `{field}` ({found} < {required})")
            }
            BadStructSize { field, found, reason } => {
                write!(f, "bad struct_size {found} in `{field}`: {reason}")
            }
            NullPointer { field } => write!(f, "null pointer in field `{field}`"),
            Misaligned { field } => write!(f, "misaligned pointer in field `{field}`"),
            NotUtf8 { field } => write!(f, "string not UTF-8 in field `{field}`"),
            StringTooLong { field } => {
                write!(f, "string in field `{field}` has no NUL terminator within {MAX_STRING_LEN} bytes")
            }
            CountTooLarge { field, count, max } => {
                write!(f, "`{field}` is {count}, more than the limit of {max}")
            }
            BadName { field, name } => write!(
                f,
                "`{}` in field `{field}` is not a name (letters, digits and `_`, not starting \
                 with a digit)",
                name.escape_debug()
            ),
            UnknownFlags { field, bits } => {
                write!(f, "unknown flag bits {bits:#x} in field `{field}` (built for a newer ABI?)")
            }
            DuplicateKind { kind } => write!(f, "the plugin declares kind `{kind}` twice"),
            ReservedKind { kind } => write!(f, "kind `{kind}` is named like a built-in kind or keyword of tvl"),
            MissingThickness { kind } => write!(
                f,
                "bad parameter declaration: kind `{kind}` has a thickness but declares no \
                 parameter `thickness`"
            ),
            BadParam { kind, param, reason } => {
                write!(f, "bad parameter declaration `{kind}.{param}`: {reason}")
            }
        }
    }
}

impl std::error::Error for PluginError {}

/// An error and its chain of sources, `a: b: c` (libloading puts the
/// loader's own message in the source).
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

/// Load the plugin at `path`, rejecting kinds named like any of `reserved`
/// (the built-in kinds and statement keywords, and the kinds of plugins
/// already loaded, if those should not be shadowed).
///
/// A bare file name is taken relative to the current directory, not looked up
/// on the system library path. The library is never unloaded, even when it
/// is rejected.
pub fn load(path: impl AsRef<Path>, reserved: &[&str]) -> Result<LoadedPlugin, PluginError> {
    let path = path.as_ref();
    // dlopen searches LD_LIBRARY_PATH and the system directories for a name
    // without a slash; a `plugin "x.so"` statement means the file `x.so`.
    let dl_path = if path.is_relative() && path.parent() == Some(Path::new("")) {
        Path::new(".").join(path)
    } else {
        path.to_owned()
    };
    // SAFETY: opening a library runs its initialisers, arbitrary code. A plugin
    // is code the user chose to run by naming it in a `plugin` statement;
    // the host defends against mistakes in it, not against malice.
    let library = unsafe { libloading::Library::new(dl_path.as_os_str()) }
        .map_err(|e| PluginError::Open { message: error_chain(&e) })?;
    // Never unload: the kinds keep raw function pointers into the library
    // (they would dangle), a Rust cdylib registers thread-local destructors
    // and other state that run at thread or process exit (unmapping their code
    // crashes then), and initialisers already ran even if we reject the
    // plugin below. Leaking a handle per loaded plugin costs nothing.
    let library: &'static libloading::Library = Box::leak(Box::new(library));
    // SAFETY: the ABI fixes the symbol's type as `EntryFn`. If a library
    // exports a `tvl_plugin_entry` of another type it is not a tvl plugin and
    // the call below is undefined behaviour; nothing can check that.
    let entry: EntryFn = match unsafe { library.get::<EntryFn>(abi::ENTRY_SYMBOL) } {
        Ok(symbol) => *symbol,
        Err(e) => return Err(PluginError::MissingEntry { message: error_chain(&e) }),
    };
    // SAFETY: the entry takes no arguments and returns a pointer, which
    // `read_descriptor` checks before use; the library stays loaded.
    let descriptor = unsafe { entry() };
    // SAFETY: the pointer comes from the entry of a library that is never
    // unloaded; by the ABI it is null or points at a descriptor valid forever.
    unsafe { read_descriptor(path, descriptor, reserved) }
}

/// Check and copy a descriptor already in memory (what [`load`] does after
/// calling the entry). Useful to test a plugin in-process, e.g. by calling the
/// `tvl_plugin_entry` that [`export_plugin!`](crate::export_plugin) generated.
///
/// # Safety
///
/// `descriptor` is null or points at a descriptor that follows the ABI —
/// every non-null pointer in it readable as documented — and stays valid,
/// with its code, for the rest of the program.
pub unsafe fn read_descriptor(
    path: &Path,
    descriptor: *const TvlPluginDescriptor,
    reserved: &[&str],
) -> Result<LoadedPlugin, PluginError> {
    if descriptor.is_null() {
        return Err(PluginError::NullDescriptor);
    }
    // Only the 8-byte header first: a descriptor of another ABI version may be
    // smaller (or less aligned) than ours, so nothing beyond it is read, nor
    // its alignment judged, until its version and size are known.
    check_aligned(descriptor.cast::<TvlAbiHeader>(), "descriptor")?;
    // SAFETY: non-null and aligned; every ABI version starts with these 8 bytes.
    let header = unsafe { descriptor.cast::<TvlAbiHeader>().read() };
    if header.abi_version != ABI_VERSION {
        return Err(PluginError::UnsupportedAbi { found: header.abi_version });
    }
    check_size::<TvlPluginDescriptor>(header.struct_size, "struct_size")?;
    check_aligned(descriptor, "descriptor")?;
    // SAFETY: the plugin declares at least `size_of::<TvlPluginDescriptor>()`
    // bytes of a v1 descriptor at this aligned address.
    let d = unsafe { descriptor.read() };
    // SAFETY: by the ABI, `name` is null or a NUL-terminated string.
    let name = unsafe { read_string(d.name, "name", false) }?;
    // SAFETY: by the ABI, `version` is null or a NUL-terminated string.
    let version = unsafe { read_string(d.version, "version", false) }?;
    // SAFETY: by the ABI, `kinds` points at `kind_count` kinds.
    let raw_kinds = unsafe { read_array(d.kinds, d.kind_count, "kinds", MAX_KINDS) }?;

    let mut seen = HashSet::new();
    let mut kinds = Vec::with_capacity(raw_kinds.len());
    for (i, k) in raw_kinds.iter().enumerate() {
        let at = format!("kinds[{i}]");
        check_flags(k.flags, abi::KIND_KNOWN_FLAGS, &format!("{at}.flags"))?;
        // SAFETY: by the ABI, a kind's `name` is null or a NUL-terminated string.
        let kind_name = unsafe { read_string(k.name, &format!("{at}.name"), false) }?;
        check_identifier(&kind_name, &format!("{at}.name"))?;
        if reserved.contains(&kind_name.as_str()) {
            return Err(PluginError::ReservedKind { kind: kind_name });
        }
        if !seen.insert(kind_name.clone()) {
            return Err(PluginError::DuplicateKind { kind: kind_name });
        }
        // SAFETY: by the ABI, a kind's `doc` is null or a NUL-terminated string.
        let doc = unsafe { read_string(k.doc, &format!("{at}.doc"), true) }?;
        let stiffness = k.stiffness.ok_or_else(|| PluginError::NullPointer { field: format!("{at}.stiffness") })?;
        // SAFETY: by the ABI, `params` points at `param_count` parameters.
        let raw_params = unsafe { read_array(k.params, k.param_count, &format!("{at}.params"), MAX_PARAMS) }?;
        let mut params: Vec<ParamInfo> = Vec::with_capacity(raw_params.len());
        for (j, p) in raw_params.iter().enumerate() {
            let pat = format!("{at}.params[{j}]");
            // SAFETY: by the ABI, a parameter's strings are null or NUL-terminated.
            let param = unsafe { read_param(p, &pat, &kind_name) }?;
            if params.iter().any(|q| q.name == param.name) {
                return Err(PluginError::BadParam {
                    kind: kind_name,
                    param: param.name,
                    reason: "declared twice".to_owned(),
                });
            }
            params.push(param);
        }
        let has_thickness = k.flags & abi::KIND_HAS_THICKNESS != 0;
        if has_thickness {
            check_thickness(&kind_name, &params)?;
        }
        kinds.push(KindInfo {
            plugin: name.clone(),
            name: kind_name,
            doc,
            params,
            has_thickness,
            stiffness,
            user_data: k.user_data as usize,
        });
    }
    Ok(LoadedPlugin { path: path.to_owned(), name, version, kinds })
}

/// Copy and check one parameter declaration.
///
/// # Safety
/// `p.name` and `p.doc` are null or NUL-terminated strings.
unsafe fn read_param(p: &TvlParam, at: &str, kind: &str) -> Result<ParamInfo, PluginError> {
    check_flags(p.flags, abi::PARAM_KNOWN_FLAGS, &format!("{at}.flags"))?;
    // SAFETY: the caller's guarantee.
    let name = unsafe { read_string(p.name, &format!("{at}.name"), false) }?;
    check_identifier(&name, &format!("{at}.name"))?;
    // SAFETY: the caller's guarantee.
    let doc = unsafe { read_string(p.doc, &format!("{at}.doc"), true) }?;
    let bad = |reason: String| PluginError::BadParam { kind: kind.to_owned(), param: name.clone(), reason };
    if p.dimension.reserved != 0 {
        return Err(bad("dimension.reserved must be 0".to_owned()));
    }
    if p.min.is_nan() || p.max.is_nan() {
        return Err(bad(format!("min ({}) and max ({}) must be numbers", p.min, p.max)));
    }
    if p.min > p.max {
        return Err(bad(format!("min {} > max {}", p.min, p.max)));
    }
    let mut info = ParamInfo {
        name: name.clone(),
        doc,
        dimension: p.dimension,
        default: None,
        min: p.min,
        max: p.max,
        min_exclusive: p.flags & abi::PARAM_MIN_EXCLUSIVE != 0,
        max_exclusive: p.flags & abi::PARAM_MAX_EXCLUSIVE != 0,
        integer: p.flags & abi::PARAM_INTEGER != 0,
        typical: None,
    };
    // ABI 1.1: a typical range, with its flag.
    if p.flags & abi::PARAM_TYPICAL != 0 {
        if p.struct_size < size_of::<TvlParam>() as u32 {
            return Err(bad(format!(
                "TVL_PARAM_TYPICAL needs the ABI 1.1 struct ({} bytes), but struct_size is {}",
                size_of::<TvlParam>(),
                p.struct_size
            )));
        }
        let (lo, hi) = (p.typical_min, p.typical_max);
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(bad(format!("typical range [{lo}, {hi}] must be two finite numbers, min ≤ max")));
        }
        if lo < info.min || hi > info.max {
            return Err(bad(format!("typical range [{lo}, {hi}] outside the allowed range {}", info.range_text())));
        }
        // SAFETY: the caller's guarantee covers the 1.1 strings too.
        let unit = unsafe { read_string(p.typical_unit, &format!("{at}.typical_unit"), true) }?;
        // SAFETY: as above.
        let source = unsafe { read_string(p.typical_source, &format!("{at}.typical_source"), true) }?;
        info.typical = Some(TypicalRange { min: lo, max: hi, unit, source });
    }
    if info.min == info.max && (info.min_exclusive || info.max_exclusive) {
        return Err(bad(format!("the range {} is empty", info.range_text())));
    }
    if p.flags & abi::PARAM_REQUIRED == 0 {
        if !info.admits(p.default_value) {
            return Err(bad(format!(
                "default {} outside the allowed range {}{}",
                p.default_value,
                info.range_text(),
                if info.integer { " of integers" } else { "" }
            )));
        }
        info.default = Some(p.default_value);
    }
    Ok(info)
}

/// A kind with a thickness needs `thickness`, a length, never negative.
fn check_thickness(kind: &str, params: &[ParamInfo]) -> Result<(), PluginError> {
    let Some(t) = params.iter().find(|p| p.name == "thickness") else {
        return Err(PluginError::MissingThickness { kind: kind.to_owned() });
    };
    let bad = |reason: String| PluginError::BadParam { kind: kind.to_owned(), param: "thickness".to_owned(), reason };
    if t.dimension != Dimension::LENGTH {
        return Err(bad(format!(
            "a kind with a thickness needs `thickness` of dimension length (m), not {}",
            t.dimension
        )));
    }
    if t.min < 0.0 {
        return Err(bad(format!("a thickness cannot be negative, but min is {}", t.min)));
    }
    Ok(())
}

fn check_identifier(name: &str, field: &str) -> Result<(), PluginError> {
    let mut chars = name.chars();
    let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(PluginError::BadName { field: field.to_owned(), name: name.to_owned() })
    }
}

fn check_flags(flags: u32, known: u32, field: &str) -> Result<(), PluginError> {
    match flags & !known {
        0 => Ok(()),
        bits => Err(PluginError::UnknownFlags { field: field.to_owned(), bits }),
    }
}

fn check_aligned<T>(ptr: *const T, field: &str) -> Result<(), PluginError> {
    if ptr.is_aligned() {
        Ok(())
    } else {
        Err(PluginError::Misaligned { field: field.to_owned() })
    }
}

fn check_size<T>(found: u32, field: &str) -> Result<(), PluginError> {
    let required = size_of::<T>() as u32;
    if found < required {
        Err(PluginError::StructTooSmall { field: field.to_owned(), found, required })
    } else {
        Ok(())
    }
}

/// Copy the NUL-terminated UTF-8 string at `ptr` (`""` for null if `nullable`).
///
/// # Safety
/// `ptr` is null or points at readable bytes up to a NUL, or at least
/// [`MAX_STRING_LEN`] + 1 readable bytes.
unsafe fn read_string(ptr: *const c_char, field: &str, nullable: bool) -> Result<String, PluginError> {
    if ptr.is_null() {
        return if nullable { Ok(String::new()) } else { Err(PluginError::NullPointer { field: field.to_owned() }) };
    }
    let mut bytes = Vec::new();
    loop {
        if bytes.len() > MAX_STRING_LEN {
            return Err(PluginError::StringTooLong { field: field.to_owned() });
        }
        // SAFETY: the caller guarantees the bytes up to the NUL (or the limit)
        // are readable; we stop at the first NUL.
        let b = unsafe { ptr.add(bytes.len()).cast::<u8>().read() };
        if b == 0 {
            break;
        }
        bytes.push(b);
    }
    String::from_utf8(bytes).map_err(|_| PluginError::NotUtf8 { field: field.to_owned() })
}

/// The v1 structs that start with `uint32_t struct_size` and come in arrays.
///
/// # Safety
/// All-zero bytes must be a valid value of the type (it holds integers,
/// floats, raw pointers and optional function pointers only).
unsafe trait Sized32: Copy {
    /// The smallest `struct_size` accepted: that of ABI 1.0.
    const MIN_SIZE: u32 = size_of::<Self>() as u32;
    /// Mark what a struct of `size` bytes, shorter than this host's, lacks.
    fn absent_tail(&mut self, _size: u32) {}
}
// SAFETY: integers, raw pointers and an `Option<fn>`: all-zero is valid.
unsafe impl Sized32 for TvlKind {}
// SAFETY: integers, floats and raw pointers: all-zero is valid.
unsafe impl Sized32 for TvlParam {
    const MIN_SIZE: u32 = abi::PARAM_V1_0_SIZE;
    fn absent_tail(&mut self, size: u32) {
        if size < size_of::<TvlParam>() as u32 {
            // A 1.0 parameter: no typical range (the zeros stand for none).
            self.typical_unit = std::ptr::null();
            self.typical_source = std::ptr::null();
        }
    }
}

/// Copy an array of `count` ABI structs at `ptr`, whose stride is the
/// `struct_size` of its first element (each element must repeat it).
///
/// # Safety
/// `ptr` is null or points at `count` elements, each of its `struct_size`
/// bytes and starting with that `u32`.
unsafe fn read_array<T: Sized32>(ptr: *const T, count: usize, field: &str, max: usize) -> Result<Vec<T>, PluginError> {
    if count == 0 {
        return Ok(Vec::new());
    }
    if count > max {
        return Err(PluginError::CountTooLarge { field: format!("{field} count"), count, max });
    }
    if ptr.is_null() {
        return Err(PluginError::NullPointer { field: field.to_owned() });
    }
    check_aligned(ptr, field)?;
    // SAFETY: non-null, aligned, count > 0: the first element's leading u32.
    let stride = unsafe { ptr.cast::<u32>().read() };
    if stride < T::MIN_SIZE {
        return Err(PluginError::StructTooSmall {
            field: format!("{field}[0].struct_size"),
            found: stride,
            required: T::MIN_SIZE,
        });
    }
    if !(stride as usize).is_multiple_of(align_of::<T>()) {
        return Err(PluginError::BadStructSize {
            field: format!("{field}[0].struct_size"),
            found: stride,
            reason: format!("an array stride must be a multiple of {}", align_of::<T>()),
        });
    }
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        // SAFETY: the caller guarantees `count` elements of `stride` bytes;
        // i < count ≤ max keeps the offset far below isize::MAX; the address
        // is aligned since `ptr` and `stride` are.
        let element = unsafe { ptr.cast::<u8>().add(i * stride as usize).cast::<T>() };
        // SAFETY: as above; every element starts with its u32 struct_size.
        let size = unsafe { element.cast::<u32>().read() };
        if size != stride {
            return Err(PluginError::BadStructSize {
                field: format!("{field}[{i}].struct_size"),
                found: size,
                reason: format!("the elements of an array share one size, and {field}[0] has {stride}"),
            });
        }
        // An older (shorter) struct: copy its bytes over zeros, then mark the
        // fields it does not have.
        let n = (stride as usize).min(size_of::<T>());
        // SAFETY: all-zero is a valid `T` (the `Sized32` contract).
        let mut value: T = unsafe { std::mem::zeroed() };
        // SAFETY: `n` ≤ stride readable bytes at `element`, `n` ≤ size_of::<T>()
        // writable bytes at `value`; the two do not overlap.
        unsafe { std::ptr::copy_nonoverlapping(element.cast::<u8>(), (&raw mut value).cast::<u8>(), n) };
        value.absent_tail(stride);
        out.push(value);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn kind_info_is_send_and_sync() {
        assert_send_sync::<KindInfo>();
        assert_send_sync::<LoadedPlugin>();
    }

    #[test]
    fn identifiers() {
        assert!(check_identifier("cspring", "f").is_ok());
        assert!(check_identifier("_a1", "f").is_ok());
        assert!(check_identifier("1a", "f").is_err());
        assert!(check_identifier("", "f").is_err());
        assert!(check_identifier("a-b", "f").is_err());
        assert!(check_identifier("é", "f").is_err());
    }

    #[test]
    fn message_text_stops_at_nul_and_tolerates_garbage() {
        let mut buf = [b'x' as c_char; 8];
        assert_eq!(message_text(&buf), "xxxxxxxx");
        buf[3] = 0;
        assert_eq!(message_text(&buf), "xxx");
        buf[0] = 0xff_u8 as c_char;
        assert_eq!(message_text(&buf), "\u{fffd}xx");
    }

    #[test]
    fn range_text() {
        let p = ParamInfo {
            name: "damp".into(),
            doc: String::new(),
            dimension: Dimension::DIMENSIONLESS,
            default: Some(0.0),
            min: 0.0,
            max: 1.0,
            min_exclusive: false,
            max_exclusive: true,
            integer: false,
            typical: None,
        };
        assert_eq!(p.range_text(), "[0, 1)");
        assert!(p.admits(0.0) && p.admits(0.5) && !p.admits(1.0) && !p.admits(f64::NAN));
        let q = ParamInfo { max: f64::INFINITY, min_exclusive: true, ..p };
        assert_eq!(q.range_text(), "> 0");
        assert!(!q.admits(0.0) && q.admits(1e9) && !q.admits(f64::INFINITY));
    }
}
