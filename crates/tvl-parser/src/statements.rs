//! The statement table: every statement keyword of the language, where it may
//! stand, how it is written and what it means — in one place.
//!
//! A line's first word decides which statement it is (docs/language.md, §1):
//! one of the keywords below, `}`, or else the kind of a component statement.
//! Everything that needs to know the statements reads this table instead of
//! keeping its own list:
//!
//! - the parser's dispatch ([`crate::syntax`]): [`Statement::from_keyword`]
//!   picks the line rule, and an exhaustive `match` on [`Statement`] maps each
//!   statement to its grammar rule and builds its syntax tree, so a statement
//!   added here and forgotten there does not compile;
//! - the syntax help of a line that does not parse ([`StatementInfo::syntax_help`]);
//! - [`KEYWORDS`], the reserved words behind "did you mean" and the names a
//!   plugin kind may not take;
//! - the formatter, which writes each statement's keyword from here;
//! - the language server's hover on a keyword and on the words of a statement
//!   ([`StatementInfo::doc`], [`Word::doc`]) and its completion of keywords at
//!   the start of a line, offered only where they may stand ([`Scope`]);
//! - the TextMate grammar of the VS Code extension, whose keyword list a test
//!   of `tvl-cli` (`tests/editor_grammar.rs`) keeps equal to [`KEYWORDS`] and
//!   rewrites with `TVL_UPDATE_GRAMMAR=1`.
//!
//! The table is written once, in the `statements!` invocation below, which
//! makes the [`Statement`] enum and the [`StatementInfo`] rows together: a row
//! cannot lack its variant nor a variant its row.
//!
//! ## Adding a statement
//!
//! 1. Its row in the table below: keyword, scope, usage forms, summary, doc,
//!    an example line, the syntax-help sentence and its words.
//! 2. Its grammar rules in `grammar.pest` (`NAME` and `NAME_line`) and its
//!    [`StmtKind`](crate::syntax::StmtKind) variant; the compiler then asks for
//!    its arms in the parser (the line rule, the tree it builds,
//!    `StmtKind::statement`) and wherever the checker matches on statements.
//! 3. docs/language.md: its keyword in §1, its row in the table of §2, its
//!    `###` section (`tests/docs.rs` checks all three against the table).
//! 4. `TVL_UPDATE_GRAMMAR=1 cargo test -p tvl-cli --test editor_grammar`
//!    regenerates the editor grammar's lists.
//!
//! Reserved words, "did you mean", hover and completion of the keyword follow
//! from the row; `tests/statements.rs` places the example at the top level and
//! in a track and holds the checker to the row's scope.

/// Where a statement may stand. The checker reports a statement in the wrong
/// place as `tvl::structure`; a test below holds it to this table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scope {
    /// Outside every track.
    TopLevel,
    /// Inside a `track NAME { … }` block.
    Track,
    /// Either: at the top level for every track, inside a track for that track.
    Both,
}

impl Scope {
    /// Whether the statement may stand inside a track (`true`) or at the top
    /// level (`false`).
    pub fn allows(self, in_track: bool) -> bool {
        match self {
            Scope::TopLevel => !in_track,
            Scope::Track => in_track,
            Scope::Both => true,
        }
    }

    /// Where, in words (as the table of docs/language.md §2 says it).
    pub fn describe(self) -> &'static str {
        match self {
            Scope::TopLevel => "top level",
            Scope::Track => "in a track",
            Scope::Both => "top level (all tracks) or in a track (that track)",
        }
    }
}

/// A word with a meaning inside a statement: `against` in `compare`, `log` in
/// `frequency`, `table` and `law` in `profile`, …
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Word {
    pub word: &'static str,
    /// A few words for a completion item.
    pub detail: &'static str,
    /// What the word means, for hover (Markdown).
    pub doc: &'static str,
    /// Whether the word is reserved like a statement keyword (listed in
    /// [`KEYWORDS`], so no plugin kind may take it).
    pub reserved: bool,
}

