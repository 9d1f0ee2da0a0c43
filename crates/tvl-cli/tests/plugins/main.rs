//! Plugins end to end, through the `tvl` binary: plugins compiled here (C,
//! with `cc`, against `tvl_plugin.h`) and the workspace's Rust plugin crates
//! (built by a nested cargo into a target directory of their own) are loaded
//! by `plugin` statements, `--plugin` and `TVL_PLUGIN_PATH`, give the numbers
//! of the built-in kinds they mirror, and every malformed one gives its own
//! `tvl::plugin` diagnostic and exit status 1 — never a crash. Most tests give
//! `--plugins` (the consent to run a file's plugins); the tests of consent
//! itself run without it.
//!
//! One test binary (the Rust plugins are built once for all of them), one
//! module per concern; [`support`] holds the helpers and the C prelude.

#[path = "../common/mod.rs"]
mod common;
mod consent;
mod finding;
mod malformed;
mod numbers;
mod support;
