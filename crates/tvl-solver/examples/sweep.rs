//! Times a sweep of the NumPy peer's chain (`table2_alt3`, the model of bench/table2-alt3.tvl)
//! over 10–500 Hz. `cargo run --release -p tvl-solver --example sweep -- [POINTS]`
#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use tvl_parser::ir::Grid;
use tvl_solver::{solve_track_with, Plan, SolveOptions};

fn time(label: &str, points: usize, f: impl FnOnce() -> f64) {
    let t = Instant::now();
    let acc = f();
    let dt = t.elapsed().as_secs_f64();
    println!("{label:<28} {:8.1} ms  {:6.1} ns/point  [{acc:.6e}]", dt * 1e3, dt * 1e9 / points as f64);
}

fn main() {
    let points: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    let mut track = common::table2_alt3();
    track.grid = Grid::Points { start: 10.0, stop: 500.0, n: points, log: false };
    let hz = track.grid.frequencies();
    let plan = Plan::new(&track).unwrap();
    let mut work = plan.work();
    let mut sweep = plan.sweep_work();

    time("floor_at (scalar)", points, || {
        hz.iter().map(|&f| plan.floor_at(std::f64::consts::TAU * f, &mut work).unwrap().velocity.norm()).sum()
    });
    time("solve_at (scalar)", points, || {
        hz.iter().map(|&f| plan.solve_at(std::f64::consts::TAU * f, &mut work).unwrap().floor.velocity.norm()).sum()
    });
    time("sweep_floor (blocks)", points, || {
        let mut acc = 0.0;
        plan.sweep_floor(&hz, &mut sweep, |_, f| acc += f.velocity.norm()).unwrap();
        acc
    });
    time("sweep (blocks, all nodes)", points, || {
        let mut acc = 0.0;
        plan.sweep(&hz, &mut sweep, |_, r| acc += r.floor.velocity.norm()).unwrap();
        acc
    });
    for threads in [1usize, 2] {
        time(&format!("solve_track, {threads} thread(s)"), points, || {
            let s = solve_track_with(&track, SolveOptions::threads(threads)).unwrap();
            s.bands.floor_velocity_db[0]
        });
        time(&format!("  floor only, {threads} thread(s)"), points, || {
            tvl_solver::solve_track_floor(&track, SolveOptions::threads(threads)).unwrap().bands.floor_velocity_db[0]
        });
    }
}
