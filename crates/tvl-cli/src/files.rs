//! Reading input files and rendering their diagnostics.

use std::io::IsTerminal;
use std::path::Path;

use tvl_parser::render::{self, Style};
use tvl_parser::{Checked, Diagnostic, Plugins, Registry};

/// A file read and checked.
pub struct Source {
    pub name: String,
    pub text: String,
    pub checked: Checked,
    /// The folder of the file: `file="…"` values are read relative to it.
    pub dir: std::path::PathBuf,
}

/// The folders `--allow-path` names, canonical: `file="…"` values may be
/// read there too (and by the language server).
static ALLOWED: std::sync::OnceLock<Vec<std::path::PathBuf>> = std::sync::OnceLock::new();

/// Set the `--allow-path` folders once, at start; each must be a folder.
pub fn allow_paths(dirs: &[std::path::PathBuf]) -> Result<(), String> {
    let mut canonical = Vec::new();
    for d in dirs {
        match std::fs::canonicalize(d) {
            Ok(c) if c.is_dir() => canonical.push(c),
            Ok(_) => return Err(format!("--allow-path `{}`: not a folder", d.display())),
            Err(e) => return Err(format!("--allow-path `{}`: {}", d.display(), io_reason(&e))),
        }
    }
    let _ = ALLOWED.set(canonical);
    Ok(())
}

/// The `--allow-path` folders (none unless given).
pub fn allowed_paths() -> &'static [std::path::PathBuf] {
    ALLOWED.get().map_or(&[], Vec::as_slice)
}

/// Read and check one file. `Err` is an I/O problem (exit status 2).
pub fn load(path: &Path, registry: &Registry, plugins: Plugins<'_>) -> Result<Source, String> {
    let name = tvl_parser::render::escape_controls(&path.display().to_string()).into_owned();
    let bytes = read_input(path).map_err(|e| format!("cannot read `{name}`: {}", io_reason(&e)))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    let (text, checked) = tvl_parser::check_bytes_with(&bytes, registry, plugins, Some(&dir), allowed_paths());
    Ok(Source { name, text, checked, dir })
}

/// Largest .tvl file read, bytes: checking takes 25–80 bytes of memory per
/// byte of text (a file of short `mass` lines is the worst measured: 1.3 GB
/// for 16 MB), so 12 MB stay below 1 GB (docs/performance.md; the
/// hostile-input tests check 10 MB files).
pub const MAX_INPUT: u64 = 12 << 20;

/// Reads a .tvl file: a regular file (or a fifo such as `<(…)`, read to its
/// end) of at most [`MAX_INPUT`] bytes; a device such as `/dev/zero` is refused.
pub fn read_input(path: &Path) -> std::io::Result<Vec<u8>> {
    tvl_parser::read_limited(path, MAX_INPUT, true)
}

/// Why a file could not be read, in the words of every command's message.
pub fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::InvalidInput | std::io::ErrorKind::FileTooLarge => e.to_string(),
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}

/// Style for diagnostics on standard error.
pub fn stderr_style() -> Style {
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let width = std::env::var("COLUMNS").ok().and_then(|c| c.parse().ok()).unwrap_or(100);
    Style { color, unicode: true, width }
}

/// At most this many diagnostics of one file are drawn on the terminal; the
/// rest are counted (`--format json` lists them all).
pub const MAX_SHOWN: usize = 50;

/// Print a file's diagnostics to standard error.
pub fn report(src: &Source, diags: &[Diagnostic]) {
    report_text(&src.name, &src.text, diags);
}

/// Print diagnostics of `text` (named `name`) to standard error.
pub fn report_text(name: &str, text: &str, diags: &[Diagnostic]) {
    let style = stderr_style();
    for d in diags.iter().take(MAX_SHOWN) {
        eprint!("{}", render::human(d, name, text, style));
    }
    if diags.len() > MAX_SHOWN {
        let more = diags.len() - MAX_SHOWN;
        let errors = diags[MAX_SHOWN..].iter().filter(|d| d.is_error()).count();
        eprintln!(
            "… and {more} more diagnostic{} ({errors} error{}) not shown; `tvl check --format json` lists them all",
            if more == 1 { "" } else { "s" },
            if errors == 1 { "" } else { "s" }
        );
    }
}
