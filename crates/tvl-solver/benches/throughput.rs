//! Solve throughput, in element-frequency evaluations per second (criterion's
//! "elements" are element × frequency pairs):
//! - the Table 2 examples at their 491 points and at 10^6 points;
//! - chains of 10 … 10^4 elements at 491 points (cost linear in elements);
//! - a 1000-point design sweep on 1 and on 2 threads.
//!
//! `cargo bench -p tvl-solver --bench throughput`; figures in docs/performance.md.

use std::path::Path;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use tvl_parser::ir::{Grid, Model, Track};
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{solve_sweep, solve_track_floor, SolveOptions};

fn load(text: &str) -> Model {
    let c = check(text, &Registry::builtin(), Plugins::Unsupported);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    c.model.expect("checks clean")
}

fn example(name: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name);
    load(&std::fs::read_to_string(path).expect("example exists"))
}

/// Two-node elements of a track (a `layer` counts once per slice).
fn elements(t: &Track) -> u64 {
    t.nodes.len() as u64 - 1
}

/// A chain of `n` layers of 0.1 m between a loaded mass and the rock.
fn chain(n: usize, points: usize) -> Model {
    let mut s = format!(
        "frequency 10Hz..500Hz points={points}\ntrack c {{\n  mass m mass=300kg\n  spread angle=26.6deg area=0.78m2\n"
    );
    for i in 0..n {
        s.push_str(&format!("  layer l{i} thickness=0.1m rho=1900kg/m3 E={}MPa damp=15%\n", 100 + i % 50));
    }
    s.push_str("  rock floor rho=2700kg/m3 cp=5000m/s\n  load m 1kN\n}\n");
    load(&s)
}

fn table2(c: &mut Criterion) {
    let mut g = c.benchmark_group("table2");
    for file in ["table2-rail.tvl", "table2-axle.tvl"] {
        let model = example(file);
        let track = model.tracks[3].clone(); // alternative 3, the longest chain
        for points in [491usize, 1_000_000] {
            let mut t = track.clone();
            if points != t.grid.len() {
                t.grid = Grid::Points { start: 10.0, stop: 500.0, n: points, log: false };
            }
            g.throughput(Throughput::Elements(elements(&t) * points as u64));
            if points > 10_000 {
                g.sample_size(10);
            }
            for threads in [1usize, 2] {
                let id = BenchmarkId::new(format!("{file}/{threads}thr"), points);
                g.bench_with_input(id, &t, |b, t| {
                    b.iter(|| solve_track_floor(t, SolveOptions::threads(threads)).unwrap())
                });
            }
        }
    }
    g.finish();
}

fn chains(c: &mut Criterion) {
    let mut g = c.benchmark_group("chain_elements");
    g.sample_size(10);
    for n in [10usize, 100, 1000, 10_000] {
        // The paper's grid (491 points) at every length: the whole solve,
        // setting up the plan included, so a cost per element that does not
        // scale with the frequencies would show as well.
        let points = 491;
        let model = chain(n, points);
        let t = &model.tracks[0];
        g.throughput(Throughput::Elements(elements(t) * points as u64));
        g.bench_with_input(BenchmarkId::from_parameter(n), t, |b, t| {
            b.iter(|| solve_track_floor(t, SolveOptions::threads(1)).unwrap())
        });
    }
    g.finish();
}

fn sweep(c: &mut Criterion) {
    let mut text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table2-rail.tvl"))
            .expect("example exists");
    // 1000 points: the mat's bed modulus of alternative 3 from 5 to 100 MN/m3.
    let at = text.rfind("  load sleeper 1kN").expect("alt3 has a load");
    text.insert_str(at, "  sweep mat.s 5MN/m3..100MN/m3 steps=1000 log\n");
    let model = load(&text);
    let sw = &model.sweeps[0];
    let mut g = c.benchmark_group("sweep_1000");
    g.sample_size(10);
    let first = sw.variant(&model.tracks[sw.track], 0).expect("point 0 of a checked sweep");
    g.throughput(Throughput::Elements(elements(&first) * first.grid.len() as u64 * 1000));
    for threads in [1usize, 2] {
        g.bench_function(BenchmarkId::new("threads", threads), |b| {
            b.iter(|| solve_sweep(&model, sw, SolveOptions::threads(threads), &|_| {}).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, table2, chains, sweep, variants);
criterion_main!(benches);

/// The peer's model (bench/table2-alt3.tvl, 491 points) with the mat's bed
/// modulus set to `s`, N/m³.
fn alt3_with(base: &Model, s: f64) -> Model {
    use tvl_solver::kinds::{mat::Mat, spring::Stiffness};
    let mut m = base.clone();
    let t = &mut m.tracks[0];
    let c = t.components.iter_mut().find(|c| c.name == "mat").expect("a mat");
    let mut mat = *c.kind.get::<Mat>().expect("a mat");
    mat.stiffness = Stiffness::PerArea(s);
    c.kind = tvl_parser::ir::ComponentKind::new(mat);
    m
}

/// The band values of 1000 variants of the mat's bed modulus (what a Python
/// loop over `with_values` solves): each solved fresh, and each through the
/// family's `StampCache`, which holds the unchanged layers' stiffnesses and
/// the grid's band weights (the same results, bit for bit).
fn variants(c: &mut Criterion) {
    use tvl_solver::{solve_model_bands, solve_model_bands_in, StampCache};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/table2-alt3.tvl");
    let base = load(&std::fs::read_to_string(path).expect("the peer model"));
    let models: Vec<Model> = (0..1000).map(|i| alt3_with(&base, 5e6 * 20f64.powf(i as f64 / 999.0))).collect();
    let mut g = c.benchmark_group("variant_bands_1000");
    g.sample_size(20);
    g.throughput(Throughput::Elements(elements(&base.tracks[0]) * base.tracks[0].grid.len() as u64 * 1000));
    let one = SolveOptions::threads(1);
    let level = |s: tvl_solver::ModelSolution| s.tracks[0].bands.floor_velocity_db[0];
    g.bench_function("fresh", |b| {
        b.iter(|| models.iter().map(|m| level(solve_model_bands(m, one).unwrap())).sum::<f64>())
    });
    let cache = StampCache::new();
    g.bench_function("family", |b| {
        b.iter(|| models.iter().map(|m| level(solve_model_bands_in(m, one, Some(&cache)).unwrap())).sum::<f64>())
    });
    g.finish();
}
