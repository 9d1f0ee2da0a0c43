//! The `tvl::syntax` diagnostic of a line that does not parse: what was
//! expected, in words, and a help that fits the slip.

use pest::error::InputLocation;

use super::{LineKind, LogicalLine, Rule};
use crate::diagnostic::{Code, Diagnostic, Span};

/// A friendly name for what the parser expected.
fn describe_rule(r: Rule) -> Option<&'static str> {
    Some(match r {
        Rule::ident => "a name",
        Rule::band_kind => "a band kind (`third-octave`)",
        Rule::number => "a number",
        Rule::quantity => "a number (with an optional unit, e.g. `1kN`)",
        Rule::unit => "a unit",
        Rule::string => "a quoted path (e.g. \"plugins/libmine.so\")",
        Rule::eq => "`=`",
        Rule::dotdot => "`..` (a range is written FROM..TO, e.g. 10Hz..500Hz)",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::dot => "`.` (sweep COMPONENT.PARAM)",
        Rule::range => "a range FROM..TO (e.g. 10Hz..500Hz)",
        Rule::param | Rule::flag => "a parameter `key=value`",
        Rule::kw_against => "`against`",
        Rule::EOI => "the end of the statement",
        Rule::kw_tvl => "`tvl`",
        Rule::kw_track => "`track`",
        Rule::band_value => "a band value `BAND=LEVEL` (e.g. `20Hz=-40dB`)",
        _ => return None,
    })
}

