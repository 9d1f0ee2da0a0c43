//! Malformed C plugin descriptors, each rejected at load time with its own
//! error and without a crash: ABI versions and struct sizes, null pointers,
//! strings, kind names and flags, parameters and their ranges.

mod common;

use std::mem::size_of;

use common::{compile_c, err, load_c};
use tvl_plugin::abi::{TvlKind, TvlPluginDescriptor};
use tvl_plugin::host::{self, PluginError};

#[test]
fn a_typical_range_must_be_sound() {
    let e = bad_param(
        "typical_inverted",
        "x",
        "0",
        r#"TVL_PARAM_TYPICAL, "x", NULL, 0.5, 0.0, 1.0, {0, 0, 0, 0}, 0.9, 0.1, NULL, NULL"#,
    );
    assert!(e.to_string().contains("typical range"), "{e}");
    let e = bad_param(
        "typical_outside",
        "x",
        "0",
        r#"TVL_PARAM_TYPICAL, "x", NULL, 0.5, 0.0, 1.0, {0, 0, 0, 0}, 0.1, 2.0, NULL, NULL"#,
    );
    assert!(e.to_string().contains("outside the allowed range"), "{e}");
    let e = err(
        "typical_old_size",
        r#"
static const TvlParam PARAMS[] = {{TVL_PARAM_V1_0_SIZE, TVL_PARAM_TYPICAL, "k", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}}};
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "cspring", NULL, PARAMS, 1, cspring, NULL}};
PLUGIN(KINDS)
"#,
    );
    assert!(e.to_string().contains("ABI 1.1"), "{e}");
}

// ----------------------------------------------------- version and sizes

/// A descriptor that is only the 8-byte header: the host must not read past it.
fn header_only(version: u32, size: u32) -> String {
    format!(
        "static const uint32_t HEADER[2] = {{{version}u, {size}u}};\n\
         TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) {{\n\
             return (const TvlPluginDescriptor *)(const void *)HEADER;\n\
         }}"
    )
}

#[test]
fn abi_version_0_and_2_are_rejected_before_anything_else_is_read() {
    for v in [0, 2] {
        let e = err(&format!("abi_{v}"), &header_only(v, 8));
        assert_eq!(e, PluginError::UnsupportedAbi { found: v });
        assert_eq!(e.to_string(), format!("abi_version {v} not supported (this host speaks 1)"));
    }
}

#[test]
fn struct_size_too_small() {
    let e = err("small_descriptor", &header_only(1, 16));
    let want = size_of::<TvlPluginDescriptor>() as u32;
    assert_eq!(e, PluginError::StructTooSmall { field: "struct_size".into(), found: 16, required: want });
    assert_eq!(e.to_string(), format!("struct_size too small in `struct_size` (16 < {want})"));
}

#[test]
fn kind_struct_size_too_small() {
    let e = err(
        "small_kind",
        r#"
static const TvlKind KINDS[] = {{16, 0, "cspring", NULL, SPRING_PARAMS, 2, cspring, NULL}};
PLUGIN(KINDS)
"#,
    );
    let want = size_of::<TvlKind>() as u32;
    assert_eq!(e, PluginError::StructTooSmall { field: "kinds[0].struct_size".into(), found: 16, required: want });
}

#[test]
fn param_struct_size_too_small() {
    let e = err(
        "small_param",
        r#"
static const TvlParam PARAMS[] = {{8, 0, "k", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}}};
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "cspring", NULL, PARAMS, 1, cspring, NULL}};
PLUGIN(KINDS)
"#,
    );
    assert!(
        matches!(&e, PluginError::StructTooSmall { field, found: 8, .. } if field == "kinds[0].params[0].struct_size"),
        "{e:?}"
    );
}

#[test]
fn array_elements_must_share_one_struct_size() {
    let e = err(
        "mixed_sizes",
        r#"
static const TvlKind KINDS[] = {
    SPRING_KIND("a", cspring),
    {sizeof(TvlKind) + 8, 0, "b", NULL, SPRING_PARAMS, 2, cspring, NULL},
};
PLUGIN(KINDS)
"#,
    );
    assert!(matches!(&e, PluginError::BadStructSize { field, .. } if field == "kinds[1].struct_size"), "{e:?}");
}

// --------------------------------------------------------- null pointers

fn null_field(name: &str, body: &str, field: &str) {
    let e = err(name, body);
    assert_eq!(e, PluginError::NullPointer { field: field.into() });
    assert_eq!(e.to_string(), format!("null pointer in field `{field}`"));
}

#[test]
fn null_plugin_name_and_version() {
    null_field(
        "null_name",
        r#"static const TvlKind KINDS[] = {SPRING_KIND("a", cspring)};
static const TvlPluginDescriptor DESC = {1, sizeof(TvlPluginDescriptor), NULL, "1", KINDS, 1};
EXPORT(DESC)"#,
        "name",
    );
    null_field(
        "null_version",
        r#"static const TvlKind KINDS[] = {SPRING_KIND("a", cspring)};
static const TvlPluginDescriptor DESC = {1, sizeof(TvlPluginDescriptor), "p", NULL, KINDS, 1};
EXPORT(DESC)"#,
        "version",
    );
}

