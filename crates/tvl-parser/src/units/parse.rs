//! The parser of unit expressions: atoms joined by `*` and `/`, each a
//! prefix, a base and a power (`m3`, `m^3`, `m³`, `m^-1`, `m⁻¹`).

use super::atoms::{lookup, pow10, Base, Lookup, Prefixes};
use super::spelling::unknown_atom;
use super::{Dimension, Unit, UnitError};

/// The largest power magnitude accepted (`m^9`).
const MAX_POWER: u32 = 9;

const NO_PREFIX_POWER_HELP: &str = "`%`, `deg` and `°` take no prefix and no power";

/// Parse a unit expression such as `MN/m3`, `kg/m^3` or `N*s/m`.
///
/// An empty text is a bare number: [`Unit::ONE`].
pub fn parse_unit(text: &str) -> Result<Unit, UnitError> {
    if text.is_empty() {
        return Ok(Unit::ONE);
    }
    let mut exp10: i32 = 0;
    let mut mantissa = 1.0_f64;
    let mut dim = Dimension::NONE;

    // The operator before the current atom and its byte offset.
    let mut op: Option<(char, usize)> = None;
    let mut pos = 0;
    loop {
        let end = text[pos..].find(['*', '/']).map_or(text.len(), |i| pos + i);
        let atom = &text[pos..end];
        if atom.is_empty() {
            return Err(match op {
                Some((c, at)) => UnitError::new(at, 1, format!("expected a unit after `{c}`")),
                // Empty first atom: the text starts with an operator.
                None => {
                    let c = text[end..].chars().next().unwrap_or('*');
                    UnitError::new(end, 1, format!("expected a unit before `{c}`"))
                }
            });
        }
        let (base, prefix_exp10, power) = parse_atom(atom, pos)?;
        let sign: i32 = if matches!(op, Some(('/', _))) { -1 } else { 1 };
        let p = sign * power;
        // p is within ±MAX_POWER, so it fits i8.
        let p8 = p as i8;
        dim = dim
            .checked_combine(base.dim, p8)
            .ok_or_else(|| UnitError::new(pos, atom.len(), "the powers of this unit are too large"))?;
        exp10 += p * (base.exp10 + prefix_exp10);
        if base.mantissa != 1.0 {
            mantissa *= base.mantissa.powi(p);
        }
        if end == text.len() {
            break;
        }
        op = text[end..].chars().next().map(|c| (c, end));
        pos = end + 1;
    }
    Ok(Unit { factor: mantissa * pow10(exp10), dim })
}

/// Parse one atom (`kN`, `m^-1`, `cm3`) starting at byte `offset` of the unit
/// text. Returns the base, the prefix exponent and the power.
fn parse_atom(atom: &str, offset: usize) -> Result<(&'static Base, i32, i32), UnitError> {
    let body_end = atom
        .find(|c: char| {
            c.is_ascii_digit()
                || c == '^'
                || c == '-'
                || c == '+'
                || c == '⁻'
                || c == '⁺'
                || superscript_digit(c).is_some()
        })
        .unwrap_or(atom.len());
    let body = &atom[..body_end];
    let rest = &atom[body_end..];
    let whole = UnitError::new(offset, atom.len(), "");

    if body.is_empty() {
        return Err(UnitError { message: format!("expected a unit, found `{atom}`"), ..whole }
            .with_help("a unit is a name such as `m`, `kN` or `MPa`, with an optional power after it"));
    }

    let atom_found = match lookup(body) {
        Lookup::Found(a) => a,
        Lookup::BadPrefix { prefix, base } => {
            let err = UnitError::new(offset, body.len(), format!("`{}` takes no prefix `{prefix}`", base.symbol));
            return Err(match base.prefixes {
                Prefixes::None => err.with_help(NO_PREFIX_POWER_HELP),
                Prefixes::Multiples => {
                    err.with_help(format!("`{}` takes only the prefixes `k`, `M` and `G`", base.symbol))
                }
                Prefixes::SubMultiples => {
                    err.with_help(format!("`{}` takes only the prefixes `n`, `µ`, `u` and `m`", base.symbol))
                }
                Prefixes::All => err,
            });
        }
        Lookup::Unknown => return Err(unknown_atom(atom, body, rest, offset)),
    };

    let power = parse_power(atom, body, rest, offset)?;
    if power != 1 && !atom_found.base.powers {
        return Err(UnitError::new(
            offset,
            atom.len(),
            format!("`{}` cannot be raised to a power", atom_found.base.symbol),
        )
        .with_help(NO_PREFIX_POWER_HELP));
    }
    Ok((atom_found.base, atom_found.prefix_exp10, power))
}

