//! `tvl solve`: check, solve every track and comparison, and hand the
//! results to the writer of the chosen format — [`crate::report::table`],
//! [`crate::report::csv`] or [`crate::report::json`] (docs/outputs.md,
//! docs/schema/solve.schema.json).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::files::Source;
use crate::number;
pub use crate::report::csv::Quantity;
use crate::report::{self, Assessed};
use crate::{output, solve_error, sweeps};

#[derive(Args, Debug)]
pub struct SolveArgs {
    /// The .tvl file to solve.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// `table`: a readable summary (band levels per track, band IL per
    /// comparison); `csv` (one long table, one value per row), `json` and
    /// `xlsx` (a workbook, a sheet per table; needs `--output`): everything,
    /// for tools.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file (atomically: the old file or the new one, never half)
    /// instead of standard output.
    #[arg(long, short, value_name = "PATH")]
    pub output: Option<PathBuf>,
    /// The node quantity of the narrow-band rows of the CSV and the workbook:
    /// displacement (m), velocity (m/s) or acceleration (m/s²).
    #[arg(long, value_enum, default_value_t = Quantity::Disp)]
    pub quantity: Quantity,
    /// CSV or workbook of band values only: no rows per grid frequency (they
    /// need every node at every frequency in memory; the band values stream).
    #[arg(long)]
    pub bands: bool,
    /// Exit with status 1 when any track exceeds the file's `limit` or breaks
    /// one of its `require` statements (status 2 when the file has neither).
    #[arg(long)]
    pub require_limit: bool,
    /// Treat warnings as errors: exit with status 1 when any warning is
    /// reported (for scripts and CI): nothing is solved or written then.
    #[arg(long)]
    pub deny_warnings: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Table,
    Csv,
    Json,
    Xlsx,
}

/// Refuses a solve that would keep more than
/// [`tvl_parser::budget::MAX_SPECTRA_VALUES`] node values, naming what asked
/// for them, the memory they take and what to do instead.
pub fn spectra_fit(model: &tvl_parser::ir::Model, what: &str) -> Result<(), String> {
    use tvl_parser::budget;
    let values = budget::spectra_values(model);
    if values <= budget::MAX_SPECTRA_VALUES {
        return Ok(());
    }
    Err(format!(
        "{what} keeps every node at every frequency: {} values (about {} in memory), above the limit of {}; \
         write the band table (`--format table`, or `--format csv --bands`), or use fewer frequencies or sublayers",
        budget::count(values),
        budget::bytes(values * budget::JSON_BYTES_PER_VALUE),
        budget::count(budget::MAX_SPECTRA_VALUES)
    ))
}

