//! The design search (docs/performance.md, "Design search"): the 10^6 designs
//! of bench/search-1e6.tvl (a 12-component chain, 200 frequencies, six
//! choices of ten values) through the shared-elimination search, against the
//! design-by-design baseline (each design its own plan, solved at every
//! frequency, scored the same way) on a regular sample of 2000 of the same
//! designs, in the same run. Both run on rayon's pool; criterion's
//! "elements" are designs, so designs per second compare directly.
//!
//! `cargo bench -p tvl-solver --bench search`.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rayon::prelude::*;
use tvl_parser::ir::{Component, Model};
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::search::{self, Scorer, Slot, Space};

fn load(text: &str) -> Model {
    let c = check(text, &Registry::builtin(), Plugins::Unsupported);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    c.model.expect("checks clean")
}

/// The file's text without its `choose` lines, with `component.param` set to `value`.
fn with_value(text: &str, component: &str, param: &str, value: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("choose"))
        .map(|l| {
            let words: Vec<&str> = l.split_whitespace().collect();
            if words.len() > 1 && words[1] == component {
                let key = format!("{param}=");
                words
                    .iter()
                    .map(|w| if w.starts_with(&key) { format!("{key}{value}") } else { w.to_string() })
                    .collect::<Vec<_>>()
                    .join(" ")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The space, its scorer and its frequencies.
fn problem() -> (Space, Scorer, Vec<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/search-1e6.tvl");
    let text = std::fs::read_to_string(path).expect("the benchmark file exists");
    let base = load(&with_value(&text, "", "", ""));
    let track = base.tracks[0].clone();
    let mut slots = Vec::new();
    for line in text.lines().filter(|l| l.trim_start().starts_with("choose")) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let (component, param) = words[1].split_once('.').expect("COMPONENT.PARAM");
        let ci = track.components.iter().position(|c| c.name == component).expect("a component");
        let alternatives: Vec<Component> = words[2..]
            .iter()
            .map(|v| load(&with_value(&text, component, param, v)).tracks[0].components[ci].clone())
            .collect();
        slots.push(Slot { component: ci, alternatives });
    }
    let limit = base.limits.first().expect("a limit");
    let scorer = Scorer::new(&track, &base.transfers[limit.transfer], base.excitations.first()).expect("scorable");
    let hz: Vec<f64> = (0..track.grid.len()).map(|i| track.grid.frequency(i)).collect();
    (Space::new(track, slots).expect("a valid space"), scorer, hz)
}

fn picks(counts: &[usize], mut i: u64) -> Vec<usize> {
    let mut p = vec![0; counts.len()];
    for k in (0..counts.len()).rev() {
        p[k] = (i % counts[k] as u64) as usize;
        i /= counts[k] as u64;
    }
    p
}

fn bench(c: &mut Criterion) {
    let (space, scorer, hz) = problem();
    let designs = space.designs() as u64;
    assert_eq!(designs, 1_000_000);
    assert_eq!(space.base().components.len(), 12);
    assert_eq!(hz.len(), 200);
    let counts = vec![10usize; 6];
    let bands = scorer.bands().len();
    let mut g = c.benchmark_group("search");
    g.sample_size(10);
    g.throughput(Throughput::Elements(designs));
    g.bench_function("shared elimination, 1e6 designs", |b| {
        b.iter(|| {
            let sinks = search::search(
                &space,
                &hz,
                || (f64::INFINITY, vec![0.0; bands]),
                |s: &mut (f64, Vec<f64>), _, floor| {
                    let l = scorer.levels(floor, &mut s.1);
                    s.0 = s.0.min(l);
                },
                &|_| {},
            )
            .expect("every design solves");
            sinks.into_iter().map(|s| s.0).fold(f64::INFINITY, f64::min)
        })
    });
    const SAMPLE: u64 = 2000;
    g.throughput(Throughput::Elements(SAMPLE));
    g.bench_function("design by design, 2000 of the 1e6", |b| {
        b.iter(|| {
            (0..SAMPLE)
                .into_par_iter()
                .map(|k| {
                    let p = picks(&counts, k * (designs / SAMPLE) + k % 10);
                    let floor = search::direct(&space, &p, &hz).expect("solves");
                    scorer.levels(&floor, &mut vec![0.0; bands])
                })
                .reduce(|| f64::INFINITY, f64::min)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