/// One row of the statement table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StatementInfo {
    pub statement: Statement,
    /// The first word of the line.
    pub keyword: &'static str,
    pub scope: Scope,
    /// The forms of the statement, as docs/language.md §2 writes them
    /// (`sweep COMPONENT.PARAM FROM..TO steps=N [log]`); two forms are
    /// separated by ` | `.
    pub usage: &'static str,
    /// One line, for a completion item.
    pub summary: &'static str,
    /// One paragraph: what the statement means (Markdown, for hover).
    pub doc: &'static str,
    /// A line that checks where the statement may stand, in a file whose track
    /// has a component `pad` (tests place it at the top and inside a track).
    pub example: &'static str,
    /// The help of a `tvl::syntax` error on a line of this statement.
    pub syntax_help: &'static str,
    /// The words with a meaning inside the statement.
    pub words: &'static [Word],
}

impl StatementInfo {
    /// The forms of [`usage`](Self::usage), one by one.
    pub fn forms(&self) -> impl Iterator<Item = &'static str> {
        self.usage.split(" | ")
    }

    /// The word `word` of this statement, if it has one.
    pub fn word(&self, word: &str) -> Option<&'static Word> {
        self.words.iter().find(|w| w.word == word)
    }
}

/// Makes the [`Statement`] enum and its table rows from one list, in order.
macro_rules! statements {
    ($($(#[$meta:meta])* $variant:ident { keyword: $keyword:literal, $($field:ident: $value:expr,)* })*) => {
        /// A statement that a keyword starts. The component statement
        /// (`KIND NAME key=value …`) has no keyword and is not one of these.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Statement {
            $($(#[$meta])* $variant,)*
        }

        /// The rows of the statement table, in the order of [`Statement`].
        pub const STATEMENTS: &[StatementInfo] = &[
            $(StatementInfo { statement: Statement::$variant, keyword: $keyword, $($field: $value,)* },)*
        ];
    };
}

impl Statement {
    /// Every statement, in table order.
    pub fn all() -> impl Iterator<Item = Statement> {
        STATEMENTS.iter().map(|s| s.statement)
    }

    /// Its row of the table.
    pub fn info(self) -> &'static StatementInfo {
        // The rows are made in the order of the variants (`statements!`).
        &STATEMENTS[self as usize]
    }

    /// The statement keyword `word` starts, if it is one.
    pub fn from_keyword(word: &str) -> Option<Statement> {
        STATEMENTS.iter().find(|s| s.keyword == word).map(|s| s.statement)
    }

    pub fn keyword(self) -> &'static str {
        self.info().keyword
    }
}

const LOG_POINTS: Word = Word {
    word: "log",
    detail: "geometric spacing of `points=N`",
    doc: "space the `points=N` of the grid geometrically",
    reserved: false,
};

statements! {
    /// `tvl 1`: the language version.
    Version {
        keyword: "tvl",
        scope: Scope::TopLevel,
        usage: "tvl 1",
        summary: "the language version (first statement)",
        doc: "the language version; the first statement of a file",
        example: "tvl 1",
        syntax_help: "write the language version as `tvl 1`",
        words: &[],
    }
    /// `frequency FROM..TO [step=… | points=N [log]]`: the frequency grid.
    Frequency {
        keyword: "frequency",
        scope: Scope::Both,
        usage: "frequency FROM..TO step=… | frequency FROM..TO points=N [log]",
        summary: "the frequency grid (of every track, or of this track)",
        doc: "the frequency grid (default 10 Hz..500 Hz, step 1 Hz); at the top for every track, or inside one track",
        example: "frequency 10Hz..500Hz step=1Hz",
        syntax_help: "write `frequency 10Hz..500Hz step=1Hz` or `frequency 10Hz..500Hz points=300 log`",
        words: &[LOG_POINTS],
    }
    /// `bands third-octave FROM..TO`: the bands of the summary.
    Bands {
        keyword: "bands",
        scope: Scope::Both,
        usage: "bands third-octave FROM..TO",
        summary: "the band summary (of every track, or of this track)",
        doc: "the third-octave bands of the summary (default 20 Hz..315 Hz); at the top for every track, or inside \
              one track",
        example: "bands third-octave 20Hz..315Hz",
        syntax_help: "write `bands third-octave 20Hz..315Hz`",
        words: &[Word {
            word: "third-octave",
            detail: "the band kind",
            doc: "the one band kind: third-octave bands named by their nominal centre (IEC 61260-1)",
            reserved: false,
        }],
    }
    /// `plugin "path"`: component kinds from a library.
    Plugin {
        keyword: "plugin",
        scope: Scope::TopLevel,
        usage: "plugin \"PATH\"",
        summary: "load component kinds from a plugin",
        doc: "load component kinds from a plugin library (only with `--plugins`; loading runs its code)",
        example: "plugin \"libnone.so\"",
        syntax_help: "write `plugin \"path/to/libplugin.so\"`",
        words: &[],
    }
    /// `track NAME {` … `}`: one track.
    Track {
        keyword: "track",
        scope: Scope::TopLevel,
        usage: "track NAME { … }",
        summary: "a track: components from the vehicle down to the rock",
        doc: "one track: a chain of components from the vehicle down to a `rock`, and at least one `load`; `}` \
              closes it on its own line",
        example: "track inner {",
        syntax_help: "write `track NAME {` and close the block with `}` on its own line",
        words: &[],
    }
    /// `spread angle=… length=… width=…`: the load spreading.
    Spread {
        keyword: "spread",
        scope: Scope::Track,
        usage: "spread angle=… length=… width=… | spread area=…",
        summary: "the load spreading below this point",
        doc: "the load spreading: the area that carries the load grows with depth below this point of the track",
        example: "spread angle=26.6deg length=2.6m width=0.3m",
        syntax_help: "write `spread angle=26.6deg length=2.6m width=0.3m` (or `area=0.78m2`)",
        words: &[],
    }
    /// `load NAME AMPLITUDE [phase=…]`: a harmonic force.
    Load {
        keyword: "load",
        scope: Scope::Track,
        usage: "load NAME AMPLITUDE [phase=…]",
        summary: "a harmonic force on a component's node",
        doc: "a harmonic force, downward positive, on the node of a component (or a node of a sliced layer)",
        example: "load pad 1kN",
        syntax_help: "write `load COMPONENT AMPLITUDE [phase=…]`, e.g. `load axle 1kN`",
        words: &[],
    }
    /// `compare A [B …] against REF`: insertion losses.
    Compare {
        keyword: "compare",
        scope: Scope::TopLevel,
        usage: "compare A [B …] against REF",
        summary: "insertion loss of tracks against a reference",
        doc: "the insertion loss of each track against the reference",
        example: "compare t against u",
        syntax_help: "write `compare TRACK… against REFERENCE`",
        words: &[Word {
            word: "against",
            detail: "the reference track follows",
            doc: "the reference track of a comparison follows: `compare A … against REF`",
            reserved: true,
        }],
    }
    /// `sweep COMPONENT.PARAM FROM..TO steps=N [log]`: a design study.
    Sweep {
        keyword: "sweep",
        scope: Scope::Track,
        usage: "sweep COMPONENT.PARAM FROM..TO steps=N [log]",
        summary: "vary a parameter: `sweep COMPONENT.PARAM FROM..TO steps=N [log]`",
        doc: "solve the track for each value (several sweeps form the full grid)",
        example: "sweep pad.k 10MN/m..100MN/m steps=3",
        syntax_help: "write `sweep COMPONENT.PARAM FROM..TO steps=N [log]`",
        words: &[Word {
            word: "log",
            detail: "geometric spacing of the steps",
            doc: "space the `steps` geometrically (both ends above zero)",
            reserved: false,
        }],
    }
    /// `transfer NAME method=… BAND=LEVEL …`: floor velocity to room sound.
    Transfer {
        keyword: "transfer",
        scope: Scope::TopLevel,
        usage: "transfer NAME method=measured|empirical BAND=LEVEL … [file=\"PATH\"]",
        summary: "floor velocity level to room sound level, per band",
        doc: "floor velocity level (re 1e-9 m/s) to room sound level, per band",
        example: "transfer room method=empirical 20Hz=-40dB",
        syntax_help: "write `transfer NAME method=empirical 20Hz=-40dB 25Hz=-39dB …` (one BAND=LEVEL per band)",
        words: &[],
    }
    /// `limit [RECEIVER] [LEVEL] [BAND=LEVEL …] transfer=NAME [margin=…]`: a receiver's room noise limit.
    Limit {
        keyword: "limit",
        scope: Scope::TopLevel,
        usage: "limit [RECEIVER] [LEVEL] [BAND=LEVEL …] transfer=NAME [margin=…dB] [file=\"PATH\"]",
        summary: "a receiver's room noise limit in dB(A) and/or per band, e.g. `limit 32dBA transfer=NAME`",
        doc: "the room noise limit of one receiver (one `limit` each, all to be met): dB(A), per-band unweighted \
              levels or both, less a safety `margin`; `tvl solve` reports pass or fail and the margin per track",
        example: "limit 32dBA transfer=room",
        syntax_help: "write `limit 32dBA transfer=NAME`",
        words: &[],
    }
    /// `spectrum NAME BAND=FORCE …`: a band force spectrum.
    Spectrum {
        keyword: "spectrum",
        scope: Scope::Track,
        usage: "spectrum NAME [name=…] BAND=FORCE … [file=\"PATH\"]",
        summary: "band force spectrum at a loaded component",
        doc: "the band force at a loaded component, replacing the unit load for levels; several, each `name=…`, \
              are each assessed and the worst governs",
        example: "spectrum pad 20Hz=1kN",
        syntax_help: "write `spectrum COMPONENT 20Hz=1.2kN 25Hz=1.1kN …` (one BAND=FORCE per band)",
        words: &[],
    }
    /// `roughness NAME wheel_mass=… contact=… BAND=LEVEL …`.
    Roughness {
        keyword: "roughness",
        scope: Scope::Track,
        usage: "roughness NAME [name=…] wheel_mass=… contact=… BAND=LEVEL … [file=\"PATH\"]",
        summary: "wheel/rail roughness spectrum turned into a contact force",
        doc: "a roughness spectrum (dB re 1 µm) turned into a contact force",
        example: "roughness pad wheel_mass=600kg contact=1.4GN/m 20Hz=10dB",
        syntax_help: "write `roughness COMPONENT wheel_mass=600kg contact=1.4GN/m 20Hz=10dB …` (dB re 1 µm per band)",
        words: &[],
    }
    /// `cost NAME per_m=…` or `cost NAME per_m3=… width=…`.
    Cost {
        keyword: "cost",
        scope: Scope::Track,
        usage: "cost NAME per_m=… | cost NAME per_m3=… width=…",
        summary: "the cost of a component, per metre of track or per cubic metre",
        doc: "the component's cost, for `tvl optimize`",
        example: "cost pad per_m=450",
        syntax_help: "write `cost COMPONENT per_m=450` or `cost COMPONENT per_m3=35 width=4.5m`",
        words: &[],
    }
    /// `choose COMPONENT.PARAM VALUE …` or `choose COMPONENT as KIND …`.
    Choose {
        keyword: "choose",
        scope: Scope::Track,
        usage: "choose COMPONENT.PARAM V1 V2 … | choose COMPONENT.PARAM FROM..TO [tol=…] | choose COMPONENT as KIND \
                key=value … [cost key=value …]",
        summary: "alternatives for a parameter, searched by `tvl optimize`",
        doc: "alternatives that `tvl optimize` searches: values of one parameter (exhaustively), a range of it \
              (for the cheapest compliant value, to `tol`), or a whole component of another kind",
        example: "choose pad.k 10MN/m 20MN/m",
        syntax_help: "write `choose COMPONENT.PARAM VALUE VALUE …`, e.g. `choose fill.thickness 0.8m 1.2m 1.6m`",
        words: &[
            Word {
                word: "tol",
                detail: "the tolerance of a range: `FROM..TO tol=1mm`",
                doc: "how closely `tvl optimize` brackets the cheapest compliant value of a range (by default a \
                      thousandth of the range)",
                reserved: false,
            },
            Word {
                word: "as",
                detail: "a whole-component alternative: `as KIND key=value …`",
                doc: "one more alternative of the whole component, of any kind: `choose COMPONENT as KIND key=value …`",
                reserved: false,
            },
            Word {
                word: "cost",
                detail: "the alternative's own price",
                doc: "the alternative's own price, with the keys of the `cost` statement: `… cost per_m=…`",
                reserved: false,
            },
        ],
    }
    /// `profile NAME table …` or `profile NAME law …`: E against depth.
    Profile {
        keyword: "profile",
        scope: Scope::TopLevel,
        usage: "profile NAME table DEPTH=E … | profile NAME law E_ref=… [p_ref=…] [n=…] [K0=…] [axle=…] [E_min=…]",
        summary: "Young's modulus against depth, for a layer's `E=NAME`: `profile NAME table …` or `law …`",
        doc: "Young's modulus against depth below the track's `spread` (the paper's §3.1, Fig. 3), for a layer's \
              `E=NAME`; at the top level, names unique",
        example: "profile fill_E table 0m=120MPa 1m=190MPa",
        syntax_help: "write `profile NAME table 0m=120MPa 0.5m=160MPa …` or `profile NAME law E_ref=100MPa \
                      p_ref=100kPa n=0.5`",
        words: &[
            Word {
                word: "table",
                detail: "`DEPTH=E` points, linear between them",
                doc: "`DEPTH=E` points (depth ≥ 0 below the `spread`, strictly increasing; E > 0): linear between \
                      points, constant beyond the first and the last",
                reserved: false,
            },
            Word {
                word: "law",
                detail: "E from the confining stress: `E_ref=… n=…`",
                doc: "the confining-stress law E = max(`E_min`, `E_ref`·(p/`p_ref`)^`n`), p = σ_v(1 + 2`K0`)/3, σ_v \
                      the self-weight of the layers above + `axle`/A(z)",
                reserved: false,
            },
        ],
    }
    /// `require QUANTITY(NODE[, FROM..TO]) <= VALUE | >= VALUE | in LO..HI`.
    Require {
        keyword: "require",
        scope: Scope::Track,
        usage: "require deflection(NODE) <= VALUE [load=…] | require stiffness(NODE[, FROM..TO]) >= VALUE | \
                require resonance(NODE) in LO..HI | require height(NODE) <= VALUE",
        summary: "a constraint on the track: deflection, stiffness, resonance or construction height at a node",
        doc: "a constraint on the track itself, checked by `tvl solve` and per design by `tvl optimize` (a design \
              that breaks one is not compliant): the static `deflection` of a node, the `stiffness` of the chain \
              below it (static, or |K(f)| over a frequency range), the `resonance` frequency of the force into \
              the rock per unit load at the loaded node, or the construction `height` below the node",
        example: "require height(pad) <= 2.2m",
        syntax_help: "write `require deflection(sleeper) <= 2mm`, `require stiffness(sleeper, 20Hz..80Hz) >= 50MN/m`, \
                      `require resonance(axle) in 8Hz..20Hz` or `require height(sleeper) <= 2.2m`",
        words: &[
            Word {
                word: "deflection",
                detail: "static deflection of the node, m",
                doc: "the static deflection of the node under the static load: `load=` on the statement, else the \
                      weight of the lumped masses at and above the node; the rock is fixed",
                reserved: false,
            },
            Word {
                word: "stiffness",
                detail: "stiffness of the chain below the node, N/m",
                doc: "the static stiffness of the chain below the node (the rock fixed), or with a range \
                      `stiffness(NODE, 20Hz..80Hz)` the magnitude of its dynamic stiffness |K(f)| at every grid \
                      frequency in the range",
                reserved: false,
            },
            Word {
                word: "resonance",
                detail: "peak frequency of the force into the rock, Hz",
                doc: "the grid frequency at which the force into the rock per unit force at the node peaks; the node \
                      is the one the track's load acts on",
                reserved: false,
            },
            Word {
                word: "height",
                detail: "construction height below the node, m",
                doc: "the construction height: the sum of the thicknesses of the components below the node down to \
                      the rock",
                reserved: false,
            },
            Word {
                word: "in",
                detail: "a range bound: `in LO..HI`",
                doc: "the quantity must lie in the range, both ends included: `require resonance(axle) in 8Hz..20Hz`",
                reserved: false,
            },
        ],
    }
}

/// How many words [`KEYWORDS`] holds.
pub const KEYWORD_COUNT: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < STATEMENTS.len() {
        n += 1;
        let mut j = 0;
        while j < STATEMENTS[i].words.len() {
            if STATEMENTS[i].words[j].reserved {
                n += 1;
            }
            j += 1;
        }
        i += 1;
    }
    n
};

