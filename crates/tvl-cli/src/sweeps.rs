//! Solving and reporting `sweep` grids: a progress bar on a terminal for work
//! longer than about a second, a table per sweep, JSON and CSV rows per point.

use std::collections::BTreeMap;
use std::io::{self, IsTerminal, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use tvl_parser::ir::Model;
use tvl_parser::syntax::{Item, Stmt, StmtKind, SyntaxTree};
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

/// The JSON of one sweep (docs/outputs.md, `sweeps` in docs/schema/solve.schema.json).
#[derive(Serialize)]
pub struct JsonSweep<'a> {
    track: &'a str,
    parameters: &'a [String],
    values: &'a [Vec<f64>],
    bands: JsonSweepBands<'a>,
}

#[derive(Serialize)]
struct JsonSweepBands<'a> {
    nominal_hz: &'a [f64],
    floor_velocity_db: &'a [Vec<f64>],
    floor_force_db: &'a [Vec<f64>],
    il_acceleration_db: BTreeMap<&'a str, &'a [Vec<f64>]>,
    il_force_db: BTreeMap<&'a str, &'a [Vec<f64>]>,
}

pub fn json<'a>(model: &'a Model, sweeps: &'a [SweepSolution]) -> Vec<JsonSweep<'a>> {
    sweeps
        .iter()
        .map(|s| JsonSweep {
            track: &model.tracks[s.track].name,
            parameters: &s.parameters,
            values: &s.values,
            bands: JsonSweepBands {
                nominal_hz: &s.nominal_hz,
                floor_velocity_db: &s.floor_velocity_db,
                floor_force_db: &s.floor_force_db,
                il_acceleration_db: s
                    .comparisons
                    .iter()
                    .map(|c| (model.tracks[c.reference].name.as_str(), c.il_acceleration_db.as_slice()))
                    .collect(),
                il_force_db: s
                    .comparisons
                    .iter()
                    .map(|c| (model.tracks[c.reference].name.as_str(), c.il_force_db.as_slice()))
                    .collect(),
            },
        })
        .collect()
}

/// A parameter value in the display unit of its kind of quantity.
fn show(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{v:.4e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn band(nom: f64) -> String {
    let s = format!("{nom:.1}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Per sweep: the band floor velocity levels against each point, and per
/// comparison the band IL_a against each point.
/// The unit each `sweep` statement of track `track` wrote its range in (that
/// of its first bound, else its second), in statement order: `(text, SI
/// factor)`, `None` for bare numbers.
pub fn written_units(tree: &SyntaxTree, track: &str) -> Vec<Option<(String, f64)>> {
    let Some(block) = tree.items.iter().find_map(|i| match i {
        Item::Track(b) if b.name.as_ref().is_some_and(|n| n.text == track) => Some(b),
        _ => None,
    }) else {
        return Vec::new();
    };
    block
        .body
        .iter()
        .filter_map(|i| match i {
            Item::Stmt(Stmt { kind: StmtKind::Sweep { range, .. }, .. }) => Some(range),
            _ => None,
        })
        .map(|r| {
            let u = r.from.unit.as_ref().or(r.to.unit.as_ref())?;
            let f = tvl_parser::registry::unit_factor(&u.text)?;
            (f.is_finite() && f != 0.0).then(|| (u.text.clone(), f))
        })
        .collect()
}

/// A table per sweep: the swept values in the unit the file wrote them in.
pub fn write_table(w: &mut dyn Write, model: &Model, tree: &SyntaxTree, sweeps: &[SweepSolution]) -> io::Result<()> {
    for s in sweeps {
        let track = &model.tracks[s.track].name;
        let units = written_units(tree, track);
        let unit = |i: usize| units.get(i).cloned().flatten();
        let names: Vec<String> = s
            .parameters
            .iter()
            .enumerate()
            .map(|(i, p)| match unit(i) {
                Some((u, _)) => format!("{p} ({u})"),
                None => p.clone(),
            })
            .collect();
        let widths: Vec<usize> = names.iter().map(|n| (n.chars().count() + 1).max(14)).collect();
        let head: String = names.iter().zip(&widths).map(|(n, &wd)| format!("{n:>wd$}")).collect();
        let bands: String = s.nominal_hz.iter().map(|&n| format!("{:>7}", band(n))).collect();
        let rows = |w: &mut dyn Write, data: &[Vec<f64>]| -> io::Result<()> {
            writeln!(w, "  {head}{bands}")?;
            for (vals, row) in s.values.iter().zip(data) {
                let v: String = vals
                    .iter()
                    .enumerate()
                    .map(|(i, &x)| format!("{:>wd$}", show(unit(i).map_or(x, |(_, f)| x / f)), wd = widths[i]))
                    .collect();
                let r: String = row.iter().map(|x| format!("{x:>7.1}")).collect();
                writeln!(w, "  {v}{r}")?;
            }
            Ok(())
        };
        writeln!(w)?;
        writeln!(
            w,
            "sweep of {track} over {} ({} points, values as the file writes them): floor velocity L_v, dB re \
             1e-9 m/s, per band (Hz)",
            s.parameters.join(" × "),
            s.values.len()
        )?;
        rows(w, &s.floor_velocity_db)?;
        for c in &s.comparisons {
            writeln!(w)?;
            writeln!(
                w,
                "sweep of {track} against {}: insertion loss IL_a, dB, per band (Hz)",
                model.tracks[c.reference].name
            )?;
            rows(w, &c.il_acceleration_db)?;
        }
    }
    Ok(())
}

/// One row per point: the parameter values, then L_v per band, then IL_F and
/// IL_a per band for each comparison.
pub fn write_csv(w: &mut dyn Write, model: &Model, sweeps: &[SweepSolution]) -> io::Result<()> {
    for s in sweeps {
        writeln!(w)?;
        writeln!(w, "# sweep of track {}: values in SI, levels and IL in dB", model.tracks[s.track].name)?;
        let mut header: Vec<String> = s.parameters.clone();
        header.extend(s.nominal_hz.iter().map(|&n| format!("floor_velocity_db_{}hz", band(n))));
        for c in &s.comparisons {
            let r = &model.tracks[c.reference].name;
            header.extend(s.nominal_hz.iter().map(|&n| format!("il_force_db_{r}_{}hz", band(n))));
            header.extend(s.nominal_hz.iter().map(|&n| format!("il_acceleration_db_{r}_{}hz", band(n))));
        }
        writeln!(w, "{}", header.join(","))?;
        for (i, vals) in s.values.iter().enumerate() {
            let mut row: Vec<String> = vals.iter().map(|v| v.to_string()).collect();
            row.extend(s.floor_velocity_db[i].iter().map(|v| v.to_string()));
            for c in &s.comparisons {
                row.extend(c.il_force_db[i].iter().map(|v| v.to_string()));
                row.extend(c.il_acceleration_db[i].iter().map(|v| v.to_string()));
            }
            writeln!(w, "{}", row.join(","))?;
        }
    }
    Ok(())
}
