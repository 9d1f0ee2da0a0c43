//! The outputs of the commands, one module per format: [`table`] (the text a
//! person reads), [`csv`] and [`json`] (for tools), [`html`] (the report page of
//! `tvl report`). The commands compute —
//! check, solve, search — and hand what they computed to these writers; the
//! writers compute nothing but the layout, and write every number through
//! [`crate::number`]. Figures are drawn by [`crate::figure`].
//!
//! A solved file reaches the writers as one [`Solved`]: whatever a format
//! shows of a file comes from there, so a new format (a spreadsheet, a
//! report page) takes the same value and needs no command of its own.

pub mod csv;
pub mod html;
pub mod json;
pub mod rows;
pub mod table;
pub mod xlsx;

use tvl_parser::ir::Model;
use tvl_parser::syntax::SyntaxTree;
use tvl_solver::levels::{Assessment, Excited, LimitReport};
use tvl_solver::{ModelSolution, SweepSolution};

/// Everything `tvl solve` computed of one file, as the writers read it.
pub struct Solved<'a> {
    /// The file's name as the user gave it.
    pub name: &'a str,
    pub model: &'a Model,
    /// The file's syntax tree (the units its sweeps were written in).
    pub tree: &'a SyntaxTree,
    pub solution: &'a ModelSolution,
    pub sweeps: &'a [SweepSolution],
    /// The assessment of each receiver's `limit`, file order (empty: none).
    pub limits: &'a [LimitReport],
    /// The tracks under an `excitation` (band force in place of the unit load).
    pub excited: &'a [Excited],
    /// The `require` statements evaluated on the tracks as written: (track
    /// index, its requirements), for the tracks that have any.
    pub requirements: &'a [(usize, Vec<crate::requirements::Met>)],
}

/// What is assessed of a solved file beside its solution — each receiver's
/// limit, the excited tracks and the requirements — owned, for a [`Solved`]
/// to borrow.
pub struct Assessed {
    pub limits: Vec<LimitReport>,
    pub excited: Vec<Excited>,
    pub requirements: Vec<(usize, Vec<crate::requirements::Met>)>,
}

impl Assessed {
    /// The limits and excitations of `model` assessed on `solution`, with the
    /// requirements the caller evaluated (it decides what an error there means).
    pub fn new(
        model: &Model,
        solution: &ModelSolution,
        requirements: Vec<(usize, Vec<crate::requirements::Met>)>,
    ) -> Assessed {
        Assessed {
            limits: tvl_solver::levels::assess_model(model, solution),
            excited: tvl_solver::levels::excited_model(model, solution),
            requirements,
        }
    }

    /// The file as the writers read it.
    pub fn solved<'a>(
        &'a self,
        name: &'a str,
        model: &'a Model,
        tree: &'a SyntaxTree,
        solution: &'a ModelSolution,
        sweeps: &'a [SweepSolution],
    ) -> Solved<'a> {
        Solved {
            name,
            model,
            tree,
            solution,
            sweeps,
            limits: &self.limits,
            excited: &self.excited,
            requirements: &self.requirements,
        }
    }
}

impl Solved<'_> {
    /// The name of the `i`-th track.
    pub fn track(&self, i: usize) -> &str {
        &self.solution.tracks[i].name
    }
}

/// Among the tracks that meet the limit and have a cost, the cheapest (costs
/// compared to the cent, so the quieter one on a tie).
pub fn cheapest_passing<'a>(model: &Model, l: &'a LimitReport) -> Option<(&'a Assessment, f64)> {
    l.tracks
        .iter()
        .filter(|a| a.pass)
        .filter_map(|a| Some((a, model.track_cost(a.track)?)))
        .min_by(|x, y| crate::cost::cmp(x.1, y.1).then(x.0.levels.total_dba.total_cmp(&y.0.levels.total_dba)))
}
