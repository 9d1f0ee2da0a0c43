//! Plugins end to end, through the `tvl` binary: plugins compiled here (C,
//! with `cc`, against `tvl_plugin.h`) and the workspace's Rust plugin crates
//! (built by a nested cargo into a target directory of their own) are loaded
//! by `plugin` statements, `--plugin` and `TVL_PLUGIN_PATH`, give the numbers
//! of the built-in kinds they mirror, and every malformed one gives its own
//! `tvl::plugin` diagnostic and exit status 1 — never a crash. Most tests give
//! `--plugins` (the consent to run a file's plugins); the tests of consent
//! itself run without it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use serde_json::Value;

// ------------------------------------------------------------------ helpers

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-plugins").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn lib_name(stem: &str) -> String {
    format!("{}{stem}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

/// Run `tvl --plugins` with `args` in `cwd`, without colour and without a
/// `TVL_PLUGIN_PATH` from outside (unless `env` sets one).
fn tvl_in(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut all = vec!["--plugins"];
    all.extend(args);
    tvl_asked(cwd, &all, env)
}

/// Run `tvl` with exactly `args` (no `--plugins` unless given), as [`tvl_in`].
fn tvl_asked(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tvl"));
    cmd.args(args)
        .current_dir(cwd)
        .env("NO_COLOR", "1")
        .env("COLUMNS", "200")
        .env_remove("TVL_PLUGIN_PATH")
        .env_remove("RUST_BACKTRACE");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().unwrap()
}

fn tvl(args: &[&str]) -> Output {
    tvl_in(&workspace(), args, &[])
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The exit status, asserting the process was not killed by a signal.
fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or_else(|| panic!("tvl died of a signal: {:?}\n{}", o.status, stderr(o)))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The C prelude of the test plugins: the header, `pspring` — the built-in
/// `spring` given `k`, K = k(1 + 2iξ)[[1, −1], [−1, 1]] — and macros.
const PRELUDE: &str = r#"
#include <math.h>
#include <stdio.h>
#include "tvl_plugin.h"

#define UNUSED __attribute__((unused))

static UNUSED int32_t pspring(const void *ud, const double *v, size_t n, double omega,
                              double area, double depth, double out[8], char *msg,
                              size_t len) {
    (void)ud; (void)omega; (void)area; (void)depth;
    if (n != 2) {
        snprintf(msg, len, "expected 2 values, got %zu", n);
        return TVL_STATUS_INTERNAL_ERROR;
    }
    double re = v[0], im = 2.0 * v[1] * v[0];
    out[0] = re;  out[1] = im;
    out[2] = -re; out[3] = -im;
    out[4] = -re; out[5] = -im;
    out[6] = re;  out[7] = im;
    return TVL_STATUS_OK;
}

static UNUSED const TvlParam SPRING_PARAMS[] = {
    {sizeof(TvlParam), TVL_PARAM_REQUIRED | TVL_PARAM_MIN_EXCLUSIVE, "k", "static stiffness",
     0.0, 0.0, INFINITY, {1, 0, -2, 0}},
    {sizeof(TvlParam), TVL_PARAM_MAX_EXCLUSIVE, "damp", "damping ratio", 0.0, 0.0, 1.0,
     {0, 0, 0, 0}},
};

#define KIND(NAME, FN) {sizeof(TvlKind), 0, NAME, "a spring", SPRING_PARAMS, 2, FN, NULL}

#define PLUGIN(KINDS) \
    static const TvlPluginDescriptor DESC = {TVL_PLUGIN_ABI_VERSION, sizeof(TvlPluginDescriptor), \
        "cplugin", "1.0", KINDS, sizeof(KINDS) / sizeof(KINDS[0])}; \
    TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return &DESC; }
"#;

const PSPRING: &str = r#"static const TvlKind KINDS[] = {KIND("pspring", pspring)}; PLUGIN(KINDS)"#;

/// Compile a C file into the shared library `dir/lib<stem>.so`.
fn cc(dir: &Path, stem: &str, src: &Path) -> PathBuf {
    let lib = dir.join(lib_name(stem));
    let include = workspace().join("crates/tvl-plugin/include");
    let out = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".to_owned()))
        .args(["-std=c99", "-Wall", "-Wextra", "-Wno-missing-field-initializers", "-Werror", "-shared", "-fPIC", "-I"])
        .arg(&include)
        .arg("-o")
        .arg(&lib)
        .arg(src)
        .arg("-lm")
        .output()
        .expect("running the C compiler `cc` (set CC to use another)");
    assert!(out.status.success(), "compiling {}:\n{}", src.display(), String::from_utf8_lossy(&out.stderr));
    lib
}

/// Compile `PRELUDE + body` into `dir/lib<stem>.so`.
fn c_plugin(dir: &Path, stem: &str, body: &str) -> PathBuf {
    let src = dir.join(format!("{stem}.c"));
    std::fs::write(&src, format!("{PRELUDE}\n{body}\n")).unwrap();
    cc(dir, stem, &src)
}

/// Build the workspace's Rust plugin crates once per test binary, into a
/// target directory of their own (so the nested cargo does not wait for the
/// lock of the `cargo test` running us), and map each crate name to its
/// cdylib, as cargo reports it.
fn rust_plugins() -> &'static HashMap<String, PathBuf> {
    static LIBS: OnceLock<HashMap<String, PathBuf>> = OnceLock::new();
    LIBS.get_or_init(|| {
        let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plugin-target");
        let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()))
            .arg("build")
            .arg("--manifest-path")
            .arg(workspace().join("Cargo.toml"))
            .args(["-p", "zener-pad", "-p", "random-msd", "-p", "test-panic", "--message-format=json"])
            .arg("--target-dir")
            .arg(&target)
            .env_remove("CARGO_BUILD_TARGET")
            .output()
            .expect("running cargo");
        assert!(out.status.success(), "building the plugin crates:\n{}", String::from_utf8_lossy(&out.stderr));
        let mut libs = HashMap::new();
        for line in String::from_utf8_lossy(&out.stdout).lines() {
            let Ok(msg) = serde_json::from_str::<Value>(line) else { continue };
            if msg["reason"] != "compiler-artifact" {
                continue;
            }
            let kinds = msg["target"]["kind"].as_array().cloned().unwrap_or_default();
            if !kinds.iter().any(|k| k == "cdylib") {
                continue;
            }
            let name = msg["target"]["name"].as_str().unwrap().replace('_', "-");
            let suffix = std::env::consts::DLL_SUFFIX;
            let lib = msg["filenames"]
                .as_array()
                .unwrap()
                .iter()
                .filter_map(Value::as_str)
                .find(|f| f.ends_with(suffix))
                .unwrap_or_else(|| panic!("no {suffix} among the artifacts of {name}: {msg}"));
            libs.insert(name, PathBuf::from(lib));
        }
        for want in ["zener-pad", "random-msd", "test-panic"] {
            assert!(libs.contains_key(want), "cargo reported no cdylib for {want}: {libs:?}");
        }
        libs
    })
}

