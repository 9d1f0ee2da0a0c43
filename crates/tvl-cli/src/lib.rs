//! The `tvl` command: thin glue between files, the front end, the solver and
//! the terminal. Parsing and checking live in `tvl-parser`, numbers in
//! `tvl-solver`; this crate reads files, renders diagnostics and writes outputs.
//!
//! It is a library too, so that other front ends (the Python package,
//! `crates/tvl-py`) write exactly what the command writes: the JSON of
//! [`solve::json`], the search of [`optimize::search`], the curve of
//! [`damping::compute`]. The binary is [`main`].

pub mod check;
pub mod cost;
pub mod damping;
mod figure;
pub mod files;
mod fmt;
mod html_report;
mod lsp;
mod number;
pub mod optimize;
mod output;
mod plot;
mod plugins;
pub mod report;
pub mod requirements;
pub mod solve;
pub mod solve_error;
pub mod sweeps;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tvl_parser::{Plugins, Registry};

/// tvl — track vibration language: check and solve railway track models.
///
/// A `.tvl` file describes one or more tracks in a rock tunnel — wagon, axle,
/// rail pads, sleeper, ballast, mats, fills, the rock floor — and the insertion
/// loss comparisons between them. tvl solves the paper's one-dimensional
/// wagon–track–tunnel model per frequency and reports floor vibration,
/// third-octave bands and insertion losses.
///
/// Trust: a `plugin "lib"` statement names code. tvl runs none unless asked —
/// `--plugins` lets a file's `plugin` statements load their libraries,
/// `--plugin PATH` loads one library; without them `check` checks everything
/// but the components of plugin kinds (and says so) and the commands that
/// need numbers refuse. `file="…"` data is read only from the .tvl file's
/// folder and below, unless `--allow-path DIR`. A run ended from inside by
/// `exit()` (a plugin) exits with status 70, never 0.
#[derive(Parser, Debug)]
#[command(
    name = "tvl",
    version,
    about = "The tvl command: check, solve, plot, report, fmt, damping, optimize and lsp for .tvl track models",
    long_about,
    after_help = EXAMPLES
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    trust: Trust,
}

/// What a run may read and run beyond the .tvl file itself. Every option of
/// trust is here, global to all commands.
#[derive(clap::Args, Debug)]
struct Trust {
    /// Load component kinds from this plugin library (repeatable): its code
    /// runs in tvl. Naming a library here is consent to run it.
    #[arg(long = "plugin", global = true, value_name = "PATH")]
    plugins: Vec<PathBuf>,
    /// Let the file's `plugin "path"` statements load their libraries
    /// (resolved relative to the .tvl file, then along TVL_PLUGIN_PATH).
    /// Without it no plugin code runs: `check` checks everything but the
    /// components of plugin kinds and says so; `solve`, `plot` and `optimize`
    /// refuse a file that needs a plugin kind's numbers.
    #[arg(long = "plugins", global = true)]
    allow_plugins: bool,
    /// Evaluate plugin kinds in a child process (a worker re-running tvl)
    /// instead of in tvl itself: a plugin that crashes or calls `exit` ends
    /// only the worker, and that becomes a diagnostic. Slower.
    #[arg(long, global = true)]
    isolate_plugins: bool,
    /// Load no plugin library at all, whatever else is given; components of
    /// plugin kinds get a warning and are not checked.
    #[arg(long, global = true)]
    no_plugins: bool,
    /// Also read `file="…"` data files from this folder and below
    /// (repeatable). Without it a data file must be in the .tvl file's folder
    /// or below: absolute paths and paths leading out (`..`, symbolic links)
    /// are refused.
    #[arg(long = "allow-path", global = true, value_name = "DIR")]
    allow_paths: Vec<PathBuf>,
    /// Say which plugin libraries were loaded, from where.
    #[arg(long, short, global = true)]
    verbose: bool,
}

