//! The one number formatter of every output of `tvl`: table cells, CSV
//! fields, messages on standard error and the tick labels of the figures all
//! write their numbers through the named styles here, so that the same
//! quantity reads the same everywhere (docs/outputs.md, "Where each output
//! lives").
//!
//! | style | for | example |
//! |---|---|---|
//! | [`hz`] | a frequency or a band's nominal label, in text | `31.5`, `3.15`, `20` |
//! | [`db`] | a level or an insertion loss in a table cell | `62.07`, `-3.40` |
//! | [`level`] | one level in a sentence (a limit, a total) | `32.0` |
//! | [`signed`] | a margin, with its sign | `+1.4`, `-0.3` |
//! | [`fixed`] | a ratio or a percentage with a fixed number of decimals | `0.1523` |
//! | [`exact`], [`exact_sci`] | CSV: the shortest text that reads back as the same `f64` | `62.0712`, `1.5e-7` |
//! | [`sci`] | a magnitude in a message, in powers of ten | `3.2e17` |
//! | [`value`] | a parameter value as the user reads it back | `0.25`, `2.5e8` |
//! | [`money`] | a cost, to the cent below 100 | `47.25`, `438` |
//! | [`tick_frequency`], [`tick_decade`], [`tick_linear`] | the tick labels of the figures | `20`, `10⁻³`, `2.5` |
//!
//! JSON numbers are not text and do not pass here: serde writes them as the
//! shortest round-trip form, which is [`exact`].

/// Trailing zeros (and a trailing point) of a fixed-point number removed.
fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A frequency, Hz, in text: at most six decimals, trailing zeros dropped
/// (`20`, `31.5`, `3.15`, `0.125`). Band labels use it too, so a band is
/// named the same in the table, the CSV headers and the messages.
pub fn hz(f: f64) -> String {
    trim(format!("{f:.6}"))
}

/// A level or an insertion loss in a table cell, dB: two decimals.
pub fn db(x: f64) -> String {
    fixed(x, 2)
}

/// One level in a sentence (a limit, a room total in dB(A)): one decimal.
pub fn level(x: f64) -> String {
    fixed(x, 1)
}

/// A margin in dB: one decimal and always a sign (`+1.4`, `-0.3`).
pub fn signed(x: f64) -> String {
    format!("{x:+.1}")
}

/// A number with `decimals` decimals (ratios, percentages, depths).
pub fn fixed(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$}")
}

/// CSV: the shortest text that reads back as the same `f64` (`62.0712…`,
/// `NaN`, `inf`), in plain notation.
pub fn exact(x: f64) -> String {
    x.to_string()
}

/// CSV: the shortest round-trip text in exponent notation (`1.5e-7`), for
/// node values that span many decades.
pub fn exact_sci(x: f64) -> String {
    format!("{x:e}")
}

/// A magnitude in a message, with `digits` decimals of the mantissa (`3.2e17`).
pub fn sci(x: f64, digits: usize) -> String {
    format!("{x:.digits$e}")
}

/// A parameter value as a person reads it back (a swept value in the unit
/// the file wrote it in): four decimals with trailing zeros dropped, or four
/// decimals of a mantissa outside 0.001 … 1e6.
pub fn value(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        sci(v, 4)
    } else {
        trim(format!("{v:.4}"))
    }
}

/// A cost for people: with its cents below 100 or when it has cents
/// (`47.25`, `0.30`, `438.50`), without them for whole amounts from 100 on
/// (`438`). Costs are compared and rounded as [`crate::cost::key`] says.
pub fn money(cost: f64) -> String {
    let k = crate::cost::key(cost);
    if !k.is_finite() {
        return exact(k);
    }
    let whole = k.abs() >= crate::cost::CENTS_BELOW || (k * 100.0).round() % 100.0 == 0.0;
    if k.abs() < 100.0 || !whole {
        fixed(k, 2)
    } else {
        fixed(k, 0)
    }
}

