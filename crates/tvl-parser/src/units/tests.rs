//! Unit parsing: every atom, prefix and power spelling, compound units,
//! dimensions in messages, and the errors and suggestions for bad units.

use super::atoms::{pow10, prefix_allowed, BASES, PREFIXES};
use super::dimension::mlt;
use super::spelling::MISSPELLINGS;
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

const PREFIX_VALUES: &[(&str, f64)] =
    &[("n", 1e-9), ("µ", 1e-6), ("μ", 1e-6), ("u", 1e-6), ("m", 1e-3), ("c", 1e-2), ("k", 1e3), ("M", 1e6), ("G", 1e9)];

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
            err(&text, 0, text.len(), &format!("`{base}` takes no prefix `{p}`"), Some("take no prefix and no power"));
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
