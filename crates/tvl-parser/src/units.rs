//! Units and dimensions of quantities (docs/language.md, "Units").
//!
//! A unit expression is unit atoms joined by `*` or `/`, read left to right
//! (`a/b*c` is a·c/b, `a/b/c` is a/(b·c)). Each atom is an optional SI prefix
//! (`n µ u m c k M G`), a base unit (`m g t s Hz N Pa % deg ° rad`) and an
//! optional integer power (`m3`, `m^3`, `m³`, `m^-1`, `m⁻¹`). Units are
//! case-sensitive: `m` is milli, `M` is mega.
//!
//! [`parse_unit`] turns the unit text glued to a number into a [`Unit`]: the
//! factor to SI and the [`Dimension`]. A mistake is a [`UnitError`] whose byte
//! span points into the unit text, with a `help` where a fix can be suggested.
//!
//! This module knows nothing of parameters or files; the caller adds the offset
//! of the unit text in the source to the span.

use std::fmt;

use crate::suggest::edit_distance;

/// Exponents of mass, length, time, plus angle and ratio (dimensionless, but
/// kept apart for messages and checks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Dimension {
    pub mass: i8,
    pub length: i8,
    pub time: i8,
    pub angle: i8,
    pub ratio: i8,
}

const fn mlt(mass: i8, length: i8, time: i8) -> Dimension {
    Dimension { mass, length, time, angle: 0, ratio: 0 }
}

impl Dimension {
    /// A plain number.
    pub const NONE: Dimension = mlt(0, 0, 0);
    /// kg
    pub const MASS: Dimension = mlt(1, 0, 0);
    /// m
    pub const LENGTH: Dimension = mlt(0, 1, 0);
    /// s
    pub const TIME: Dimension = mlt(0, 0, 1);
    /// 1/s
    pub const FREQUENCY: Dimension = mlt(0, 0, -1);
    /// N = kg·m/s²
    pub const FORCE: Dimension = mlt(1, 1, -2);
    /// Pa = N/m²
    pub const PRESSURE: Dimension = mlt(1, -1, -2);
    /// N/m
    pub const STIFFNESS: Dimension = mlt(1, 0, -2);
    /// N/m³, a stiffness per area
    pub const BED_MODULUS: Dimension = mlt(1, -2, -2);
    /// kg/m³
    pub const DENSITY: Dimension = mlt(1, -3, 0);
    /// m/s
    pub const VELOCITY: Dimension = mlt(0, 1, -1);
    /// m²
    pub const AREA: Dimension = mlt(0, 2, 0);
    /// m³
    pub const VOLUME: Dimension = mlt(0, 3, 0);
    /// rad
    pub const ANGLE: Dimension = Dimension { mass: 0, length: 0, time: 0, angle: 1, ratio: 0 };
    /// A fraction (`%`).
    pub const RATIO: Dimension = Dimension { mass: 0, length: 0, time: 0, angle: 0, ratio: 1 };