/// A tick of a log frequency axis given as log10 of the frequency: 1, 2, 5,
/// 10, 20, 0.5 … (about four significant digits, trailing zeros dropped).
pub fn tick_frequency(log_f: f64) -> String {
    let f = 10f64.powf(log_f);
    let digits = (3 - f.log10().floor() as i32).max(0) as usize;
    trim(format!("{f:.digits$}"))
}

/// A tick of a log axis given as the exponent: 10^k with a superscript
/// exponent, or m×10^k between decades (`10⁻³`, `2×10⁻³`, `1`, `5`).
pub fn tick_decade(e: f64) -> String {
    let k = e.floor() as i32;
    let m = 10f64.powf(e - k as f64).round() as i32;
    let (k, m) = if m >= 10 { (k + 1, 1) } else { (k, m) };
    let power = match k {
        0 => String::new(),
        1 => "10".into(),
        _ => format!("10{}", superscript(k)),
    };
    match (m, power.is_empty()) {
        (1, true) => "1".into(),
        (1, false) => power,
        (m, true) => m.to_string(),
        (m, false) => format!("{m}×{power}"),
    }
}

/// An integer in superscript digits (`-3` → `⁻³`).
fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// A tick of a linear axis: at most three decimals, trailing zeros dropped,
/// never `-0`.
pub fn tick_linear(y: f64) -> String {
    let s = trim(format!("{y:.3}"));
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_and_band_labels() {
        assert_eq!(hz(20.0), "20");
        assert_eq!(hz(31.5), "31.5");
        assert_eq!(hz(3.15), "3.15");
        assert_eq!(hz(0.125), "0.125");
        assert_eq!(hz(1000.0), "1000");
        assert_eq!(hz(12.3456789), "12.345679");
    }

    #[test]
    fn table_and_sentence_levels() {
        assert_eq!(db(62.0712), "62.07");
        assert_eq!(db(-3.4), "-3.40");
        assert_eq!(db(f64::NAN), "NaN");
        assert_eq!(db(f64::NEG_INFINITY), "-inf");
        assert_eq!(format!("{:>8}", db(1.0)), format!("{:>8.2}", 1.0));
        assert_eq!(level(32.0), "32.0");
        assert_eq!(signed(1.44), "+1.4");
        assert_eq!(signed(-0.3), "-0.3");
    }

    #[test]
    fn csv_fields_read_back_exactly() {
        for x in [62.071_234_567_890_12, 1.5e-7, -3.0, 1e300, 0.1 + 0.2] {
            assert_eq!(exact(x).parse::<f64>().unwrap(), x);
            assert_eq!(exact_sci(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(exact_sci(1.5e-7), "1.5e-7");
        assert_eq!(exact(31.5), "31.5");
    }

    #[test]
    fn messages_and_values() {
        assert_eq!(sci(3.21e17, 1), "3.2e17");
        assert_eq!(value(0.25), "0.25");
        assert_eq!(value(40.0), "40");
        assert_eq!(value(2.5e8), "2.5000e8");
        assert_eq!(value(0.0), "0");
    }

    #[test]
    fn costs_print_with_cents_below_100() {
        assert_eq!(money(47.25), "47.25");
        assert_eq!(money(47.25000000000001), "47.25");
        assert_eq!(money(0.1 + 0.2), "0.30");
        assert_eq!(money(47.0), "47.00");
        assert_eq!(money(438.0), "438");
        assert_eq!(money(438.5), "438.50");
        assert_eq!(money(1e8 + 0.25), "100000000");
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_decade(-3.0), "10⁻³");
        assert_eq!(tick_decade(0.0), "1");
        assert_eq!(tick_decade(1.0), "10");
        assert_eq!(tick_decade(2.0), "10²");
        assert_eq!(tick_decade(2f64.log10() - 3.0), "2×10⁻³");
        assert_eq!(tick_decade(5f64.log10()), "5");
        assert_eq!(tick_frequency(2f64.log10()), "2");
        assert_eq!(tick_frequency(0.5f64.log10()), "0.5");
        assert_eq!(tick_frequency(500f64.log10()), "500");
        assert_eq!(tick_linear(-0.0001), "0");
        assert_eq!(tick_linear(2.5), "2.5");
        assert_eq!(tick_linear(-10.0), "-10");
    }
}
