//! The frequency-domain solver of the 1-D wagon–track–tunnel chain (the
//! paper's §2, docs/model.md): it turns a checked [`tvl_ir::Model`] into numbers —
//! element dynamic stiffnesses, load spreading, assembly of the tridiagonal
//! dynamic stiffness, its solve by LU with partial pivoting at every frequency,
//! floor force, velocity and acceleration, third-octave bands and insertion
//! losses. It knows nothing of text: errors point back at statements only through
//! the IR's opaque [`SourceId`](tvl_ir::SourceId)s.
//!
//! [`solve_model`] does everything. To stream, build a [`Plan`] once per track
//! and either call [`Plan::solve_at`] (or [`Plan::floor_at`]) per frequency with
//! one reused [`Work`], or sweep a whole grid with [`Plan::sweep`],
//! [`Plan::sweep_floor`] or [`Plan::sweep_blocks`] (blocks of [`LANES`]
//! frequencies, the fast path) with one reused [`SweepWork`]. Nothing allocates
//! per frequency.
//!
//! [`rail`] solves a rail on a row of sleeper supports (continuous or
//! discrete, Euler–Bernoulli or Timoshenko) and the EN 15461 decay rate.

pub mod bands;
pub mod cache;
pub mod cone;
pub mod element;
pub mod error;
pub mod kinds;
pub mod levels;
pub mod plan;
pub mod rail;
pub mod rail_track;
pub mod requirements;
pub mod search;
pub mod solution;
pub mod spreading;
pub mod streaming;
pub mod study;
pub mod sweep;
pub mod tridiagonal;

pub use num_complex::Complex64;

pub use bands::{BandLayout, FORCE_REFERENCE, VELOCITY_REFERENCE};
pub use cache::StampCache;
pub use element::{DynamicStiffness, Element, ElementError, ExternalElement, FrequencyFunction, Rod};
pub use error::SolveError;
pub use plan::{Assembled, Coupling, Floor, FloorSpec, FrequencyResult, PlacedElement, Plan, Stamps, Work};
pub use solution::{
    applied_load, compare, insertion_loss_db, solve_model, solve_model_floor, solve_model_with, solve_track,
    solve_track_floor, solve_track_with, ComparisonBands, ComparisonSolution, FloorSpectra, ModelSolution,
    NodeSolution, SolveOptions, TrackBands, TrackSolution,
};
pub use spreading::Geometry;
pub use streaming::{solve_model_bands, solve_model_bands_in};
pub use study::{solve_sweep, SweepComparison, SweepSolution};
pub use sweep::{instruction_set, Block, SweepWork, LANES};
