//! Helpers shared by the integration tests: scratch directories, compiling C
//! plugins against `include/tvl_plugin.h`, and building the Rust plugin crates.

#![allow(dead_code)] // each test binary uses a different subset

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use tvl_plugin::host::{self, LoadedPlugin, PluginError};

/// The built-in kinds and statement keywords of docs/language.md (what the CLI passes).
pub const RESERVED: &[&str] = &[
    "mass",
    "spring",
    "mass_spring",
    "mat",
    "layer",
    "rock",
    "tvl",
    "frequency",
    "bands",
    "plugin",
    "track",
    "spread",
    "load",
    "compare",
    "sweep",
];

/// A fresh directory under the target's scratch space, one per test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("tvl-plugin-tests").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn include_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("include")
}

/// A prelude for C test plugins: the header, a good spring function and its
/// parameters, and macros for a kind and for the entry.
pub const PRELUDE: &str = r#"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "tvl_plugin.h"

#define UNUSED __attribute__((unused))

/* K = k(1 + 2i xi) [[1, -1], [-1, 1]] */
static UNUSED int32_t cspring(const void *ud, const double *v, size_t n, double omega,
                              double area, double depth, double out[8], char *msg,
                              size_t len) {
    (void)ud; (void)omega; (void)area; (void)depth;
    if (n != 2) {
        snprintf(msg, len, "expected 2 values, got %zu", n);
        return TVL_STATUS_INTERNAL_ERROR;
    }
    double re = v[0], im = 2.0 * v[0] * v[1];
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

#define SPRING_KIND(NAME, FN) \
    {sizeof(TvlKind), 0, NAME, "a spring", SPRING_PARAMS, 2, FN, NULL}

#define EXPORT(DESC) \
    TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return &DESC; }

#define PLUGIN(KINDS) \
    static const TvlPluginDescriptor DESC = {TVL_PLUGIN_ABI_VERSION, sizeof(TvlPluginDescriptor), \
        "cplugin", "1.2.3", KINDS, sizeof(KINDS) / sizeof(KINDS[0])}; \
    EXPORT(DESC)
"#;

/// Compile `PRELUDE + body` into a shared library named after the test.
pub fn compile_c(name: &str, body: &str) -> PathBuf {
    let dir = scratch(name);
    let src = dir.join(format!("{name}.c"));
    std::fs::write(&src, format!("{PRELUDE}\n{body}\n")).unwrap();
    let lib = dir.join(format!("{}{name}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX));
    let output = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".to_owned()))
        // The fixtures initialise `TvlParam` positionally as ABI 1.0 did; the
        // fields 1.1 appends are then zero, which means "none".
        .args(["-std=c99", "-Wall", "-Wextra", "-Wno-missing-field-initializers", "-pedantic", "-Werror"])
        .args(["-shared", "-fPIC"])
        .arg("-I")
        .arg(include_dir())
        .arg("-o")
        .arg(&lib)
        .arg(&src)
        .arg("-lm")
        .output()
        .expect("running the C compiler `cc` (set CC to use another)");
    assert!(output.status.success(), "compiling {}:\n{}", src.display(), String::from_utf8_lossy(&output.stderr));
    lib
}

/// Compile a C plugin and load it through the host.
pub fn load_c(name: &str, body: &str) -> Result<LoadedPlugin, PluginError> {
    host::load(compile_c(name, body), RESERVED)
}

/// Build the workspace's Rust plugin crates once per test binary (into their
/// own target directory, so the nested cargo never waits on the lock of the
/// `cargo test` that runs us), and return the directory holding the libraries.
pub fn rust_plugins_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plugin-target");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
        let output = Command::new(cargo)
            .arg("build")
            .arg("--manifest-path")
            .arg(workspace.join("Cargo.toml"))
            .args(["-p", "zener-pad", "-p", "test-panic"])
            .arg("--target-dir")
            .arg(&target)
            .env_remove("CARGO_BUILD_TARGET")
            .output()
            .expect("running cargo");
        assert!(
            output.status.success(),
            "cargo build of the plugin crates failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        target.join("debug")
    })
}

/// The path of a Rust plugin library built by [`rust_plugins_dir`].
pub fn rust_plugin(lib_name: &str) -> PathBuf {
    rust_plugins_dir().join(format!("{}{lib_name}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX))
}

/// Load the C plugin `body`, expecting an error (printed, and returned).
pub fn err(name: &str, body: &str) -> PluginError {
    match load_c(name, body) {
        Ok(p) => panic!("{name}: loaded, expected an error: {p:?}"),
        Err(e) => {
            eprintln!("{name}: {e}");
            e
        }
    }
}
