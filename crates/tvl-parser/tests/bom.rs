//! A byte-order mark at the start of a file (some Windows editors write one)
//! is not part of the first statement: the file checks and formats as without
//! it, and spans still point at the right bytes of the file as written.

use tvl_parser::format::format;
use tvl_parser::{check, Plugins, Registry};

const TEXT: &str = "track t {\n  mass m mass=300kg\n  spread angle=26.6deg area=0.78m2\n  \
    layer ballast thickness=0.3m rho=1900kg/m3 E=100MPa damp=5%\n  rock floor rho=2700kg/m3 cp=5000m/s\n  \
    load m 1kN\n}\n";

#[test]
fn a_byte_order_mark_is_not_part_of_the_first_statement() {
    let registry = Registry::builtin();
    let plain = check(TEXT, &registry, Plugins::Unsupported);
    let marked_text = format!("\u{feff}{TEXT}");
    let marked = check(&marked_text, &registry, Plugins::Unsupported);
    assert!(!plain.has_errors() && !marked.has_errors(), "{:?}", marked.diagnostics);
    assert_eq!(plain.model.unwrap().tracks[0].nodes, marked.model.unwrap().tracks[0].nodes);
    assert_eq!(format(&marked_text, &registry).unwrap(), format(TEXT, &registry).unwrap());

    // An error on the first line: its span covers the bytes of the bad value.
    let bad = "\u{feff}track t {\n  mass m mass=-1kg\n}\n";
    let c = check(bad, &registry, Plugins::Unsupported);
    let d = c.diagnostics.iter().find(|d| d.is_error()).expect("the negative mass is an error");
    assert_eq!(&bad[d.span.start..d.span.end], "-1kg");
    assert_eq!(c.diagnostics.iter().filter(|d| d.is_error()).count(), 1, "{:?}", c.diagnostics);
}
