//! `tvl damping` end to end: the single value, the Fig. 4(d) curve, the SVG,
//! determinism with the seed, and usage errors.

use std::process::Command;

fn tvl(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tvl")).args(args).output().expect("run tvl");
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// The numbers of a curve table: (cov %, ξ half-power, ξ least squares).
fn rows(stdout: &str) -> Vec<(f64, f64, f64)> {
    stdout
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
            (v.len() == 4).then(|| (v[0], v[1], v[2]))
        })
        .collect()
}

#[test]
fn one_path_without_scatter_is_the_material_damping() {
    let (code, out, err) = tvl(&["damping", "--subsystems", "1", "--cov", "0", "--damp", "3%"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("ξ, half-power        0.0300"), "{out}");
    assert!(out.contains("ξ, least squares     0.0300"), "{out}");
}

#[test]
fn the_curve_of_fig_4d() {
    let dir = std::env::temp_dir().join(format!("tvl-damping-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("fig4d.svg");
    let args = ["damping", "--subsystems", "1000", "--cov", "0.05..0.5", "--steps", "10", "--seed", "1"];
    let (code, out, err) = tvl(&[&args[..], &["--plot", svg.to_str().unwrap()]].concat());
    assert_eq!(code, 0, "{err}");
    let r = rows(&out);
    assert_eq!(r.len(), 10, "{out}");
    assert!((r[0].0 - 5.0).abs() < 1e-9 && (r[9].0 - 50.0).abs() < 1e-9);
    for w in r.windows(2) {
        assert!(w[1].2 > w[0].2, "least squares grows with cov: {out}");
    }
    // Realistic scatter (30–50 %) gives the ≥ 15 % the paper asks of granular layers.
    for row in r.iter().filter(|row| row.0 >= 30.0) {
        assert!(row.1 >= 0.15 && row.2 >= 0.15, "{out}");
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("half-power bandwidth"));
    // Same seed, same numbers; another seed, other numbers.
    let (_, again, _) = tvl(&args);
    assert_eq!(rows(&again), r);
    let (_, other, _) = tvl(&["damping", "--subsystems", "1000", "--cov", "0.05..0.5", "--seed", "2"]);
    assert_ne!(rows(&other), r);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["damping", "--cov", "1.5"][..],
        &["damping", "--cov", "x"],
        &["damping", "--cov", "0.1..0.2", "--steps", "1"],
        &["damping", "--cov", "0.1", "--subsystems", "0"],
        &["damping", "--cov", "0.1", "--damp", "1.2"],
    ] {
        let (code, _, err) = tvl(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.starts_with("tvl damping: "), "{err}");
    }
}

/// Out-of-range requests are refused at once with the limit named, instead
/// of running for minutes (or failing late on an undamped fit).
#[test]
fn requests_beyond_the_limits_are_refused() {
    for (args, says) in [
        (&["--cov", "0.3", "--damp", "0"][..], "--damp must be in (0, 1)"),
        (&["--cov", "0.1..0.3", "--steps", "1000000"], "--steps must be in 2 … 200"),
        (&["--cov", "0.1..0.3", "--steps", "10", "-n", "1000000"], "more than 2000000 in one run"),
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_tvl")).arg("damping").args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(says),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
