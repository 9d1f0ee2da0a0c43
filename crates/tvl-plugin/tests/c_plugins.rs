//! C plugins compiled against `include/tvl_plugin.h` and loaded through the
//! host: the header stays in sync with the Rust ABI, a good plugin works, a
//! library that is not one is named as such, and a kind's stiffness results
//! are checked (non-finite, non-symmetric, refused) without a crash. The
//! malformed descriptors are in `c_malformed.rs`.

mod common;

use std::mem::{offset_of, size_of};

use common::{compile_c, err, load_c, scratch, RESERVED};
use tvl_plugin::abi::{Dimension, TvlKind, TvlParam, TvlPluginDescriptor, STATUS_OUT_OF_RANGE};
use tvl_plugin::host::{self, PluginError, StiffnessError};

// ---------------------------------------------------------------- the header

#[test]
fn header_layout_matches_the_rust_abi() {
    let lib = compile_c(
        "layout",
        r#"
#include <stddef.h>
#define F(T, f) offsetof(T, f)
struct align_desc { char c; TvlPluginDescriptor x; };
struct align_kind { char c; TvlKind x; };
struct align_param { char c; TvlParam x; };
static const size_t LAYOUT[] = {
    sizeof(TvlPluginDescriptor), F(TvlPluginDescriptor, abi_version),
    F(TvlPluginDescriptor, struct_size), F(TvlPluginDescriptor, name),
    F(TvlPluginDescriptor, version), F(TvlPluginDescriptor, kinds),
    F(TvlPluginDescriptor, kind_count),
    sizeof(TvlKind), F(TvlKind, struct_size), F(TvlKind, flags), F(TvlKind, name),
    F(TvlKind, doc), F(TvlKind, params), F(TvlKind, param_count), F(TvlKind, stiffness),
    F(TvlKind, user_data),
    sizeof(TvlParam), F(TvlParam, struct_size), F(TvlParam, flags), F(TvlParam, name),
    F(TvlParam, doc), F(TvlParam, default_value), F(TvlParam, min), F(TvlParam, max),
    F(TvlParam, dimension), F(TvlParam, typical_min), F(TvlParam, typical_max),
    F(TvlParam, typical_unit), F(TvlParam, typical_source), TVL_PARAM_V1_0_SIZE,
    sizeof(TvlDimension), F(TvlDimension, mass), F(TvlDimension, length),
    F(TvlDimension, time), F(TvlDimension, reserved),
    F(struct align_desc, x), F(struct align_kind, x), F(struct align_param, x),
    TVL_PLUGIN_ABI_VERSION, TVL_STATUS_OK, TVL_STATUS_INVALID_PARAMETERS,
    TVL_STATUS_OUT_OF_RANGE, TVL_STATUS_INTERNAL_ERROR, TVL_STATUS_PANIC,
    TVL_KIND_HAS_THICKNESS, TVL_PARAM_REQUIRED, TVL_PARAM_MIN_EXCLUSIVE,
    TVL_PARAM_MAX_EXCLUSIVE, TVL_PARAM_INTEGER, TVL_PARAM_TYPICAL, TVL_MESSAGE_CAPACITY,
};
TVL_PLUGIN_EXPORT size_t tvl_test_layout(size_t i) {
    return i < sizeof(LAYOUT) / sizeof(LAYOUT[0]) ? LAYOUT[i] : (size_t)-1;
}
"#,
    );
    use tvl_plugin::abi::*;
    let rust: Vec<(&str, usize)> = vec![
        ("sizeof(TvlPluginDescriptor)", size_of::<TvlPluginDescriptor>()),
        ("abi_version", offset_of!(TvlPluginDescriptor, abi_version)),
        ("struct_size", offset_of!(TvlPluginDescriptor, struct_size)),
        ("name", offset_of!(TvlPluginDescriptor, name)),
        ("version", offset_of!(TvlPluginDescriptor, version)),
        ("kinds", offset_of!(TvlPluginDescriptor, kinds)),
        ("kind_count", offset_of!(TvlPluginDescriptor, kind_count)),
        ("sizeof(TvlKind)", size_of::<TvlKind>()),
        ("struct_size", offset_of!(TvlKind, struct_size)),
        ("flags", offset_of!(TvlKind, flags)),
        ("name", offset_of!(TvlKind, name)),
        ("doc", offset_of!(TvlKind, doc)),
        ("params", offset_of!(TvlKind, params)),
        ("param_count", offset_of!(TvlKind, param_count)),
        ("stiffness", offset_of!(TvlKind, stiffness)),
        ("user_data", offset_of!(TvlKind, user_data)),
        ("sizeof(TvlParam)", size_of::<TvlParam>()),
        ("struct_size", offset_of!(TvlParam, struct_size)),
        ("flags", offset_of!(TvlParam, flags)),
        ("name", offset_of!(TvlParam, name)),
        ("doc", offset_of!(TvlParam, doc)),
        ("default_value", offset_of!(TvlParam, default_value)),
        ("min", offset_of!(TvlParam, min)),
        ("max", offset_of!(TvlParam, max)),
        ("dimension", offset_of!(TvlParam, dimension)),
        ("typical_min", offset_of!(TvlParam, typical_min)),
        ("typical_max", offset_of!(TvlParam, typical_max)),
        ("typical_unit", offset_of!(TvlParam, typical_unit)),
        ("typical_source", offset_of!(TvlParam, typical_source)),
        ("TVL_PARAM_V1_0_SIZE", PARAM_V1_0_SIZE as usize),
        ("sizeof(TvlDimension)", size_of::<Dimension>()),
        ("mass", offset_of!(Dimension, mass)),
        ("length", offset_of!(Dimension, length)),
        ("time", offset_of!(Dimension, time)),
        ("reserved", offset_of!(Dimension, reserved)),
        ("alignof(TvlPluginDescriptor)", align_of::<TvlPluginDescriptor>()),
        ("alignof(TvlKind)", align_of::<TvlKind>()),
        ("alignof(TvlParam)", align_of::<TvlParam>()),
        ("TVL_PLUGIN_ABI_VERSION", ABI_VERSION as usize),
        ("TVL_STATUS_OK", STATUS_OK as usize),
        ("TVL_STATUS_INVALID_PARAMETERS", STATUS_INVALID_PARAMETERS as usize),
        ("TVL_STATUS_OUT_OF_RANGE", STATUS_OUT_OF_RANGE as usize),
        ("TVL_STATUS_INTERNAL_ERROR", STATUS_INTERNAL_ERROR as usize),
        ("TVL_STATUS_PANIC", STATUS_PANIC as usize),
        ("TVL_KIND_HAS_THICKNESS", KIND_HAS_THICKNESS as usize),
        ("TVL_PARAM_REQUIRED", PARAM_REQUIRED as usize),
        ("TVL_PARAM_MIN_EXCLUSIVE", PARAM_MIN_EXCLUSIVE as usize),
        ("TVL_PARAM_MAX_EXCLUSIVE", PARAM_MAX_EXCLUSIVE as usize),
        ("TVL_PARAM_INTEGER", PARAM_INTEGER as usize),
        ("TVL_PARAM_TYPICAL", PARAM_TYPICAL as usize),
        ("TVL_MESSAGE_CAPACITY", MESSAGE_CAPACITY),
    ];
    // SAFETY: a library we just compiled; `tvl_test_layout` has this type.
    let c: Vec<usize> = unsafe {
        let lib = libloading::Library::new(lib.as_os_str()).unwrap();
        let f = lib.get::<unsafe extern "C" fn(usize) -> usize>(b"tvl_test_layout\0").unwrap();
        let mut values = Vec::new();
        for i in 0..=rust.len() {
            values.push(f(i));
        }
        std::mem::forget(lib);
        values
    };
    assert_eq!(c[rust.len()], usize::MAX, "the C table is longer than the Rust one");
    for (i, (what, r)) in rust.iter().enumerate() {
        assert_eq!(c[i], *r, "entry {i} ({what}): C {} vs Rust {r}", c[i]);
    }
}

