//! `tvl check`: check every file and print its diagnostics, rendered on
//! standard error or as JSON ([`crate::report::json::check`]) on standard
//! output.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use tvl_parser::render;

use crate::{files, output, report};

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The .tvl files to check.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Output format: `human` (rendered diagnostics on stderr) or `json` (on stdout).
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Treat warnings as errors: exit with status 1 when any warning is
    /// reported (for scripts and CI).
    #[arg(long)]
    pub deny_warnings: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Human,
    Json,
}

pub fn run(args: &CheckArgs, env: &crate::Env) -> u8 {
    let mut io_error = false;
    let mut any_error = false;
    let mut any_warning = false;
    let mut json = Vec::new();
    for path in &args.files {
        let src = match env.load(path) {
            Ok(s) => s,
            Err(msg) => {
                eprintln!("tvl: {msg}");
                if args.format == Format::Json {
                    json.push(io_diagnostic(path, &msg));
                }
                io_error = true;
                continue;
            }
        };
        let diags = &src.checked.diagnostics;
        any_error |= src.checked.has_errors();
        any_warning |= diags.iter().any(|d| !d.is_error());
        match args.format {
            Format::Json => json.extend(render::json_all(diags, &src.name, &src.text)),
            Format::Human => {
                files::report(&src, diags);
                let errors = diags.iter().filter(|d| d.is_error()).count();
                let warnings = diags.len() - errors;
                if errors == 0 && src.checked.model.is_none() {
                    println!(
                        "{}: no errors in what could be checked — components of plugin kinds were not checked{}{}",
                        src.name,
                        if warnings > 0 { format!(" ({warnings} warning{})", plural(warnings)) } else { String::new() },
                        if env.no_plugins {
                            ""
                        } else {
                            "; no plugin code was run: give --plugins to check them with their plugins"
                        }
                    );
                } else if errors == 0 {
                    let model = src.checked.model.as_ref();
                    let tracks = model.map_or(0, |m| m.tracks.len());
                    let cmps = model.map_or(0, |m| m.comparisons.len());
                    println!(
                        "{}: ok — {tracks} track{}, {cmps} comparison{}{}",
                        src.name,
                        plural(tracks),
                        plural(cmps),
                        if warnings > 0 { format!(", {warnings} warning{}", plural(warnings)) } else { String::new() }
                    );
                } else {
                    eprintln!(
                        "{}: {errors} error{}{}",
                        src.name,
                        plural(errors),
                        if warnings > 0 { format!(", {warnings} warning{}", plural(warnings)) } else { String::new() }
                    );
                }
            }
        }
    }
    if args.format == Format::Json {
        if let Err(msg) = output::emit(None, |w| report::json::check(w, &json)) {
            eprintln!("tvl: {msg}");
            return 2;
        }
    }
    if io_error {
        2
    } else if any_error || (args.deny_warnings && any_warning) {
        1
    } else {
        0
    }
}

/// A file that could not be read, as a JSON diagnostic (`tvl::io`) at its
/// start, so that a tool reading the JSON sees why nothing was checked.
pub fn io_diagnostic(path: &std::path::Path, msg: &str) -> render::JsonDiagnostic {
    render::JsonDiagnostic {
        code: "tvl::io".into(),
        severity: tvl_parser::Severity::Error,
        message: msg.to_string(),
        file: path.display().to_string(),
        line: 1,
        column: 1,
        span: render::JsonSpan { offset: 0, length: 0 },
        help: Some("check the path: the file must exist, be readable and be a regular file".into()),
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
