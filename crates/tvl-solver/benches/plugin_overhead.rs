//! The cost of the plugin boundary. Two tracks, each solved over the default
//! grid (10–500 Hz, 491 frequencies, one thread) three ways — `plugin_overhead`:
//! a chain of `N_SPRINGS` springs between masses on the rock, the worst case
//! (nothing but springs, which cost the built-in solver next to nothing);
//! `track_with_plugin_pad`: a usual track whose rail pad is the spring:
//!
//! - `builtin`: the built-in `spring` kind;
//! - `c_plugin`: a C `pspring` (K = k(1 + 2iξ)[[1, −1], [−1, 1]]), compiled
//!   here with `cc` against `tvl_plugin.h` and loaded with `dlopen` through
//!   `tvl_plugin::host` — exactly what `tvl` does;
//! - `rust_plugin`: the same spring written with the Rust SDK
//!   (`ComponentKind` + `export_plugin!`, so with its `catch_unwind`
//!   trampoline), exported by this binary and read through the host.
//!
//! Throughput is counted in plugin element-frequencies (springs × frequencies),
//! so criterion's "time per element" is the solve time per spring per frequency.
//! The target (docs/plugins.md): a solve through plugin kinds costs less than
//! twice the built-in one. `call/*` times one stiffness evaluation alone
//! (`c_plugin_element`: as the solver makes it, with its own checks).
//!
//! ```text
//! cargo bench -p tvl-solver --bench plugin_overhead
//! ```

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use tvl_parser::ir::{ComponentKind as IrKind, External, ExternalStiffness, Model, RawStiffness};
use tvl_parser::{Plugins, Registry};
use tvl_plugin::host::{self, KindInfo};
use tvl_plugin::{Complex, ComponentKind, Dimension, DynamicStiffness, KindError, Param};
use tvl_solver::kinds::spring::{Spring, Stiffness};
use tvl_solver::{solve_model_with, ExternalElement, SolveOptions};

/// Springs in the chain.
const N_SPRINGS: usize = 32;

// ------------------------------------------------------ the Rust SDK spring

/// The built-in `spring` given `k`, as a plugin kind.
struct SdkSpring;

impl ComponentKind for SdkSpring {
    const NAME: &'static str = "rspring";
    const DOC: &'static str = "spring (bench)";
    const PARAMS: &'static [Param] = &[
        Param::required("k", Dimension::STIFFNESS, "stiffness").greater_than(0.0),
        Param::optional("damp", Dimension::DIMENSIONLESS, 0.0, "damping ratio").at_least(0.0).less_than(1.0),
    ];
    fn stiffness(values: &[f64], _omega: f64, _area: f64, _depth: f64) -> Result<DynamicStiffness, KindError> {
        let &[k, damp] = values else { return Err(KindError::internal("expected 2 values")) };
        Ok(DynamicStiffness::spring(Complex::new(k, 2.0 * damp * k)))
    }
}

tvl_plugin::export_plugin! {
    name: "bench-spring",
    version: "0.0.0",
    kinds: [SdkSpring],
}

// ------------------------------------------------------------ the C spring

const C_SPRING: &str = r#"
#include <math.h>
#include "tvl_plugin.h"
static int32_t pspring(const void *ud, const double *v, size_t n, double omega, double area,
                       double depth, double out[8], char *msg, size_t len) {
    (void)ud; (void)n; (void)omega; (void)area; (void)depth; (void)msg; (void)len;
    double re = v[0], im = 2.0 * v[1] * v[0];
    out[0] = re;  out[1] = im;  out[2] = -re; out[3] = -im;
    out[4] = -re; out[5] = -im; out[6] = re;  out[7] = im;
    return TVL_STATUS_OK;
}
static const TvlParam PARAMS[] = {
    {sizeof(TvlParam), TVL_PARAM_REQUIRED | TVL_PARAM_MIN_EXCLUSIVE, "k", NULL, 0.0, 0.0, INFINITY, {1, 0, -2, 0}},
    {sizeof(TvlParam), TVL_PARAM_MAX_EXCLUSIVE, "damp", NULL, 0.0, 0.0, 1.0, {0, 0, 0, 0}},
};
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "pspring", NULL, PARAMS, 2, pspring, NULL}};
static const TvlPluginDescriptor DESC = {TVL_PLUGIN_ABI_VERSION, sizeof(TvlPluginDescriptor), "bench-c", "0.0.0", KINDS, 1};
TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return &DESC; }
"#;

