//! `textDocument/definition`: from a name in `load NAME …` to the component of
//! the track, and from a name in `compare … against …` to the track.

use lsp_types::{GotoDefinitionParams, GotoDefinitionResponse, Location};

use crate::lsp::analysis::{self, LineAt};
use crate::lsp::world::World;

pub fn definition(world: &World, params: GotoDefinitionParams) -> Option<GotoDefinitionResponse> {
    let uri = params.text_document_position_params.text_document.uri;
    let doc = world.documents.get(&uri)?;
    let offset = doc.index.offset(&doc.text, params.text_document_position_params.position);
    let line = LineAt::new(&doc.text, offset);
    if line.in_comment() {
        return None;
    }
    let (index, token) = line.token_under()?;
    let tree = &doc.checked.tree;
    let target = match (line.first()?, index) {
        ("load", 1) => {
            let track = analysis::enclosing_track(tree, offset)?;
            analysis::components(track).find(|(_, n)| n.text == token.text).map(|(_, n)| n.span)?
        }
        ("sweep", 1) => {
            let component = token.text.split('.').next()?;
            let track = analysis::enclosing_track(tree, offset)?;
            analysis::components(track).find(|(_, n)| n.text == component).map(|(_, n)| n.span)?
        }
        ("compare", i) if i >= 1 && token.text != "against" => {
            analysis::tracks(tree).find_map(|t| t.name.as_ref().filter(|n| n.text == token.text)).map(|n| n.span)?
        }
        _ => return None,
    };
    Some(GotoDefinitionResponse::Scalar(Location::new(uri.clone(), doc.index.range(&doc.text, target))))
}