#[test]
fn null_kinds_array_with_a_count() {
    null_field(
        "null_kinds",
        "static const TvlPluginDescriptor DESC = {1, sizeof(TvlPluginDescriptor), \"p\", \"1\", NULL, 3};\nEXPORT(DESC)",
        "kinds",
    );
}

#[test]
fn no_kinds_at_all_is_fine() {
    let p = load_c(
        "no_kinds",
        "static const TvlPluginDescriptor DESC = {1, sizeof(TvlPluginDescriptor), \"p\", \"1\", NULL, 0};\nEXPORT(DESC)",
    )
    .unwrap();
    assert!(p.kinds.is_empty());
}

#[test]
fn null_kind_name_and_stiffness() {
    null_field(
        "null_kind_name",
        "static const TvlKind KINDS[] = {SPRING_KIND(\"a\", cspring), SPRING_KIND(NULL, cspring)};\nPLUGIN(KINDS)",
        "kinds[1].name",
    );
    null_field(
        "null_stiffness",
        "static const TvlKind KINDS[] = {SPRING_KIND(\"a\", NULL)};\nPLUGIN(KINDS)",
        "kinds[0].stiffness",
    );
}

#[test]
fn null_params_and_param_name() {
    null_field(
        "null_params",
        r#"static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "a", NULL, NULL, 2, cspring, NULL}};
PLUGIN(KINDS)"#,
        "kinds[0].params",
    );
    null_field(
        "null_param_name",
        r#"static const TvlParam PARAMS[] = {{sizeof(TvlParam), 0, NULL, NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}}};
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "a", NULL, PARAMS, 1, cspring, NULL}};
PLUGIN(KINDS)"#,
        "kinds[0].params[0].name",
    );
}

// ------------------------------------------------------------- strings

#[test]
fn strings_must_be_utf8() {
    let e = err("not_utf8", "static const TvlKind KINDS[] = {SPRING_KIND(\"caf\\xe9\", cspring)};\nPLUGIN(KINDS)");
    assert_eq!(e, PluginError::NotUtf8 { field: "kinds[0].name".into() });
    assert_eq!(e.to_string(), "string not UTF-8 in field `kinds[0].name`");
    let e = err(
        "doc_not_utf8",
        r#"static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "a", "\xff\xfe", SPRING_PARAMS, 2, cspring, NULL}};
PLUGIN(KINDS)"#,
    );
    assert_eq!(e, PluginError::NotUtf8 { field: "kinds[0].doc".into() });
}

#[test]
fn kind_names_must_be_identifiers() {
    let e = err("bad_name", "static const TvlKind KINDS[] = {SPRING_KIND(\"c spring\", cspring)};\nPLUGIN(KINDS)");
    assert_eq!(e, PluginError::BadName { field: "kinds[0].name".into(), name: "c spring".into() });
}

// ------------------------------------------------------------ the kinds

#[test]
fn kind_named_like_a_built_in_or_keyword() {
    for name in ["mat", "track", "sweep"] {
        let e = err(
            &format!("reserved_{name}"),
            &format!("static const TvlKind KINDS[] = {{SPRING_KIND(\"{name}\", cspring)}};\nPLUGIN(KINDS)"),
        );
        assert_eq!(e, PluginError::ReservedKind { kind: name.into() });
        assert!(e.to_string().contains("named like a built-in kind or keyword"), "{e}");
    }
    // the list is the caller's: without it, `mat` would load
    let lib = compile_c(
        "reserved_by_caller",
        "static const TvlKind KINDS[] = {SPRING_KIND(\"mat\", cspring)};\nPLUGIN(KINDS)",
    );
    assert!(host::load(&lib, &[]).is_ok());
}

#[test]
fn duplicate_kinds() {
    let e = err(
        "duplicate",
        "static const TvlKind KINDS[] = {SPRING_KIND(\"a\", cspring), SPRING_KIND(\"b\", cspring), SPRING_KIND(\"a\", cspring)};\nPLUGIN(KINDS)",
    );
    assert_eq!(e, PluginError::DuplicateKind { kind: "a".into() });
    assert_eq!(e.to_string(), "the plugin declares kind `a` twice");
}

#[test]
fn unknown_flags() {
    let e = err(
        "kind_flags",
        r#"static const TvlKind KINDS[] = {{sizeof(TvlKind), 1u << 7, "a", NULL, SPRING_PARAMS, 2, cspring, NULL}};
PLUGIN(KINDS)"#,
    );
    assert_eq!(e, PluginError::UnknownFlags { field: "kinds[0].flags".into(), bits: 0x80 });
}

// ------------------------------------------------------- the parameters

