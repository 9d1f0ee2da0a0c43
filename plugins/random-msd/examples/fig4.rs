//! The numbers of the README (paper §3.2, Fig. 4), from `tvl solve --format
//! json` output and from the library directly.
//!
//! ```text
//! cargo run --release -p random-msd --example fig4 -- response fig4c.json 150 200 225 250 275 300 350 400
//! cargo run --release -p random-msd --example fig4 -- fit fig4d.json
//! cargo run --release -p random-msd --example fig4 -- direct
//! ```
//!
//! `response`: |F_floor| of every track at the given frequencies (Hz), and
//! its largest value between the lowest and the highest of them. `fit`: the apparent damping of every track, fitted to
//! F_floor·ω² (proportional to the layer's transfer stiffness K12 when a huge
//! mass imposes the motion of its top, as in fig4d.tvl). `direct`: the
//! apparent damping of the same layers computed by the library alone, on the
//! grid of fig4d.tvl and on the library's default grid, over ten seeds.

use std::f64::consts::PI;

use random_msd::assembly::{self, Subsystem};
use random_msd::fit::{self, apparent_damping};
use tvl_plugin::Complex;

struct Track {
    name: String,
    omega: Vec<f64>,
    force: Vec<Complex>,
}

fn read(path: &str) -> Vec<Track> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {path}: {e}"));
    let json: serde_json::Value = serde_json::from_str(&text).expect("tvl JSON");
    let f64s = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array().expect("an array").iter().map(|x| x.as_f64().expect("a number")).collect()
    };
    json["tracks"]
        .as_array()
        .expect("tracks")
        .iter()
        .map(|t| Track {
            name: t["name"].as_str().expect("name").to_owned(),
            omega: f64s(&t["frequency_hz"]).into_iter().map(|f| 2.0 * PI * f).collect(),
            force: t["floor"]["force_n"]
                .as_array()
                .expect("force_n")
                .iter()
                .map(|z| {
                    let z = f64s(z);
                    Complex::new(z[0], z[1])
                })
                .collect(),
        })
        .collect()
}

fn response(path: &str, hz: &[f64]) {
    let tracks = read(path);
    print!("| f (Hz) |");
    for t in &tracks {
        print!(" {} |", t.name);
    }
    println!();
    println!("|---:|{}", "---:|".repeat(tracks.len()));
    for &f in hz {
        print!("| {f} |");
        for t in &tracks {
            let i = t.omega.iter().position(|w| (w / (2.0 * PI) - f).abs() < 1e-6).expect("frequency on the grid");
            print!(" {:.1} |", t.force[i].abs());
        }
        println!();
    }
    let (lo, hi) = hz.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &f| (a.min(f), b.max(f)));
    print!("| max {lo}–{hi} |");
    for t in &tracks {
        let (f, m) = t
            .omega
            .iter()
            .zip(&t.force)
            .map(|(w, z)| (w / (2.0 * PI), z.abs()))
            .filter(|(f, _)| *f >= lo - 1e-9 && *f <= hi + 1e-9)
            .fold((0.0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
        print!(" {m:.1} ({f:.0} Hz) |");
    }
    println!();
}

fn fit_tracks(path: &str) {
    println!("| track | ξ half-power | ξ least squares | f₀ half-power (Hz) |");
    println!("|---|---:|---:|---:|");
    for t in read(path) {
        let h: Vec<Complex> = t.omega.iter().zip(&t.force).map(|(w, f)| *f * (w * w)).collect();
        let mag: Vec<f64> = h.iter().map(|z| z.abs()).collect();
        let hp = fit::half_power(&t.omega, &mag);
        let ls = fit::least_squares(&t.omega, &h);
        match (hp, ls) {
            (Ok(hp), Ok(ls)) => {
                println!("| {} | {:.3} | {:.3} | {:.0} |", t.name, hp.damping, ls.damping, hp.resonance / (2.0 * PI))
            }
            (hp, ls) => println!("| {} | {hp:?} | {ls:?} | |", t.name),
        }
    }
}

fn stats(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

fn direct() {
    // fig4d.tvl's layer and grid
    let grid: Vec<f64> = (0..=1560).map(|i| 2.0 * PI * (20.0 + 0.5 * i as f64)).collect();
    let covs = [0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5];
    println!("seed 1, n = 1000, on the grid of fig4d.tvl (20–800 Hz, 0.5 Hz):");
    println!("| cov | ξ half-power | ξ least squares |");
    println!("|---:|---:|---:|");
    for cov in covs {
        let subs = layer(1000, cov, 1);
        let h: Vec<Complex> = grid.iter().map(|&w| assembly::stiffness(&subs, w).k12).collect();
        let mag: Vec<f64> = h.iter().map(|z| z.abs()).collect();
        let hp = fit::half_power(&grid, &mag).unwrap();
        let ls = fit::least_squares(&grid, &h).unwrap();
        println!("| {cov} | {:.3} | {:.3} |", hp.damping, ls.damping);
    }
    for n in [100, 1000] {
        println!();
        println!("n = {n}, `apparent_damping` (its default grid), mean ± standard deviation over seeds 1–10:");
        println!("| cov | ξ half-power | ξ least squares |");
        println!("|---:|---:|---:|");
        for cov in covs {
            let (hp, ls): (Vec<f64>, Vec<f64>) = (1..=10)
                .map(|seed| {
                    let d = apparent_damping(&layer(n, cov, seed)).unwrap();
                    (d.half_power.damping, d.least_squares.damping)
                })
                .unzip();
            let ((a, b), (c, d)) = (stats(&hp), stats(&ls));
            println!("| {cov} | {a:.3} ± {b:.3} | {c:.3} ± {d:.3} |");
        }
    }
}

/// The layer of fig4c.tvl and fig4d.tvl.
fn layer(n: usize, cov: f64, seed: u64) -> Vec<Subsystem> {
    let mean = Subsystem::mean_of_layer(200e6, 2100.0, 0.4, 1.0, n, 0.02);
    assembly::assemble(mean, n, cov, seed)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("response") if args.len() >= 3 => {
            let hz: Vec<f64> = args[2..].iter().map(|a| a.parse().expect("a frequency in Hz")).collect();
            response(&args[1], &hz);
        }
        Some("fit") if args.len() == 2 => fit_tracks(&args[1]),
        Some("direct") => direct(),
        _ => {
            eprintln!("usage: fig4 response FILE.json HZ...   |   fig4 fit FILE.json   |   fig4 direct");
            std::process::exit(2);
        }
    }
}
