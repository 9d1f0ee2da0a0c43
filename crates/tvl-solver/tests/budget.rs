//! The work estimate of `tvl_parser::budget` against the work the solver
//! does: for random chains, grids, sweeps and sublayer counts, the estimate
//! is within a factor 3 of the element-frequencies counted from the solver's
//! own plans (elements placed × frequency points, over every track and every
//! sweep point). And a refused file is refused before it is built: checking
//! it allocates a small fraction of what the model would take.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use tvl_parser::{budget, check_limited, Limits, Plugins, Registry};
use tvl_solver::Plan;

/// Counts the bytes live on the heap and their peak since the last reset.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// The tests of this file run one at a time, so that the peak is one check's.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// A track of `layers` (sublayer counts), an optional mat, a grid of `points`
/// and a sweep of `steps` points per swept parameter.
fn model_text(name: &str, layers: &[u32], mat: bool, points: usize, sweeps: &[usize]) -> String {
    let mut s = format!(
        "track {name} {{\n  frequency 10Hz..200Hz points={points}\n  mass_spring axle mass=1200kg k=500MN/m damp=10%\n  \
         mass sleeper mass=300kg\n  spread angle=26.6deg length=2.6m width=0.3m\n"
    );
    for (i, n) in layers.iter().enumerate() {
        s += &format!("  layer l{i} thickness=0.5m rho=1800kg/m3 E=150MPa damp=15% sublayers={n}\n");
    }
    if mat {
        s += "  mat pad thickness=25mm s=20MN/m3 damp=10%\n";
    }
    s += "  rock floor rho=2700kg/m3 cp=5000m/s\n  load axle 1kN\n";
    // One sweep per parameter: the pad's bed modulus, then each layer's E.
    let mut targets: Vec<String> = Vec::new();
    if mat {
        targets.push("pad.s 10MN/m3..40MN/m3".into());
    }
    targets.extend((0..layers.len()).map(|i| format!("l{i}.E 100MPa..200MPa")));
    for (target, steps) in targets.iter().zip(sweeps) {
        s += &format!("  sweep {target} steps={steps}\n");
    }
    s + "}\n"
}

fn text_of(tracks: &[(Vec<u32>, bool, usize, Vec<usize>)]) -> String {
    let mut s = String::from("bands third-octave 20Hz..160Hz\n");
    for (k, (layers, mat, points, sweeps)) in tracks.iter().enumerate() {
        s += &model_text(&format!("t{k}"), layers, *mat, *points, sweeps);
    }
    s
}

/// The element-frequencies the solver works through: per track and per sweep
/// point, the elements of its plan × its frequency points.
fn measured(model: &tvl_parser::ir::Model) -> f64 {
    let mut total = 0.0;
    for t in &model.tracks {
        total += Plan::new(t).unwrap().elements().len() as f64 * t.grid.len() as f64;
    }
    for s in &model.sweeps {
        let base = &model.tracks[s.track];
        for i in 0..s.len() {
            let v = s.variant(base, i).unwrap();
            total += Plan::new(&v).unwrap().elements().len() as f64 * v.grid.len() as f64;
        }
    }
    total
}

/// At least 50 points on 10–200 Hz: a step below 3.9 Hz, so that the 20 Hz
/// band (17.8–22.4 Hz, the narrowest) always holds a grid point.
fn track_strategy() -> impl Strategy<Value = (Vec<u32>, bool, usize, Vec<usize>)> {
    (prop::collection::vec(1u32..400, 1..4), any::<bool>(), 50usize..400, prop::collection::vec(2usize..12, 0..3))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn the_estimate_is_within_a_factor_three_of_the_solver_s_work(
        tracks in prop::collection::vec(track_strategy(), 1..3)
    ) {
        let _one = serial();
        let text = text_of(&tracks);
        let checked = tvl_parser::check(&text, &Registry::builtin(), Plugins::Unsupported);
        prop_assert!(!checked.has_errors(), "{text}\n{:?}", checked.diagnostics);
        let model = checked.model.unwrap();
        let estimate = budget::solve_work(&model);
        let work = measured(&model);
        prop_assert!(work > 0.0);
        let ratio = estimate / work;
        prop_assert!((1.0 / 3.0..=3.0).contains(&ratio), "estimate {estimate} vs measured {work}\n{text}");
    }

    #[test]
    fn a_refused_file_is_refused_before_it_is_built(
        sublayers in 2000u32..10_000,
        steps in 20_000usize..100_000,
        points in 400usize..2000,
    ) {
        let _one = serial();
        let text = text_of(&[(vec![sublayers], true, points, vec![steps])]);
        // What the model would hold if it were built: a track per point.
        let would = sublayers as f64 * steps as f64 * budget::BYTES_PER_NODE;
        PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
        let before = LIVE.load(Ordering::Relaxed);
        let checked = check_limited(&text, &Registry::builtin(), Plugins::Unsupported, None, &[], &Limits::CLI);
        let peak = PEAK.load(Ordering::Relaxed).saturating_sub(before);
        let d = checked.diagnostics.iter().find(|d| d.code == tvl_parser::Code::TooLarge);
        prop_assert!(d.is_some(), "{:?}", checked.diagnostics);
        let d = d.unwrap();
        prop_assert!(d.message.contains("element-frequencies") && d.message.contains("sweep points"), "{}", d.message);
        // The estimate the message states is the product of the counts.
        let ef = budget::Work { elements: sublayers as usize + 2, frequencies: points, points: steps, designs: 1 };
        prop_assert!(d.message.contains(&budget::count(ef.element_frequencies())), "{}", d.message);
        // A thousandth of what the model would take, and below 8 MB.
        prop_assert!((peak as f64) < 8e6 && (peak as f64) < would / 1000.0, "peak {peak} bytes vs {would}");
    }
}

