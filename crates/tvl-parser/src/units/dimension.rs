//! [`Dimension`] lives in the IR crate (`tvl_ir::dimension`): the kind table
//! writes its schemas with it, and the IR knows no parser. This module keeps
//! the name where the unit parser's modules look for it.

pub use tvl_ir::Dimension;

/// kg^mass · m^length · s^time (for the tests).
#[cfg(test)]
pub(super) const fn mlt(mass: i8, length: i8, time: i8) -> Dimension {
    Dimension::mlt(mass, length, time)
}