// ------------------------------------------------------------ a good plugin

const GOOD: &str = r#"
/* Scales a spring by the double user_data points at. */
static int32_t scaled(const void *ud, const double *v, size_t n, double omega, double area,
                      double depth, double out[8], char *msg, size_t len) {
    int32_t s = cspring(NULL, v, n, omega, area, depth, out, msg, len);
    for (int i = 0; i < 8; i++) out[i] *= *(const double *)ud;
    return s;
}
/* Echoes its inputs: K11 = (omega, area), K12 = K21 = (depth, n), K22 = (v[0], 0). */
static int32_t echo(const void *ud, const double *v, size_t n, double omega, double area,
                    double depth, double out[8], char *msg, size_t len) {
    (void)ud; (void)msg; (void)len;
    out[0] = omega; out[1] = area;
    out[2] = depth; out[3] = (double)n;
    out[4] = depth; out[5] = (double)n;
    out[6] = v[0];  out[7] = 0.0;
    return TVL_STATUS_OK;
}
static const double TEN = 10.0;
static const TvlParam SLAB_PARAMS[] = {
    {sizeof(TvlParam), TVL_PARAM_REQUIRED | TVL_PARAM_MIN_EXCLUSIVE, "thickness", NULL,
     0.0, 0.0, INFINITY, {0, 1, 0, 0}},
    {sizeof(TvlParam), TVL_PARAM_INTEGER, "slices", "slice count", 4.0, 1.0, 100.0,
     {0, 0, 0, 0}},
};
static const TvlKind KINDS[] = {
    SPRING_KIND("cspring", cspring),
    {sizeof(TvlKind), 0, "cspring10", "ten springs", SPRING_PARAMS, 2, scaled, &TEN},
    {sizeof(TvlKind), TVL_KIND_HAS_THICKNESS, "slab", NULL, SLAB_PARAMS, 2, echo, NULL},
};
PLUGIN(KINDS)
"#;

