//! `textDocument/formatting`: the layout of `tvl fmt`, as one edit of the whole
//! document. A document with syntax errors is left alone (no edits).

use lsp_types::{DocumentFormattingParams, Range, TextEdit};

use crate::lsp::log::log;
use crate::lsp::world::World;

pub fn formatting(world: &World, params: DocumentFormattingParams) -> Option<Vec<TextEdit>> {
    let doc = world.documents.get(&params.text_document.uri)?;
    match tvl_parser::format::format(&doc.text, &world.registry) {
        Ok(out) if out == doc.text => Some(Vec::new()),
        Ok(out) => {
            let whole = Range::new(doc.index.position(&doc.text, 0), doc.index.end(&doc.text));
            Some(vec![TextEdit::new(whole, out)])
        }
        Err(errors) => {
            log!(
                "tvl lsp: not formatting {}: {} syntax error{}",
                params.text_document.uri.as_str(),
                errors.len(),
                if errors.len() == 1 { "" } else { "s" }
            );
            None
        }
    }
}