pub fn run(args: &SolveArgs, env: &crate::Env) -> u8 {
    let long = matches!(args.format, Format::Csv | Format::Xlsx);
    if args.bands && !long {
        eprintln!("tvl: warning: --bands applies to --format csv and xlsx only; ignored");
    }
    if args.quantity != Quantity::Disp && (!long || args.bands) {
        eprintln!(
            "tvl: warning: --quantity applies to the narrow-band rows of --format csv and xlsx (without --bands) \
             only; ignored"
        );
    }
    if args.format == Format::Xlsx && args.output.is_none() {
        eprintln!(
            "tvl: --format xlsx writes a binary workbook: give `--output FILE.xlsx` (it is not written to standard \
             output)"
        );
        return 2;
    }
    let outputs: Vec<(&str, &std::path::Path)> = args.output.iter().map(|p| ("--output", p.as_path())).collect();
    if let Err(msg) = output::check_outputs(&outputs, &[&args.file]) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    let src = match env.load_model_denying(&args.file, "solved", args.deny_warnings) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let model = src.checked.model.as_ref().expect("load_model returns a checked model");
    if env.verbose {
        // The E of each slice of a layer with `E=PROFILE`.
        for t in &model.tracks {
            for c in &t.components {
                if let Some(tvl_solver::kinds::layer::Layer { thickness, slice_e: Some(es), .. }) = c.kind.get() {
                    let h = thickness / es.len() as f64;
                    let list: Vec<String> = es
                        .iter()
                        .enumerate()
                        .map(|(i, e)| {
                            format!("{}m {}MPa", number::fixed((i as f64 + 0.5) * h, 3), number::fixed(e / 1e6, 1))
                        })
                        .collect();
                    eprintln!(
                        "{}: layer `{}`: {} slices, E at mid-slice depth in the layer: {}",
                        t.name,
                        c.name,
                        es.len(),
                        list.join(", ")
                    );
                }
            }
        }
    }
    // The table and the band CSV need band values only: they stream, holding
    // no spectrum, so memory does not grow with the grid.
    // A `roughness` needs every frequency's driving-point receptance: no streaming.
    let roughness =
        model.excitations.iter().any(|e| matches!(e.kind, tvl_parser::ir::ExcitationKind::Roughness { .. }));
    let bands_only = !roughness && (args.format == Format::Table || (long && args.bands));
    if !bands_only {
        let what = match args.format {
            Format::Json => "`--format json`",
            Format::Csv => "`--format csv`",
            Format::Xlsx => "`--format xlsx`",
            Format::Table => "a `roughness` excitation",
        };
        if let Err(msg) = spectra_fit(model, what) {
            eprintln!("tvl: {}: {msg}", src.name);
            return 2;
        }
    }
    // The narrow-band sheet has a row per node and frequency: refuse before
    // solving what a sheet cannot hold.
    let narrow_rows = tvl_parser::budget::spectra_values(model);
    if args.format == Format::Xlsx && !args.bands && narrow_rows + 1.0 > report::xlsx::MAX_ROWS as f64 {
        eprintln!(
            "tvl: {}: `--format xlsx`: the narrow_band sheet would have {} rows (a node × a frequency each), more \
             than the {} of an Excel sheet: give `--bands` (band values only) or use fewer frequencies",
            src.name,
            tvl_parser::budget::count(narrow_rows),
            report::xlsx::MAX_ROWS
        );
        return 2;
    }
    let solved = if bands_only {
        tvl_solver::solve_model_bands(model, tvl_solver::SolveOptions::default())
    } else {
        tvl_solver::solve_model(model)
    };
    let solved = solved.and_then(|s| Ok((s, sweeps::solve_all(model)?)));
    if args.require_limit && model.limits.is_empty() && model.requirements.is_empty() {
        eprintln!(
            "tvl: --require-limit: {} has no `limit` statement (e.g. `limit 32dBA transfer=NAME`) and no `require`",
            src.name
        );
        return 2;
    }
    let (solution, sweeps) = match solved {
        Ok(s) => s,
        Err(e) => {
            solve_error::report(&src, &e);
            return 1;
        }
    };
    if warn_non_finite(&src, &solution) && args.deny_warnings {
        eprintln!("{}: warnings and --deny-warnings: nothing written", src.name);
        return 1;
    }
    let requirements = match crate::requirements::of_model(model) {
        Ok(r) => r,
        Err(e) => {
            solve_error::report(&src, &e);
            return 1;
        }
    };
    let assessed = Assessed::new(model, &solution, requirements);
    let solved = assessed.solved(&src.name, model, &src.checked.tree, &solution, &sweeps);
    let (limits, requirements) = (&assessed.limits, &assessed.requirements);
    let what = report::rows::SolveRows { quantity: args.quantity, bands_only: args.bands };
    let result = match args.format {
        Format::Xlsx => {
            let input = report::xlsx::Input { name: &src.name, text: &src.text, command: "solve" };
            let path = args.output.as_deref().expect("refused above without --output");
            report::xlsx::solve(&solved, what, &input)
                .and_then(|book| output::write_atomic(path, |w| w.write_all(&book)))
        }
        _ => output::emit(args.output.as_deref(), |w| match args.format {
            Format::Table => report::table::solve(w, &solved),
            Format::Json => report::json::solve(w, &solved),
            Format::Csv | Format::Xlsx => report::csv::solve(w, &solved, what),
        }),
    };
    match result {
        Ok(()) if args.require_limit && requirements.iter().any(|(_, m)| m.iter().any(|m| !m.pass)) => {
            let broken: Vec<String> = requirements
                .iter()
                .flat_map(|(ti, m)| {
                    m.iter().filter(|m| !m.pass).map(|m| format!("{}: {}", model.tracks[*ti].name, m.requirement))
                })
                .collect();
            eprintln!("tvl: --require-limit: a requirement is not met: {}", broken.join("; "));
            if limits.iter().any(|l| !l.all_pass()) {
                eprintln!("tvl: --require-limit: and a track is over a limit");
            }
            1
        }
        Ok(()) if args.require_limit && limits.iter().any(|l| !l.all_pass()) => {
            for l in limits.iter().filter(|l| !l.all_pass()) {
                let failed: Vec<&str> =
                    l.tracks.iter().filter(|a| !a.pass).map(|a| solution.tracks[a.track].name.as_str()).collect();
                let what = match l.limit_dba {
                    Some(x) => format!("the limit of {} dB(A)", number::level(x)),
                    None => "the per-band limit".to_string(),
                };
                let whom = if limits.len() > 1 || l.receiver != l.transfer {
                    format!(" at receiver {}", l.receiver)
                } else {
                    String::new()
                };
                let margin = if l.safety_margin_db != 0.0 {
                    format!(" with a margin of {} dB", number::level(l.safety_margin_db))
                } else {
                    String::new()
                };
                eprintln!(
                    "tvl: --require-limit: over {what}{whom}{margin}: {} ({} of {} tracks)",
                    failed.join(", "),
                    failed.len(),
                    l.tracks.len()
                );
            }
            1
        }
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("tvl: {msg}");
            2
        }
    }
}