#[test]
fn good_c_plugin_loads_and_computes() {
    let p = load_c("good", GOOD).unwrap();
    assert_eq!((p.name.as_str(), p.version.as_str()), ("cplugin", "1.2.3"));
    assert!(p.path.ends_with("libgood.so") || p.path.to_string_lossy().contains("good"));
    let names: Vec<_> = p.kinds.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(names, ["cspring", "cspring10", "slab"]);

    let spring = &p.kinds[0];
    assert_eq!(spring.plugin, "cplugin");
    assert_eq!(spring.doc, "a spring");
    assert!(!spring.has_thickness);
    let k = &spring.params[0];
    assert_eq!((k.name.as_str(), k.doc.as_str()), ("k", "static stiffness"));
    assert_eq!(k.dimension, Dimension::STIFFNESS);
    assert!(k.required() && k.min_exclusive && !k.max_exclusive && !k.integer);
    assert_eq!((k.min, k.max), (0.0, f64::INFINITY));
    let damp = &spring.params[1];
    assert_eq!(damp.default, Some(0.0));
    assert_eq!(damp.range_text(), "[0, 1)");

    // K = k(1 + 2iξ)·[[1, −1], [−1, 1]]
    let out = spring.stiffness(&[1e8, 0.1], 100.0, f64::NAN, f64::NAN).unwrap();
    assert_eq!(out, [(1e8, 2e7), (-1e8, -2e7), (-1e8, -2e7), (1e8, 2e7)]);

    // user_data reaches the function
    let out = p.kinds[1].stiffness(&[1e8, 0.0], 1.0, 1.0, 0.0).unwrap();
    assert_eq!(out[0], (1e9, 0.0));

    // a kind with a thickness, a null doc, an integer parameter, and its inputs
    let slab = &p.kinds[2];
    assert!(slab.has_thickness);
    assert_eq!(slab.doc, "");
    assert_eq!(slab.params[0].doc, "");
    assert!(slab.params[1].integer && slab.params[1].default == Some(4.0));
    let out = slab.stiffness(&[0.3, 4.0], 628.0, 0.78, 1.5).unwrap();
    assert_eq!(out, [(628.0, 0.78), (1.5, 2.0), (1.5, 2.0), (0.3, 0.0)]);

    // KindInfo is Send + Sync: call it from several threads at once
    let spring = spring.clone();
    std::thread::scope(|s| {
        for t in 0..4 {
            let spring = &spring;
            s.spawn(move || {
                for i in 0..1000 {
                    let k = 1.0 + (t * 1000 + i) as f64;
                    let out = spring.stiffness(&[k, 0.25], 1.0, 1.0, 0.0).unwrap();
                    assert_eq!(out[3], (k, 0.5 * k));
                }
            });
        }
    });
}

