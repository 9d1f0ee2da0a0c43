//! The one place where a [`SolveError`] becomes a diagnostic: `tvl solve`,
//! `tvl plot`, the sweeps and every design of `tvl optimize` report a failed
//! solve through [`diagnostic`] (or [`report`], which also prints it), so the
//! same failure gives the same code, message, label and help in every
//! command.

use tvl_parser::{Checked, Code, Diagnostic};
use tvl_solver::SolveError;

use crate::files::{self, Source};
use crate::number;

/// Print the diagnostic of a solve error of the file `src` on standard error.
pub fn report(src: &Source, e: &SolveError) {
    files::report(src, std::slice::from_ref(&diagnostic(&src.checked, e)));
}

/// A solve error as a diagnostic on the statement it names, in the checked
/// file `checked` (the file itself, or one design of `tvl optimize`): the one
/// mapping of [`SolveError`] to codes and messages.
pub fn diagnostic(checked: &Checked, e: &SolveError) -> Diagnostic {
    let span = e.source().map(|id| checked.span_of(id)).unwrap_or_default();
    // The component a source names, as the user wrote it. Source ids are
    // unique in a file, so this also finds it when the track's name carries a
    // sweep point.
    let component = |id: tvl_parser::ir::SourceId| {
        checked.model.iter().flat_map(|m| &m.tracks).flat_map(|t| &t.components).find(|c| c.source == id)
    };
    match e {
        SolveError::Singular { track, frequency_hz, .. } => Diagnostic::new(
            Code::Singular,
            span,
            format!("the dynamic stiffness of track `{track}` is singular at {} Hz", number::hz(*frequency_hz)),
        )
        .with_label("singular here")
        .with_help("an undamped resonance falls exactly on a grid frequency: add damping (`damp=…`) or move the grid"),
        SolveError::IllConditioned { track, frequency_hz, source, ratio } => {
            let what = component(*source).map_or_else(String::new, |c| format!(": `{}` is the stiffest part", c.name));
            Diagnostic::new(
                Code::Singular,
                span,
                format!(
                    "the dynamic stiffness of track `{track}` cannot be solved at {} Hz: its stiffnesses differ by a \
                     factor of {}, beyond the precision of 64-bit numbers",
                    number::hz(*frequency_hz),
                    number::sci(*ratio, 1)
                ),
            )
            .with_label(format!("ill-conditioned{what}"))
            .with_help(
                "this is no resonance but rounding: a thickness, modulus, density or stiffness in this track is \
                 out of all proportion to the others: check the values and their units",
            )
        }
        SolveError::Overflow { track, frequency_hz, source } => match component(*source) {
            // A damped component whose own stiffness left the floating-point range.
            Some(c) => Diagnostic::new(
                Code::Overflow,
                span,
                format!(
                    "the dynamic stiffness of `{}` in track `{track}` at {} Hz is beyond the range of \
                     floating-point numbers",
                    c.name,
                    number::hz(*frequency_hz)
                ),
            )
            .with_label("overflows here")
            .with_help(format!(
                "`{}` is damped, so this is no resonance: one of its values (a density, mass, modulus or size \
                 near 1e308, or a thickness near 1e-308) is out of range: check the values and their units",
                c.name
            )),
            None => Diagnostic::new(
                Code::Overflow,
                span,
                format!(
                    "the response of track `{track}` at {} Hz is beyond the range of floating-point numbers",
                    number::hz(*frequency_hz)
                ),
            )
            .with_label("overflows here")
            .with_help(
                "a load, mass, modulus or size in this track is near 1e308 (or a thickness near 1e-308): \
                 check the values and their units",
            ),
        },
        SolveError::Plugin { track, plugin, kind, component: id, frequency_hz, message } => {
            // Drop the solver's "the plugin reported:" when the host's text
            // already says "the plugin …".
            let name = component(*id).map_or("?", |c| c.name.as_str());
            let message = message.strip_prefix("the plugin reported: ").unwrap_or(message);
            Diagnostic::new(
                Code::Plugin,
                span,
                format!(
                    "plugin `{plugin}`, kind `{kind}`, component `{name}` of track `{track}` failed at {} Hz: {message}",
                    number::hz(*frequency_hz)
                ),
            )
            .with_label(format!("this `{kind}` component"))
            .with_help(
                "nothing was written. A panic, a non-finite or a non-symmetric stiffness is a bug in the \
                 plugin; another status means it cannot evaluate this component here (its message says why)",
            )
        }
        SolveError::EmptyBand { .. } | SolveError::GridMismatch { .. } => {
            Diagnostic::new(Code::Frequency, span, e.to_string())
        }
        _ => Diagnostic::new(Code::Structure, span, e.to_string()),
    }
}
