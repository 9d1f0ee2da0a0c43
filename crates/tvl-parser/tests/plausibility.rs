//! Typical ranges (`tvl::warning::implausible`): every built-in parameter has
//! one whose default lies inside it; values a user plausibly mistypes warn at
//! their line with the unit that was meant; the examples do not warn.

use tvl_parser::diagnostic::line_column;
use tvl_parser::registry::{self, KindSchema, ParamType};
use tvl_parser::{check, Code, Plugins, Registry};

/// Every schema of the built-in statements whose values are quantities.
fn schemas() -> Vec<KindSchema> {
    let r = Registry::builtin();
    let mut v: Vec<KindSchema> = r.kinds().cloned().collect();
    v.extend([r.spread_schema().clone(), r.load_schema().clone(), r.frequency_schema().clone()]);
    v.push(registry::roughness_schema());
    v
}

#[test]
fn every_builtin_parameter_has_a_typical_range_holding_its_default() {
    let mut n = 0;
    for k in schemas() {
        for p in &k.params {
            if matches!(p.ty, ParamType::Choice(_) | ParamType::Table) {
                assert!(p.typical.is_none(), "{}.{}: a word or a table has no range", k.name, p.name);
                continue;
            }
            let t = p.typical.as_ref().unwrap_or_else(|| panic!("{}.{} has no typical range", k.name, p.name));
            assert!(t.lo <= t.hi && t.lo.is_finite() && t.hi.is_finite(), "{}.{}", k.name, p.name);
            assert!(!t.source.is_empty(), "{}.{}: no source", k.name, p.name);
            // The typical range lies within the allowed one.
            if let Some(b) = p.min {
                assert!(t.lo >= b.value, "{}.{}: typical below the allowed minimum", k.name, p.name);
            }
            if let Some(b) = p.max {
                assert!(t.hi <= b.value, "{}.{}: typical above the allowed maximum", k.name, p.name);
            }
            if let Some(d) = p.default {
                assert!(t.contains(d), "{}.{}: default {d} outside {}", k.name, p.name, t.range_text());
            }
            n += 1;
        }
    }
    assert!(n > 30, "only {n} parameters");
}

const BASE: &str = "\
track t {
  mass_spring wagon    mass=22500kg k=8MN/m   damp=10%
  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=200MPa damp=15%
  mat   mat     thickness=40mm s=20MN/m3 damp=15%
  rock floor rho=2700kg/m3 cp=5000m/s
  load unsprung 1kN
}
";

/// (what the base file has, what a user wrote instead, the line, what the help must name).
const MISTAKES: &[(&str, &str, usize, &str)] = &[
    ("s=20MN/m3", "s=0.02", 6, "0.02N/mm3"),
    ("s=20MN/m3", "s=20", 6, "20MN/m3"),
    ("s=20MN/m3", "s=0.02MN/m3", 6, "0.02N/mm3"),
    ("s=20MN/m3", "s=20N/mm3", 6, "20MN/m3"),
    ("s=20MN/m3", "s=20kN/m3", 6, "20MN/m3"),
    ("thickness=40mm", "thickness=25", 6, "25mm"),
    ("thickness=40mm", "thickness=40m", 6, "40mm"),
    ("thickness=40mm", "thickness=4cm", 0, ""),
    ("thickness=0.6m", "thickness=600", 5, "600mm"),
    ("thickness=0.6m", "thickness=600m", 5, "600mm"),
    ("E=200MPa", "E=200", 5, "200MPa"),
    ("E=200MPa", "E=200kPa", 5, "200MPa"),
    ("E=200MPa", "E=200GPa", 5, "200MPa"),
    ("rho=2100kg/m3", "rho=2.1", 5, "2.1t/m3"),
    ("rho=2700kg/m3", "rho=2.7", 7, "2.7t/m3"),
    ("rho=2700kg/m3", "rho=2.7kg/m3", 7, "2.7t/m3"),
    ("cp=5000m/s", "cp=5", 7, "5km/s"),
    ("k=395GN/m", "k=395", 3, "395MN/m"),
    ("k=8MN/m", "k=8", 2, "8MN/m"),
    ("length=2.6m", "length=2600", 4, "2600mm"),
    ("width=0.3m", "width=300", 4, "300mm"),
    ("mass=1500kg", "mass=1.5", 3, "1.5t"),
    ("damp=15%", "loss=1.5", 5, "1.5%"),
    ("load unsprung 1kN", "load unsprung 1kN phase=90", 8, "90deg"),
    // Each value is fine, the pair is not: the wagon is lighter than its axle.
    ("mass=22500kg", "mass=22.5", 2, "t"),
];

#[test]
fn mistyped_values_warn_at_their_line_naming_the_unit_meant() {
    let r = Registry::builtin();
    let clean = check(BASE, &r, Plugins::Unsupported);
    assert!(clean.diagnostics.is_empty(), "{:#?}", clean.diagnostics);
    for &(from, to, line, unit) in MISTAKES {
        assert!(BASE.contains(from), "{from}");
        let text = BASE.replacen(from, to, 1);
        let c = check(&text, &r, Plugins::Unsupported);
        assert!(!c.has_errors(), "{to}: {:#?}", c.diagnostics);
        let warns: Vec<_> = c.diagnostics.iter().filter(|d| d.code == Code::WarnImplausible).collect();
        if line == 0 {
            assert!(warns.is_empty(), "{to} is plausible: {warns:#?}");
            continue;
        }
        assert_eq!(warns.len(), 1, "{to}: {:#?}", c.diagnostics);
        let d = warns[0];
        assert_eq!(line_column(&text, d.span.start).0, line, "{to}: {d:#?}");
        let help = d.help.as_deref().unwrap_or("");
        assert!(help.contains(unit), "{to}: the help should name `{unit}`: {help}");
    }
}