const EXAMPLES: &str = "Examples:
  tvl check examples/table1.tvl
  tvl solve examples/table1.tvl
  tvl solve examples/table2-rail.tvl --format json --output table2-rail.json";

#[derive(Subcommand, Debug)]
enum Command {
    /// Parse and validate files; print every problem at once.
    ///
    /// Exit status: 0 when no errors (warnings allowed), 1 when any error (or,
    /// with --deny-warnings, any warning), 2 on a usage or I/O error.
    #[command(after_help = "Examples:\n  tvl check examples/table1.tvl\n  tvl check --format json examples/*.tvl")]
    Check(check::CheckArgs),
    /// Check, then solve every track and comparison of a file.
    ///
    /// Exit status: 0 on success, 1 when the file has errors (or, with
    /// --deny-warnings, warnings) or a system is singular, 2 on a usage or I/O
    /// error.
    #[command(
        after_help = "Examples:\n  tvl solve examples/table1.tvl\n  tvl solve examples/table1.tvl --format csv --quantity acc --output table1.csv\n  tvl solve examples/sweep-mat.tvl --format xlsx --output sweep-mat.xlsx\n  tvl solve examples/table2-axle.tvl --format json"
    )]
    Solve(solve::SolveArgs),
    /// Check, solve and draw one figure of a file as SVG, PNG or PDF (by the
    /// output's extension).
    ///
    /// `accelerations`: |a| at every interface of one track (the paper's
    /// Fig. 5(a)); `insertion-loss`: every comparison, narrow band and
    /// third-octave bands (Figs. 5(b), 6, 7); `floor`: the floor velocity level
    /// of every track; `sweep`: a sweep's band values against its points.
    /// Frequency is on a log axis over the grid's range.
    ///
    /// Exit status: 0 on success, 1 when the file has errors or a system is
    /// singular, 2 on a usage or I/O error.
    #[command(
        after_help = "Examples:\n  tvl plot examples/table1.tvl --output table1-il.svg\n  tvl plot examples/table1.tvl --what accelerations --track with_mat -o table1-acc.svg\n  tvl plot examples/table2-rail.tvl --il acceleration -o table2-rail.svg\n  tvl plot examples/table2-axle.tvl --what floor -o table2-axle-floor.svg\n  tvl plot examples/sweep-mat.tvl --what sweep -o sweep-mat.png\n  tvl plot examples/table1.tvl --show bands --size 1200x750 -o table1-il.pdf"
    )]
    Plot(plot::PlotArgs),
    /// Check and solve a file and write one self-contained HTML page of it:
    /// the model as written, its components (as written and in SI) and
    /// derived facts, band tables, insertion losses, room levels, sweeps and
    /// every figure, inline; it prints well to PDF from a browser.
    ///
    /// Exit status: 0 on success, 1 when the file has errors (or, with
    /// --deny-warnings, warnings) or a system is singular, 2 on a usage or I/O
    /// error.
    #[command(after_help = "Examples:\n  tvl report examples/table1.tvl --output table1.html")]
    Report(html_report::ReportArgs),
    /// Rewrite files in the canonical layout (or, with --check, list those
    /// that would change).
    ///
    /// Exit status: 0 when every file is formatted, 1 when a file has syntax
    /// errors or (with --check) would change, 2 on a usage or I/O error.
    #[command(after_help = "Examples:\n  tvl fmt examples/*.tvl\n  tvl fmt --check examples/*.tvl")]
    Fmt(fmt::FmtArgs),
    /// The apparent damping of a random granular layer (the paper's Fig. 4(d)).
    ///
    /// Builds N parallel spring–mass–spring load paths whose stiffness and
    /// mass scatter with coefficient of variation --cov (as the `random-msd`
    /// plugin), fits the single system that matches their transfer stiffness
    /// and prints its damping ratio; a --cov range prints the curve.
    ///
    /// Exit status: 0 on success, 2 on a usage or I/O error.
    #[command(
        after_help = "Examples:\n  tvl damping --subsystems 1000 --cov 30%\n  tvl damping --subsystems 1000 --cov 0.05..0.5 --steps 10 --plot fig4d.svg\n  tvl damping --cov 0.05..0.5 --format json"
    )]
    Damping(damping::DampingArgs),
    /// Search every combination of the file's `choose` alternatives for the
    /// cheapest design that meets its `limit`, and print the Pareto front of
    /// cost against room level.
    ///
    /// The search is exhaustive and parallel, at most 10 000 designs (above
    /// that it refuses). Exit status: 0 on success, 1 when the file has errors
    /// (or, with --deny-warnings, warnings), a design fails to solve or there
    /// are too many designs, 2 on a usage or I/O error (or a file without
    /// `limit`).
    #[command(
        after_help = "Examples:\n  tvl optimize examples/optimize.tvl\n  tvl optimize examples/optimize.tvl --plot pareto.svg\n  tvl optimize examples/optimize.tvl --format json\n  tvl optimize examples/optimize.tvl --format csv --output designs.csv"
    )]
    Optimize(optimize::OptimizeArgs),
    /// Run the language server over standard input and output (for editors).
    ///
    /// Plugins are loaded only when the client sets the initialization option
    /// `{"loadPlugins": true}`.
    Lsp(lsp::LspArgs),
    /// A worker of `--isolate-plugins`: loads one library and answers its
    /// parent's stiffness requests on standard input and output.
    #[command(name = "__plugin-worker", hide = true)]
    PluginWorker { library: PathBuf },
}

