//! The tvl side of `bench/peer.sh`: solve the first track of a .tvl file
//! in-process, timed like the NumPy peer (see `bench/peer.sh`) (wall time of the
//! solve alone, excluding start-up and parsing), and print the same lines:
//! `solve_seconds S points N`, then the third-octave floor velocity levels.
//!
//! `cargo run --release -p tvl-solver --example peer -- FILE [--points N] [--repeat R] [--threads T] [--spectra]`
//! `--points N` replaces the file's grid by N linearly spaced points over its
//! range (as the peer's `np.linspace`).

use std::time::Instant;

use tvl_parser::ir::Grid;
use tvl_parser::{check, Plugins, Registry};
use tvl_solver::{solve_model_bands, solve_track_floor, SolveOptions};

fn arg(args: &[String], name: &str) -> Option<usize> {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: peer FILE [--points N] [--repeat R] [--threads T]");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| {
        eprintln!("cannot read {path}: {e}");
        std::process::exit(2)
    });
    let checked = check(&text, &Registry::builtin(), Plugins::Unsupported);
    let Some(mut model) = checked.model else {
        eprintln!("{path} has errors: run `tvl check {path}`");
        std::process::exit(1)
    };
    let mut track = model.tracks[0].clone();
    if let Some(n) = arg(&args, "--points") {
        let (start, stop) = (track.grid.frequency(0), track.grid.frequency(track.grid.len() - 1));
        track.grid = Grid::Points { start, stop, n, log: false };
    }
    let repeat = arg(&args, "--repeat").unwrap_or(1).max(1);
    let threads = arg(&args, "--threads").unwrap_or(1);
    let options = SolveOptions::threads(threads);
    let points = track.grid.len();
    // `--spectra`: keep the floor spectra (as the peer does) instead of
    // streaming them into band sums (as `tvl solve` does for a table).
    let spectra = args.iter().any(|a| a == "--spectra");
    model.tracks = vec![track];
    model.comparisons.clear();
    model.sweeps.clear();
    let solve = || {
        if spectra {
            solve_track_floor(&model.tracks[0], options).expect("the track solves")
        } else {
            solve_model_bands(&model, options).expect("the track solves").tracks.remove(0)
        }
    };
    let mut solution = solve();
    let t = Instant::now();
    for _ in 0..repeat {
        solution = solve();
    }
    let dt = t.elapsed().as_secs_f64() / repeat as f64;
    println!("solve_seconds {dt:.6} points {points}");
    eprintln!("tvl blocks run in: {}", tvl_solver::instruction_set());
    for (nom, lv) in solution.bands.layout.nominal_hz.iter().zip(&solution.bands.floor_velocity_db) {
        println!("{:>6} Hz  {lv:7.2} dB", format!("{nom}"));
    }
}
