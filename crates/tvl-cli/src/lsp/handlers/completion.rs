//! `textDocument/completion`: statement keywords and kinds at the start of a
//! line, the parameters of the statement's kind (those not yet given first),
//! units that fit a parameter's dimension after `key=NUMBER`, the words of a
//! choice after `key=`, component names after `load ` and track names after
//! `compare ` and `against `.

use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionParams, CompletionResponse, CompletionTextEdit, Documentation,
    MarkupContent, MarkupKind, TextEdit,
};
use tvl_parser::registry::{KindSchema, ParamType, Registry};
use tvl_parser::statements::{self, Statement};
use tvl_parser::units::{self, Dimension};
use tvl_parser::Span;

use crate::lsp::analysis::{self, LineAt};
use crate::lsp::world::{Document, World};

pub fn completion(world: &World, params: CompletionParams) -> Option<CompletionResponse> {
    let pos = params.text_document_position;
    let doc = world.documents.get(&pos.text_document.uri)?;
    let offset = doc.index.offset(&doc.text, pos.position);
    let items = items_at(doc, offset);
    Some(CompletionResponse::Array(items))
}

/// What to offer at `offset` (public for tests).
pub fn items_at(doc: &Document, offset: usize) -> Vec<CompletionItem> {
    let line = LineAt::new(&doc.text, offset);
    if line.in_comment() {
        return Vec::new();
    }
    let (typed, typed_start) = line.typed();
    let index = line.index_at();
    let registry = &doc.checked.registry;
    let tree = &doc.checked.tree;
    let edit = Edit { doc, span: Span::new(typed_start, offset) };
    if index == 0 {
        return line_start(&edit, registry, analysis::enclosing_track(tree, offset).is_some());
    }
    let Some(first) = line.first() else {
        return Vec::new();
    };
    let given: Vec<&str> = line
        .tokens
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != index)
        .map(|(_, t)| t.text.split('=').next().unwrap_or(""))
        .collect();
    match first {
        "load" => match index {
            1 => analysis::enclosing_track(tree, offset)
                .map(|t| {
                    analysis::components(t)
                        .map(|(kind, name)| {
                            edit.item(&name.text, CompletionItemKind::VARIABLE, Some(kind.text.clone()), None, None)
                        })
                        .collect()
                })
                .unwrap_or_default(),
            2 => units_after_number(&edit, typed, typed_start, Dimension::FORCE),
            _ => parameters(&edit, registry.load_schema(), typed, typed_start, &given),
        },
        "compare" => {
            let after_against = line.tokens.iter().take(index).any(|t| t.text == "against");
            let mut items: Vec<CompletionItem> = analysis::tracks(tree)
                .filter_map(|t| t.name.as_ref())
                .filter(|n| after_against || !given.contains(&n.text.as_str()))
                .map(|n| edit.item(&n.text, CompletionItemKind::MODULE, Some("track".into()), None, None))
                .collect();
            if !after_against && index >= 2 {
                items.extend(edit.word(Statement::Compare, "against", CompletionItemKind::KEYWORD, Some("1")));
            }
            items
        }
        "spread" => parameters(&edit, registry.spread_schema(), typed, typed_start, &given),
        "frequency" => match index {
            1 => Vec::new(),
            _ => {
                let mut items = parameters(&edit, registry.frequency_schema(), typed, typed_start, &given);
                if !typed.contains('=') && !given.contains(&"log") {
                    items.extend(edit.word(Statement::Frequency, "log", CompletionItemKind::KEYWORD, None));
                }
                items
            }
        },
        "bands" => match index {
            1 => {
                edit.word(Statement::Bands, "third-octave", CompletionItemKind::ENUM_MEMBER, None).into_iter().collect()
            }
            _ => Vec::new(),
        },
        "profile" => profile(&edit, &line, index, typed, &given),
        // The other statements offer nothing after their keyword.
        _ if Statement::from_keyword(first).is_some() => Vec::new(),
        kind => match (registry.get(kind), index) {
            (Some(schema), i) if i >= 2 => parameters(&edit, schema, typed, typed_start, &given),
            _ => Vec::new(),
        },
    }
}