fn rust_plugin(name: &str) -> &'static Path {
    &rust_plugins()[name]
}

/// A .tvl line that loads the library at `lib` (an absolute path).
fn plugin_line(lib: &Path) -> String {
    format!("plugin \"{}\"\n", lib.display())
}

/// A track with a pad between the axle and the sleeper, the pad's statement given.
fn pad_track(name: &str, pad: &str) -> String {
    format!(
        "track {name} {{
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass axle mass=1200kg
  {pad}
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}}
"
    )
}

/// Write `text` to `dir/name` and return its path.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `tvl solve --format json` of a file, asserting success.
fn solve_json(file: &Path, extra: &[&str]) -> Value {
    let mut args = extra.to_vec();
    args.extend(["solve", s(file), "--format", "json"]);
    let o = tvl(&args);
    assert_eq!(code(&o), 0, "tvl {args:?}:\n{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `tvl check --format json` of a file: (exit status, diagnostics).
fn check_json(file: &Path, extra: &[&str]) -> (i32, Vec<Value>) {
    let mut args = extra.to_vec();
    args.extend(["check", "--format", "json", s(file)]);
    let o = tvl(&args);
    let v: Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("tvl {args:?}: not JSON ({e}):\n{}\n{}", stdout(&o), stderr(&o)));
    (code(&o), v["diagnostics"].as_array().unwrap().clone())
}

/// Every number of a JSON value, in order (for comparing two solutions).
fn numbers(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(n) => out.push(n.as_f64().unwrap()),
        Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

/// Assert two solved tracks agree: every array of numbers to `rel` of its
/// largest magnitude (a component of a displacement near zero is compared at
/// the scale of its array).
fn assert_same_track(a: &Value, b: &Value, rel: f64) {
    let fields =
        [("nodes", &a["nodes"], &b["nodes"]), ("floor", &a["floor"], &b["floor"]), ("bands", &a["bands"], &b["bands"])];
    for (what, x, y) in fields {
        let keys: Vec<String> = match x {
            Value::Object(o) => o.keys().cloned().collect(),
            _ => vec![String::new()],
        };
        for key in keys {
            let (xa, ya) = if key.is_empty() { (x, y) } else { (&x[&key], &y[&key]) };
            let (mut p, mut q) = (Vec::new(), Vec::new());
            numbers(xa, &mut p);
            numbers(ya, &mut q);
            assert_eq!(p.len(), q.len(), "{what}.{key}: lengths differ");
            let scale = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (i, (u, v)) in p.iter().zip(&q).enumerate() {
                assert!((u - v).abs() <= rel * scale, "{what}.{key}[{i}]: {u} vs {v} (scale {scale})");
            }
        }
    }
}

fn assert_plugin_diagnostic(diags: &[Value], needles: &[&str]) {
    let found = diags.iter().find(|d| d["code"] == "tvl::plugin");
    let Some(d) = found else { panic!("no tvl::plugin diagnostic among {diags:#?}") };
    assert_eq!(d["severity"], "error");
    let msg = d["message"].as_str().unwrap();
    for n in needles {
        assert!(msg.contains(n), "`{n}` not in the message: {msg}");
    }
}

// ------------------------------------------------ a plugin spring = `spring`

#[test]
fn a_plugin_spring_gives_the_numbers_of_the_builtin_spring() {
    let dir = scratch("pspring");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(
        &dir,
        "pads.tvl",
        &format!(
            "{}{}{}",
            plugin_line(&lib),
            pad_track("builtin", "spring pad k=500MN/m damp=10%"),
            pad_track("plugin", "pspring pad k=500MN/m damp=10%")
        ),
    );
    let v = solve_json(&file, &[]);
    let tracks = v["tracks"].as_array().unwrap();
    assert_eq!(tracks.len(), 2);
    assert_eq!(tracks[0]["frequency_hz"], tracks[1]["frequency_hz"]);
    assert_same_track(&tracks[0], &tracks[1], 1e-12);
}

#[test]
fn plugin_parameters_get_the_builtin_checks() {
    let dir = scratch("pspring_params");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(
        &dir,
        "bad.tvl",
        &format!(
            "{}{}{}{}{}{}",
            plugin_line(&lib),
            pad_track("a", "pspring pad k=-5MN/m"),
            pad_track("b", "pspring pad k=5MPa"),
            pad_track("c", "pspring pad k=5MN/m kk=5MN/m"),
            pad_track("d", "pspring pad damp=1%"),
            pad_track("e", "pspring pad k=5MN/m damp=1")
        ),
    );
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1);
    let codes: Vec<&str> = diags.iter().map(|d| d["code"].as_str().unwrap()).collect();
    for want in ["tvl::range", "tvl::dimension", "tvl::unknown_param", "tvl::missing_param"] {
        assert!(codes.contains(&want), "no {want} among {diags:#?}");
    }
    assert_eq!(diags.iter().filter(|d| d["code"] == "tvl::range").count(), 2, "{diags:#?}");
    let unknown = diags.iter().find(|d| d["code"] == "tvl::unknown_param").unwrap();
    assert!(unknown["help"].as_str().unwrap().contains("`k`"), "{unknown:#}");
}

// ------------------------------------------------------- the example plugins

#[test]
fn the_c_example_builds_with_cc_and_solves() {
    let dir = scratch("c_example");
    let example = workspace().join("plugins/c-example");
    cc(&dir, "kelvin", &example.join("kelvin.c"));
    // the example file as shipped, beside the library: `plugin "kelvin"`
    let file = dir.join("kelvin.tvl");
    std::fs::copy(example.join("kelvin.tvl"), &file).unwrap();
    let o = tvl_in(&dir, &["solve", "kelvin.tvl"], &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("insertion loss of viscous_pad against hysteretic_pad"), "{}", stdout(&o));

    // a mass on the Kelvin–Voigt element on a rigid floor:
    // F_floor/F = K/(K − Mω²), K = k + iωc
    let (m, k, c) = (100.0, 1e6, 300.0);
    let text = format!(
        "plugin \"kelvin\"\nfrequency 1Hz..50Hz step=0.25Hz\nbands third-octave 2Hz..40Hz\n\
         track t {{\n  mass top mass={m}kg\n  kelvin el k={k}N/m c={c}N*s/m\n  \
         spread area=1m2 angle=0deg\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load top 1N\n}}\n"
    );
    let v = solve_json(&write(&dir, "sdof.tvl", &text), &[]);
    let t = &v["tracks"][0];
    for (f, force) in t["frequency_hz"].as_array().unwrap().iter().zip(t["floor"]["force_n"].as_array().unwrap()) {
        let w = 2.0 * std::f64::consts::PI * f.as_f64().unwrap();
        let (kr, ki) = (k - m * w * w, w * c); // K − Mω²
        let den = kr * kr + ki * ki;
        // K / (K − Mω²) with K = k + iωc
        let (re, im) = ((k * kr + w * c * ki) / den, (w * c * kr - k * ki) / den);
        let (fr, fi) = (force[0].as_f64().unwrap(), force[1].as_f64().unwrap());
        let scale = re.hypot(im);
        assert!((fr - re).hypot(fi - im) <= 1e-12 * scale, "{f} Hz: {fr} + {fi}i vs {re} + {im}i");
    }
}

/// The C example declares a typical range for `k` (ABI 1.1): a bare `k=500`
/// (meant: MN/m) warns as a built-in parameter would, naming MN/m.
#[test]
fn a_plugin_typical_range_warns_like_a_builtin_one() {
    let dir = scratch("c_example_typical");
    let example = workspace().join("plugins/c-example");
    cc(&dir, "kelvin", &example.join("kelvin.c"));
    let text = "plugin \"kelvin\"\ntrack t {\n  mass top mass=100kg\n  kelvin el k=500 c=300N*s/m\n  \
                spread area=1m2 angle=0deg\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load top 1N\n}\n";
    let file = write(&dir, "typical.tvl", text);
    let o = tvl_in(&dir, &["check", file.to_str().unwrap()], &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("tvl::warning::implausible") && err.contains("`k=500MN/m`"), "{err}");
    assert!(err.contains("1–10000 MN/m") && err.contains("rail pad and baseplate datasheets"), "{err}");
    let o = tvl_in(&dir, &["check", "--deny-warnings", file.to_str().unwrap()], &[]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
}

#[test]
fn random_msd_without_scatter_is_the_builtin_mat() {
    let dir = scratch("random_msd_mat");
    let lib = rust_plugin("random-msd");
    let layer = |kind: &str| {
        format!(
            "track {kind} {{
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%
  {}
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
}}
",
            if kind == "mat" {
                "mat granular thickness=0.4m s=500MN/m3 rho=2100kg/m3 damp=2%".to_owned()
            } else {
                format!(
                    "random_msd granular thickness=0.4m n={kind_n} cov=0 seed=3 E=200MPa rho=2100kg/m3",
                    kind_n = &kind[1..]
                )
            }
        )
    };
    let text = format!("{}{}{}{}", plugin_line(lib), layer("mat"), layer("n1"), layer("n1000"));
    let v = solve_json(&write(&dir, "layers.tvl", &text), &[]);
    let t = v["tracks"].as_array().unwrap();
    // the node depths and areas too: the plugin's thickness advances the spread
    assert_eq!(t[0]["footprint_area_m2"], t[1]["footprint_area_m2"]);
    assert_same_track(&t[0], &t[1], 1e-12);
    assert_same_track(&t[0], &t[2], 1e-12);
}

