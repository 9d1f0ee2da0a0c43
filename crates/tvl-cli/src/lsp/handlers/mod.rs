//! One module per request kind, each a function of the [`World`](super::world::World)
//! and the request's parameters.

pub mod completion;
pub mod definition;
pub mod diagnostics;
pub mod document_symbol;
pub mod formatting;
pub mod hover;
pub mod hover_statement;