/// The diagnostic of `line` (its text `text`), a line of `kind` that did not
/// parse with error `e`.
pub(super) fn syntax_error(line: LogicalLine, text: &str, e: &pest::error::Error<Rule>, kind: LineKind) -> Diagnostic {
    let rule = kind.rule();
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let pos = pos.min(text.len());
    let at = |from: usize, len: usize| Span::new(line.start + from, line.start + from + len);
    // The offending token: from pos to the next white space (at least one char).
    let rest = &text[pos..];
    let tok_len = if rest.is_empty() || rest.starts_with(['\n', '\r']) {
        0
    } else {
        let l = rest.find([' ', '\t', '\r', '\n', '#']).unwrap_or(rest.len());
        if l == 0 {
            rest.chars().next().map_or(0, char::len_utf8)
        } else {
            l
        }
    };
    let token = &rest[..tok_len];
    let found = match token {
        "" => "the end of the line".to_string(),
        " " | "\t" => "a space".to_string(),
        t => format!("`{t}`"),
    };
    let mut positives: &[Rule] = &[];
    if let pest::error::ErrorVariant::ParsingError { positives: p, .. } = &e.variant {
        positives = p;
    }
    // Where a parameter's value was expected, say "a value": the alternatives
    // (quantity, quoted string, word) read badly one by one.
    let value_expected = rule != Rule::plugin_line
        && positives.contains(&Rule::string)
        && (positives.contains(&Rule::quantity) || positives.contains(&Rule::number));
    let mut expected: Vec<&str> = Vec::new();
    if value_expected {
        expected.push("a value (a number with its unit, e.g. `0.3m`, or a word)");
    }
    for r in positives {
        if value_expected && matches!(r, Rule::quantity | Rule::string | Rule::ident | Rule::number) {
            continue;
        }
        if let Some(d) = describe_rule(*r) {
            if !expected.contains(&d) {
                expected.push(d);
            }
        }
    }
    let expected = match expected.len() {
        0 => None,
        1 => Some(expected[0].to_string()),
        _ => {
            let last = expected.pop().unwrap_or_default();
            Some(format!("{} or {}", expected.join(", "), last))
        }
    };
    let generic = match &expected {
        Some(x) => format!("expected {x}, found {found}"),
        None => format!("unexpected {found}"),
    };

    // The word before the error, and whether white space separates it.
    let before = &text[..pos];
    let trimmed = before.trim_end_matches([' ', '\t', '\\', '\r', '\n']);
    let spaced = trimmed.len() < before.len();
    let prev_start = trimmed.rfind([' ', '\t', '\r', '\n']).map_or(0, |i| i + 1);
    let prev = &trimmed[prev_start..];
    let is_name = |w: &str| {
        w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    let next_word = |from: &str| from.split_whitespace().next().unwrap_or("").to_string();

    // `key=` followed at once by something that is not a value (`mass=-inf`).
    let glued = rest.split(|c: char| c.is_whitespace()).next().unwrap_or("");
    if !spaced && prev.ends_with('=') && value_expected && !glued.is_empty() && !glued.contains('=') {
        let key = prev.trim_end_matches('=');
        let key = key.rsplit(['=', ' ']).next().unwrap_or(key);
        let span = at(pos, glued.len());
        return Diagnostic::new(Code::Syntax, span, format!("`{glued}` is not a value for `{key}=`"))
            .with_label("not a value")
            .with_help(
                "a value is a finite number with its unit (`300kg`, `1.5e6N/m`), a word (`rigid`) \
                 or a quoted string (`\"values.csv\"`)",
            );
    }
    // `key=` with nothing (or a space) after it.
    if !spaced && prev.ends_with('=') && value_expected {
        let key = prev.trim_end_matches('=');
        let key = key.rsplit(['=', ' ']).next().unwrap_or(key);
        let span = at(pos - key.len() - 1, key.len() + 1);
        let help = match next_word(rest) {
            w if !w.is_empty() && !w.contains('=') => format!("write `{key}={w}`, with no space after `=`"),
            _ => match crate::registry::choice_words(key) {
                Some(words) => format!(
                    "`{key}` takes a word, one of {}: write e.g. `{key}={}`",
                    words.iter().map(|w| format!("`{w}`")).collect::<Vec<_>>().join(", "),
                    words[0]
                ),
                None => format!("write the value right after `=`, e.g. `{key}=…` with a number and its unit"),
            },
        };
        return Diagnostic::new(Code::Syntax, span, format!("`{key}=` has no value"))
            .with_label("value missing")
            .with_help(help);
    }
    // A stray `=`: `key = value`, or `=` with no key.
    if let Some(after) = token.strip_prefix('=') {
        let value = if after.is_empty() { next_word(&rest[1..]) } else { after.to_string() };
        let help = if spaced && is_name(prev) && !value.is_empty() {
            format!("write `{prev}={value}`: a parameter is one word `key=value`, with no spaces around `=`")
        } else {
            "a parameter is one word `key=value`, with no spaces around `=`, e.g. `thickness=0.3m`".to_string()
        };
        return Diagnostic::new(Code::Syntax, at(pos, 1), format!("unexpected `=`: {}", generic_tail(&expected)))
            .with_label("here")
            .with_help(help);
    }
    // A decimal comma: `0,3m`.
    if let Some(c) = token.find(',') {
        let word = format!("{}{}", if spaced { "" } else { prev }, token);
        let fixed = word.replacen(',', ".", 1);
        let number_before = word[..word.find(',').unwrap_or(0)].ends_with(|c: char| c.is_ascii_digit());
        let (message, help) = if number_before {
            ("numbers are written with a decimal point, found `,`", format!("write `{fixed}`"))
        } else {
            ("unexpected `,`", "parameters are separated by spaces, not commas".to_string())
        };
        return Diagnostic::new(Code::Syntax, at(pos + c, 1), message).with_label("here").with_help(help);
    }
    // `10Hz-500Hz`: the unit swallowed a `-` meant as the range operator.
    if expected.as_deref().is_some_and(|x| x.starts_with("`..`")) && !prev.is_empty() {
        let dash = prev.char_indices().skip(1).find(|&(i, c)| {
            c == '-'
                && !prev[..i].ends_with(['^', 'e', 'E'])
                && prev[i + 1..].starts_with(|d: char| d.is_ascii_digit() || d == '.')
        });
        if let Some((i, _)) = dash {
            let fixed = format!("{}..{}", &prev[..i], &prev[i + 1..]);
            return Diagnostic::new(
                Code::Syntax,
                at(prev_start + i, 1),
                "a range is written FROM..TO with `..`, found `-`",
            )
            .with_label("not a range operator")
            .with_help(format!("write `{fixed}`"));
        }
    }
    // An unclosed string.
    if token.starts_with('"') && !rest[1..].contains('"') {
        let end = rest.trim_end_matches(['\r', '\n']).len();
        return Diagnostic::new(Code::Syntax, at(pos, end), "the quoted path has no closing `\"`")
            .with_label("unclosed")
            .with_help("end the path with `\"`, e.g. `plugin \"plugins/libmine.so\"`");
    }
    let help = syntax_help(kind, token, prev, spaced, before, expected.as_deref());
    Diagnostic::new(Code::Syntax, at(pos, tok_len), generic).with_label("here").with_help_opt(help)
}

/// "expected X" (or nothing) for a message that names the found token first.
fn generic_tail(expected: &Option<String>) -> String {
    match expected {
        Some(x) => format!("expected {x}"),
        None => "not allowed here".to_string(),
    }
}

fn syntax_help(
    kind: LineKind,
    token: &str,
    prev: &str,
    spaced: bool,
    before: &str,
    expected: Option<&str>,
) -> Option<String> {
    let rule = kind.rule();
    let usage = match kind {
        LineKind::Statement(s) => s.info().syntax_help,
        LineKind::Close => "`}` stands alone on its line",
        LineKind::Component => {
            "a component is written `KIND NAME key=value …`, e.g. `layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%`"
        }
    };
    let is_name = |w: &str| {
        w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    let numberish = |t: &str| t.trim_start_matches(['+', '-']).starts_with(|c: char| c.is_ascii_digit() || c == '.');
    // `track a { mass b mass=1 }`: statements on the header line.
    if rule == Rule::track_line && before.contains('{') {
        return Some(
            "a track's statements go on the lines after `track NAME {`, one per line, and `}` alone on the last line"
                .into(),
        );
    }
    if token.starts_with('}') && rule != Rule::close_line {
        return Some("`}` closes a track and stands alone on its own line".into());
    }
    // `sublayers 4`: a key and its value apart.
    let in_options = matches!(rule, Rule::component_line | Rule::spread_line | Rule::frequency_line | Rule::load_line);
    if in_options && spaced && is_name(prev) && numberish(token) && expected.is_some_and(|e| e.contains("a name")) {
        return Some(format!("did you mean `{prev}={token}`? a parameter is written `key=value`, with no spaces"));
    }
    if numberish(token) && expected.is_some_and(|e| e.starts_with("a name")) {
        return Some(format!("names start with a letter or `_`; {usage}"));
    }
    Some(usage.to_string())
}
