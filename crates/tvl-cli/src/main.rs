//! The `tvl` command: thin glue between files, the front end, the solver and
//! the terminal. Parsing and checking live in `tvl-parser`, numbers in
//! `tvl-solver`; this crate reads files, renders diagnostics and writes outputs.

mod check;
mod files;
mod output;
mod solve;

use std::path::Path;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tvl_parser::{Plugins, Registry};

/// tvl — track vibration language: check and solve railway track models.
///
/// A `.tvl` file describes one or more tracks in a rock tunnel — wagon, axle,
/// rail pads, sleeper, ballast, mats, fills, the rock floor — and the insertion
/// loss comparisons between them. tvl solves the paper's one-dimensional
/// wagon–track–tunnel model per frequency and reports floor vibration, third-
/// octave bands and insertion losses.
#[derive(Parser, Debug)]
#[command(name = "tvl", version, about, long_about, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const EXAMPLES: &str = "Examples:
  tvl check examples/table1.tvl
  tvl solve examples/table1.tvl
  tvl solve examples/table2-rail.tvl --format json --output table2-rail.json";

#[derive(Subcommand, Debug)]
enum Command {
    /// Parse and validate files; print every problem at once.
    ///
    /// Exit status: 0 when no errors (warnings allowed), 1 when any error,
    /// 2 on a usage or I/O error.
    #[command(after_help = "Examples:\n  tvl check examples/table1.tvl\n  tvl check --format json examples/*.tvl")]
    Check(check::CheckArgs),
    /// Check, then solve every track and comparison of a file.
    ///
    /// Exit status: 0 on success, 1 when the file has errors or a system is
    /// singular, 2 on a usage or I/O error.
    #[command(after_help = "Examples:\n  tvl solve examples/table1.tvl\n  tvl solve examples/table1.tvl --format csv --quantity acc --output table1.csv\n  tvl solve examples/table2-axle.tvl --format json")]
    Solve(solve::SolveArgs),
}

/// What every command shares: the registry of kinds and how plugins load.
pub struct Env {
    pub registry: Registry,
}

impl Env {
    fn new() -> Self {
        Env { registry: Registry::builtin() }
    }

    /// Read and check a file.
    pub fn load(&self, path: &Path) -> Result<files::Source, String> {
        files::load(path, &self.registry, Plugins::Unsupported)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let env = Env::new();
    let code = match cli.command {
        Command::Check(args) => check::run(&args, &env),
        Command::Solve(args) => solve::run(&args, &env),
    };
    ExitCode::from(code)
}
