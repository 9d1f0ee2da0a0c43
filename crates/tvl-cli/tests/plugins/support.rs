//! What the plugin tests share: running `tvl`, scratch folders, compiling C
//! plugins against the header, building the Rust plugins once, and comparing
//! solutions.

use std::collections::HashMap;
use std::sync::OnceLock;

pub use serde_json::Value;
pub use std::path::{Path, PathBuf};
pub use std::process::{Command, Output};

// ------------------------------------------------------------------ helpers

pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh folder for one test.
pub fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-plugins").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn lib_name(stem: &str) -> String {
    format!("{}{stem}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

/// Run `tvl --plugins` with `args` in `cwd`, without colour and without a
/// `TVL_PLUGIN_PATH` from outside (unless `env` sets one).
pub fn tvl_in(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut all = vec!["--plugins"];
    all.extend(args);
    tvl_asked(cwd, &all, env)
}

/// Run `tvl` with exactly `args` (no `--plugins` unless given), as [`tvl_in`].
pub fn tvl_asked(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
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

pub fn tvl(args: &[&str]) -> Output {
    tvl_in(&workspace(), args, &[])
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The exit status, asserting the process was not killed by a signal.
pub fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or_else(|| panic!("tvl died of a signal: {:?}\n{}", o.status, stderr(o)))
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The C prelude of the test plugins: the header, `pspring` — the built-in
/// `spring` given `k`, K = k(1 + 2iξ)[[1, −1], [−1, 1]] — and macros.
pub const PRELUDE: &str = r#"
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

pub const PSPRING: &str = r#"static const TvlKind KINDS[] = {KIND("pspring", pspring)}; PLUGIN(KINDS)"#;

/// Compile a C file into the shared library `dir/lib<stem>.so`.
pub fn cc(dir: &Path, stem: &str, src: &Path) -> PathBuf {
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
pub fn c_plugin(dir: &Path, stem: &str, body: &str) -> PathBuf {
    let src = dir.join(format!("{stem}.c"));
    std::fs::write(&src, format!("{PRELUDE}\n{body}\n")).unwrap();
    cc(dir, stem, &src)
}

/// Build the workspace's Rust plugin crates once per test binary, into a
/// target directory of their own (so the nested cargo does not wait for the
/// lock of the `cargo test` running us), and map each crate name to its
/// cdylib, as cargo reports it.
pub fn rust_plugins() -> &'static HashMap<String, PathBuf> {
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

pub fn rust_plugin(name: &str) -> &'static Path {
    &rust_plugins()[name]
}

/// A .tvl line that loads the library at `lib` (an absolute path).
pub fn plugin_line(lib: &Path) -> String {
    format!("plugin \"{}\"\n", lib.display())
}

/// A track with a pad between the axle and the sleeper, the pad's statement given.
pub fn pad_track(name: &str, pad: &str) -> String {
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
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `tvl solve --format json` of a file, asserting success.
pub fn solve_json(file: &Path, extra: &[&str]) -> Value {
    let mut args = extra.to_vec();
    args.extend(["solve", s(file), "--format", "json"]);
    let o = tvl(&args);
    assert_eq!(code(&o), 0, "tvl {args:?}:\n{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `tvl check --format json` of a file: (exit status, diagnostics).
pub fn check_json(file: &Path, extra: &[&str]) -> (i32, Vec<Value>) {
    let mut args = extra.to_vec();
    args.extend(["check", "--format", "json", s(file)]);
    let o = tvl(&args);
    let v: Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("tvl {args:?}: not JSON ({e}):\n{}\n{}", stdout(&o), stderr(&o)));
    (code(&o), v["diagnostics"].as_array().unwrap().clone())
}

/// Every number of a JSON value, in order (for comparing two solutions).
pub fn numbers(v: &Value, out: &mut Vec<f64>) {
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
pub fn assert_same_track(a: &Value, b: &Value, rel: f64) {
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

pub fn assert_plugin_diagnostic(diags: &[Value], needles: &[&str]) {
    let found = diags.iter().find(|d| d["code"] == "tvl::plugin");
    let Some(d) = found else { panic!("no tvl::plugin diagnostic among {diags:#?}") };
    assert_eq!(d["severity"], "error");
    let msg = d["message"].as_str().unwrap();
    for n in needles {
        assert!(msg.contains(n), "`{n}` not in the message: {msg}");
    }
}

/// Kinds with bad results: a NaN stiffness, a non-symmetric one, a refusal.
pub const BAD_RESULTS: &str = r#"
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