#[test]
fn random_msd_fig4c_example_runs_and_one_path_is_the_mean_layer() {
    let dir = scratch("fig4c");
    let example = workspace().join("plugins/random-msd/examples/fig4c.tvl");
    let text = std::fs::read_to_string(example).unwrap();
    let line = text.lines().find(|l| l.starts_with("plugin ")).unwrap();
    let text = text.replace(line, plugin_line(rust_plugin("random-msd")).trim_end());
    let v = solve_json(&write(&dir, "fig4c.tvl", &text), &[]);
    let tracks: HashMap<&str, &Value> =
        v["tracks"].as_array().unwrap().iter().map(|t| (t["name"].as_str().unwrap(), t)).collect();
    assert_eq!(tracks.len(), 7);
    // n = 1 is the mean layer whatever the scatter: the `mat` with 2 %
    assert_same_track(tracks["n1"], tracks["sdof_2pct"], 1e-12);
    // and 1000 random paths smear the 246 Hz resonance: the largest floor
    // force over the grid drops several-fold
    let peak = |t: &Value| {
        t["floor"]["force_n"]
            .as_array()
            .unwrap()
            .iter()
            .fold(0.0f64, |m, z| m.max(z[0].as_f64().unwrap().hypot(z[1].as_f64().unwrap())))
    };
    let (one, many, damped) = (peak(tracks["n1"]), peak(tracks["n1000"]), peak(tracks["sdof_23pct"]));
    assert!(many < 0.3 * one, "peak |F|: n=1 {one} N, n=1000 {many} N");
    assert!(many < 1.5 * damped && many > 0.75 * damped, "peak |F|: n=1000 {many} N, 23 % mat {damped} N");
}

