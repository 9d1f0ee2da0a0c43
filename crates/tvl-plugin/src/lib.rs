//! The tvl component-plugin ABI (version 1), the safe SDK a plugin author
//! writes against, and the host-side loader tvl uses to open plugins.
//!
//! A plugin is a shared library that adds component kinds: two-node elements
//! with a symmetric 2×2 complex dynamic stiffness at angular frequency ω
//! (docs/plugins.md). [`abi`] holds the `#[repr(C)]` types (mirrored in C by
//! `include/tvl_plugin.h`); [`sdk`] lets a Rust author implement
//! [`ComponentKind`] and export it with [`export_plugin!`], panics caught at
//! the boundary; [`host`] loads a library, validates its descriptor and calls
//! its kinds, turning every fault into an error value. This crate depends on
//! no other tvl crate: it knows nothing of the language, units or solving —
//! the caller passes in the names a plugin may not take, and checks parameter
//! values against the [`host::ParamInfo`]s it returns.

pub mod abi;
pub mod host;
pub mod sdk;

pub use abi::Dimension;
pub use sdk::{Complex, ComponentKind, DynamicStiffness, KindError, Param};