#[test]
fn the_range_is_named_in_the_usual_unit() {
    let text = BASE.replacen("s=20MN/m3", "s=0.02", 1);
    let c = check(&text, &Registry::builtin(), Plugins::Unsupported);
    let d = &c.diagnostics[0];
    assert_eq!(d.code.as_str(), "tvl::warning::implausible");
    assert!(d.message.contains("2–500 MN/m3"), "{}", d.message);
    let d = &check(&BASE.replacen("thickness=40mm", "thickness=40m", 1), &Registry::builtin(), Plugins::Unsupported)
        .diagnostics[0];
    assert!(d.message.contains("5–200 mm") && d.message.contains("40000 mm"), "{}", d.message);
}

#[test]
fn derived_checks_speak_only_when_every_value_is_plausible() {
    let r = Registry::builtin();
    // 25 m of mat: the value warns; the depth and footprint it causes do not repeat it.
    let c = check(&BASE.replacen("thickness=40mm", "thickness=25", 1), &r, Plugins::Unsupported);
    assert_eq!(c.diagnostics.len(), 1, "{:#?}", c.diagnostics);
    // Five plausible 4.5 m fills: the chain is too deep.
    let fills = "  layer f1 thickness=4.5m rho=1900kg/m3 E=100MPa\n".repeat(5);
    let deep = BASE.replacen("  rock", &format!("{fills}  rock"), 1);
    let c = check(&deep, &r, Plugins::Unsupported);
    assert!(c.has_errors(), "duplicate names are an error");
    let fills: String =
        (1..=5).map(|i| format!("  layer f{i} thickness=4.5m rho=1900kg/m3 E=100MPa damp=15%\n")).collect();
    let deep = BASE.replacen("  rock", &format!("{fills}  rock"), 1);
    let c = check(&deep, &r, Plugins::Unsupported);
    let w: Vec<_> = c.diagnostics.iter().filter(|d| d.code == Code::WarnImplausible).collect();
    assert_eq!(w.len(), 1, "{:#?}", c.diagnostics);
    assert!(w[0].message.contains("23.14 m") && w[0].message.contains("20 m"), "{}", w[0].message);
    // Four fills, 18.6 m deep: plausible depth, but the footprint is 21 m wide.
    let fills: String =
        (1..=4).map(|i| format!("  layer f{i} thickness=4.5m rho=1900kg/m3 E=100MPa damp=15%\n")).collect();
    let wide = BASE.replacen("  rock", &format!("{fills}  rock"), 1);
    let c = check(&wide, &r, Plugins::Unsupported);
    let w: Vec<_> = c.diagnostics.iter().filter(|d| d.code == Code::WarnImplausible).collect();
    assert_eq!(w.len(), 1, "{:#?}", c.diagnostics);
    assert!(w[0].message.contains("footprint"), "{}", w[0].message);
    assert_eq!(line_column(&wide, w[0].span.start).0, 4, "at the `spread`");
}

/// No example warns of an implausible value; the only warnings in examples/
/// are the paper's own nearly massless ballast (Fig. 6), on purpose.
#[test]
fn examples_are_free_of_implausible_values() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut n = 0;
    for dir in [root.clone(), root.join("tutorial")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "tvl") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let c = tvl_parser::check_in(&text, &Registry::builtin(), Plugins::Unsupported, Some(&dir));
            for d in c.diagnostics.iter().filter(|d| !d.is_error()) {
                assert_eq!(d.code, Code::WarnNearlyMassless, "{}: {d:#?}", path.display());
            }
            n += 1;
        }
    }
    assert!(n >= 10, "{n} examples");
}

/// docs/language.md lists every typical range and its source, as the registry
/// has them: the table between the markers is this test's output.
#[test]
fn the_typical_ranges_are_documented_as_the_registry_has_them() {
    let mut table = String::from("| parameter | typical range | source |\n|---|---|---|\n");
    for k in schemas() {
        for p in &k.params {
            if let Some(t) = &p.typical {
                table.push_str(&format!("| `{}` `{}` | {} | {} |\n", k.name, p.name, t.range_text(), t.source));
            }
        }
    }
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/language.md")).unwrap();
    let start = "<!-- typical ranges: generated by crates/tvl-parser/tests/plausibility.rs -->\n";
    let end = "<!-- end of typical ranges -->";
    let found = doc.split_once(start).and_then(|(_, rest)| rest.split_once(end)).map(|(t, _)| t);
    assert_eq!(found, Some(table.as_str()), "docs/language.md should hold, between the markers:\n{table}");
}

#[test]
fn many_implausible_values_are_reported_up_to_a_bound() {
    let slices: String = (0..500).map(|i| format!("  layer l{i} thickness=1mm rho=1800kg/m3 E=150MPa\n")).collect();
    let text = BASE.replacen("  rock", &format!("{slices}  rock"), 1);
    let c = check(&text, &Registry::builtin(), Plugins::Unsupported);
    let n = c.diagnostics.iter().filter(|d| d.code == Code::WarnImplausible).count();
    assert_eq!(n, 21, "20 values and one `and more`");
    assert!(c.diagnostics.last().unwrap().message.contains("only the first 20"));
}