/// What every command shares: the registry of kinds and how plugins load.
pub struct Env {
    pub registry: Registry,
    pub no_plugins: bool,
    /// `--plugins`: `plugin` statements load their libraries.
    pub allow_plugins: bool,
    pub verbose: bool,
}

/// Why a file's `plugin` statements were not loaded.
const NOT_ASKED: &str = "plugin code runs only when asked: give `--plugins` to load the libraries the file names";
const NO_PLUGINS: &str = "--no-plugins was given";

impl Env {
    /// The built-in kinds plus those of every `--plugin` library.
    fn new(trust: &Trust) -> Result<Self, String> {
        let mut registry = Registry::builtin();
        if trust.isolate_plugins {
            plugins::isolate();
        }
        if !trust.no_plugins {
            for p in &trust.plugins {
                if std::fs::metadata(p).is_err() {
                    return Err(format!("cannot load plugin `{}`: no such file", p.display()));
                }
                plugins::load_into(p, &mut registry, trust.verbose)
                    .map_err(|e| format!("cannot load plugin `{}`: {e}", p.display()))?;
            }
        }
        Ok(Env { registry, no_plugins: trust.no_plugins, allow_plugins: trust.allow_plugins, verbose: trust.verbose })
    }

    /// Read and check a file for a command that needs its model: the
    /// diagnostics are printed; `Err` is the exit status (2 for I/O, 1 when the
    /// file has errors or plugin components could not be loaded), and the
    /// message says that nothing was `done` (e.g. "solved").
    pub fn load_model(&self, path: &Path, done: &str) -> Result<files::Source, u8> {
        let src = self.load(path).map_err(|msg| {
            eprintln!("tvl: {msg}");
            2u8
        })?;
        files::report(&src, &src.checked.diagnostics);
        if src.checked.model.is_none() {
            let n = src.checked.diagnostics.iter().filter(|d| d.is_error()).count();
            if n > 0 {
                eprintln!("{}: {n} error{}; nothing {done}", src.name, if n == 1 { "" } else { "s" });
            } else if self.no_plugins {
                eprintln!("{}: nothing {done}: components of plugin kinds were not loaded (--no-plugins)", src.name);
            } else {
                eprintln!(
                    "{}: nothing {done}: components of plugin kinds need their plugin's code; give `--plugins` \
                     to run the libraries the file names (or `--plugin PATH`)",
                    src.name
                );
            }
            return Err(1);
        }
        Ok(src)
    }

