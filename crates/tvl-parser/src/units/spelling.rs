//! Suggestions for a unit tvl does not know: listed mis-spellings, a unit
//! equal but for case, two known atoms run together, or the nearest known
//! atom by edit distance.

use super::atoms::{lookup, Lookup, KNOWN_ATOMS};
use super::UnitError;
use crate::suggest::edit_distance;

/// Common mis-spellings of a unit body and what was meant.
pub(super) const MISSPELLINGS: &[(&str, &str)] = &[
    ("kpa", "kPa"),
    ("Kpa", "kPa"),
    ("KPa", "kPa"),
    ("KPA", "kPa"),
    ("mpa", "MPa"),
    ("Mpa", "MPa"),
    ("MPA", "MPa"),
    ("gpa", "GPa"),
    ("Gpa", "GPa"),
    ("GPA", "GPa"),
    ("pa", "Pa"),
    ("PA", "Pa"),
    ("Kg", "kg"),
    ("KG", "kg"),
    ("kn", "kN"),
    ("Kn", "kN"),
    ("KN", "kN"),
    ("mn", "MN"),
    ("Mn", "MN"),
    ("gn", "GN"),
    ("Gn", "GN"),
    ("n", "N"),
    ("sec", "s"),
    ("secs", "s"),
    ("second", "s"),
    ("seconds", "s"),
    ("S", "s"),
    ("msec", "ms"),
    ("hz", "Hz"),
    ("HZ", "Hz"),
    ("hertz", "Hz"),
    ("khz", "kHz"),
    ("KHz", "kHz"),
    ("Deg", "deg"),
    ("DEG", "deg"),
    ("degs", "deg"),
    ("degree", "deg"),
    ("degrees", "deg"),
    ("rads", "rad"),
    ("radian", "rad"),
    ("radians", "rad"),
    ("percent", "%"),
    ("pct", "%"),
    ("ton", "t"),
    ("tons", "t"),
    ("tonne", "t"),
    ("tonnes", "t"),
    ("T", "t"),
    ("M", "m"),
    ("meter", "m"),
    ("meters", "m"),
    ("metre", "m"),
    ("metres", "m"),
    ("KM", "km"),
    ("Km", "km"),
    ("MM", "mm"),
    ("CM", "cm"),
];

/// The error for an atom whose body is not a known unit, with the best
/// suggestion as help.
pub(super) fn unknown_atom(atom: &str, body: &str, rest: &str, offset: usize) -> UnitError {
    let listed = MISSPELLINGS.iter().any(|(w, _)| *w == body);
    // Two known units run together: `kgm3` → `kg/m3`, `Nm` → `N*m`.
    if let Some((a, b)) = split_known(body).filter(|_| !listed) {
        let suggestion = if rest.is_empty() { format!("{a}*{b}") } else { format!("{a}/{b}{rest}") };
        return UnitError::new(offset, atom.len(), format!("unknown unit `{atom}`"))
            .with_help(format!("did you mean `{suggestion}`? join units with `*` or `/`"));
    }
    let err = UnitError::new(offset, body.len(), format!("unknown unit `{body}`"));
    if !listed && body.contains(['·', '.', ' ', '×']) {
        return err.with_help("join units with `*` or `/`, e.g. `N*s/m`");
    }
    match suggest(body) {
        Some(s) => {
            let mut help = format!("did you mean `{s}`?");
            if s.to_lowercase() == body.to_lowercase() {
                if s.starts_with('M') && body.starts_with('m') {
                    help.push_str(" units are case-sensitive: `m` is milli, `M` is mega");
                } else {
                    help.push_str(" units are case-sensitive");
                }
            }
            err.with_help(help)
        }
        None => err.with_help(
            "known units are m, g, t, s, Hz, N, Pa, %, deg, ° and rad, \
             with the prefixes n, µ, u, m, c, k, M, G (e.g. mm, kN, MPa)",
        ),
    }
}

/// `body` as two known atoms run together, the first as long as possible.
fn split_known(body: &str) -> Option<(&str, &str)> {
    let is_known = |s: &str| matches!(lookup(s), Lookup::Found(_));
    body.char_indices().skip(1).map(|(i, _)| body.split_at(i)).filter(|(a, b)| is_known(a) && is_known(b)).last()
}

/// The known unit closest to an unknown `body`: a listed mis-spelling, else a
/// unit equal but for case, else the nearest by [`edit_distance`] (a swap of
/// two neighbours is one edit): at most 1 for up to three characters, else at
/// most 2, and always less than the length of `body`.
pub fn suggest(body: &str) -> Option<&'static str> {
    if let Some(&(_, s)) = MISSPELLINGS.iter().find(|(w, _)| *w == body) {
        return Some(s);
    }
    let lower = body.to_lowercase();
    if let Some(s) = KNOWN_ATOMS.iter().find(|k| k.to_lowercase() == lower) {
        return Some(s);
    }
    let n = body.chars().count();
    let (best, d) = KNOWN_ATOMS.iter().map(|k| (*k, edit_distance(body, k))).min_by_key(|&(_, d)| d)?;
    let allowed = if n <= 3 { 1 } else { 2 };
    (d <= allowed && d < n).then_some(best)
}