    /// The product of two dimensions (exponents add; saturating, never panics).
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, o: Self) -> Self {
        Dimension {
            mass: self.mass.saturating_add(o.mass),
            length: self.length.saturating_add(o.length),
            time: self.time.saturating_add(o.time),
            angle: self.angle.saturating_add(o.angle),
            ratio: self.ratio.saturating_add(o.ratio),
        }
    }

    /// The quotient of two dimensions (exponents subtract; saturating).
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, o: Self) -> Self {
        Dimension {
            mass: self.mass.saturating_sub(o.mass),
            length: self.length.saturating_sub(o.length),
            time: self.time.saturating_sub(o.time),
            angle: self.angle.saturating_sub(o.angle),
            ratio: self.ratio.saturating_sub(o.ratio),
        }
    }

    /// The dimension raised to an integer power (exponents multiply; saturating).
    pub fn powi(self, p: i8) -> Self {
        Dimension {
            mass: self.mass.saturating_mul(p),
            length: self.length.saturating_mul(p),
            time: self.time.saturating_mul(p),
            angle: self.angle.saturating_mul(p),
            ratio: self.ratio.saturating_mul(p),
        }
    }

    /// True when mass, length and time all have exponent 0 (a plain number, a
    /// ratio or an angle).
    pub fn is_dimensionless(&self) -> bool {
        self.mass == 0 && self.length == 0 && self.time == 0
    }

    fn checked_combine(self, o: Self, p: i8) -> Option<Self> {
        let f = |a: i8, b: i8| b.checked_mul(p).and_then(|b| a.checked_add(b));
        Some(Dimension {
            mass: f(self.mass, o.mass)?,
            length: f(self.length, o.length)?,
            time: f(self.time, o.time)?,
            angle: f(self.angle, o.angle)?,
            ratio: f(self.ratio, o.ratio)?,
        })
    }

    /// A name for messages: "a pressure", "a stiffness per area", ..., or
    /// "a quantity of dimension kg·m⁻¹·s⁻²" for a dimension without a name.
    pub fn describe(&self) -> String {
        let name = match *self {
            Self::PRESSURE => "a pressure",
            Self::BED_MODULUS => "a stiffness per area",
            Self::FORCE => "a force",
            Self::MASS => "a mass",
            Self::LENGTH => "a length",
            Self::TIME => "a time",
            Self::FREQUENCY => "a frequency",
            Self::DENSITY => "a density",
            Self::VELOCITY => "a velocity",
            Self::AREA => "an area",
            Self::VOLUME => "a volume",
            Self::STIFFNESS => "a stiffness",
            Self::ANGLE => "an angle",
            Self::RATIO => "a ratio",
            Self::NONE => "a plain number",
            _ => return format!("a quantity of dimension {}", self.symbolic()),
        };
        name.to_string()
    }

    /// `kg·m⁻¹·s⁻²` style product of base symbols with superscript powers.
    fn symbolic(&self) -> String {
        let parts: Vec<String> =
            [("kg", self.mass), ("m", self.length), ("s", self.time), ("rad", self.angle), ("ratio", self.ratio)]
                .iter()
                .filter(|(_, e)| *e != 0)
                .map(|(sym, e)| if *e == 1 { sym.to_string() } else { format!("{sym}{}", superscript(*e)) })
                .collect();
        if parts.is_empty() {
            "1".to_string()
        } else {
            parts.join("·")
        }
    }

    /// Typical units to suggest in messages ("expected a pressure (e.g. MPa)").
    /// Empty for dimensions without common units.
    pub fn example_units(&self) -> &'static [&'static str] {
        match *self {
            Self::PRESSURE => &["Pa", "kPa", "MPa", "GPa"],
            Self::BED_MODULUS => &["N/m3", "kN/m3", "MN/m3", "N/mm3"],
            Self::STIFFNESS => &["N/m", "kN/mm", "MN/m", "GN/m"],
            Self::FORCE => &["N", "kN", "MN"],
            Self::MASS => &["kg", "t", "g"],
            Self::LENGTH => &["m", "mm", "cm", "km"],
            Self::DENSITY => &["kg/m3", "t/m3", "g/cm3"],
            Self::VELOCITY => &["m/s", "km/s"],
            Self::FREQUENCY => &["Hz"],
            Self::ANGLE => &["deg", "rad", "°"],
            Self::RATIO => &["%"],
            Self::AREA => &["m2", "cm2", "mm2"],
            Self::TIME => &["s", "ms"],
            _ => &[],
        }
    }

    /// The SI unit as text for display ("Pa", "N/m3", "kg", "m", "rad", "" for
    /// a ratio or a plain number). Other dimensions are spelt from kg, m, s and
    /// rad, e.g. `kg*m/s3` or `s^-1*rad`, in a form [`parse_unit`] reads back
    /// (a ratio exponent is left out: its SI unit is 1).
    pub fn si_unit(&self) -> String {
        let named = match *self {
            Self::PRESSURE => "Pa",
            Self::BED_MODULUS => "N/m3",
            Self::STIFFNESS => "N/m",
            Self::FORCE => "N",
            Self::MASS => "kg",
            Self::LENGTH => "m",
            Self::TIME => "s",
            Self::FREQUENCY => "Hz",
            Self::DENSITY => "kg/m3",
            Self::VELOCITY => "m/s",
            Self::AREA => "m2",
            Self::VOLUME => "m3",
            Self::ANGLE => "rad",
            Self::RATIO | Self::NONE => "",
            _ => return self.si_composed(),
        };
        named.to_string()
    }

    fn si_composed(&self) -> String {
        let atoms = [("kg", self.mass), ("m", self.length), ("s", self.time), ("rad", self.angle)];
        let with_power = |sym: &str, e: i8| {
            if e == 1 {
                sym.to_string()
            } else {
                format!("{sym}{e}")
            }
        };
        let num: Vec<String> = atoms.iter().filter(|(_, e)| *e > 0).map(|(s, e)| with_power(s, *e)).collect();
        let den: Vec<String> = atoms.iter().filter(|(_, e)| *e < 0).map(|(s, e)| with_power(s, -*e)).collect();
        match (num.is_empty(), den.is_empty()) {
            (_, true) => num.join("*"),
            (false, false) => format!("{}/{}", num.join("*"), den.join("/")),
            (true, false) => {
                atoms.iter().filter(|(_, e)| *e < 0).map(|(s, e)| format!("{s}^{e}")).collect::<Vec<_>>().join("*")
            }
        }
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe())
    }
}

/// An integer written with Unicode superscripts: `-2` → `⁻²`.
fn superscript(e: i8) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if e < 0 {
        s.push('⁻');
    }
    for d in e.unsigned_abs().to_string().bytes() {
        s.push(DIGITS[usize::from(d - b'0')]);
    }
    s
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

/// A parsed unit: a value in this unit is `number * factor` in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub factor: f64,
    pub dim: Dimension,
}

impl Unit {
    /// The unit of a bare number: factor 1, no dimension.
    pub const ONE: Unit = Unit { factor: 1.0, dim: Dimension::NONE };