/// `profile NAME table|law …`: the two forms after the name, then the
/// parameters of `law` not yet given (a table's `DEPTH=E` points are the
/// user's own).
fn profile(edit: &Edit<'_>, line: &LineAt<'_>, index: usize, typed: &str, given: &[&str]) -> Vec<CompletionItem> {
    const LAW: &[(&str, &str)] = &[
        ("E_ref", "pressure, required: Young's modulus at the reference mean stress"),
        ("p_ref", "pressure, default 100 kPa: the reference mean stress"),
        ("n", "number, default 0.5: the stress exponent"),
        ("K0", "number, default 0.5: the earth pressure coefficient at rest"),
        ("axle", "force, default 0: a static load spread like the track's `spread`"),
        ("E_min", "pressure, default 0: the lower bound of E"),
    ];
    match index {
        2 => ["table", "law"]
            .iter()
            .filter_map(|w| edit.word(Statement::Profile, w, CompletionItemKind::KEYWORD, None))
            .collect(),
        i if i >= 3 && line.tokens.get(2).is_some_and(|t| t.text == "law") && !typed.contains('=') => LAW
            .iter()
            .filter(|(k, _)| !given.contains(k))
            .map(|(k, doc)| {
                let insert = format!("{k}=");
                edit.item_with(k, &insert, edit.span, CompletionItemKind::PROPERTY, Some(doc.to_string()), None, None)
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// Completion items that replace what was typed of the current word.
struct Edit<'d> {
    doc: &'d Document,
    span: Span,
}

impl Edit<'_> {
    /// The word `word` of `statement`, as the statement table describes it
    /// (`None` if the table has no such word).
    fn word(
        &self,
        statement: Statement,
        word: &str,
        kind: CompletionItemKind,
        sort: Option<&str>,
    ) -> Option<CompletionItem> {
        let w = statement.info().word(word)?;
        Some(self.item(w.word, kind, Some(w.detail.to_string()), Some(w.doc.to_string()), sort))
    }

    fn item(
        &self,
        label: &str,
        kind: CompletionItemKind,
        detail: Option<String>,
        documentation: Option<String>,
        sort: Option<&str>,
    ) -> CompletionItem {
        self.item_with(label, label, self.span, kind, detail, documentation, sort)
    }

    #[allow(clippy::too_many_arguments)]
    fn item_with(
        &self,
        label: &str,
        insert: &str,
        span: Span,
        kind: CompletionItemKind,
        detail: Option<String>,
        documentation: Option<String>,
        sort: Option<&str>,
    ) -> CompletionItem {
        let range = self.doc.index.range(&self.doc.text, span);
        CompletionItem {
            label: label.to_string(),
            kind: Some(kind),
            detail,
            documentation: documentation
                .map(|d| Documentation::MarkupContent(MarkupContent { kind: MarkupKind::Markdown, value: d })),
            sort_text: sort.map(|s| format!("{s}{label}")),
            text_edit: Some(CompletionTextEdit::Edit(TextEdit::new(range, insert.to_string()))),
            ..CompletionItem::default()
        }
    }
}

fn line_start(edit: &Edit<'_>, registry: &Registry, in_track: bool) -> Vec<CompletionItem> {
    // The statements that may stand here (the statement table's scopes).
    let mut items: Vec<CompletionItem> = statements::allowed(in_track)
        .map(|s| {
            let doc = super::hover_statement::describe(s);
            edit.item(s.keyword, CompletionItemKind::KEYWORD, Some(s.summary.to_string()), Some(doc), Some("1"))
        })
        .collect();
    if in_track {
        items.extend(registry.kinds().map(|k| {
            edit.item(
                &k.name,
                CompletionItemKind::CLASS,
                Some(k.doc.clone()),
                k.reference.as_ref().map(|r| format!("Paper: {r}")),
                Some("0"),
            )
        }));
    }
    items
}

/// After the kind and name (or `spread`, `load … AMPLITUDE`, `frequency RANGE`):
/// a parameter key, or the value of one.
fn parameters(
    edit: &Edit<'_>,
    schema: &KindSchema,
    typed: &str,
    typed_start: usize,
    given: &[&str],
) -> Vec<CompletionItem> {
    if let Some((key, value)) = typed.split_once('=') {
        let Some(p) = schema.param(key) else {
            return Vec::new();
        };
        let value_start = typed_start + key.len() + 1;
        return match &p.ty {
            ParamType::Quantity(d) => units_after_number(edit, value, value_start, *d),
            ParamType::Choice(words) => {
                let span = Span::new(value_start, edit.span.end);
                words
                    .iter()
                    .map(|w| {
                        edit.item_with(w, w, span, CompletionItemKind::ENUM_MEMBER, Some(p.doc.clone()), None, None)
                    })
                    .collect()
            }
            ParamType::Integer | ParamType::Table => Vec::new(),
        };
    }
    schema
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let taken = given.contains(&p.name.as_str());
            let conflicting = !taken
                && schema.alternative_of(&p.name).is_some_and(|alt| {
                    alt.sets.iter().any(|set| !set.contains(&p.name) && set.iter().any(|n| given.contains(&n.as_str())))
                });
            // Not given first, then those that would conflict, then those given.
            let rank = if taken {
                2
            } else if conflicting {
                1
            } else {
                0
            };
            let mut doc = type_line(p);
            if let Some(alt) = schema.alternative_of(&p.name) {
                let sets: Vec<String> = alt.sets.iter().map(|s| format!("`{}`", s.join("` + `"))).collect();
                doc.push_str(&format!("\n\none of {}", sets.join(" or ")));
            }
            let sort = format!("{rank}{i:03}");
            let label = p.name.as_str();
            let insert = format!("{label}=");
            edit.item_with(
                label,
                &insert,
                edit.span,
                CompletionItemKind::PROPERTY,
                Some(p.doc.clone()),
                Some(doc),
                Some(&sort),
            )
        })
        .collect()
}

