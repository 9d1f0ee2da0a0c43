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
}

/// Read and check one file. `Err` is an I/O problem (exit status 2).
pub fn load(path: &Path, registry: &Registry, plugins: Plugins<'_>) -> Result<Source, String> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read `{name}`: {}", io_reason(&e)))?;
    let (text, checked) = tvl_parser::check_bytes(&bytes, registry, plugins);
    Ok(Source { name, text, checked })
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ if e.raw_os_error() == Some(21) => "it is a directory".into(),
        _ => e.to_string(),
    }
}

/// Style for diagnostics on standard error.
pub fn stderr_style() -> Style {
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let width = std::env::var("COLUMNS").ok().and_then(|c| c.parse().ok()).unwrap_or(100);
    Style { color, unicode: true, width }
}

/// Print a file's diagnostics to standard error.
pub fn report(src: &Source, diags: &[Diagnostic]) {
    let style = stderr_style();
    for d in diags {
        eprint!("{}", render::human(d, &src.name, &src.text, style));
    }
}
