//! Every malformed plugin, at load time and at solve time (in a design or a
//! sweep point too), gives its own `tvl::plugin` diagnostic and exit status 1,
//! never a crash.

use super::support::*;

// ------------------------------------------- malformed plugins: load time

/// Load the library at `lib` by a `plugin` statement in a file whose track
/// is otherwise fine; expect exactly one error, a `tvl::plugin` naming the
/// problem, and status 1 from both `check` and `solve`.
fn assert_rejected_at_load(test: &str, lib: &Path, needles: &[&str]) {
    let dir = lib.parent().unwrap();
    let file =
        write(dir, &format!("{test}.tvl"), &format!("{}{}", plugin_line(lib), pad_track("t", "spring pad k=1GN/m")));
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1, "{diags:#?}");
    assert_eq!(diags.len(), 1, "{diags:#?}");
    assert_plugin_diagnostic(&diags, needles);
    assert_eq!(diags[0]["line"], 1);
    let o = tvl(&["solve", s(&file)]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("tvl::plugin"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
}

#[test]
fn entry_returning_null() {
    let dir = scratch("null_entry");
    let lib = c_plugin(
        &dir,
        "null_entry",
        "TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return NULL; }",
    );
    assert_rejected_at_load(
        "null_entry",
        &lib,
        &["cannot load plugin", "`tvl_plugin_entry` returned a null descriptor"],
    );
}

#[test]
fn entry_symbol_missing() {
    let dir = scratch("no_symbol");
    let lib = c_plugin(&dir, "no_symbol", "TVL_PLUGIN_EXPORT int not_the_entry(void) { return 1; }");
    assert_rejected_at_load("no_symbol", &lib, &["does not export the symbol `tvl_plugin_entry`"]);
}

#[test]
fn file_not_a_library() {
    let dir = scratch("not_a_library");
    let lib = write(&dir, &lib_name("text"), "this is a text file, not a shared library\n");
    assert_rejected_at_load("not_a_library", &lib, &["not a loadable shared library"]);
}

#[test]
fn missing_file_names_where_it_looked() {
    let dir = scratch("missing");
    let lib = dir.join(lib_name("nowhere"));
    assert_rejected_at_load("missing", &lib, &["no such file", "looked at"]);
}

/// A descriptor that is only the 8-byte header.
fn header_only(version: u32, size: u32) -> String {
    format!(
        "static const uint32_t HEADER[2] = {{{version}u, {size}u}};\n\
         TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) {{\n\
             return (const TvlPluginDescriptor *)(const void *)HEADER;\n\
         }}"
    )
}

#[test]
fn abi_versions_0_and_2() {
    for v in [0, 2] {
        let dir = scratch(&format!("abi_{v}"));
        let lib = c_plugin(&dir, &format!("abi_{v}"), &header_only(v, 40));
        assert_rejected_at_load(
            &format!("abi_{v}"),
            &lib,
            &[&format!("abi_version {v} not supported (this host speaks 1)")],
        );
    }
}

#[test]
fn struct_size_too_small() {
    let dir = scratch("small");
    let lib = c_plugin(&dir, "small", &header_only(1, 16));
    assert_rejected_at_load("small", &lib, &["struct_size too small in `struct_size` (16 < "]);
    let dir = scratch("small_kind");
    let lib = c_plugin(
        &dir,
        "small_kind",
        r#"static const TvlKind KINDS[] = {{16, 0, "pspring", NULL, SPRING_PARAMS, 2, pspring, NULL}}; PLUGIN(KINDS)"#,
    );
    assert_rejected_at_load("small_kind", &lib, &["struct_size too small in `kinds[0].struct_size` (16 < "]);
}

#[test]
fn a_kind_named_like_a_builtin() {
    let dir = scratch("named_mat");
    let lib = c_plugin(&dir, "named_mat", r#"static const TvlKind KINDS[] = {KIND("mat", pspring)}; PLUGIN(KINDS)"#);
    assert_rejected_at_load("named_mat", &lib, &["kind `mat` is named like a built-in kind"]);
}

// ------------------------------------------ malformed plugins: solve time

/// Solve a file with one track whose pad is `pad` (a kind of the plugin at
/// `lib`): `check` passes, `solve` fails with a `tvl::plugin` diagnostic that
/// names the plugin, the kind, the component and the frequency, and status 1.
fn assert_rejected_at_solve(test: &str, lib: &Path, pad: &str, needles: &[&str]) -> String {
    let dir = scratch(test);
    let file = write(&dir, "t.tvl", &format!("{}{}", plugin_line(lib), pad_track("t", pad)));
    let (status, diags) = check_json(&file, &[]);
    assert_eq!((status, diags.len()), (0, 0), "{diags:#?}");
    for format in ["table", "json"] {
        let out = dir.join("out");
        let o = tvl(&["solve", s(&file), "--format", format, "--output", s(&out)]);
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert!(!out.exists(), "an output was written");
        let err = stderr(&o);
        assert!(err.contains("tvl::plugin"), "{err}");
        for n in needles {
            assert!(err.contains(n), "`{n}` not in:\n{err}");
        }
    }
    stderr(&tvl(&["solve", s(&file)]))
}
#[test]
fn a_non_finite_result() {
    let dir = scratch("bad_results_nan");
    let lib = c_plugin(&dir, "bad", BAD_RESULTS);
    assert_rejected_at_solve(
        "nan",
        &lib,
        "nan_k pad k=500MN/m",
        &[
            "plugin `cplugin`",
            "kind `nan_k`",
            "component `pad`",
            "track `t`",
            "at 13 Hz",
            "non-finite",
            "K11 = 500000000 + NaNi",
        ],
    );
}

#[test]
fn an_asymmetric_result() {
    let dir = scratch("bad_results_asym");
    let lib = c_plugin(&dir, "bad", BAD_RESULTS);
    assert_rejected_at_solve(
        "asym",
        &lib,
        "lopsided pad k=500MN/m",
        &["kind `lopsided`", "component `pad`", "at 10 Hz", "non-symmetric", "K12 and K21 differ by 9.901e-3"],
    );
}

#[test]
fn a_refusal_with_a_status_and_message() {
    let dir = scratch("bad_results_status");
    let lib = c_plugin(&dir, "bad", BAD_RESULTS);
    assert_rejected_at_solve(
        "refuses",
        &lib,
        "refuses pad k=5GN/m",
        &["kind `refuses`", "component `pad`", "status 1 (invalid parameters): k must not exceed 1 GN/m here"],
    );
}

#[test]
fn a_panicking_plugin() {
    let err = assert_rejected_at_solve(
        "panic",
        rust_plugin("test-panic"),
        "panicky pad mode=1",
        &[
            "plugin `test-panic`",
            "kind `panicky`",
            "component `pad`",
            "at 10 Hz",
            "status 4 (panic)",
            "deliberate panic at ω = 62.83",
        ],
    );
    // the plugin's default panic hook printed its message; the host did not
    // panic (its status was 1, not 101) and said which plugin failed
    assert!(err.contains("panicked at plugins/test-panic/src/lib.rs"), "{err}");
}

#[test]
fn random_msd_needs_a_spread() {
    let text = "track t {
  mass top mass=20t
  random_msd layer thickness=0.4m n=10 cov=0.3 E=200MPa rho=2100kg/m3
  spread area=1m2 angle=0deg
  rock floor rho=2700kg/m3 cp=5000m/s
  load top 1kN
}
";
    let dir = scratch("random_msd_spread");
    let file = write(&dir, "t.tvl", &format!("{}{text}", plugin_line(rust_plugin("random-msd"))));
    let o = tvl(&["solve", s(&file)]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(err.contains("tvl::plugin") && err.contains("random_msd needs a spread above it"), "{err}");
    assert!(err.contains("component `layer`") && err.contains("at 10 Hz"), "{err}");
}

// ------------------------------ plugin failures in designs and sweep points

/// `pspring` that refuses a stiffness above 1 GN/m.
const CAPPED: &str = r#"
static int32_t capped(const void *ud, const double *v, size_t n, double omega, double area,
                      double depth, double out[8], char *msg, size_t len) {
    if (n == 2 && v[0] > 1e9) {
        snprintf(msg, len, "k must not exceed 1 GN/m here");
        return TVL_STATUS_INVALID_PARAMETERS;
    }
    return pspring(ud, v, n, omega, area, depth, out, msg, len);
}
static const TvlKind KINDS[] = {KIND("capped", capped)};
PLUGIN(KINDS)
"#;

/// A plugin that fails inside `tvl optimize` is reported as what it is — a
/// `tvl::plugin` naming the plugin, the kind and the component, through the
/// same mapping as `tvl solve` — not as a singular system; and a failure at a
/// sweep point names the component too (it once said `component ?`).
#[test]
fn a_plugin_failure_in_a_design_or_at_a_sweep_point_names_the_component() {
    let dir = scratch("capped_in_designs");
    let lib = c_plugin(&dir, "capped", CAPPED);
    let levels = "frequency 10Hz..100Hz step=1Hz\nbands third-octave 20Hz..80Hz\n\
                  transfer building method=empirical 20Hz=-38dB 25Hz=-38dB 31.5Hz=-38dB 40Hz=-38dB 50Hz=-38dB \
                  63Hz=-38dB 80Hz=-38dB\nlimit 32dBA transfer=building\n";
    let track = pad_track("t", "capped pad k=500MN/m")
        .replace("  load axle 1kN\n", "  load axle 1kN\n  choose pad.k 500MN/m 5GN/m\n");
    let file = write(&dir, "opt.tvl", &format!("{}{levels}{track}", plugin_line(&lib)));
    let o = tvl(&["optimize", s(&file)]);
    let err = stderr(&o);
    assert_eq!(code(&o), 1, "{err}");
    assert!(!err.contains("tvl::singular"), "{err}");
    for n in ["tvl::plugin", "plugin `cplugin`", "kind `capped`", "component `pad`", "at 10 Hz", "k must not exceed"] {
        assert!(err.contains(n), "`{n}` not in:\n{err}");
    }

    let track = pad_track("t", "capped pad k=500MN/m")
        .replace("  load axle 1kN\n", "  load axle 1kN\n  sweep pad.k 500MN/m..5GN/m steps=2\n");
    let file = write(&dir, "sweep.tvl", &format!("{}{track}", plugin_line(&lib)));
    let o = tvl(&["solve", s(&file)]);
    let err = stderr(&o);
    assert_eq!(code(&o), 1, "{err}");
    for n in ["tvl::plugin", "kind `capped`", "component `pad`", "at the sweep point", "at 10 Hz"] {
        assert!(err.contains(n), "`{n}` not in:\n{err}");
    }
}