fn bad_param(name: &str, param: &str, kind_flags: &str, fields: &str) -> PluginError {
    let e = err(
        name,
        &format!(
            r#"static const TvlParam PARAMS[] = {{
    {{sizeof(TvlParam), TVL_PARAM_REQUIRED, "k", NULL, 0.0, 0.0, INFINITY, {{1, 0, -2, 0}}}},
    {{sizeof(TvlParam), {fields}}},
}};
static const TvlKind KINDS[] = {{{{sizeof(TvlKind), {kind_flags}, "pad", NULL, PARAMS, 2, cspring, NULL}}}};
PLUGIN(KINDS)"#
        ),
    );
    match &e {
        PluginError::BadParam { kind, param: p, .. } => {
            assert_eq!((kind.as_str(), p.as_str()), ("pad", param), "{e:?}");
        }
        PluginError::MissingThickness { kind } => assert_eq!(kind, "pad"),
        other => panic!("{name}: {other:?}"),
    }
    e
}

#[test]
fn min_above_max() {
    let e = bad_param("min_max", "x", "0", r#"0, "x", NULL, 0.5, 1.0, 0.0, {0, 0, 0, 0}"#);
    assert_eq!(e.to_string(), "bad parameter declaration `pad.x`: min 1 > max 0");
}

#[test]
fn nan_bound() {
    bad_param("nan_bound", "x", "0", r#"0, "x", NULL, 0.5, NAN, 1.0, {0, 0, 0, 0}"#);
}

#[test]
fn default_outside_the_range() {
    let e =
        bad_param("default_out", "damp", "0", r#"TVL_PARAM_MAX_EXCLUSIVE, "damp", NULL, 1.0, 0.0, 1.0, {0, 0, 0, 0}"#);
    assert_eq!(e.to_string(), "bad parameter declaration `pad.damp`: default 1 outside the allowed range [0, 1)");
    bad_param("default_nan", "damp", "0", r#"0, "damp", NULL, NAN, 0.0, 1.0, {0, 0, 0, 0}"#);
    bad_param("default_frac", "n", "0", r#"TVL_PARAM_INTEGER, "n", NULL, 1.5, 0.0, 9.0, {0, 0, 0, 0}"#);
    // a required parameter's default is ignored
    let p = load_c(
        "default_ignored",
        r#"static const TvlParam PARAMS[] = {
    {sizeof(TvlParam), TVL_PARAM_REQUIRED, "k", NULL, NAN, 0.0, 1.0, {1, 0, -2, 0}},
};
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "pad", NULL, PARAMS, 1, cspring, NULL}};
PLUGIN(KINDS)"#,
    )
    .unwrap();
    assert_eq!(p.kinds[0].params[0].default, None);
}

#[test]
fn empty_range() {
    bad_param("empty_range", "x", "0", r#"TVL_PARAM_MIN_EXCLUSIVE, "x", NULL, 1.0, 1.0, 1.0, {0, 0, 0, 0}"#);
}

#[test]
fn parameter_declared_twice() {
    let e = bad_param("param_twice", "k", "0", r#"0, "k", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}"#);
    assert!(e.to_string().ends_with("declared twice"), "{e}");
}

#[test]
fn parameter_flags_and_reserved_dimension_byte() {
    let e = err(
        "param_flags",
        r#"static const TvlParam PARAMS[] = {{sizeof(TvlParam), 1u << 9, "k", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}}};
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "pad", NULL, PARAMS, 1, cspring, NULL}};
PLUGIN(KINDS)"#,
    );
    assert_eq!(e, PluginError::UnknownFlags { field: "kinds[0].params[0].flags".into(), bits: 0x200 });
    bad_param("dim_reserved", "x", "0", r#"0, "x", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 1}"#);
}

#[test]
fn thickness_without_a_thickness_parameter() {
    let e = bad_param("no_thickness", "", "TVL_KIND_HAS_THICKNESS", r#"0, "depth", NULL, 0.0, 0.0, 1.0, {0, 1, 0, 0}"#);
    assert_eq!(e, PluginError::MissingThickness { kind: "pad".into() });
    assert!(e.to_string().contains("declares no parameter `thickness`"), "{e}");
}

#[test]
fn thickness_of_the_wrong_dimension_or_sign() {
    let e = bad_param(
        "thickness_pressure",
        "thickness",
        "TVL_KIND_HAS_THICKNESS",
        r#"TVL_PARAM_REQUIRED, "thickness", NULL, 0.0, 0.0, INFINITY, {1, -1, -2, 0}"#,
    );
    assert!(e.to_string().contains("not kg·m^-1·s^-2"), "{e}");
    bad_param(
        "thickness_negative",
        "thickness",
        "TVL_KIND_HAS_THICKNESS",
        r#"TVL_PARAM_REQUIRED, "thickness", NULL, 0.0, -1.0, INFINITY, {0, 1, 0, 0}"#,
    );
}
