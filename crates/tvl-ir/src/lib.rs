//! The checked intermediate representation: what the solver consumes.
//!
//! Every value is in SI units, every name is resolved to an index, and every
//! statement that can fail later (a singular frequency, a plugin fault) keeps an
//! opaque [`SourceId`] so the front end can point back at the text. Nothing here
//! knows about spans, files, diagnostics or physics: a component's kind is
//! opaque data ([`ComponentKind`]) that only its module in the solver's kind
//! table reads. The schema vocabulary ([`schema`]) is here because both the
//! front end (which validates against it) and the kind table (which writes it)
//! need it. std only.

pub mod component;
pub mod dimension;
pub mod grid;
pub mod model;
pub mod schema;

pub use component::{Component, ComponentKind, External, ExternalStiffness, KindData, RawStiffness};
pub use dimension::Dimension;
pub use grid::{Bands, Grid};
pub use model::*;
