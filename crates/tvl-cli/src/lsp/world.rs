//! The server's state: the open documents, each with its text, line index and
//! the result of checking it, plus what was negotiated at initialisation.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use lsp_types::Uri;
use tvl_parser::{Checked, Plugins, Registry};

use super::analysis::check_document;
use super::line_index::{Encoding, LineIndex};
use super::log::log;
use crate::plugins;

/// Why plugin statements are not loaded unless the client asks.
pub const SKIP_REASON: &str = "plugins are loaded only when the client enables `loadPlugins`";
/// Why they are not loaded when the server was started with `--no-plugins`
/// (whatever the client asks).
pub const NO_PLUGINS_REASON: &str = "the language server was started with `--no-plugins`";

/// One open document, checked as of its last change.
pub struct Document {
    pub text: String,
    pub version: i32,
    pub index: LineIndex,
    pub checked: Checked,
}

pub struct World {
    pub encoding: Encoding,
    /// The client set the initialization option `{"loadPlugins": true}` (and
    /// the server was not started with `--no-plugins`): `plugin` statements
    /// load their libraries, as in `tvl check`. Otherwise no library is ever
    /// loaded, and a `plugin` statement gets a warning.
    pub load_plugins: bool,
    /// What a `plugin` statement's warning says when plugins are not loaded.
    pub skip_reason: &'static str,
    /// The kinds known before any `plugin` statement (with the `--plugin`
    /// libraries once plugins are enabled).
    pub registry: Registry,
    pub documents: HashMap<Uri, Document>,
}

impl World {
    pub fn new(encoding: Encoding, load_plugins: bool, extra: &[PathBuf]) -> Self {
        let mut registry = Registry::builtin();
        if load_plugins {
            for p in extra {
                if let Err(e) = plugins::load_into(p, &mut registry, false) {
                    log!("tvl lsp: cannot load plugin `{}`: {e}", p.display());
                }
            }
        }
        World { encoding, load_plugins, skip_reason: SKIP_REASON, registry, documents: HashMap::new() }
    }

    /// Store a document's new text and check it.
    pub fn update(&mut self, uri: Uri, version: i32, text: String) -> &Document {
        // `file="…"` values are read beside a saved document.
        let dir = file_path(&uri).and_then(|p| p.parent().map(Path::to_path_buf));
        let dir = dir.as_deref();
        let checked = if self.load_plugins {
            // The same host as `tvl check`: paths relative to the file, then
            // along TVL_PLUGIN_PATH. An untitled document resolves from the
            // server's working folder.
            let base = file_path(&uri).and_then(|p| p.parent().map(Path::to_path_buf)).unwrap_or_default();
            let mut host = plugins::FileHost { base, verbose: false };
            check_document(&text, &self.registry, Plugins::Load(&mut host), dir)
        } else {
            let reason = self.skip_reason;
            check_document(&text, &self.registry, Plugins::Skip { reason }, dir)
        };
        let index = LineIndex::new(&text, self.encoding);
        self.documents.insert(uri.clone(), Document { text, version, index, checked });
        &self.documents[&uri]
    }
}

/// The local path of a `file:` URI.
fn file_path(uri: &Uri) -> Option<PathBuf> {
    let s = uri.as_str();
    let rest = s.strip_prefix("file://")?;
    // `file:///path` or `file://localhost/path`.
    let path = rest.strip_prefix("localhost").unwrap_or(rest);
    Some(PathBuf::from(percent_decode(path)?))
}

fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_paths() {
        let uri: Uri = "file:///home/a%20b/t%C3%A4.tvl".parse().unwrap();
        assert_eq!(file_path(&uri), Some(PathBuf::from("/home/a b/tä.tvl")));
        let uri: Uri = "untitled:Untitled-1".parse().unwrap();
        assert_eq!(file_path(&uri), None);
    }
}