/// The limits themselves: a file just under the work limit checks, one just
/// over is refused, at the sweep that drives it.
#[test]
fn the_work_limit_is_a_sharp_edge() {
    let _one = serial();
    // 1 + 1000 + 1 elements (axle spring, slices, pad) × 400 frequencies, for
    // the track as written and each sweep point.
    let per_point = 1002.0 * 400.0;
    let most = (Limits::CLI.work / per_point).floor() as usize - 1;
    for (steps, refused) in [(most, false), (most + 1, true)] {
        let text = text_of(&[(vec![1000], true, 400, vec![steps])]);
        let checked = tvl_parser::check(&text, &Registry::builtin(), Plugins::Unsupported);
        let too_large: Vec<_> = checked.diagnostics.iter().filter(|d| d.code == tvl_parser::Code::TooLarge).collect();
        assert_eq!(!too_large.is_empty(), refused, "steps={steps}: {:?}", checked.diagnostics);
        if refused {
            let at = too_large[0].span;
            assert!(text[at.start..at.end].starts_with("sweep pad.s"), "{}", &text[at.start..at.end]);
        } else {
            assert_eq!(checked.model.unwrap().sweeps[0].len(), steps);
        }
    }
}

/// Bytes at the peak of checking `text` within `limits`, and the checked file.
fn check_peak(text: &str, limits: &Limits) -> (usize, tvl_parser::Checked) {
    PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
    let before = LIVE.load(Ordering::Relaxed);
    let checked = check_limited(text, &Registry::builtin(), Plugins::Unsupported, None, &[], limits);
    (PEAK.load(Ordering::Relaxed).saturating_sub(before), checked)
}

/// A sweep is kept as its axes: checking a file with a 10 000-point sweep
/// takes about the memory of the same file without it (issue 15 §3), on the
/// command line's limits and the language server's. When each point's
/// components were built at check time, the sweeps below took 25 to 37
/// times the memory of the file without them.
#[test]
fn a_ten_thousand_point_sweep_checks_in_the_memory_of_its_statements() {
    let _one = serial();
    let base = "track t {\n  frequency 10Hz..400Hz points=100\n  mass_spring axle mass=1200kg k=500MN/m damp=10%\n  \
                mass sleeper mass=300kg\n  spread angle=26.6deg length=2.6m width=0.3m\n  \
                mat pad thickness=25mm s=20MN/m3 damp=10%\n  layer l0 thickness=0.5m rho=1800kg/m3 E=150MPa damp=15%\n  \
                rock floor rho=2700kg/m3 cp=5000m/s\n  load axle 1kN\n";
    let sweeps = [
        // One axis of 10 000 values.
        "  sweep pad.s 10MN/m3..40MN/m3 steps=10000 log\n",
        // Two axes of one component: 10 000 combinations of its parameters.
        "  sweep pad.s 10MN/m3..40MN/m3 steps=100\n  sweep pad.damp 1%..20% steps=100\n",
        // Two components.
        "  sweep pad.s 10MN/m3..40MN/m3 steps=100\n  sweep l0.E 100MPa..200MPa steps=100\n",
    ];
    for limits in [Limits::CLI, Limits::EDITOR] {
        let (without, checked) = check_peak(&format!("{base}}}\n"), &limits);
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        for sweep in sweeps {
            let text = format!("{base}{sweep}}}\n");
            let (with, checked) = check_peak(&text, &limits);
            assert!(!checked.has_errors(), "{text}\n{:?}", checked.diagnostics);
            let model = checked.model.expect("a model");
            assert_eq!(model.sweeps[0].len(), 10_000, "{text}");
            assert!(with <= 2 * without, "{sweep}: {with} bytes with the sweep, {without} without");
            // Its points are still there when asked for: the last is the end of each range.
            let sw = &model.sweeps[0];
            let last = sw.point(sw.len() - 1);
            let ends: Vec<f64> = sw.axes.iter().map(|a| a.to).collect();
            assert_eq!(last, ends);
            assert!(sw.variant(&model.tracks[0], sw.len() - 1).is_some());
            assert!(sw.variant(&model.tracks[0], sw.len()).is_none());
        }
    }
}
