//! The errors a solve can end in. Each names its track and, where one exists, the
//! [`SourceId`] of the statement to point at; the front end turns those into
//! diagnostics (`tvl::singular`, `tvl::overflow`, `tvl::plugin`, `tvl::structure`, `tvl::frequency`).

use std::fmt;

use tvl_ir::SourceId;

/// Why a track or a model could not be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError {
    /// The dynamic stiffness is singular at this frequency: a zero pivot after
    /// partial pivoting, or a non-finite stiffness or solution (an undamped element
    /// exactly at one of its own resonances). `source` is the component whose
    /// stiffness became non-finite when one can be named, else the track.
    Singular { track: String, frequency_hz: f64, source: SourceId },
    /// Beyond the floating-point range: the system solved but the response
    /// overflowed (`source` the track), or the dynamic stiffness of a damped
    /// component is not finite (`source` that component: a damped element has
    /// no resonance, so one of its values is near 1e308 or 1e−308).
    Overflow { track: String, frequency_hz: f64, source: SourceId },
    /// A zero pivot in a system whose stiffnesses differ by more than
    /// [`crate::plan::ILL_CONDITIONED`] (`ratio`): rounding, not a resonance.
    /// `source` is the stiffest component.
    IllConditioned { track: String, frequency_hz: f64, source: SourceId, ratio: f64 },
    /// A plugin kind failed: it returned an error, a non-finite value, or a
    /// non-symmetric matrix.
    Plugin { track: String, plugin: String, kind: String, component: SourceId, frequency_hz: f64, message: String },
    /// The floor velocity needs the footprint area, and the track has no `spread`.
    NoFootprint { track: String, source: SourceId },
    /// A component whose size depends on area (a `layer`, a `mat` given `s` or
    /// `rho`, a `spring` given `s`) stands above the `spread` statement.
    NeedsSpread { track: String, component: SourceId },
    /// A third-octave band holds no point of the frequency grid.
    EmptyBand { track: String, band: i32, nominal_hz: f64, source: SourceId },
    /// Two compared tracks do not share one frequency grid.
    GridMismatch { track: String, reference: String, source: SourceId },
    /// The IR breaks an invariant the front end guarantees (a bug upstream).
    InvalidModel { track: String, message: String },
}

/// A value in SI for a message: plain below 1e6, else in exponent form.
pub(crate) fn si(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl SolveError {
    /// The error of one sweep point: its track is named with the point's
    /// values, and an error that points at the whole track (`track_source`)
    /// points at the sweep statement instead.
    pub fn at_sweep_point(self, values: &str, track_source: SourceId, sweep_source: SourceId) -> SolveError {
        let label = |track: String| format!("{track}` at the sweep point `{values}");
        let place = |s: SourceId| if s == track_source { sweep_source } else { s };
        match self {
            SolveError::Singular { track, frequency_hz, source } => {
                SolveError::Singular { track: label(track), frequency_hz, source: place(source) }
            }
            SolveError::Overflow { track, frequency_hz, source } => {
                SolveError::Overflow { track: label(track), frequency_hz, source: place(source) }
            }
            SolveError::IllConditioned { track, frequency_hz, source, ratio } => {
                SolveError::IllConditioned { track: label(track), frequency_hz, source: place(source), ratio }
            }
            SolveError::Plugin { track, plugin, kind, component, frequency_hz, message } => {
                SolveError::Plugin { track: label(track), plugin, kind, component, frequency_hz, message }
            }
            other => other,
        }
    }

    /// The statement to point at, if any. (This shadows
    /// `std::error::Error::source`, which is `None`: no solve error wraps another.)
    pub fn source(&self) -> Option<SourceId> {
        match self {
            SolveError::Singular { source, .. }
            | SolveError::Overflow { source, .. }
            | SolveError::IllConditioned { source, .. }
            | SolveError::NoFootprint { source, .. }
            | SolveError::EmptyBand { source, .. }
            | SolveError::GridMismatch { source, .. } => Some(*source),
            SolveError::Plugin { component, .. } | SolveError::NeedsSpread { component, .. } => Some(*component),
            SolveError::InvalidModel { .. } => None,
        }
    }

    /// The name of the track the error belongs to.
    pub fn track(&self) -> &str {
        match self {
            SolveError::Singular { track, .. }
            | SolveError::Overflow { track, .. }
            | SolveError::IllConditioned { track, .. }
            | SolveError::Plugin { track, .. }
            | SolveError::NoFootprint { track, .. }
            | SolveError::NeedsSpread { track, .. }
            | SolveError::EmptyBand { track, .. }
            | SolveError::GridMismatch { track, .. }
            | SolveError::InvalidModel { track, .. } => track,
        }
    }
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Singular { track, frequency_hz, .. } => {
                write!(f, "track `{track}`: the dynamic stiffness is singular at {frequency_hz} Hz")
            }
            SolveError::Overflow { track, frequency_hz, .. } => {
                write!(f, "track `{track}`: the response at {frequency_hz} Hz is beyond the floating-point range")
            }
            SolveError::IllConditioned { track, frequency_hz, ratio, .. } => write!(
                f,
                "track `{track}`: the dynamic stiffness is numerically singular at {frequency_hz} Hz (its \
                 stiffnesses differ by a factor of {ratio:.1e})"
            ),
            SolveError::Plugin { track, plugin, kind, frequency_hz, message, .. } => {
                write!(f, "track `{track}`: plugin `{plugin}`, kind `{kind}` failed at {frequency_hz} Hz: {message}")
            }
            SolveError::NoFootprint { track, .. } => {
                write!(f, "track `{track}` has no `spread`: the floor velocity needs the footprint area")
            }
            SolveError::NeedsSpread { track, .. } => {
                write!(f, "track `{track}`: a component whose size depends on area stands above the `spread` statement")
            }
            SolveError::EmptyBand { track, nominal_hz, .. } => {
                write!(f, "track `{track}`: the {nominal_hz} Hz third-octave band holds no point of the frequency grid")
            }
            SolveError::GridMismatch { track, reference, .. } => {
                write!(f, "tracks `{track}` and `{reference}` are compared but do not share one frequency grid")
            }
            SolveError::InvalidModel { track, message } => write!(f, "track `{track}`: invalid model: {message}"),
        }
    }
}

impl std::error::Error for SolveError {}