#[test]
fn loading_twice_gives_the_same_plugin() {
    let lib = compile_c("twice", GOOD);
    let a = host::load(&lib, RESERVED).unwrap();
    let b = host::load(&lib, RESERVED).unwrap();
    assert_eq!(a.kinds.len(), b.kinds.len());
    assert_eq!(a.kinds[0].stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0), b.kinds[0].stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0));
}

#[test]
fn larger_structs_from_a_newer_minor_revision_are_accepted() {
    // Each struct grown by trailing fields; the arrays stride by struct_size.
    let p = load_c(
        "larger",
        r#"
typedef struct { TvlParam p; double future[3]; } BigParam;
typedef struct { TvlKind k; double future[5]; } BigKind;
typedef struct { TvlPluginDescriptor d; const char *future; } BigDesc;
static const BigParam PARAMS[] = {
    {{sizeof(BigParam), TVL_PARAM_REQUIRED, "k", NULL, 0.0, 0.0, INFINITY, {1, 0, -2, 0}}, {0}},
    {{sizeof(BigParam), 0, "damp", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}}, {0}},
};
static const BigKind KINDS[] = {
    {{sizeof(BigKind), 0, "first", NULL, &PARAMS[0].p, 2, cspring, NULL}, {0}},
    {{sizeof(BigKind), 0, "second", NULL, &PARAMS[0].p, 2, cspring, NULL}, {0}},
};
static const BigDesc DESC = {{TVL_PLUGIN_ABI_VERSION, sizeof(BigDesc), "big", "2.0",
                              &KINDS[0].k, 2}, "later"};
TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return &DESC.d; }
"#,
    )
    .unwrap();
    let names: Vec<_> = p.kinds.iter().map(|k| k.name.as_str()).collect();
    assert_eq!(names, ["first", "second"]);
    assert_eq!(p.kinds[1].params[1].name, "damp");
    assert_eq!(p.kinds[1].stiffness(&[2.0, 0.5], 1.0, 1.0, 0.0).unwrap()[0], (2.0, 2.0));
}

/// ABI 1.1 appends a typical range to `TvlParam`: read with its flag, and a
/// 1.0 parameter array (stride `TVL_PARAM_V1_0_SIZE`) still loads, without one.
#[test]
fn typical_ranges_of_abi_1_1_and_parameters_of_abi_1_0() {
    let p = load_c(
        "typical",
        r#"
static const TvlParam NEW[] = {
    {sizeof(TvlParam), TVL_PARAM_REQUIRED | TVL_PARAM_TYPICAL, "k", NULL, 0.0, 0.0, INFINITY, {1, 0, -2, 0},
     1e7, 2e9, "MN/m", "rail pad datasheets"},
    {sizeof(TvlParam), 0, "damp", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}},
};
/* An ABI 1.0 plugin: its parameters end after `dimension`. */
typedef struct {
    uint32_t struct_size, flags; const char *name, *doc; double default_value, min, max;
    TvlDimension dimension;
} OldParam;
static const OldParam OLD[] = {
    {TVL_PARAM_V1_0_SIZE, TVL_PARAM_REQUIRED, "k", NULL, 0.0, 0.0, INFINITY, {1, 0, -2, 0}},
    {TVL_PARAM_V1_0_SIZE, 0, "damp", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}},
};
static const TvlKind KINDS[] = {
    {sizeof(TvlKind), 0, "newpad", NULL, NEW, 2, cspring, NULL},
    {sizeof(TvlKind), 0, "oldpad", NULL, (const TvlParam *)OLD, 2, cspring, NULL},
};
PLUGIN(KINDS)
"#,
    )
    .unwrap();
    assert_eq!(tvl_plugin::abi::PARAM_V1_0_SIZE, 56, "the 1.0 size is fixed forever");
    let t = p.kinds[0].params[0].typical.as_ref().expect("a typical range");
    assert_eq!((t.min, t.max, t.unit.as_str(), t.source.as_str()), (1e7, 2e9, "MN/m", "rail pad datasheets"));
    assert!(p.kinds[0].params[1].typical.is_none(), "no flag, no range (the zeros are ignored)");
    let old = &p.kinds[1].params;
    assert_eq!(old.len(), 2);
    assert!(old.iter().all(|q| q.typical.is_none()));
    assert_eq!(old[1].name, "damp");
    assert_eq!((old[1].max, old[1].default), (1.0, Some(0.0)));
    assert_eq!(p.kinds[1].stiffness(&[2.0, 0.5], 1.0, 1.0, 0.0).unwrap()[0], (2.0, 2.0));
}
// --------------------------------------------------- the library and entry