/// The reserved words: each statement keyword, followed by its reserved words
/// (`compare`, `against`), in table order. No plugin kind may take one, and
/// "did you mean" offers them for a misspelt first word.
pub const KEYWORDS: [&str; KEYWORD_COUNT] = {
    let mut out = [""; KEYWORD_COUNT];
    let mut n = 0;
    let mut i = 0;
    while i < STATEMENTS.len() {
        out[n] = STATEMENTS[i].keyword;
        n += 1;
        let mut j = 0;
        while j < STATEMENTS[i].words.len() {
            if STATEMENTS[i].words[j].reserved {
                out[n] = STATEMENTS[i].words[j].word;
                n += 1;
            }
            j += 1;
        }
        i += 1;
    }
    out
};

/// The statements that may start a line inside a track (`in_track`) or at the
/// top level, in table order: what an editor offers at the start of a line.
pub fn allowed(in_track: bool) -> impl Iterator<Item = &'static StatementInfo> {
    STATEMENTS.iter().filter(move |s| s.scope.allows(in_track))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_in_variant_order_and_keywords_unique() {
        for (i, row) in STATEMENTS.iter().enumerate() {
            assert_eq!(row.statement as usize, i, "{row:?}");
            assert_eq!(row.statement.info(), row);
            assert_eq!(Statement::from_keyword(row.keyword), Some(row.statement));
        }
        let mut words: Vec<&str> = KEYWORDS.to_vec();
        words.sort_unstable();
        words.dedup();
        assert_eq!(words.len(), KEYWORDS.len(), "a keyword twice: {KEYWORDS:?}");
        assert_eq!(Statement::from_keyword("layer"), None);
        assert_eq!(Statement::from_keyword("against"), None, "a word of `compare`, not a statement");
    }

    #[test]
    fn keywords_are_the_statements_then_their_reserved_words() {
        assert_eq!(
            KEYWORDS,
            [
                "tvl",
                "frequency",
                "bands",
                "plugin",
                "track",
                "spread",
                "load",
                "compare",
                "against",
                "sweep",
                "transfer",
                "limit",
                "spectrum",
                "roughness",
                "cost",
                "choose",
                "profile",
                "require"
            ]
        );
    }

    #[test]
    fn every_row_is_written_out() {
        for s in STATEMENTS {
            let k = s.keyword;
            assert!(s.forms().all(|f| f.starts_with(k)), "`{k}`: every form starts with the keyword");
            assert!(s.example.starts_with(k), "`{k}`: the example starts with the keyword");
            assert!(s.syntax_help.contains(&format!("`{k} ")), "`{k}`: the syntax help shows the statement");
            for text in [s.summary, s.doc] {
                assert!(!text.is_empty() && !text.ends_with('.'), "`{k}`: {text:?}");
            }
            for w in s.words {
                assert!(s.usage.contains(w.word), "`{k}`: the usage shows the word `{}`", w.word);
            }
        }
    }

    #[test]
    fn scopes() {
        let top: Vec<&str> = allowed(false).map(|s| s.keyword).collect();
        let track: Vec<&str> = allowed(true).map(|s| s.keyword).collect();
        assert!(top.contains(&"profile") && !track.contains(&"profile"));
        assert!(track.contains(&"load") && !top.contains(&"load"));
        assert!(top.contains(&"frequency") && track.contains(&"frequency"));
    }
}