#[test]
fn zener_pad_loads_and_solves() {
    let dir = scratch("zener");
    let text = format!(
        "{}{}",
        plugin_line(rust_plugin("zener-pad")),
        pad_track("soft", "zener_pad pad k0=500MN/m kinf=1500MN/m tau=0.2ms alpha=1")
    );
    let v = solve_json(&write(&dir, "zener.tvl", &text), &[]);
    assert_eq!(v["tracks"][0]["name"], "soft");
}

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

const BAD_RESULTS: &str = r#"
static int32_t nan_k(const void *ud, const double *v, size_t n, double omega, double area,
                     double depth, double out[8], char *msg, size_t len) {
    int32_t s = pspring(ud, v, n, omega, area, depth, out, msg, len);
    if (omega > 2.0 * 3.14159265358979 * 12.5) out[1] = NAN; /* from 13 Hz */
    return s;
}
static int32_t lopsided(const void *ud, const double *v, size_t n, double omega, double area,
                        double depth, double out[8], char *msg, size_t len) {
    int32_t s = pspring(ud, v, n, omega, area, depth, out, msg, len);
    out[4] *= 1.01; /* K21 != K12 */
    return s;
}
static int32_t refuses(const void *ud, const double *v, size_t n, double omega, double area,
                       double depth, double out[8], char *msg, size_t len) {
    (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out;
    snprintf(msg, len, "k must not exceed 1 GN/m here");
    return TVL_STATUS_INVALID_PARAMETERS;
}
static const TvlKind KINDS[] = {KIND("nan_k", nan_k), KIND("lopsided", lopsided), KIND("refuses", refuses)};
PLUGIN(KINDS)
"#;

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

// ------------------------------------------------- where libraries are found

#[test]
fn a_plugin_statement_is_resolved_relative_to_the_file() {
    let dir = scratch("relative");
    std::fs::create_dir_all(dir.join("model/libs")).unwrap();
    c_plugin(&dir.join("model/libs"), "pspring", PSPRING);
    let file = write(
        &dir.join("model"),
        "m.tvl",
        &format!("plugin \"libs/{}\"\n{}", lib_name("pspring"), pad_track("t", "pspring pad k=1GN/m")),
    );
    // from another working directory: relative to the file, not to the cwd
    for cwd in [dir.clone(), std::env::temp_dir()] {
        let o = tvl_in(&cwd, &["check", s(&file)], &[]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    // the platform's naming from a bare stem: `plugin "libs/pspring"`
    let file = write(
        &dir.join("model"),
        "stem.tvl",
        &format!("plugin \"libs/pspring\"\n{}", pad_track("t", "pspring pad k=1GN/m")),
    );
    assert_eq!(code(&tvl(&["check", s(&file)])), 0);
}

#[test]
fn tvl_plugin_path_is_searched_after_the_file_folder() {
    let dir = scratch("search_path");
    let libs = dir.join("libs");
    std::fs::create_dir_all(&libs).unwrap();
    c_plugin(&libs, "pspring", PSPRING);
    let file = write(&dir, "m.tvl", &format!("plugin \"pspring\"\n{}", pad_track("t", "pspring pad k=1GN/m")));
    let o = tvl(&["check", s(&file)]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("tvl::plugin") && stderr(&o).contains("no such file"), "{}", stderr(&o));
    let path = std::env::join_paths([dir.join("empty"), libs.clone()]).unwrap();
    let o = tvl_in(&workspace(), &["--verbose", "check", s(&file)], &[("TVL_PLUGIN_PATH", path.to_str().unwrap())]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("from {}", libs.canonicalize().unwrap().join(lib_name("pspring")).display())));
}

#[test]
fn the_plugin_option_loads_a_library_for_every_file() {
    let dir = scratch("option");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(&dir, "m.tvl", &pad_track("t", "pspring pad k=1GN/m"));
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1);
    assert!(diags.iter().any(|d| d["code"] == "tvl::unknown_kind"), "{diags:#?}");
    let (status, diags) = check_json(&file, &["--plugin", s(&lib)]);
    assert_eq!((status, diags.len()), (0, 0), "{diags:#?}");
    // and after the subcommand too (a global option)
    let o = tvl(&["solve", s(&file), "--plugin", s(&lib), "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // a broken --plugin is a usage error, before any file is read
    let o = tvl(&["--plugin", s(&dir.join("missing.so")), "check", s(&file)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("cannot load plugin"), "{}", stderr(&o));
}

#[test]
fn no_plugins_loads_nothing_and_only_warns() {
    let dir = scratch("no_plugins");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let text = format!(
        "{}plugin \"{}\"\n{}",
        plugin_line(&lib),
        dir.join("does-not-exist.so").display(),
        pad_track("t", "pspring pad k=1GN/m")
    );
    let file = write(&dir, "m.tvl", &text);
    let (status, _) = check_json(&file, &[]);
    assert_eq!(status, 1, "the missing library is an error when plugins load");
    let (status, diags) = check_json(&file, &["--no-plugins"]);
    assert_eq!(status, 0, "{diags:#?}");
    assert!(!diags.is_empty());
    for d in &diags {
        assert_eq!(d["severity"], "warning", "{d:#}");
        assert!(d["code"].as_str().unwrap().starts_with("tvl::warning::"), "{d:#}");
    }
    let o = tvl(&["--no-plugins", "--verbose", "--plugin", s(&lib), "check", s(&file)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(!stderr(&o).contains("loaded plugin"), "{}", stderr(&o));
}

#[test]
fn verbose_says_where_each_library_came_from() {
    let dir = scratch("verbose");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(
        &dir,
        "m.tvl",
        &format!("{}{}", plugin_line(rust_plugin("zener-pad")), pad_track("t", "pspring pad k=1GN/m")),
    );
    let o = tvl(&["--verbose", "--plugin", s(&lib), "check", s(&file)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let err = stderr(&o);
    let canon = |p: &Path| p.canonicalize().unwrap().display().to_string();
    assert!(err.contains(&format!("loaded plugin `cplugin` 1.0 from {} (kinds: pspring)", canon(&lib))), "{err}");
    assert!(
        err.contains(&format!(
            "loaded plugin `zener-pad` 0.1.0 from {} (kinds: zener_pad)",
            canon(rust_plugin("zener-pad"))
        )),
        "{err}"
    );
    // quiet without it
    let o = tvl(&["--plugin", s(&lib), "check", s(&file)]);
    assert!(!stderr(&o).contains("loaded plugin"), "{}", stderr(&o));
}

#[test]
fn a_library_named_twice_is_loaded_once() {
    let dir = scratch("twice");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let text = format!("{0}{0}{1}", plugin_line(&lib), pad_track("t", "pspring pad k=1GN/m"));
    let file = write(&dir, "m.tvl", &text);
    let o = tvl(&["--verbose", "--plugin", s(&lib), "check", s(&file)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.matches("loaded plugin `cplugin`").count(), 1, "{err}");
    assert_eq!(err.matches("is already loaded").count(), 2, "{err}");
    // but another library with a kind of the same name is refused
    let other = scratch("twice_other");
    let lib2 = c_plugin(&other, "pspring", PSPRING);
    let file = write(
        &dir,
        "two.tvl",
        &format!("{}{}{}", plugin_line(&lib), plugin_line(&lib2), pad_track("t", "pspring pad k=1GN/m")),
    );
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1);
    assert_plugin_diagnostic(
        &diags,
        &[
            "kind `pspring` of plugin `cplugin` is already defined by plugin `cplugin`",
            "two plugins cannot define the same kind",
        ],
    );
    assert!(!diags.iter().any(|d| d["message"].as_str().unwrap().contains("named like a built-in")), "{diags:#?}");
}

/// `--plugin` naming nothing, or a folder, says which (exit 2, before any file
/// is read); a `plugin` statement naming a folder says it is one.
#[test]
fn a_missing_plugin_or_a_folder_is_named_as_such() {
    let example = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table1.tvl");
    let dir = std::env::temp_dir().join(format!("tvl-plugin-folder-{}", std::process::id()));
    let folder = dir.join("kinds.so");
    std::fs::create_dir_all(&folder).unwrap();
    for (plugin, says) in [(dir.join("missing.so"), "no such file"), (folder.clone(), "it is a folder")] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_tvl"))
            .arg("--plugin")
            .arg(&plugin)
            .arg("check")
            .arg(&example)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains(says), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let file = dir.join("t.tvl");
    std::fs::write(&file, format!("plugin \"kinds.so\"\n{}", std::fs::read_to_string(&example).unwrap())).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tvl"))
        .arg("--plugins")
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("kinds.so`: it is a folder"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

// ------------------------------------------------ plugin code only when asked

/// A plugin whose constructor, run by `dlopen`, writes the file named by
/// `TVL_TEST_MARKER`, and whose `pspring` calls `exit(0)` above 20 Hz when
/// `TVL_TEST_EXIT` is set (or crashes when `TVL_TEST_CRASH` is; prints to
/// standard output at every call when `TVL_TEST_PRINT` is).
const MARKER: &str = r#"
#include <stdlib.h>
__attribute__((constructor)) static void mark(void) {
    const char *path = getenv("TVL_TEST_MARKER");
    if (path) { FILE *f = fopen(path, "w"); if (f) fclose(f); }
}
static int32_t exiting(const void *ud, const double *v, size_t n, double omega, double area,
                       double depth, double out[8], char *msg, size_t len) {
    if (getenv("TVL_TEST_PRINT")) { printf("%s", "\x01\x02 garbage from the plugin\n"); fflush(stdout); }
    if (omega > 2.0 * 3.14159265358979 * 20.0) {
        if (getenv("TVL_TEST_EXIT")) exit(0);
        if (getenv("TVL_TEST_CRASH")) abort();
    }
    return pspring(ud, v, n, omega, area, depth, out, msg, len);
}
static const TvlKind KINDS[] = {KIND("pspring", exiting)}; PLUGIN(KINDS)
"#;

fn marker_setup(test: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = scratch(test);
    let lib = c_plugin(&dir, "marker", MARKER);
    let file = write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "pspring pad k=500MN/m")));
    (dir.clone(), file, dir.join("marker-written"))
}

#[test]
fn check_runs_no_plugin_code_unless_asked() {
    let (dir, file, marker) = marker_setup("marker");
    let m = marker.to_str().unwrap();
    for args in [vec!["check", s(&file)], vec!["check", "--format", "json", s(&file)], vec!["fmt", "--check", s(&file)]]
    {
        let o = tvl_asked(&dir, &args, &[("TVL_TEST_MARKER", m)]);
        assert!(!marker.exists(), "tvl {args:?} ran the plugin's constructor:\n{}", stderr(&o));
        assert!(o.status.code().is_some());
    }
    // `check` says what it did not check, and how to check it.
    let o = tvl_asked(&dir, &["check", s(&file)], &[("TVL_TEST_MARKER", m)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("components of plugin kinds were not checked"), "{}", stdout(&o));
    assert!(stdout(&o).contains("no plugin code was run: give --plugins"), "{}", stdout(&o));
    assert!(stderr(&o).contains("plugin code runs only when asked: give `--plugins`"), "{}", stderr(&o));
    // A command that needs numbers refuses, saying how to opt in.
    let out = dir.join("out.json");
    for cmd in [vec!["solve", s(&file), "-o", s(&out)], vec!["plot", s(&file), "-o", s(&dir.join("p.svg"))]] {
        let o = tvl_asked(&dir, &cmd, &[("TVL_TEST_MARKER", m)]);
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert!(stderr(&o).contains("give `--plugins`"), "{}", stderr(&o));
        assert!(!marker.exists());
    }
    assert!(!out.exists());
    // Asked: the library loads (its constructor runs) and the file solves.
    let o = tvl_asked(&dir, &["--plugins", "solve", s(&file), "-o", s(&out)], &[("TVL_TEST_MARKER", m)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(marker.exists() && out.exists());
    // --plugin PATH is consent for that library only.
    std::fs::remove_file(&marker).unwrap();
    let plain = write(&dir, "plain.tvl", &pad_track("t", "pspring pad k=500MN/m"));
    let lib = dir.join(lib_name("marker"));
    let o = tvl_asked(&dir, &["--plugin", s(&lib), "check", s(&plain)], &[("TVL_TEST_MARKER", m)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(marker.exists());
}

/// The entries of `dir` other than `keep`.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn a_plugin_calling_exit_mid_solve_is_not_success() {
    let (dir, file, _) = marker_setup("exit");
    let before = entries(&dir);
    for format in ["table", "json", "csv"] {
        let out = dir.join(format!("out.{format}"));
        let o = tvl_in(&dir, &["solve", s(&file), "--format", format, "-o", s(&out)], &[("TVL_TEST_EXIT", "1")]);
        assert_eq!(code(&o), 70, "exit(0) in a plugin must not exit 0:\n{}", stderr(&o));
        assert!(stderr(&o).contains("ended by exit() before tvl finished"), "{}", stderr(&o));
        assert!(!out.exists(), "an output was written");
        assert_eq!(entries(&dir), before, "a file was left beside the output");
        assert!(stdout(&o).is_empty(), "{}", stdout(&o));
        // To standard output: nothing written, and the status says so.
        let o = tvl_in(&dir, &["solve", s(&file), "--format", format], &[("TVL_TEST_EXIT", "1")]);
        assert_eq!(code(&o), 70, "{}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    }
    // Isolated, the worker's exit is a diagnostic of the component.
    let out = dir.join("iso.json");
    for (var, says) in [("TVL_TEST_EXIT", "exit status: 0"), ("TVL_TEST_CRASH", "signal")] {
        let o = tvl_in(&dir, &["--isolate-plugins", "solve", s(&file), "-o", s(&out)], &[(var, "1")]);
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("tvl::plugin") && err.contains("the plugin worker process ended"), "{err}");
        assert!(err.contains(says), "{err}");
        assert!(err.contains("component `pad` of track `t`"), "{err}");
        assert!(!out.exists());
        assert_eq!(entries(&dir), before);
    }
}

#[test]
fn isolated_plugins_give_the_same_numbers() {
    let dir = scratch("isolated");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file =
        write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "pspring pad k=500MN/m damp=10%")));
    let a = solve_json(&file, &[]);
    let b = solve_json(&file, &["--isolate-plugins"]);
    assert_same_track(&a["tracks"][0], &b["tracks"][0], 0.0);
    // A refusal and a bad parameter are the same diagnostics through a worker.
    let bad = c_plugin(&dir, "bad", BAD_RESULTS);
    let file = write(&dir, "r.tvl", &format!("{}{}", plugin_line(&bad), pad_track("t", "refuses pad k=500MN/m")));
    let o = tvl(&["--isolate-plugins", "solve", s(&file)]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("k must not exceed 1 GN/m here"), "{}", stderr(&o));
    let file = write(&dir, "p.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "pspring pad k=-1MN/m")));
    let (status, diags) = check_json(&file, &["--isolate-plugins"]);
    assert_eq!(status, 1, "{diags:#?}");
    // A load failure in the worker is the load diagnostic.
    let null = c_plugin(
        &dir,
        "null_entry",
        "TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return NULL; }",
    );
    let file = write(&dir, "n.tvl", &format!("{}{}", plugin_line(&null), pad_track("t", "spring pad k=1GN/m")));
    let (status, diags) = check_json(&file, &["--isolate-plugins"]);
    assert_eq!(status, 1);
    assert_plugin_diagnostic(&diags, &["`tvl_plugin_entry` returned a null descriptor"]);
}

/// Wait for `child` at most a minute: a hang is a failure, not a stuck test.
fn wait_bounded(mut child: std::process::Child) -> Output {
    let start = std::time::Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            panic!("tvl hung");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[cfg(unix)]
#[test]
fn a_fifo_or_device_as_plugin_is_named_and_not_waited_on() {
    let dir = scratch("fifo");
    let fifo = dir.join(lib_name("fifo"));
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let mut cases = vec![(fifo.clone(), "named pipe (FIFO)")];
    if Path::new("/dev/null").exists() {
        cases.push((PathBuf::from("/dev/null"), "it is a device"));
    }
    for (lib, says) in cases {
        let spawn = |args: &[&str]| {
            Command::new(env!("CARGO_BIN_EXE_tvl"))
                .args(args)
                .current_dir(&dir)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        };
        let file = write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "spring pad k=1GN/m")));
        let o = wait_bounded(spawn(&["--plugin", s(&lib), "check", s(&file)]));
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert!(stderr(&o).contains(says) && !stderr(&o).contains("no such file"), "{}", stderr(&o));
        let o = wait_bounded(spawn(&["--plugins", "check", s(&file)]));
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert!(stderr(&o).contains(says) && !stderr(&o).contains("no such file"), "{}", stderr(&o));
    }
}

#[test]
fn plugin_strings_cannot_write_escape_sequences() {
    let dir = scratch("escapes");
    let lib = c_plugin(
        &dir,
        "esc",
        r#"static int32_t refuses(const void *ud, const double *v, size_t n, double omega, double area,
                       double depth, double out[8], char *msg, size_t len) {
    (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out;
    snprintf(msg, len, "no \x1b[2J\x1b]0;owned\x07 way");
    return TVL_STATUS_INVALID_PARAMETERS;
}
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "refuses", "doc \x1b[31m", SPRING_PARAMS, 2, refuses, NULL}};
static const TvlPluginDescriptor DESC = {TVL_PLUGIN_ABI_VERSION, sizeof(TvlPluginDescriptor),
    "c\x1b[8mplugin", "1\x1b[0m", KINDS, 1};
TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return &DESC; }"#,
    );
    let file = write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "refuses pad k=1GN/m")));
    for extra in [vec![], vec!["--isolate-plugins"]] {
        let mut args = extra.clone();
        args.extend(["--verbose", "solve", s(&file)]);
        let o = tvl(&args);
        assert_eq!(code(&o), 1);
        let err = stderr(&o);
        assert!(!err.contains('\x1b') && !err.contains('\x07'), "{err:?}");
        assert!(err.contains("no \\u{1b}[2J"), "{err}");
    }
}

/// `tvl lsp` started with `--no-plugins` says so, even when its client asks
/// for plugins (it does not blame the client's `loadPlugins`).
#[test]
fn the_language_servers_no_plugins_warning_is_accurate() {
    use std::io::Write as _;
    let frame = |v: Value| {
        let body = v.to_string();
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    };
    let dir = scratch("lsp_no_plugins");
    let uri = format!("file://{}/m.tvl", dir.display());
    let text = format!("plugin \"libnothing.so\"\n{}", pad_track("t", "spring pad k=1GN/m"));
    let run = |args: &[&str], load: bool| -> String {
        let mut input = String::new();
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "id": 1, "method": "initialize",
            "params": {"capabilities": {}, "initializationOptions": {"loadPlugins": load}}}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
            "textDocument": {"uri": uri, "languageId": "tvl", "version": 1, "text": text}}}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "method": "exit"}));
        let mut child = Command::new(env!("CARGO_BIN_EXE_tvl"))
            .args(args)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
        String::from_utf8_lossy(&wait_bounded(child).stdout).into_owned()
    };
    let out = run(&["--no-plugins", "lsp"], true);
    assert!(out.contains("was not loaded: the language server was started with `--no-plugins`"), "{out}");
    assert!(!out.contains("loadPlugins"), "{out}");
    let out = run(&["lsp"], false);
    assert!(out.contains("plugins are loaded only when the client enables `loadPlugins`"), "{out}");
}