    /// [`Env::load_model`], and with `--deny-warnings` (`deny`) a file with
    /// any warning is refused too, with status 1, before anything is done.
    pub fn load_model_denying(&self, path: &Path, done: &str, deny: bool) -> Result<files::Source, u8> {
        let src = self.load_model(path, done)?;
        let n = src.checked.diagnostics.iter().filter(|d| !d.is_error()).count();
        if deny && n > 0 {
            eprintln!("{}: {n} warning{} and --deny-warnings; nothing {done}", src.name, if n == 1 { "" } else { "s" });
            return Err(1);
        }
        Ok(src)
    }

    /// Read and check a file, loading the plugins it names.
    pub fn load(&self, path: &Path) -> Result<files::Source, String> {
        if self.no_plugins {
            return files::load(path, &self.registry, Plugins::Skip { reason: NO_PLUGINS });
        }
        if !self.allow_plugins {
            return files::load(path, &self.registry, Plugins::Skip { reason: NOT_ASKED });
        }
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut host = plugins::FileHost { base, verbose: self.verbose };
        files::load(path, &self.registry, Plugins::Load(&mut host))
    }
}

/// Sweeps and `tvl optimize` run on rayon's global pool, which takes its size
/// from `RAYON_NUM_THREADS`. More threads than 4 × the cores only cost (100 000
/// took minutes to start): above that the pool is capped, with a warning.
fn limit_threads() {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let asked = std::env::var("RAYON_NUM_THREADS").ok().and_then(|v| v.trim().parse::<usize>().ok());
    if let Some(n) = asked.filter(|&n| n > 4 * cores) {
        eprintln!("tvl: warning: RAYON_NUM_THREADS={n} on {cores} cores: using {}", 4 * cores);
        let _ = rayon::ThreadPoolBuilder::new().num_threads(4 * cores).build_global();
    }
}

/// The `tvl` command: parses the command line and runs it.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    // A plugin worker (`--isolate-plugins`): its ending is read by its parent.
    if let Command::PluginWorker { library } = &cli.command {
        return ExitCode::from(plugins::worker::serve(library));
    }
    // From here, an `exit()` from inside (a plugin's) is a failed run, not a
    // success: see `output::guard`. The run ends by returning from `main`.
    output::guard::start();
    // A panic that escapes is tvl's own failure (status 101), not an `exit`
    // from inside: disarm the guard before it unwinds out of `main`.
    let code = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli))).unwrap_or_else(|panic| {
        output::guard::finish();
        std::panic::resume_unwind(panic)
    });
    output::guard::finish();
    ExitCode::from(code)
}

fn run(cli: Cli) -> u8 {
    if let Err(msg) = files::allow_paths(&cli.trust.allow_paths) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    // The language server loads no plugin before its client allows it.
    if let Command::Lsp(args) = &cli.command {
        if cli.trust.isolate_plugins {
            plugins::isolate();
        }
        return lsp::run(args, &cli.trust.plugins, cli.trust.no_plugins);
    }
    limit_threads();
    let env = match Env::new(&cli.trust) {
        Ok(env) => env,
        Err(msg) => {
            eprintln!("tvl: {msg}");
            return 2;
        }
    };
    match cli.command {
        Command::Check(args) => check::run(&args, &env),
        Command::Solve(args) => solve::run(&args, &env),
        Command::Plot(args) => plot::run(&args, &env),
        Command::Report(args) => html_report::run(&args, &env),
        Command::Fmt(args) => fmt::run(&args, &env),
        Command::Optimize(args) => optimize::run(&args, &env),
        Command::Damping(args) => damping::run(&args),
        Command::Lsp(_) | Command::PluginWorker { .. } => unreachable!("started above"),
    }
}
