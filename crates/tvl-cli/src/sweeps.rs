//! Solving `sweep` grids, with a progress bar on a terminal for work longer
//! than about a second. Their table, CSV and JSON are written by
//! [`crate::report`].

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use tvl_parser::ir::Model;
use tvl_solver::{SolveError, SolveOptions, SweepSolution};

/// Solve every sweep of the model, with a progress bar on standard error when
/// it is a terminal and the work lasts more than about a second.
pub fn solve_all(model: &Model) -> Result<Vec<SweepSolution>, SolveError> {
    let total: usize = model.sweeps.iter().map(|s| s.len()).sum();
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} points, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let terminal = std::io::stderr().is_terminal();
    let start = Instant::now();
    let shown = AtomicBool::new(false);
    let mut out = Vec::with_capacity(model.sweeps.len());
    let mut before = 0u64;
    for sweep in &model.sweeps {
        bar.set_message(format!("sweep of {}", model.tracks[sweep.track].name));
        let progress = |done: usize| {
            if terminal && !shown.load(Ordering::Relaxed) && start.elapsed() > Duration::from_millis(800) {
                shown.store(true, Ordering::Relaxed);
                bar.set_draw_target(ProgressDrawTarget::stderr());
            }
            bar.set_position(before + done as u64);
        };
        out.push(tvl_solver::solve_sweep(model, sweep, SolveOptions::default(), &progress)?);
        before += sweep.len() as u64;
    }
    bar.finish_and_clear();
    Ok(out)
}
