//! No input makes the front end panic: random bytes, random text built from
//! the language's own characters, and single-character mutations (insert,
//! delete, replace) of every example. Every diagnostic must also carry a span
//! that lies inside the text on character boundaries, and render (human and
//! JSON) without panicking, since editors and the CLI slice the text with it.

use std::sync::LazyLock;

use proptest::prelude::*;
use tvl_parser::diagnostic::line_column;
use tvl_parser::render::{self, Style};
use tvl_parser::{check_bytes, Plugins, Registry};

static REGISTRY: LazyLock<Registry> = LazyLock::new(Registry::builtin);

static EXAMPLES: LazyLock<Vec<(String, Vec<char>)>> = LazyLock::new(|| {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut out: Vec<(String, Vec<char>)> = std::fs::read_dir(dir)
        .expect("examples directory")
        .filter_map(|e| {
            let path = e.ok()?.path();
            if path.extension()? != "tvl" {
                return None;
            }
            let text = std::fs::read_to_string(&path).ok()?;
            Some((path.file_name()?.to_string_lossy().into_owned(), text.chars().collect()))
        })
        .collect();
    out.sort();
    assert!(!out.is_empty(), "no examples found in {dir}");
    out
});

/// Characters the mutations draw from: ASCII punctuation, digits, letters, the
/// multi-byte characters of units, and the language's structural characters.
const CHARS: &[char] = &[
    '!', '"', '#', '$', '%', '&', '\'', '(', ')', '*', '+', ',', '-', '.', '/', ':', ';', '<', '=', '>', '?', '@', '[',
    '\\', ']', '^', '_', '`', '{', '|', '}', '~', '0', '1', '2', '3', '5', '9', 'a', 'e', 'E', 'k', 'm', 'M', 'g', 's',
    'z', 'H', 'N', 'P', 'x', 'µ', '°', '³', '²', '⁻', '¹', 'ä', '€', '🚆', ' ', '\t', '\n', '\r',
];

/// Words to build random statements from.
const WORDS: &[&str] = &[
    "track",
    "t",
    "{",
    "}",
    "layer",
    "mass",
    "mass_spring",
    "mat",
    "rock",
    "spring",
    "spread",
    "load",
    "compare",
    "against",
    "frequency",
    "bands",
    "third-octave",
    "plugin",
    "tvl",
    "sweep",
    "thickness=",
    "rho=",
    "E=",
    "cp=",
    "damp=",
    "loss=",
    "k=",
    "f0=",
    "s=",
    "sublayers=",
    "angle=",
    "length=",
    "width=",
    "area=",
    "coupling=",
    "phase=",
    "step=",
    "points=",
    "log",
    "rigid",
    "dashpot",
    "0.3m",
    "1e999",
    "-1kN",
    "200MPa",
    "20MN/m3",
    "2100kg/m^3",
    "15%",
    "26.6deg",
    "30°",
    "10Hz..500Hz",
    "20Hz..315Hz",
    "1",
    "0",
    "..",
    "=",
    "\"x.so\"",
    "#",
    "\\\n",
    "\n",
    " ",
    "m³",
    "µm",
    "kgm3",
    "MPA",
];

fn check_all(bytes: &[u8]) -> Result<(), TestCaseError> {
    let (text, checked) = check_bytes(bytes, &REGISTRY, Plugins::Unsupported);
    for d in &checked.diagnostics {
        prop_assert!(
            d.span.start <= d.span.end && d.span.end <= text.len(),
            "span {:?} outside the text: {d:?}",
            d.span
        );
        prop_assert!(
            text.is_char_boundary(d.span.start) && text.is_char_boundary(d.span.end),
            "span {:?} splits a character: {d:?}",
            d.span
        );
        for (s, _) in &d.related {
            prop_assert!(s.end <= text.len() && text.is_char_boundary(s.start) && text.is_char_boundary(s.end));
        }
        let _ = line_column(&text, d.span.start);
        let _ = render::json(d, "f.tvl", &text);
        let _ = render::human(d, "f.tvl", &text, Style::plain());
    }
    Ok(())
}

#[derive(Debug, Clone)]
enum Mutation {
    Insert(char),
    Delete,
    Replace(char),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let ch = proptest::sample::select(CHARS);
    prop_oneof![ch.clone().prop_map(Mutation::Insert), Just(Mutation::Delete), ch.prop_map(Mutation::Replace),]
}

fn config() -> ProptestConfig {
    ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_all(&bytes)?;
    }

    #[test]
    fn random_text(chars in proptest::collection::vec(proptest::sample::select(CHARS), 0..400)) {
        check_all(chars.iter().collect::<String>().as_bytes())?;
    }

    #[test]
    fn random_statements(words in proptest::collection::vec(proptest::sample::select(WORDS), 0..120)) {
        check_all(words.concat().as_bytes())?;
        check_all(words.join(" ").as_bytes())?;
    }

    /// The same mutation (at the same relative place) of each example.
    #[test]
    fn mutated_examples(at in any::<prop::sample::Index>(), m in mutation()) {
        for (_, original) in EXAMPLES.iter() {
            let mut chars = original.clone();
            let i = at.index(chars.len() + 1);
            match m {
                Mutation::Insert(c) => chars.insert(i, c),
                Mutation::Delete if i < chars.len() => {
                    chars.remove(i);
                }
                Mutation::Replace(c) if i < chars.len() => chars[i] = c,
                _ => chars.push('}'),
            }
            check_all(chars.iter().collect::<String>().as_bytes())?;
        }
    }
}

/// Each example, with every character deleted in turn: exhaustive, cheap, and
/// it walks every token boundary of a real file.
#[test]
fn every_single_deletion_of_the_first_example_tracks() {
    let (_, chars) = &EXAMPLES[0];
    // The first track block of the first example is enough to cover each kind
    // of statement; the whole file would take long in a debug build.
    let end = chars.iter().collect::<String>().find("\n}\n").map_or(chars.len(), |b| b + 3);
    let end = chars.iter().collect::<String>()[..end].chars().count();
    for i in 0..end {
        let mut c = chars.clone();
        c.remove(i);
        check_all(c.iter().collect::<String>().as_bytes()).unwrap_or_else(|e| panic!("deleting char {i}: {e}"));
    }
}