#[test]
fn file_not_a_library() {
    let dir = scratch("text_file");
    let path = dir.join("libnot_a_plugin.so");
    std::fs::write(&path, "this is a text file, not a shared library\n").unwrap();
    let e = host::load(&path, RESERVED).unwrap_err();
    eprintln!("{e}");
    let PluginError::Open { message } = &e else { panic!("{e:?}") };
    assert!(message.contains("invalid ELF header") || message.contains("too short"), "{message}");
    assert!(e.to_string().starts_with("not a loadable shared library: "));
}

#[test]
fn missing_file() {
    let path = scratch("missing_file").join("libnowhere.so");
    let e = host::load(&path, RESERVED).unwrap_err();
    eprintln!("{e}");
    let PluginError::Open { message } = &e else { panic!("{e:?}") };
    assert!(message.contains("No such file"), "{message}");
}

#[test]
fn bare_file_name_is_not_searched_on_the_library_path() {
    // `libm.so.6` exists on the system library path, but not in the cwd.
    let e = host::load("libm.so.6", RESERVED).unwrap_err();
    assert!(matches!(e, PluginError::Open { .. }), "{e:?}");
}

#[test]
fn symbol_missing() {
    let e = err("no_symbol", "TVL_PLUGIN_EXPORT int not_the_entry(void) { return 1; }");
    assert!(matches!(e, PluginError::MissingEntry { .. }), "{e:?}");
    assert!(e.to_string().contains("`tvl_plugin_entry`"));
}

#[test]
fn entry_returns_null() {
    let e = err("null_entry", "TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return NULL; }");
    assert_eq!(e, PluginError::NullDescriptor);
    assert_eq!(e.to_string(), "`tvl_plugin_entry` returned a null descriptor");
}

// ------------------------------------------------------- stiffness calls

fn one_kind(name: &str, function: &str) -> tvl_plugin::host::KindInfo {
    let p = load_c(
        name,
        &format!("{function}\nstatic const TvlKind KINDS[] = {{SPRING_KIND(\"bad\", stiffness)}};\nPLUGIN(KINDS)"),
    )
    .unwrap();
    p.kinds.into_iter().next().unwrap()
}

const SIGNATURE: &str = "static int32_t stiffness(const void *ud, const double *v, size_t n, double omega, double area, double depth, double out[8], char *msg, size_t len)";

#[test]
fn nan_output() {
    let kind = one_kind(
        "nan_output",
        &format!("{SIGNATURE} {{ int32_t s = cspring(ud, v, n, omega, area, depth, out, msg, len); out[5] = NAN; out[4] = 0; return s; }}"),
    );
    let e = kind.stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0).unwrap_err();
    eprintln!("{e}");
    let StiffnessError::NonFinite { entry: "K21", value } = e else { panic!("{e:?}") };
    assert!(value.1.is_nan());
}

#[test]
fn unwritten_output_is_caught_as_non_finite() {
    let kind = one_kind(
        "unwritten",
        &format!("{SIGNATURE} {{ (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out; (void)msg; (void)len; return 0; }}"),
    );
    let e = kind.stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0).unwrap_err();
    assert!(matches!(e, StiffnessError::NonFinite { entry: "K11", .. }), "{e:?}");
}

#[test]
fn infinite_output() {
    let kind = one_kind(
        "inf_output",
        &format!("{SIGNATURE} {{ int32_t s = cspring(ud, v, n, omega, area, depth, out, msg, len); out[0] = INFINITY; return s; }}"),
    );
    let e = kind.stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0).unwrap_err();
    assert!(matches!(e, StiffnessError::NonFinite { entry: "K11", .. }), "{e:?}");
}

