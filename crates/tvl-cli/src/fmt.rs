//! `tvl fmt`: rewrite files in the canonical layout of `tvl_parser::format`.

use std::io::Read;
use std::path::{Path, PathBuf};

use clap::Args;

use crate::{files, output};

#[derive(Args, Debug)]
pub struct FmtArgs {
    /// The .tvl files to format in place (`-` reads standard input and writes
    /// standard output).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Change nothing: list the files whose layout would change and exit 1 if any.
    #[arg(long)]
    pub check: bool,
}

/// What happened to one file.
enum Outcome {
    Unchanged,
    Changed,
    /// Syntax errors (reported): the file is left alone.
    Invalid,
}

pub fn run(args: &FmtArgs, env: &crate::Env) -> u8 {
    let mut io_error = false;
    let mut invalid = false;
    let mut changed = Vec::new();
    for path in &args.files {
        let result = if path.as_os_str() == "-" { stdin(args, env) } else { file(path, args, env) };
        match result {
            Ok(Outcome::Unchanged) => {}
            Ok(Outcome::Changed) => changed.push(path.display().to_string()),
            Ok(Outcome::Invalid) => invalid = true,
            Err(msg) => {
                eprintln!("tvl: {msg}");
                io_error = true;
            }
        }
    }
    if args.check {
        for name in &changed {
            println!("would reformat {name}");
        }
        if !changed.is_empty() {
            let n = changed.len();
            eprintln!("{n} file{} would be reformatted", if n == 1 { "" } else { "s" });
        }
    }
    if io_error {
        2
    } else if invalid || (args.check && !changed.is_empty()) {
        1
    } else {
        0
    }
}

/// Format text, reporting syntax errors under `name`.
fn formatted(name: &str, bytes: &[u8], env: &crate::Env) -> Option<(String, String)> {
    let (text, diags) = match std::str::from_utf8(bytes) {
        Ok(text) => match tvl_parser::format::format(text, &env.registry) {
            Ok(out) => return Some((text.to_string(), out)),
            Err(diags) => (text.to_string(), diags),
        },
        // The same diagnostic as `tvl check` gives for the bad byte.
        Err(_) => {
            let (text, checked) = tvl_parser::check_bytes(bytes, &env.registry, tvl_parser::Plugins::Unsupported);
            (text, checked.diagnostics)
        }
    };
    files::report_text(name, &text, &diags);
    let n = diags.iter().filter(|d| d.is_error()).count();
    eprintln!("{name}: not formatted, {n} syntax error{}", if n == 1 { "" } else { "s" });
    None
}

fn file(path: &Path, args: &FmtArgs, env: &crate::Env) -> Result<Outcome, String> {
    let name = path.display().to_string();
    let bytes = crate::files::read_input(path).map_err(|e| format!("cannot read `{name}`: {e}"))?;
    let Some((text, out)) = formatted(&name, &bytes, env) else {
        return Ok(Outcome::Invalid);
    };
    if out == text {
        return Ok(Outcome::Unchanged);
    }
    if !args.check {
        // Write through a symbolic link to its target, and keep the file's mode.
        let target = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let perms = std::fs::metadata(&target).map(|m| m.permissions()).ok();
        output::write_atomic(&target, |w| w.write_all(out.as_bytes()))?;
        if let Some(p) = perms {
            let _ = std::fs::set_permissions(&target, p);
        }
        eprintln!("formatted {name}");
    }
    Ok(Outcome::Changed)
}

fn stdin(args: &FmtArgs, env: &crate::Env) -> Result<Outcome, String> {
    let mut bytes = Vec::new();
    std::io::stdin().read_to_end(&mut bytes).map_err(|e| format!("cannot read standard input: {e}"))?;
    let Some((text, out)) = formatted("<stdin>", &bytes, env) else {
        return Ok(Outcome::Invalid);
    };
    if !args.check {
        output::emit(None, |w| w.write_all(out.as_bytes()))?;
    }
    Ok(if out == text { Outcome::Unchanged } else { Outcome::Changed })
}