/// The C header and docs/plugins.md list every name the host reserves: the
/// built-in kinds and statement keywords it passes to `host::load`.
#[test]
fn the_header_and_the_docs_list_every_reserved_name() {
    let header = std::fs::read_to_string(workspace().join("crates/tvl-plugin/include/tvl_plugin.h")).unwrap();
    let docs = std::fs::read_to_string(workspace().join("docs/plugins.md")).unwrap();
    let header_list = &header[header.find("built-in kinds:").unwrap()..header.find("nor like a kind").unwrap()];
    let docs_list = &docs[docs.find("### Reserved names").unwrap()..];
    let docs_list = &docs_list[..docs_list.find("\n## ").unwrap()];
    let words = |text: &str| -> Vec<String> {
        text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).map(str::to_owned).collect()
    };
    let (h, d) = (words(header_list), words(docs_list));
    for name in tvl_parser::registry::builtin_kinds().iter().chain(tvl_parser::syntax::KEYWORDS.iter()) {
        assert!(h.iter().any(|w| w == name), "`{name}` is reserved but not listed in tvl_plugin.h");
        assert!(d.iter().any(|w| w == name), "`{name}` is reserved but not listed in docs/plugins.md");
    }
    // And each reserved name is refused at load.
    let dir = scratch("reserved");
    for name in ["choose", "profile", "rock"] {
        let lib = c_plugin(
            &dir,
            &format!("named_{name}"),
            &format!(r#"static const TvlKind KINDS[] = {{KIND("{name}", pspring)}}; PLUGIN(KINDS)"#),
        );
        let file = write(
            &dir,
            &format!("{name}.tvl"),
            &format!("{}{}", plugin_line(&lib), pad_track("t", "spring pad k=1GN/m")),
        );
        let (status, diags) = check_json(&file, &[]);
        assert_eq!(status, 1);
        assert_plugin_diagnostic(&diags, &[&format!("kind `{name}` is named like a built-in kind or keyword")]);
    }
}

