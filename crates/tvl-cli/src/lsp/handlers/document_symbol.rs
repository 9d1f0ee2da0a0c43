//! `textDocument/documentSymbol`: the tracks and, inside each, its components.

use lsp_types::{DocumentSymbol, DocumentSymbolParams, DocumentSymbolResponse, SymbolKind};
use tvl_parser::syntax::{Item, StmtKind, TrackBlock};
use tvl_parser::Span;

use crate::lsp::world::{Document, World};

pub fn document_symbol(world: &World, params: DocumentSymbolParams) -> Option<DocumentSymbolResponse> {
    let doc = world.documents.get(&params.text_document.uri)?;
    let symbols = doc.checked.tree.items.iter().filter_map(|i| track_symbol(doc, i, 0)).collect();
    Some(DocumentSymbolResponse::Nested(symbols))
}

/// Nested tracks are an error, but are shown (to a bounded depth) where they stand.
const MAX_DEPTH: usize = 16;

fn track_symbol(doc: &Document, item: &Item, depth: usize) -> Option<DocumentSymbol> {
    let Item::Track(t) = item else {
        return None;
    };
    let name_span = t.name.as_ref().map_or(t.header, |n| n.span);
    let mut children = Vec::new();
    for i in &t.body {
        match i {
            Item::Stmt(s) => {
                if let StmtKind::Component { kind, name, .. } = &s.kind {
                    children.push(symbol(
                        doc,
                        &name.text,
                        Some(kind.text.clone()),
                        SymbolKind::FIELD,
                        s.span,
                        name.span,
                        None,
                    ));
                }
            }
            Item::Track(_) if depth < MAX_DEPTH => children.extend(track_symbol(doc, i, depth + 1)),
            Item::Track(_) => {}
        }
    }
    let range = Span::new(t.header.start, t.close.map_or_else(|| end_of_body(t), |c| c.end));
    let name = t.name.as_ref().map_or_else(|| "track".to_string(), |n| n.text.clone());
    Some(symbol(doc, &name, Some("track".into()), SymbolKind::MODULE, range, name_span, Some(children)))
}

fn end_of_body(t: &TrackBlock) -> usize {
    t.body
        .iter()
        .map(|i| match i {
            Item::Stmt(s) => s.span.end,
            Item::Track(inner) => inner.close.map_or(inner.header.end, |c| c.end),
        })
        .max()
        .unwrap_or(t.header.end)
}

#[allow(deprecated)] // `DocumentSymbol::deprecated` must be written, as `None`.
fn symbol(
    doc: &Document,
    name: &str,
    detail: Option<String>,
    kind: SymbolKind,
    range: Span,
    selection: Span,
    children: Option<Vec<DocumentSymbol>>,
) -> DocumentSymbol {
    DocumentSymbol {
        name: name.to_string(),
        detail,
        kind,
        tags: None,
        deprecated: None,
        range: doc.index.range(&doc.text, range),
        selection_range: doc.index.range(&doc.text, selection),
        children,
    }
}
