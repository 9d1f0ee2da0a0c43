//! The .tvl front end: text → syntax tree with spans → checked IR.
//!
//! This crate parses the language of docs/language.md ([`syntax`]), checks units and
//! dimensions ([`units`]), validates component parameters against the schemas
//! of the kind [`registry`], and lowers a file to the [`ir::Model`] the solver
//! consumes ([`check()`]). It reports every problem at once as [`Diagnostic`]s
//! and renders them ([`render`]); [`format`](mod@format) lays a file out canonically.
//! The component kinds come from the solver's kind table
//! (`tvl_solver::kinds`: each kind's schema and lowering beside its physics);
//! nothing else of the solver is used here. It loads no library itself:
//! plugin statements go through a caller's [`PluginHost`].
//!
//! The statements of the language are listed once, in the statement table
//! [`statements`] (keyword, scope, usage, doc): the parser's dispatch, the
//! syntax help, the reserved words, the formatter, the language server and
//! the editor grammar all read it.

pub mod budget;
pub mod check;
pub mod diagnostic;
pub mod format;
pub mod registry;
pub mod render;
pub mod statements;
pub mod suggest;
pub mod syntax;
pub mod units;

/// The checked model lives in its own crate, so the solver needs no front end;
/// `tvl_parser::ir::…` paths keep working.
pub use tvl_ir as ir;

pub use budget::Limits;
pub use check::{check, check_in, check_limited, check_with, Checked, PluginHost, Plugins, MAX_GRID_POINTS};
pub use diagnostic::{Code, Diagnostic, Severity, Span};
pub use registry::Registry;

/// Check text that may not be UTF-8: invalid bytes are one `tvl::syntax`
/// diagnostic at the first bad byte (the text is then checked no further).
pub fn check_bytes(bytes: &[u8], registry: &Registry, plugins: Plugins<'_>) -> (String, Checked) {
    check_bytes_in(bytes, registry, plugins, None)
}

/// [`check_bytes`] for a file in folder `dir` (`file="…"` values are read
/// relative to it; see [`check_in`]).
pub fn check_bytes_in(
    bytes: &[u8],
    registry: &Registry,
    plugins: Plugins<'_>,
    dir: Option<&std::path::Path>,
) -> (String, Checked) {
    check_bytes_with(bytes, registry, plugins, dir, &[])
}

/// [`check_bytes_in`] that may also read `file="…"` values from the folders
/// `allowed` (see [`check_with`]).
pub fn check_bytes_with(
    bytes: &[u8],
    registry: &Registry,
    plugins: Plugins<'_>,
    dir: Option<&std::path::Path>,
    allowed: &[std::path::PathBuf],
) -> (String, Checked) {
    match std::str::from_utf8(bytes) {
        Ok(s) => (s.to_string(), check_with(s, registry, plugins, dir, allowed)),
        Err(e) => {
            let at = e.valid_up_to();
            let text = String::from_utf8_lossy(bytes).into_owned();
            let bad = e.error_len().unwrap_or(1);
            let d = Diagnostic::new(
                Code::Syntax,
                Span::new(at, at + text[at..].chars().next().map_or(0, char::len_utf8)),
                format!("the file is not valid UTF-8 (byte 0x{:02x} at offset {at})", bytes[at]),
            )
            .with_label("invalid UTF-8")
            .with_help(format!(
                "save the file as UTF-8; {bad} byte{} here cannot be decoded",
                if bad == 1 { "" } else { "s" }
            ));
            let checked = Checked {
                model: None,
                diagnostics: vec![d],
                sources: Vec::new(),
                tree: Default::default(),
                registry: registry.clone(),
            };
            (text, checked)
        }
    }
}

/// Reads at most `max` bytes of `path`, refusing rather than reading forever:
/// a folder, a device or socket, a fifo unless `fifo_ok` (`<(…)` on a command
/// line), and a file longer than `max` are errors whose text says which.
pub fn read_limited(path: &std::path::Path, max: u64, fifo_ok: bool) -> std::io::Result<Vec<u8>> {
    use std::io::{Error, ErrorKind, Read};
    #[cfg(unix)]
    let is_fifo = |m: &std::fs::Metadata| std::os::unix::fs::FileTypeExt::is_fifo(&m.file_type());
    // Windows has no fifo a path names as a file.
    #[cfg(not(unix))]
    let is_fifo = |_: &std::fs::Metadata| false;
    let meta = std::fs::metadata(path)?;
    if meta.is_dir() {
        return Err(Error::new(ErrorKind::InvalidInput, "it is a directory"));
    }
    if !(meta.is_file() || fifo_ok && is_fifo(&meta)) {
        return Err(Error::new(ErrorKind::InvalidInput, "it is not a regular file (a device, fifo or socket)"));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(Error::new(ErrorKind::FileTooLarge, format!("it is larger than {} MB", max >> 20)));
    }
    Ok(bytes)
}