fn type_line(p: &tvl_parser::registry::ParamSchema) -> String {
    match &p.ty {
        ParamType::Quantity(d) => {
            let eg = d.example_units();
            if eg.is_empty() {
                d.describe()
            } else {
                format!("{} ({})", d.describe(), eg.join(", "))
            }
        }
        ParamType::Integer => "a whole number".into(),
        ParamType::Choice(w) => format!("one of {}", w.join(", ")),
        ParamType::Table => "a quoted path to a CSV table".into(),
    }
}

/// Units of a dimension, once a number has been typed: the common ones first,
/// then every other prefixed atom of that dimension.
fn units_after_number(edit: &Edit<'_>, value: &str, value_start: usize, dim: Dimension) -> Vec<CompletionItem> {
    let n = analysis::number_prefix(value);
    if n == 0 {
        return Vec::new();
    }
    let span = Span::new(value_start + n, edit.span.end);
    let mut names: Vec<&str> = dim.example_units().to_vec();
    for atom in units::known_atoms() {
        if !names.contains(atom) && units::parse_unit(atom).is_ok_and(|u| u.dim == dim) {
            names.push(atom);
        }
    }
    names
        .iter()
        .enumerate()
        .map(|(i, u)| {
            let factor = units::parse_unit(u).map(|x| x.factor).unwrap_or(f64::NAN);
            let detail = format!("{} · 1 {u} = {factor:e} {}", dim.describe(), dim.si_unit());
            edit.item_with(u, u, span, CompletionItemKind::UNIT, Some(detail), None, Some(&format!("{i:03}")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lsp::line_index::Encoding;

    /// The keywords offered at the start of a line are those of the
    /// statement table that may stand there, each with its summary.
    #[test]
    fn keywords_at_the_start_of_a_line_follow_the_table_scopes() {
        let mut world = World::new(Encoding::Utf16, false, &[]);
        let text = "\ntrack t {\n  \n  rock floor rho=2700kg/m3 cp=5000m/s\n}\n";
        let uri: lsp_types::Uri = "file:///keywords.tvl".parse().unwrap();
        let doc = world.update(uri, 1, text.to_string());
        for (offset, in_track) in [(0, false), (text.find("  \n").unwrap() + 2, true)] {
            let items = items_at(doc, offset);
            let keywords: Vec<&str> = items
                .iter()
                .filter(|i| i.kind == Some(CompletionItemKind::KEYWORD))
                .map(|i| i.label.as_str())
                .collect();
            let expected: Vec<&str> = statements::allowed(in_track).map(|s| s.keyword).collect();
            assert_eq!(keywords, expected, "in a track: {in_track}");
            for s in statements::allowed(in_track) {
                let item = items.iter().find(|i| i.label == s.keyword).unwrap();
                assert_eq!(item.detail.as_deref(), Some(s.summary));
            }
            let kinds = items.iter().filter(|i| i.kind == Some(CompletionItemKind::CLASS)).count();
            assert_eq!(kinds > 0, in_track, "kinds are offered in a track only");
        }
    }
}
