//! The formatter over every example and every fixture without syntax errors:
//! formatting twice changes nothing, the checked model is the same before and
//! after, and so are the diagnostics. The formatted examples are snapshots.

use std::path::{Path, PathBuf};

use tvl_parser::format::format;
use tvl_parser::ir::{Model, SourceId};
use tvl_parser::{check, syntax, Plugins, Registry};

fn tvl_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tvl"))
        .collect();
    files.sort();
    files
}

fn examples() -> Vec<PathBuf> {
    tvl_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples"))
}

fn fixtures() -> Vec<PathBuf> {
    tvl_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures"))
}

/// Source ids number statements in the order they are checked; blank them so
/// two models of the same meaning compare equal.
fn normalised(mut m: Model) -> Model {
    let none = SourceId(0);
    for t in &mut m.tracks {
        t.source = none;
        if let Some(s) = &mut t.spread {
            s.source = none;
        }
        for c in &mut t.components {
            c.source = none;
        }
        for l in &mut t.loads {
            l.source = none;
        }
    }
    for c in &mut m.comparisons {
        c.source = none;
    }
    m
}

/// What a check says, without places: (code, message), sorted.
fn findings(source: &str) -> (Option<Model>, Vec<(String, String)>) {
    let checked = check(source, &Registry::builtin(), Plugins::Skip { reason: "not in tests" });
    let mut d: Vec<(String, String)> =
        checked.diagnostics.iter().map(|d| (d.code.as_str().to_string(), d.message.clone())).collect();
    d.sort();
    (checked.model.map(normalised), d)
}

const VERSION_NOT_FIRST: &str = "the `tvl` version line must be the first statement";

/// Returns how many files were checked.
fn check_files(files: &[PathBuf]) -> usize {
    let registry = Registry::builtin();
    let mut n = 0;
    for path in files {
        let name = path.display();
        let Ok(text) = String::from_utf8(std::fs::read(path).unwrap()) else {
            continue;
        };
        if !syntax::parse(&text).1.is_empty() {
            assert!(format(&text, &registry).is_err(), "{name}: formatted despite syntax errors");
            continue;
        }
        let once = format(&text, &registry).unwrap_or_else(|d| panic!("{name}: {d:#?}"));
        let twice = format(&once, &registry).unwrap_or_else(|d| panic!("{name} formatted: {d:#?}"));
        assert_eq!(twice, once, "{name}: formatting is not idempotent");
        assert!(syntax::parse(&once).1.is_empty(), "{name}: the formatted text has syntax errors:\n{once}");

        let (model, mut diags) = findings(&text);
        let (fmodel, fdiags) = findings(&once);
        // The one fix the formatter makes: it moves a misplaced `tvl` line up.
        let moved = diags.iter().any(|(_, m)| m == VERSION_NOT_FIRST);
        diags.retain(|(_, m)| m != VERSION_NOT_FIRST);
        assert_eq!(fdiags, diags, "{name}: the diagnostics changed:\n{once}");
        if !moved || diags.iter().any(|(c, _)| !c.starts_with("tvl::warning::")) {
            assert_eq!(fmodel, model, "{name}: the checked model changed:\n{once}");
        } else {
            assert!(fmodel.is_some(), "{name}: moving the version line up should leave a valid model");
        }
        n += 1;
    }
    n
}

#[test]
fn examples_are_idempotent_and_keep_their_meaning() {
    let files = examples();
    assert!(files.len() >= 4);
    assert_eq!(check_files(&files), files.len(), "every example formats");
}

#[test]
fn fixtures_are_idempotent_and_keep_their_meaning() {
    let n = check_files(&fixtures());
    assert!(n >= 50, "only {n} fixtures were formatted");
}

#[test]
fn formatted_examples() {
    for path in examples() {
        let text = std::fs::read_to_string(&path).unwrap();
        let out = format(&text, &Registry::builtin()).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        insta::assert_snapshot!(format!("formatted-{name}"), out);
    }
}

#[test]
fn a_misplaced_version_line_moves_up_and_its_error_goes() {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/structure-version-not-first.tvl"),
    )
    .unwrap();
    let out = format(&src, &Registry::builtin()).unwrap();
    assert!(out.starts_with("tvl 1\nfrequency "), "{out}");
}

// ---------------------------------------------------------------------------
// Properties over generated text.

mod generated {
    use super::*;
    use proptest::prelude::*;

    /// Format and compare what the check says before and after.
    fn keeps_meaning(text: &str) -> Result<(), TestCaseError> {
        if !syntax::parse(text).1.is_empty() {
            prop_assert!(format(text, &Registry::builtin()).is_err());
            return Ok(());
        }
        let once = format(text, &Registry::builtin()).map_err(|d| TestCaseError::fail(format!("{d:?}")))?;
        let twice = format(&once, &Registry::builtin()).map_err(|d| TestCaseError::fail(format!("{d:?}")))?;
        prop_assert_eq!(&twice, &once, "not idempotent; input:\n{}", text);
        let (model, mut diags) = findings(text);
        let (fmodel, fdiags) = findings(&once);
        let moved = diags.iter().any(|(_, m)| m == VERSION_NOT_FIRST);
        diags.retain(|(_, m)| m != VERSION_NOT_FIRST);
        prop_assert_eq!(fdiags, diags, "diagnostics changed; input:\n{}\nformatted:\n{}", text, once);
        if !moved {
            prop_assert_eq!(fmodel, model, "model changed; input:\n{}\nformatted:\n{}", text, once);
        }
        Ok(())
    }