#[test]
fn asymmetric_output() {
    let kind = one_kind(
        "asymmetric",
        &format!("{SIGNATURE} {{ int32_t s = cspring(ud, v, n, omega, area, depth, out, msg, len); out[4] *= 1.01; return s; }}"),
    );
    let e = kind.stiffness(&[2e8, 0.1], 1.0, 1.0, 0.0).unwrap_err();
    eprintln!("{e}");
    let StiffnessError::Asymmetric { rel } = e else { panic!("{e:?}") };
    assert!((rel - 0.01).abs() < 1e-3, "{rel}");
    assert!(
        e.to_string().starts_with("the plugin returned a non-symmetric stiffness: K12 and K21 differ by 9.712e-3"),
        "{e}"
    );
    // rounding-level asymmetry is accepted
    let kind = one_kind(
        "nearly_symmetric",
        &format!("{SIGNATURE} {{ int32_t s = cspring(ud, v, n, omega, area, depth, out, msg, len); out[4] *= 1.0 + 1e-13; return s; }}"),
    );
    assert!(kind.stiffness(&[2e8, 0.1], 1.0, 1.0, 0.0).is_ok());
}

#[test]
fn non_zero_status_with_message() {
    let kind = one_kind(
        "status_message",
        &format!("{SIGNATURE} {{ (void)ud; (void)v; (void)n; (void)area; (void)depth; (void)out; snprintf(msg, len, \"omega %g is above the model's limit\", omega); return TVL_STATUS_OUT_OF_RANGE; }}"),
    );
    let e = kind.stiffness(&[1.0, 0.0], 1e6, 1.0, 0.0).unwrap_err();
    assert_eq!(
        e,
        StiffnessError::Status { code: STATUS_OUT_OF_RANGE, message: "omega 1e+06 is above the model's limit".into() }
    );
    assert_eq!(e.to_string(), "the plugin returned status 2 (out of range): omega 1e+06 is above the model's limit");
}

#[test]
fn non_zero_status_without_message_and_unknown_code() {
    let kind = one_kind(
        "status_bare",
        &format!("{SIGNATURE} {{ (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out; (void)msg; (void)len; return 77; }}"),
    );
    let e = kind.stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0).unwrap_err();
    assert_eq!(e.to_string(), "the plugin returned status 77 (unknown status) without a message");
}

#[test]
fn message_filling_the_whole_buffer_without_nul() {
    let kind = one_kind(
        "message_overflow",
        &format!("{SIGNATURE} {{ (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out; memset(msg, 'x', len); return TVL_STATUS_INTERNAL_ERROR; }}"),
    );
    let StiffnessError::Status { code: 3, message } = kind.stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0).unwrap_err() else {
        panic!()
    };
    assert_eq!(message.len(), tvl_plugin::abi::MESSAGE_CAPACITY);
    assert!(message.bytes().all(|b| b == b'x'));
    // the host reuses one buffer per thread: a later failure without a
    // message does not inherit this one
    let bare = one_kind(
        "message_after_overflow",
        &format!("{SIGNATURE} {{ (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out; (void)msg; (void)len; return TVL_STATUS_INTERNAL_ERROR; }}"),
    );
    let e = bare.stiffness(&[1.0, 0.0], 1.0, 1.0, 0.0).unwrap_err();
    assert_eq!(e, StiffnessError::Status { code: 3, message: String::new() });
}

#[test]
fn wrong_value_count_is_refused_before_calling() {
    let p = load_c("value_count", GOOD).unwrap();
    let e = p.kinds[0].stiffness(&[1.0], 1.0, 1.0, 0.0).unwrap_err();
    assert_eq!(e, StiffnessError::WrongValueCount { expected: 2, found: 1 });
}

#[test]
fn sizes_on_64_bit_targets() {
    if size_of::<usize>() == 8 {
        assert_eq!(size_of::<TvlPluginDescriptor>(), 40);
        assert_eq!(size_of::<TvlKind>(), 56);
        // ABI 1.1 appended the typical range: 56 bytes in 1.0.
        assert_eq!(size_of::<TvlParam>(), 88);
        assert_eq!(tvl_plugin::abi::PARAM_V1_0_SIZE, 56);
    }
}
