//! The workspace's Rust plugins (`plugins/zener-pad`, the example, and
//! `plugins/test-panic`, a fixture), built as real cdylibs by a nested cargo
//! and loaded through the host.

mod common;

use std::f64::consts::PI;

use common::{rust_plugin, RESERVED};
use tvl_plugin::abi::{Dimension, STATUS_INVALID_PARAMETERS, STATUS_PANIC};
use tvl_plugin::host::{self, StiffnessError};

const K0: f64 = 500e6;
const KINF: f64 = 1500e6;
const TAU: f64 = 0.2e-3;

fn close(a: (f64, f64), b: (f64, f64), rel: f64) -> bool {
    let scale = b.0.hypot(b.1);
    (a.0 - b.0).hypot(a.1 - b.1) <= rel * scale
}

#[test]
fn zener_pad_loads_and_matches_the_standard_linear_solid() {
    let p = host::load(rust_plugin("zener_pad"), RESERVED).unwrap();
    assert_eq!(p.name, "zener-pad");
    assert_eq!(p.version, "0.1.0");
    assert_eq!(p.kinds.len(), 1);
    let kind = &p.kinds[0];
    assert_eq!(kind.name, "zener_pad");
    assert!(!kind.has_thickness);
    let names: Vec<_> = kind.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["k0", "kinf", "tau", "alpha", "damp"]);
    assert_eq!(kind.params[0].dimension, Dimension::STIFFNESS);
    assert_eq!(kind.params[2].dimension, Dimension::TIME);
    assert!(kind.params[0].required() && kind.params[0].min_exclusive);
    assert_eq!(kind.params[3].default, Some(1.0));
    assert_eq!(kind.params[3].range_text(), "(0, 1]");
    assert_eq!(kind.params[4].range_text(), "[0, 1)");

    // ω → 0: the static stiffness k0·[[1, −1], [−1, 1]]
    let k = kind.stiffness(&[K0, KINF, TAU, 1.0, 0.0], 1e-6, f64::NAN, f64::NAN).unwrap();
    assert!(close(k[0], (K0, 0.0), 1e-9) && close(k[1], (-K0, 0.0), 1e-9), "{k:?}");
    // ωτ = 1, α = 1: K = ((k0 + k∞) + i(k∞ − k0)) / 2
    let k = kind.stiffness(&[K0, KINF, TAU, 1.0, 0.0], 1.0 / TAU, 1.0, 0.0).unwrap();
    let want = ((K0 + KINF) / 2.0, (KINF - K0) / 2.0);
    assert!(close(k[0], want, 1e-12) && close(k[3], want, 1e-12), "{k:?}");
    assert_eq!(k[1], k[2]);
    // ω → ∞: k∞
    let k = kind.stiffness(&[K0, KINF, TAU, 0.5, 0.0], 1e20, 1.0, 0.0).unwrap();
    assert!(close(k[0], (KINF, 0.0), 1e-4), "{k:?}");
    // kinf < k0 is refused by the plugin, with its message
    let e = kind.stiffness(&[KINF, K0, TAU, 1.0, 0.0], 100.0, 1.0, 0.0).unwrap_err();
    let StiffnessError::Status { code, message } = &e else { panic!("{e:?}") };
    assert_eq!(*code, STATUS_INVALID_PARAMETERS);
    assert!(message.starts_with("kinf (") && message.contains("at least k0"), "{message}");

    // from several threads at once
    std::thread::scope(|s| {
        for t in 0..4 {
            s.spawn(move || {
                for i in 1..500 {
                    let f = (t * 500 + i) as f64;
                    let k = kind.stiffness(&[K0, KINF, TAU, 0.8, 0.05], 2.0 * PI * f, 1.0, 0.0).unwrap();
                    assert!(k[0].0 >= K0 && k[0].0 <= KINF * 1.0001 && k[0].1 > 0.0);
                }
            });
        }
    });
}

#[test]
fn a_panicking_kind_returns_status_4_and_the_host_carries_on() {
    let p = host::load(rust_plugin("test_panic"), RESERVED).unwrap();
    let kind = &p.kinds[0];
    assert_eq!(kind.name, "panicky");
    for (mode, text) in [
        (0.0, "panicked: deliberate panic"),
        (1.0, "panicked: deliberate panic at ω = 314"),
        (2.0, "panicked (no message)"),
    ] {
        for _ in 0..2 {
            let e = kind.stiffness(&[mode], 314.0, 1.0, 0.0).unwrap_err();
            assert_eq!(e, StiffnessError::Status { code: STATUS_PANIC, message: text.to_owned() }, "mode {mode}");
            assert!(e.to_string().starts_with("the plugin returned status 4 (panic): "));
        }
    }
    // the plugin still works after its panics, and so does the host
    let k = kind.stiffness(&[3.0], 1.0, 1.0, 0.0).unwrap();
    assert_eq!(k, [(1.0, 0.0), (-1.0, -0.0), (-1.0, -0.0), (1.0, 0.0)]);
    // panics on several threads at once (each prints its message to stderr:
    // the plugin keeps the default panic hook)
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| {
                for _ in 0..3 {
                    let e = kind.stiffness(&[0.0], 1.0, 1.0, 0.0).unwrap_err();
                    assert!(matches!(e, StiffnessError::Status { code: 4, .. }));
                }
            });
        }
    });
}