/// Compile the C spring with `cc -O2`; `None` (and a note) without a C compiler.
fn compile_c_spring() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plugin-overhead");
    std::fs::create_dir_all(&dir).unwrap();
    let src = dir.join("pspring.c");
    std::fs::write(&src, C_SPRING).unwrap();
    let lib = dir.join(format!("{}pspring{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX));
    let include = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tvl-plugin/include");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let status = Command::new(&cc)
        .args(["-std=c99", "-O2", "-shared", "-fPIC", "-I"])
        .arg(include)
        .arg("-o")
        .arg(&lib)
        .arg(&src)
        .status();
    match status {
        Ok(s) if s.success() => Some(lib),
        other => {
            eprintln!("plugin_overhead: cannot compile the C spring with `{cc}` ({other:?}); skipping c_plugin");
            None
        }
    }
}

// ------------------------------------------------------------ the models

/// A plugin kind as the solver sees it (what `tvl` does in its plugins.rs).
#[derive(Debug)]
struct HostKind(KindInfo);

impl ExternalStiffness for HostKind {
    fn plugin_name(&self) -> &str {
        &self.0.plugin
    }
    fn kind_name(&self) -> &str {
        &self.0.name
    }
    fn stiffness(&self, values: &[f64], omega: f64, area: f64, depth: f64) -> Result<RawStiffness, String> {
        let k = self.0.stiffness(values, omega, area, depth).map_err(|e| e.to_string())?;
        Ok([[k[0].0, k[0].1], [k[1].0, k[1].1], [k[2].0, k[2].1], [k[3].0, k[3].1]])
    }
}

/// A model checked from text, with built-in kinds only.
fn checked(text: &str) -> Model {
    let checked = tvl_parser::check(text, &Registry::builtin(), Plugins::Unsupported);
    checked.model.unwrap_or_else(|| panic!("the bench model does not check: {:?}", checked.diagnostics))
}

/// The chain: `N_SPRINGS` built-in springs between masses.
fn chain_model() -> Model {
    let mut text = String::from("tvl 1\ntrack chain {\n  mass m0 mass=300kg\n");
    for i in 1..=N_SPRINGS {
        let k = 200.0 + 10.0 * i as f64;
        text.push_str(&format!("  spring s{i} k={k}MN/m damp=5%\n  mass m{i} mass={}kg\n", 100 + i));
    }
    text.push_str("  spread area=1m2 angle=0deg\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load m0 1kN\n}\n");
    checked(&text)
}

/// A usual track (the paper's Table 2, alternative 1) whose one spring, the rail
/// pad, becomes the plugin kind.
const TRACK: &str = "tvl 1
track alt1 {
  mass_spring wagon mass=21300kg f0=3Hz damp=10%
  mass axle mass=1200kg
  spring pad k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%
  mat mat thickness=85mm s=24MN/m3 damp=15%
  layer fill thickness=1.6m rho=1900kg/m3 E=100MPa damp=15% sublayers=4
  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load axle 1kN
}
";

/// The same model with every spring replaced by the plugin kind `kind`.
fn plugin_model(builtin: &Model, kind: &KindInfo) -> Model {
    let kind: Arc<dyn ExternalStiffness> = Arc::new(HostKind(kind.clone()));
    let mut model = builtin.clone();
    for c in &mut model.tracks[0].components {
        if let Some(&Spring { stiffness: Stiffness::Total(k), damping }) = c.kind.get::<Spring>() {
            c.kind = IrKind::new(External { kind: Arc::clone(&kind), values: vec![k, damping], thickness: None });
        }
    }
    model
}

fn frequencies(model: &Model) -> usize {
    model.tracks[0].grid.frequencies().len()
}

fn bench(c: &mut Criterion) {
    let one_thread = SolveOptions { threads: std::num::NonZeroUsize::MIN };
    let rust_kind = {
        // SAFETY: the descriptor `export_plugin!` built in this binary: static,
        // valid for the rest of the program.
        let p = unsafe { host::read_descriptor(Path::new("bench"), tvl_plugin_entry(), &[]) }.unwrap();
        p.kinds[0].clone()
    };
    let c_kind = compile_c_spring().map(|lib| host::load(lib, &[]).unwrap().kinds[0].clone());

    for (group, builtin, springs) in
        [("plugin_overhead", chain_model(), N_SPRINGS), ("track_with_plugin_pad", checked(TRACK), 1)]
    {
        let nf = frequencies(&builtin);
        let mut models = vec![("builtin", builtin.clone()), ("rust_plugin", plugin_model(&builtin, &rust_kind))];
        if let Some(k) = &c_kind {
            models.push(("c_plugin", plugin_model(&builtin, k)));
        }
        // the same numbers every way (to rounding)
        let reference = solve_model_with(&builtin, one_thread).unwrap();
        for (name, m) in &models {
            let s = solve_model_with(m, one_thread).unwrap();
            for (a, b) in s.tracks[0].floor.force.iter().zip(&reference.tracks[0].floor.force) {
                assert!((a - b).norm() <= 1e-12 * b.norm(), "{group}/{name}: {a} vs {b}");
            }
        }
        let mut g = c.benchmark_group(group);
        // per plugin element and frequency
        g.throughput(Throughput::Elements((springs * nf) as u64));
        for (name, m) in &models {
            g.bench_function(*name, |b| b.iter(|| solve_model_with(black_box(m), one_thread).unwrap()));
        }
        g.finish();
    }

    let mut g = c.benchmark_group("call");
    g.throughput(Throughput::Elements(1));
    let values = [300e6, 0.05];
    g.bench_function("builtin", |b| {
        b.iter(|| tvl_solver::element::spring_stiffness(tvl_solver::element::damped(black_box(values[0]), values[1])))
    });
    g.bench_function("rust_plugin", |b| b.iter(|| rust_kind.stiffness(black_box(&values), 1000.0, 1.0, 0.0).unwrap()));
    if let Some(k) = &c_kind {
        g.bench_function("c_plugin", |b| b.iter(|| k.stiffness(black_box(&values), 1000.0, 1.0, 0.0).unwrap()));
        // and as the solver calls it: through `ExternalStiffness` and its checks
        let element = ExternalElement {
            kind: Arc::new(HostKind(k.clone())),
            values: values.to_vec(),
            area: f64::NAN,
            depth: f64::NAN,
        };
        g.bench_function("c_plugin_element", |b| b.iter(|| element.stiffness(black_box(1000.0)).unwrap()));
        let adapter: &dyn ExternalStiffness = &*element.kind;
        g.bench_function("c_plugin_adapter", |b| {
            b.iter(|| adapter.stiffness(black_box(&values), 1000.0, f64::NAN, f64::NAN).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