/// A plugin that prints to its standard output cannot corrupt the worker's
/// protocol: the numbers are those of the quiet in-process run.
#[test]
fn a_printing_plugin_does_not_corrupt_the_isolated_protocol() {
    let (dir, file, _) = marker_setup("printing");
    let quiet = tvl_in(&dir, &["solve", s(&file), "--format", "json"], &[]);
    assert_eq!(code(&quiet), 0, "{}", stderr(&quiet));
    let loud = tvl_in(&dir, &["--isolate-plugins", "solve", s(&file), "--format", "json"], &[("TVL_TEST_PRINT", "1")]);
    assert_eq!(code(&loud), 0, "{}", stderr(&loud));
    assert_eq!(stdout(&quiet), stdout(&loud));
    assert!(stderr(&loud).contains("garbage from the plugin"), "the plugin's output goes to standard error");
}

/// `--help` says how plugins and data files are trusted.
#[test]
fn help_says_what_runs_and_what_is_read() {
    let o = tvl_asked(&workspace(), &["--help"], &[]);
    assert_eq!(code(&o), 0);
    let help = stdout(&o);
    for needle in
        ["--plugins", "--plugin <PATH>", "--isolate-plugins", "--no-plugins", "--allow-path <DIR>", "status 70"]
    {
        assert!(help.contains(needle), "`{needle}` not in --help:\n{help}");
    }
    let o = tvl_asked(&workspace(), &["check", "--help"], &[]);
    assert!(stdout(&o).contains("--plugins"), "{}", stdout(&o));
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