    /// A small deterministic generator of layouts, driven by proptest's seeds.
    struct Gen(u64);

    impl Gen {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
            xs[(self.next() % xs.len() as u64) as usize]
        }
        fn chance(&mut self, in_ten: u64) -> bool {
            self.next() % 10 < in_ten
        }
        /// White space between two words: spaces, a tab, or a continuation.
        fn gap(&mut self) -> &'static str {
            ["  ", " ", "\t", " \\\n    ", "   "][(self.next() % 5) as usize]
        }
        fn words(&mut self, words: &[&str]) -> String {
            let mut s = String::new();
            for (i, w) in words.iter().enumerate() {
                if i > 0 {
                    s.push_str(self.gap());
                }
                s.push_str(w);
            }
            s
        }
        fn shuffled<'a>(&mut self, xs: &[&'a str]) -> Vec<&'a str> {
            let mut v = xs.to_vec();
            for i in (1..v.len()).rev() {
                let j = (self.next() % (i as u64 + 1)) as usize;
                v.swap(i, j);
            }
            v
        }
        fn line(&mut self, indent: &str, words: &[&str], out: &mut String) {
            if self.chance(2) {
                out.push_str(indent);
                out.push_str(self.pick(&["# a note", "#", "# ünïcode °", "## two"]));
                out.push('\n');
            }
            if self.chance(2) {
                out.push('\n');
            }
            out.push_str(indent);
            out.push_str(&self.words(words));
            if self.chance(3) {
                out.push_str(self.pick(&[" # trailing", "  #x", "\t# tab"]));
            }
            out.push('\n');
        }
    }

    fn file(seed: u64) -> String {
        let mut g = Gen(seed | 1);
        let mut out = String::new();
        let header: Vec<Vec<&str>> = vec![
            vec!["tvl", "1"],
            vec!["frequency", "10Hz..500Hz", "step=1Hz"],
            vec!["frequency", "1Hz..500Hz", "log", "points=60"],
            vec!["bands", "third-octave", "20Hz..315Hz"],
        ];
        for h in &header {
            if g.chance(5) {
                g.line("", h, &mut out);
            }
        }
        let comps: Vec<Vec<&str>> = vec![
            vec!["mass_spring", "wagon", "damp=10%", "mass=21300kg", "f0=3Hz"],
            vec!["mass", "sleeper", "mass=300kg"],
            vec!["spread", "width=0.3m", "angle=26.6deg", "length=2.6m"],
            vec!["layer", "ballast", "thickness=0.6m", "rho=1800kg/m3", "E=150MPa", "damp=15%", "sublayers=2"],
            vec!["mat", "pad", "s=20MN/m3", "thickness=25mm", "loss=0.3", "rho=500kg/m3"],
            vec!["spring", "k1", "k=1GN/m", "damp=1%"],
            vec!["rock", "floor", "coupling=dashpot", "cp=5000m/s", "rho=2700kg/m3"],
            vec!["load", "sleeper", "1kN", "phase=90deg"],
        ];
        for name in ["a", "b"] {
            let indent = g.pick(&["", "  ", "    ", "\t"]);
            g.line("", &["track", name, "{"], &mut out);
            for c in &comps {
                if g.chance(8) {
                    // Keep kind and name (or keyword and target) in place; shuffle the parameters.
                    let fixed = if c[0] == "spread" {
                        1
                    } else if c[0] == "load" {
                        3
                    } else {
                        2
                    };
                    let mut words: Vec<&str> = c[..fixed].to_vec();
                    words.extend(g.shuffled(&c[fixed..]));
                    g.line(indent, &words, &mut out);
                }
            }
            g.line("", &["}"], &mut out);
        }
        if g.chance(7) {
            g.line("", &["compare", "b", "against", "a"], &mut out);
        }
        if g.chance(5) {
            out.push_str("# the end\n");
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        #[test]
        fn generated_layouts(seed in any::<u64>()) {
            keeps_meaning(&file(seed))?;
        }

        #[test]
        fn mutated_examples(which in 0usize..4, at in any::<usize>(), op in 0u8..3, c in prop::sample::select(vec![' ', '\n', '#', '\\', '=', '.', '"', '{', '}', 'x', '1', '\t'])) {
            let files = examples();
            let text = std::fs::read_to_string(&files[which % files.len()]).unwrap();
            let chars: Vec<char> = text.chars().collect();
            let i = at % (chars.len() + 1);
            let mut m = chars.clone();
            match op {
                0 => m.insert(i, c),
                1 if i < m.len() => { m.remove(i); }
                _ if i < m.len() => m[i] = c,
                _ => m.push(c),
            }
            keeps_meaning(&m.into_iter().collect::<String>())?;
        }
    }
}