/// Says on standard error which band levels are not finite numbers: a floor
/// response that died out below the floating-point range (−∞ dB, `null` in
/// JSON), or an insertion loss between two such responses (NaN). Returns
/// whether it said anything.
fn warn_non_finite(src: &Source, sol: &tvl_solver::ModelSolution) -> bool {
    let mut warned = false;
    // "the 125, 160 Hz bands" where `v` is not finite, if anywhere.
    let bad = |v: &[f64], layout: &tvl_solver::BandLayout| -> Option<String> {
        let bands: Vec<String> =
            v.iter().zip(&layout.nominal_hz).filter(|(x, _)| !x.is_finite()).map(|(_, n)| number::hz(*n)).collect();
        let plural = if bands.len() == 1 { "" } else { "s" };
        (!bands.is_empty()).then(|| format!("the {} Hz band{plural}", bands.join(", ")))
    };
    for t in &sol.tracks {
        if let Some(bands) = bad(&t.bands.floor_velocity_db, &t.bands.layout) {
            warned = true;
            eprintln!(
                "tvl: {}: warning: track `{}`: the floor velocity is zero or below the floating-point range (−∞ dB) \
                 in {bands}: nothing measurable reaches the floor there",
                src.name, t.name
            );
        }
    }
    for c in &sol.comparisons {
        if let Some(bands) = bad(&c.bands.il_acceleration_db, &c.bands.layout) {
            warned = true;
            eprintln!(
                "tvl: {}: warning: insertion loss of `{}` against `{}` is not a number in {bands}: \
                 a floor response there is below the floating-point range",
                src.name, sol.tracks[c.track].name, sol.tracks[c.reference].name
            );
        }
    }
    warned
}

/// The text of `tvl solve --format json` (with its final newline) for a
/// model, its full solution ([`tvl_solver::solve_model`]) and its sweeps
/// ([`crate::sweeps::solve_all`]): the noise limit and the excitations are
/// assessed here, as the command does. The Python package's
/// `Result.to_json()` is this.
pub fn json(
    model: &tvl_parser::ir::Model,
    solution: &tvl_solver::ModelSolution,
    sweeps: &[tvl_solver::SweepSolution],
) -> String {
    // The JSON does not read the syntax tree (only the table and CSV name a
    // sweep's units as written).
    let tree = tvl_parser::syntax::SyntaxTree::default();
    // A requirement that cannot be evaluated is left out here (`tvl solve`
    // reports it as an error).
    let requirements = crate::requirements::of_model(model).unwrap_or_default();
    let assessed = Assessed::new(model, solution, requirements);
    let solved = assessed.solved("", model, &tree, solution, sweeps);
    let mut out = Vec::new();
    report::json::solve(&mut out, &solved).expect("writing to memory does not fail");
    String::from_utf8(out).expect("serde_json writes UTF-8")
}
