//! The random spring–mass–spring assembly of the paper's §3.2 (Fig. 4): a
//! granular layer as `n` parallel load paths whose stiffness and mass scatter
//! with a coefficient of variation, and the apparent damping of the result.
//!
//! - [`assembly`] builds the load paths from a seed and sums them into one
//!   2×2 dynamic stiffness (eq. (1) of the paper per path);
//! - [`fit`] measures the apparent damping of the assembly's transfer
//!   stiffness (half-power bandwidth and a least-squares SDOF fit);
//! - [`prng`] is the seeded generator behind both, so that the same
//!   `(seed, n, cov)` gives the same numbers on every call, thread and host.
//!
//! Both `tvl damping` and the `random-msd` example plugin use this crate, so
//! they agree by construction and the binary does not depend on a plugin. It
//! depends only on the `tvl-plugin` SDK (for its complex and 2×2 stiffness
//! types), never on the parser or the solver.

pub mod assembly;
pub mod fit;
pub mod prng;