/// Parse the power after an atom's body: ``, `3`, `^3`, `^-1`, `³`, `⁻¹`.
fn parse_power(atom: &str, body: &str, rest: &str, offset: usize) -> Result<i32, UnitError> {
    let span = |message: String| UnitError::new(offset, atom.len(), message);
    if rest.is_empty() {
        return Ok(1);
    }
    let (negative, digits, leftover): (bool, String, &str) = if let Some(after) = rest.strip_prefix('^') {
        let (neg, after) = match after.strip_prefix('-') {
            Some(a) => (true, a),
            None => (false, after),
        };
        let n = after.bytes().take_while(u8::is_ascii_digit).count();
        if n == 0 {
            return Err(span("expected an integer power after `^`".to_string())
                .with_help(format!("write e.g. `{body}^3` or `{body}^-1`")));
        }
        (neg, after[..n].to_string(), &after[n..])
    } else if rest.starts_with(|c: char| c.is_ascii_digit()) {
        let n = rest.bytes().take_while(u8::is_ascii_digit).count();
        (false, rest[..n].to_string(), &rest[n..])
    } else if rest.starts_with(['⁻', '⁺']) || rest.starts_with(|c| superscript_digit(c).is_some()) {
        let (neg, after) = match rest.strip_prefix('⁻') {
            Some(a) => (true, a),
            None => (false, rest.strip_prefix('⁺').unwrap_or(rest)),
        };
        let mut digits = String::new();
        let mut used = 0;
        for c in after.chars() {
            match superscript_digit(c) {
                Some(d) => {
                    digits.push(char::from_digit(d, 10).unwrap_or('0'));
                    used += c.len_utf8();
                }
                None => break,
            }
        }
        if digits.is_empty() {
            let sign = rest.chars().next().unwrap_or('⁻');
            return Err(span(format!("expected a superscript power after `{sign}`"))
                .with_help(format!("write e.g. `{body}⁻¹` or `{body}^-1`")));
        }
        (neg, digits, &after[used..])
    } else {
        // `-` or `+` directly after the unit.
        let sign = rest.chars().next().unwrap_or('-');
        return Err(span(format!("unexpected `{sign}` in unit `{atom}`"))
            .with_help(format!("write a power with `^`, e.g. `{body}^-1`")));
    };
    if !leftover.is_empty() {
        return Err(span(format!("unexpected `{leftover}` after the power in unit `{atom}`"))
            .with_help("join units with `*` or `/`, e.g. `N*s/m`"));
    }
    let magnitude = digits.parse::<u32>().unwrap_or(u32::MAX);
    if magnitude == 0 {
        return Err(
            span(format!("power 0 in unit `{atom}`")).with_help("a unit to the power 0 is 1; leave the unit out")
        );
    }
    if magnitude > MAX_POWER {
        let shown = if negative { format!("-{digits}") } else { digits };
        return Err(span(format!("power `{shown}` is out of range"))
            .with_help(format!("powers go from -{MAX_POWER} to {MAX_POWER}")));
    }
    let m = magnitude as i32;
    Ok(if negative { -m } else { m })
}

/// The value of a superscript digit, if `c` is one.
fn superscript_digit(c: char) -> Option<u32> {
    match c {
        '⁰' => Some(0),
        '¹' => Some(1),
        '²' => Some(2),
        '³' => Some(3),
        '⁴'..='⁹' => Some(c as u32 - '⁰' as u32),
        _ => None,
    }
}