    /// `number` in this unit, in SI. Where the factor is the reciprocal of a
    /// power of ten (`mm`, `%`, `g`) this divides by that power, so `85mm` gives
    /// exactly the double nearest to 0.085 and `15%` the one nearest to 0.15.
    pub fn to_si(&self, number: f64) -> f64 {
        if self.factor > 0.0 && self.factor < 1.0 {
            let inv = 1.0 / self.factor;
            if inv <= 1e22 && inv.fract() == 0.0 && 1.0 / inv == self.factor {
                return number / inv;
            }
        }
        number * self.factor
    }
}

/// A mistake in a unit expression. `offset` and `len` are in bytes within the
/// unit text given to [`parse_unit`] and point at the offending atom (or, for a
/// missing atom, at the `*` or `/` next to the gap).
#[derive(Debug, Clone, PartialEq)]
pub struct UnitError {
    pub offset: usize,
    pub len: usize,
    pub message: String,
    pub help: Option<String>,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for UnitError {}

impl UnitError {
    fn new(offset: usize, len: usize, message: impl Into<String>) -> Self {
        UnitError { offset, len, message: message.into(), help: None }
    }

    fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// Which prefixes a base unit takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Prefixes {
    /// n µ u m c k M G
    All,
    /// k M G (the tonne: kt, Mt, Gt)
    Multiples,
    /// n µ u m (mrad, µrad)
    SubMultiples,
    /// none (`%`, `deg`, `°`)
    None,
}

/// A base unit atom without prefix.
struct Base {
    symbol: &'static str,
    dim: Dimension,
    /// Decimal part of the factor to SI: 10^exp10.
    exp10: i32,
    /// Non-decimal part of the factor to SI (π/180 for degrees, else 1).
    mantissa: f64,
    prefixes: Prefixes,
    /// Whether a power other than 1 is allowed.
    powers: bool,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

const BASES: &[Base] = &[
    Base { symbol: "m", dim: Dimension::LENGTH, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "g", dim: Dimension::MASS, exp10: -3, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "t", dim: Dimension::MASS, exp10: 3, mantissa: 1.0, prefixes: Prefixes::Multiples, powers: true },
    Base { symbol: "s", dim: Dimension::TIME, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "Hz", dim: Dimension::FREQUENCY, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "N", dim: Dimension::FORCE, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "Pa", dim: Dimension::PRESSURE, exp10: 0, mantissa: 1.0, prefixes: Prefixes::All, powers: true },
    Base { symbol: "%", dim: Dimension::RATIO, exp10: -2, mantissa: 1.0, prefixes: Prefixes::None, powers: false },
    Base { symbol: "deg", dim: Dimension::ANGLE, exp10: 0, mantissa: DEG, prefixes: Prefixes::None, powers: false },
    Base { symbol: "°", dim: Dimension::ANGLE, exp10: 0, mantissa: DEG, prefixes: Prefixes::None, powers: false },
    Base {
        symbol: "rad",
        dim: Dimension::ANGLE,
        exp10: 0,
        mantissa: 1.0,
        prefixes: Prefixes::SubMultiples,
        powers: true,
    },
];

/// SI prefixes and their powers of ten. Both U+00B5 (micro sign) and U+03BC
/// (Greek mu) are micro, as is the ASCII `u`.
const PREFIXES: &[(&str, i32)] =
    &[("n", -9), ("\u{b5}", -6), ("\u{3bc}", -6), ("u", -6), ("m", -3), ("c", -2), ("k", 3), ("M", 6), ("G", 9)];

fn prefix_allowed(rule: Prefixes, prefix: &str) -> bool {
    match rule {
        Prefixes::All => true,
        Prefixes::Multiples => matches!(prefix, "k" | "M" | "G"),
        Prefixes::SubMultiples => matches!(prefix, "n" | "\u{b5}" | "\u{3bc}" | "u" | "m"),
        Prefixes::None => false,
    }
}

/// Every unit atom (with its prefixes) known, for completion and did-you-mean,
/// the common ones first. The Greek mu (U+03BC) spelling of micro is accepted
/// but not listed (it looks the same as the micro sign `µ` listed).
pub fn known_atoms() -> &'static [&'static str] {
    KNOWN_ATOMS
}

#[rustfmt::skip]
const KNOWN_ATOMS: &[&str] = &[
    // base units
    "m", "g", "t", "s", "Hz", "N", "Pa", "%", "deg", "°", "rad",
    // the common prefixed ones
    "kg", "mm", "cm", "km", "kN", "MN", "GN", "kPa", "MPa", "GPa", "ms", "kHz", "mrad",
    // length
    "nm", "µm", "um", "Mm", "Gm",
    // mass
    "ng", "µg", "ug", "mg", "cg", "Mg", "Gg", "kt", "Mt", "Gt",
    // time
    "ns", "µs", "us", "cs", "ks", "Ms", "Gs",
    // frequency
    "nHz", "µHz", "uHz", "mHz", "cHz", "MHz", "GHz",
    // force
    "nN", "µN", "uN", "mN", "cN",
    // pressure
    "nPa", "µPa", "uPa", "mPa", "cPa",
    // angle
    "nrad", "µrad", "urad",
];

/// A resolved atom: its base and prefix exponent.
struct Atom {
    base: &'static Base,
    prefix_exp10: i32,
}

enum Lookup {
    Found(Atom),
    /// A known base with a prefix it does not take.
    BadPrefix {
        prefix: &'static str,
        base: &'static Base,
    },
    Unknown,
}

/// Resolve an atom body (no power): first the whole text as a base unit, then
/// prefix + base.
fn lookup(body: &str) -> Lookup {
    if let Some(base) = BASES.iter().find(|b| b.symbol == body) {
        return Lookup::Found(Atom { base, prefix_exp10: 0 });
    }
    let mut bad = None;
    for &(prefix, exp) in PREFIXES {
        let Some(rest) = body.strip_prefix(prefix) else {
            continue;
        };
        if let Some(base) = BASES.iter().find(|b| b.symbol == rest) {
            if prefix_allowed(base.prefixes, prefix) {
                return Lookup::Found(Atom { base, prefix_exp10: exp });
            }
            bad.get_or_insert(Lookup::BadPrefix { prefix, base });
        }
    }
    bad.unwrap_or(Lookup::Unknown)
}

/// 10^e, correctly rounded: exact for 0 ≤ e ≤ 22, and one correctly rounded
/// division for -22 ≤ e < 0 (so `10^-3` is the same double as the literal
/// `1e-3`).
fn pow10(e: i32) -> f64 {
    if (0..=22).contains(&e) {
        let mut v = 1.0;
        for _ in 0..e {
            v *= 10.0;
        }
        v
    } else if (-22..0).contains(&e) {
        1.0 / pow10(-e)
    } else {
        format!("1e{e}").parse().unwrap_or(f64::NAN)
    }
}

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

/// Common mis-spellings of a unit body and what was meant.
const MISSPELLINGS: &[(&str, &str)] = &[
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
fn unknown_atom(atom: &str, body: &str, rest: &str, offset: usize) -> UnitError {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        a == b || ((a - b) / b).abs() <= 1e-15
    }

    #[track_caller]
    fn check(text: &str, factor: f64, dim: Dimension) {
        let u = parse_unit(text).unwrap_or_else(|e| panic!("`{text}`: {e:?}"));
        assert!(close(u.factor, factor), "`{text}`: factor {} != {factor}", u.factor);
        assert_eq!(u.dim, dim, "`{text}`: dimension");
    }

    #[track_caller]
    fn err(text: &str, offset: usize, len: usize, message: &str, help: Option<&str>) {
        let e = parse_unit(text).expect_err(text);
        assert_eq!((e.offset, e.len, e.message.as_str()), (offset, len, message), "`{text}`: {e:?}");
        match help {
            Some(h) => {
                let got = e.help.as_deref().unwrap_or("");
                assert!(got.contains(h), "`{text}`: help {got:?} lacks {h:?}");
            }
            None => assert_eq!(e.help, None, "`{text}`"),
        }
    }

    const PREFIX_VALUES: &[(&str, f64)] = &[
        ("n", 1e-9),
        ("µ", 1e-6),
        ("μ", 1e-6),
        ("u", 1e-6),
        ("m", 1e-3),
        ("c", 1e-2),
        ("k", 1e3),
        ("M", 1e6),
        ("G", 1e9),
    ];

    #[test]
    fn units_every_base_atom_alone() {
        check("m", 1.0, Dimension::LENGTH);
        check("g", 1e-3, Dimension::MASS);
        check("t", 1e3, Dimension::MASS);
        check("s", 1.0, Dimension::TIME);
        check("Hz", 1.0, Dimension::FREQUENCY);
        check("N", 1.0, Dimension::FORCE);
        check("Pa", 1.0, Dimension::PRESSURE);
        check("%", 0.01, Dimension::RATIO);
        check("deg", std::f64::consts::PI / 180.0, Dimension::ANGLE);
        check("°", std::f64::consts::PI / 180.0, Dimension::ANGLE);
        check("rad", 1.0, Dimension::ANGLE);
        assert_eq!(parse_unit("").unwrap(), Unit::ONE);
    }

    #[test]
    fn units_every_allowed_prefix() {
        let bases: &[(&str, f64, Dimension, &[&str])] = &[
            ("m", 1.0, Dimension::LENGTH, &["n", "µ", "μ", "u", "m", "c", "k", "M", "G"]),
            ("g", 1e-3, Dimension::MASS, &["n", "µ", "μ", "u", "m", "c", "k", "M", "G"]),
            ("t", 1e3, Dimension::MASS, &["k", "M", "G"]),
            ("s", 1.0, Dimension::TIME, &["n", "µ", "μ", "u", "m", "c", "k", "M", "G"]),
            ("Hz", 1.0, Dimension::FREQUENCY, &["n", "µ", "μ", "u", "m", "c", "k", "M", "G"]),
            ("N", 1.0, Dimension::FORCE, &["n", "µ", "μ", "u", "m", "c", "k", "M", "G"]),
            ("Pa", 1.0, Dimension::PRESSURE, &["n", "µ", "μ", "u", "m", "c", "k", "M", "G"]),
            ("rad", 1.0, Dimension::ANGLE, &["n", "µ", "μ", "u", "m"]),
        ];
        let mut count = 0;
        for &(base, f, dim, prefixes) in bases {
            for &(p, pf) in PREFIX_VALUES {
                let text = format!("{p}{base}");
                if prefixes.contains(&p) {
                    check(&text, pf * f, dim);
                    count += 1;
                } else {
                    let e = parse_unit(&text).expect_err(&text);
                    assert_eq!((e.offset, e.len), (0, text.len()), "{text}");
                    assert!(e.message.contains("takes no prefix"), "{text}: {e:?}");
                    assert!(e.help.is_some(), "{text}");
                }
            }
        }
        assert_eq!(count, 6 * 9 + 3 + 5);
        // Exact round values.
        assert_eq!(parse_unit("mm").unwrap().factor, 1e-3);
        assert_eq!(parse_unit("kg").unwrap().factor, 1.0);
        assert_eq!(parse_unit("Mg").unwrap().factor, 1e3);
        assert_eq!(parse_unit("mg").unwrap().factor, 1e-6);
        assert_eq!(parse_unit("kt").unwrap().factor, 1e6);
        assert_eq!(parse_unit("GPa").unwrap().factor, 1e9);
        assert_eq!(parse_unit("ms").unwrap().factor, 1e-3);
        assert_eq!(parse_unit("mrad").unwrap().factor, 1e-3);
    }

    #[test]
    fn units_no_prefix_atoms() {
        for base in ["%", "deg", "°"] {
            for &(p, _) in PREFIX_VALUES {
                let text = format!("{p}{base}");
                err(
                    &text,
                    0,
                    text.len(),
                    &format!("`{base}` takes no prefix `{p}`"),
                    Some("take no prefix and no power"),
                );
            }
        }
    }

    #[test]
    fn units_known_atoms_match_the_tables() {
        let mut expected = std::collections::BTreeSet::new();
        for base in BASES {
            expected.insert(base.symbol.to_string());
            for &(p, _) in PREFIXES {
                if p != "\u{3bc}" && prefix_allowed(base.prefixes, p) {
                    expected.insert(format!("{p}{}", base.symbol));
                }
            }
        }
        let listed: std::collections::BTreeSet<String> = known_atoms().iter().map(|s| s.to_string()).collect();
        assert_eq!(listed.len(), known_atoms().len(), "duplicates in known_atoms");
        assert_eq!(listed, expected);
        for atom in known_atoms() {
            assert!(parse_unit(atom).is_ok(), "{atom}");
        }
    }

    #[test]
    fn units_powers_in_all_spellings() {
        for text in ["m3", "m^3", "m³"] {
            check(text, 1.0, Dimension::VOLUME);
        }
        for text in ["m2", "m^2", "m²"] {
            check(text, 1.0, Dimension::AREA);
        }
        for text in ["m^-1", "m⁻¹"] {
            check(text, 1.0, Dimension::LENGTH.powi(-1));
        }
        for text in ["cm3", "cm^3", "cm³"] {
            check(text, 1e-6, Dimension::VOLUME);
        }
        check("mm2", 1e-6, Dimension::AREA);
        check("cm2", 1e-4, Dimension::AREA);
        check("km^-2", 1e-6, Dimension::AREA.powi(-1));
        check("s⁻²", 1.0, mlt(0, 0, -2));
        check("m⁴", 1.0, mlt(0, 4, 0));
        check("m⁹", 1.0, mlt(0, 9, 0));
        check("m^9", 1.0, mlt(0, 9, 0));
        check("m^-9", 1.0, mlt(0, -9, 0));
        check("s^-1", 1.0, Dimension::FREQUENCY);
        check("deg^1", std::f64::consts::PI / 180.0, Dimension::ANGLE);
        check("%1", 0.01, Dimension::RATIO);
        check("m/s2", 1.0, mlt(0, 1, -2));
        check("mm^-1", 1e3, mlt(0, -1, 0));
    }

    #[test]
    fn units_compound() {
        check("MN/m3", 1e6, Dimension::BED_MODULUS);
        check("kN/m3", 1e3, Dimension::BED_MODULUS);
        check("N/m3", 1.0, Dimension::BED_MODULUS);
        check("kN/mm", 1e6, Dimension::STIFFNESS);
        check("kg/m^3", 1.0, Dimension::DENSITY);
        check("kg/m3", 1.0, Dimension::DENSITY);
        check("kg/m³", 1.0, Dimension::DENSITY);
        check("N/mm3", 1e9, Dimension::BED_MODULUS);
        check("t/m3", 1e3, Dimension::DENSITY);
        check("g/cm3", 1e3, Dimension::DENSITY);
        check("km/s", 1e3, Dimension::VELOCITY);
        check("m/s", 1.0, Dimension::VELOCITY);
        check("N*s/m", 1.0, mlt(1, 0, -1));
        check("MPa", 1e6, Dimension::PRESSURE);
        check("GN/m", 1e9, Dimension::STIFFNESS);
        check("MN/m", 1e6, Dimension::STIFFNESS);
        check("N/m", 1.0, Dimension::STIFFNESS);
        check("N/m^2", 1.0, Dimension::PRESSURE);
        check("kg*m/s2", 1.0, Dimension::FORCE);
        check("kg*m*s^-2", 1.0, Dimension::FORCE);
        check("kg*m^-1*s⁻²", 1.0, Dimension::PRESSURE);
        check("deg/s", std::f64::consts::PI / 180.0, mlt(0, 0, -1).mul(Dimension::ANGLE));
        check("rad/deg", 180.0 / std::f64::consts::PI, Dimension::NONE);
        check("Hz*s", 1.0, Dimension::NONE);
        check("N/kN", 1e-3, Dimension::NONE);
        check("μm/m", 1e-6, Dimension::NONE);
        // Exact values, not only within 1e-15.
        for (text, f) in [
            ("MN/m3", 1e6),
            ("N/mm3", 1e9),
            ("kN/mm", 1e6),
            ("t/m3", 1e3),
            ("g/cm3", 1e3),
            ("km/s", 1e3),
            ("GN/m", 1e9),
            ("MPa", 1e6),
        ] {
            assert_eq!(parse_unit(text).unwrap().factor, f, "{text}");
        }
    }

    #[test]
    fn units_left_to_right() {
        // a/b*c = a·c/b; a/b/c = a/(b·c)
        check("N/m*s", 1.0, mlt(1, 0, -1));
        check("N/m/s", 1.0, mlt(1, 0, -3));
        check("kN/m/mm", 1e6, Dimension::PRESSURE);
        check("kN/m*mm", 1.0, Dimension::FORCE);
    }

    #[test]
    fn units_to_si_is_exact_for_decimal_fractions() {
        let mm = parse_unit("mm").unwrap();
        assert_eq!(mm.to_si(85.0), 0.085);
        assert_eq!(parse_unit("%").unwrap().to_si(15.0), 0.15);
        assert_eq!(parse_unit("MPa").unwrap().to_si(200.0), 200e6);
        assert_eq!(parse_unit("g/cm3").unwrap().to_si(2.1), 2100.0);
        assert!(close(parse_unit("deg").unwrap().to_si(180.0), std::f64::consts::PI));
    }

    #[test]
    fn units_describe_common_dimensions() {
        let cases = [
            (Dimension::PRESSURE, "a pressure"),
            (Dimension::BED_MODULUS, "a stiffness per area"),
            (Dimension::FORCE, "a force"),
            (Dimension::MASS, "a mass"),
            (Dimension::LENGTH, "a length"),
            (Dimension::TIME, "a time"),
            (Dimension::FREQUENCY, "a frequency"),
            (Dimension::DENSITY, "a density"),
            (Dimension::VELOCITY, "a velocity"),
            (Dimension::AREA, "an area"),
            (Dimension::VOLUME, "a volume"),
            (Dimension::STIFFNESS, "a stiffness"),
            (Dimension::ANGLE, "an angle"),
            (Dimension::RATIO, "a ratio"),
            (Dimension::NONE, "a plain number"),
        ];
        for (d, s) in cases {
            assert_eq!(d.describe(), s);
            assert_eq!(d.to_string(), s);
        }
        assert_eq!(mlt(1, -1, -1).describe(), "a quantity of dimension kg·m⁻¹·s⁻¹");
        assert_eq!(mlt(0, 1, -2).describe(), "a quantity of dimension m·s⁻²");
        assert_eq!(Dimension::ANGLE.div(Dimension::TIME).describe(), "a quantity of dimension s⁻¹·rad");
        assert_eq!(parse_unit("MN/m3").unwrap().dim.describe(), "a stiffness per area");
    }

    #[test]
    fn units_dimension_arithmetic() {
        assert_eq!(Dimension::FORCE.div(Dimension::AREA), Dimension::PRESSURE);
        assert_eq!(Dimension::FORCE.div(Dimension::LENGTH), Dimension::STIFFNESS);
        assert_eq!(Dimension::STIFFNESS.div(Dimension::AREA), Dimension::BED_MODULUS);
        assert_eq!(Dimension::MASS.div(Dimension::LENGTH.powi(3)), Dimension::DENSITY);
        assert_eq!(Dimension::PRESSURE.mul(Dimension::AREA), Dimension::FORCE);
        assert_eq!(Dimension::TIME.powi(-1), Dimension::FREQUENCY);
        assert_eq!(Dimension::LENGTH.powi(0), Dimension::NONE);
        assert_eq!(Dimension::default(), Dimension::NONE);
        // Saturates instead of overflowing.
        assert_eq!(Dimension::LENGTH.powi(100).powi(100).length, i8::MAX);
        assert!(Dimension::RATIO.is_dimensionless());
        assert!(!Dimension::AREA.is_dimensionless());
    }

    #[test]
    fn units_example_and_si_units() {
        assert_eq!(Dimension::PRESSURE.example_units(), ["Pa", "kPa", "MPa", "GPa"]);
        assert_eq!(Dimension::BED_MODULUS.example_units(), ["N/m3", "kN/m3", "MN/m3", "N/mm3"]);
        assert_eq!(Dimension::STIFFNESS.example_units(), ["N/m", "kN/mm", "MN/m", "GN/m"]);
        assert_eq!(Dimension::FORCE.example_units(), ["N", "kN", "MN"]);
        assert_eq!(Dimension::MASS.example_units(), ["kg", "t", "g"]);
        assert_eq!(Dimension::LENGTH.example_units(), ["m", "mm", "cm", "km"]);
        assert_eq!(Dimension::DENSITY.example_units(), ["kg/m3", "t/m3", "g/cm3"]);
        assert_eq!(Dimension::VELOCITY.example_units(), ["m/s", "km/s"]);
        assert_eq!(Dimension::FREQUENCY.example_units(), ["Hz"]);
        assert_eq!(Dimension::ANGLE.example_units(), ["deg", "rad", "°"]);
        assert_eq!(Dimension::RATIO.example_units(), ["%"]);
        assert_eq!(Dimension::AREA.example_units(), ["m2", "cm2", "mm2"]);
        assert_eq!(Dimension::TIME.example_units(), ["s", "ms"]);
        assert!(Dimension::NONE.example_units().is_empty());
        assert!(mlt(1, -1, -1).example_units().is_empty());
        // Every example unit parses to its dimension.
        let all = [
            Dimension::PRESSURE,
            Dimension::BED_MODULUS,
            Dimension::STIFFNESS,
            Dimension::FORCE,
            Dimension::MASS,
            Dimension::LENGTH,
            Dimension::DENSITY,
            Dimension::VELOCITY,
            Dimension::FREQUENCY,
            Dimension::ANGLE,
            Dimension::RATIO,
            Dimension::AREA,
            Dimension::TIME,
            Dimension::VOLUME,
            Dimension::NONE,
        ];
        for d in all {
            for u in d.example_units() {
                assert_eq!(parse_unit(u).unwrap().dim, d, "{u}");
            }
            // The SI unit parses back with factor 1 (a ratio's SI unit is "").
            let si = d.si_unit();
            let parsed = parse_unit(&si).unwrap();
            assert_eq!(parsed.factor, 1.0, "{si}");
            if d != Dimension::RATIO {
                assert_eq!(parsed.dim, d, "{si}");
            }
        }
        assert_eq!(Dimension::PRESSURE.si_unit(), "Pa");
        assert_eq!(Dimension::BED_MODULUS.si_unit(), "N/m3");
        assert_eq!(Dimension::MASS.si_unit(), "kg");
        assert_eq!(Dimension::LENGTH.si_unit(), "m");
        assert_eq!(Dimension::ANGLE.si_unit(), "rad");
        assert_eq!(Dimension::RATIO.si_unit(), "");
        assert_eq!(Dimension::NONE.si_unit(), "");
        for d in [mlt(1, 1, -3), mlt(1, -1, -1), mlt(0, -2, -1), mlt(2, 0, 0)] {
            let si = d.si_unit();
            let parsed = parse_unit(&si).unwrap_or_else(|e| panic!("{si}: {e:?}"));
            assert_eq!((parsed.factor, parsed.dim), (1.0, d), "{si}");
        }
        assert_eq!(mlt(1, 1, -3).si_unit(), "kg*m/s3");
        assert_eq!(mlt(0, -2, -1).si_unit(), "m^-2*s^-1");
    }

    #[test]
    fn units_unknown_atoms_with_help() {
        err("xyz", 0, 3, "unknown unit `xyz`", Some("known units are"));
        err("kpa", 0, 3, "unknown unit `kpa`", Some("did you mean `kPa`? units are case-sensitive"));
        err(
            "mpa",
            0,
            3,
            "unknown unit `mpa`",
            Some("did you mean `MPa`? units are case-sensitive: `m` is milli, `M` is mega"),
        );
        err("Kg", 0, 2, "unknown unit `Kg`", Some("did you mean `kg`? units are case-sensitive"));
        err("Kg/m3", 0, 2, "unknown unit `Kg`", Some("did you mean `kg`?"));
        err("kgm3", 0, 4, "unknown unit `kgm3`", Some("did you mean `kg/m3`?"));
        err("kgm^3", 0, 5, "unknown unit `kgm^3`", Some("did you mean `kg/m^3`?"));
        err("MNm3", 0, 4, "unknown unit `MNm3`", Some("did you mean `MN/m3`?"));
        err("Nm", 0, 2, "unknown unit `Nm`", Some("did you mean `N*m`?"));
        err("sec", 0, 3, "unknown unit `sec`", Some("did you mean `s`?"));
        err("m/sec", 2, 3, "unknown unit `sec`", Some("did you mean `s`?"));
        err("hz", 0, 2, "unknown unit `hz`", Some("did you mean `Hz`? units are case-sensitive"));
        err("KN", 0, 2, "unknown unit `KN`", Some("did you mean `kN`?"));
        err("Mpa", 0, 3, "unknown unit `Mpa`", Some("did you mean `MPa`?"));
        err("GHZ", 0, 3, "unknown unit `GHZ`", Some("did you mean `GHz`?"));
        err("Pas", 0, 3, "unknown unit `Pas`", Some("did you mean `Pa*s`?"));
        err("Paa", 0, 3, "unknown unit `Paa`", Some("did you mean `Pa`?"));
        err("rads", 0, 4, "unknown unit `rads`", Some("did you mean `rad`?"));
        err("m⁺", 0, 4, "expected a superscript power after `⁺`", Some("`m⁻¹`"));
        err("degree", 0, 6, "unknown unit `degree`", Some("did you mean `deg`?"));
        err("N·s", 0, 4, "unknown unit `N·s`", Some("join units with `*`"));
        err("x", 0, 1, "unknown unit `x`", Some("known units are"));
        // Spans are bytes: `µ` is two bytes.
        err("µm/xyz", 4, 3, "unknown unit `xyz`", Some("known units are"));
        err("kN/MN/foo2", 6, 3, "unknown unit `foo`", Some("known units are"));
    }

    #[test]
    fn units_suggestions_are_known() {
        for (_, s) in MISSPELLINGS {
            assert!(parse_unit(s).is_ok(), "{s}");
        }
        for (w, _) in MISSPELLINGS {
            assert!(parse_unit(w).is_err(), "{w} is a mis-spelling but parses");
        }
        assert_eq!(suggest("kPA"), Some("kPa"));
        assert_eq!(suggest("qqqq"), None);
        // A swap of two neighbours is one edit, as it is for names (plain
        // Levenshtein made it two, and `MaP` got no suggestion).
        assert_eq!(suggest("MaP"), Some("MPa"));
        assert_eq!(suggest("kzH"), Some("kHz"));
    }

    #[test]
    fn units_empty_atoms() {
        err("N/", 1, 1, "expected a unit after `/`", None);
        err("m//s", 1, 1, "expected a unit after `/`", None);
        err("m*", 1, 1, "expected a unit after `*`", None);
        err("m/*s", 1, 1, "expected a unit after `/`", None);
        err("m*/s", 1, 1, "expected a unit after `*`", None);
        err("*m", 0, 1, "expected a unit before `*`", None);
        err("/s", 0, 1, "expected a unit before `/`", None);
        err("3", 0, 1, "expected a unit, found `3`", Some("a unit is a name"));
        err("N/^2", 2, 2, "expected a unit, found `^2`", Some("a unit is a name"));
    }

    #[test]
    fn units_bad_powers() {
        err("m^", 0, 2, "expected an integer power after `^`", Some("`m^3`"));
        err("m^x", 0, 3, "expected an integer power after `^`", Some("`m^3`"));
        err("kg/m^", 3, 2, "expected an integer power after `^`", Some("`m^3`"));
        err("m^-", 0, 3, "expected an integer power after `^`", Some("`m^-1`"));
        err("m^999", 0, 5, "power `999` is out of range", Some("from -9 to 9"));
        err("m^-10", 0, 5, "power `-10` is out of range", Some("from -9 to 9"));
        err("m10", 0, 3, "power `10` is out of range", Some("from -9 to 9"));
        err("m^99999999999999", 0, 16, "power `99999999999999` is out of range", Some("-9"));
        err("m¹⁰", 0, 6, "power `10` is out of range", Some("-9"));
        err("m^0", 0, 3, "power 0 in unit `m^0`", Some("leave the unit out"));
        err("m-1", 0, 3, "unexpected `-` in unit `m-1`", Some("`m^-1`"));
        err("m⁻", 0, 4, "expected a superscript power after `⁻`", Some("`m⁻¹`"));
        err("m3x", 0, 3, "unexpected `x` after the power in unit `m3x`", Some("join units"));
        err("m^3³", 0, 5, "unexpected `³` after the power in unit `m^3³`", Some("join units"));
        err("%2", 0, 2, "`%` cannot be raised to a power", Some("no power"));
        err("deg^2", 0, 5, "`deg` cannot be raised to a power", Some("no power"));
        err("N/°²", 2, 4, "`°` cannot be raised to a power", Some("no power"));
        err("deg^-1", 0, 6, "`deg` cannot be raised to a power", Some("no power"));
        // Powers too large for the dimension exponents overall.
        let many = ["Pa9"; 8].join("*");
        let e = parse_unit(&many).expect_err("overflow");
        assert_eq!(e.message, "the powers of this unit are too large");
        assert_eq!((e.offset, e.len), (28, 3));
    }

    #[test]
    fn units_prefix_errors() {
        err("mt", 0, 2, "`t` takes no prefix `m`", Some("only the prefixes `k`, `M` and `G`"));
        err("krad", 0, 4, "`rad` takes no prefix `k`", Some("only the prefixes `n`"));
        err("k%", 0, 2, "`%` takes no prefix `k`", Some("no prefix"));
        err("m/mdeg", 2, 4, "`deg` takes no prefix `m`", Some("no prefix"));
    }

    #[test]
    fn units_pow10() {
        assert_eq!(pow10(-3), 1e-3);
        assert_eq!(pow10(22), 1e22);
        assert_eq!(pow10(-30), 1e-30);
        assert_eq!(pow10(30), 1e30);
    }
}
