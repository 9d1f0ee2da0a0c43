//! The statement table (`tvl_parser::statements`) agrees with what the parser
//! and the checker do: each statement's example parses as that statement, and
//! it stands without a placement error exactly where its scope says.

use tvl_parser::statements::{Scope, Statement, STATEMENTS};
use tvl_parser::syntax::{self, Item};
use tvl_parser::{check, Code, Plugins, Registry};

const TRACK: &str = "track t {\n  spring pad k=20MN/m\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load pad 1kN\n";

/// The labels of the `tvl::structure` errors that say a statement is in the
/// wrong place.
const MISPLACED: [&str; 4] =
    ["outside any track", "inside a track", "a track inside a track", "not the first statement"];

/// `line` at the top of a file (`in_track` false) or inside its track `t`.
fn file_with(line: &str, in_track: bool) -> String {
    let reference = "track u {\n  spring pad k=10MN/m\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load pad 1kN\n}\n";
    if in_track {
        format!("{TRACK}  {line}\n}}\n{reference}")
    } else {
        format!("{line}\n{TRACK}}}\n{reference}")
    }
}

/// The example line, with the `}` a `track` header needs.
fn example(s: Statement) -> String {
    match s {
        Statement::Track => {
            format!("{}\n  mass m mass=1kg\n  rock r rho=1kg/m3 cp=1m/s\n  load m 1N\n}}", s.info().example)
        }
        _ => s.info().example.to_string(),
    }
}

#[test]
fn each_example_parses_as_its_statement() {
    for row in STATEMENTS {
        let (tree, diags) = syntax::parse(&example(row.statement));
        assert!(diags.is_empty(), "`{}`: {diags:#?}", row.example);
        match &tree.items[0] {
            Item::Stmt(s) => assert_eq!(s.kind.statement(), Some(row.statement), "`{}`", row.example),
            Item::Track(_) => assert_eq!(row.statement, Statement::Track),
        }
    }
}

#[test]
fn the_checker_places_statements_where_the_table_says() {
    let registry = Registry::builtin();
    for row in STATEMENTS {
        for in_track in [false, true] {
            let text = file_with(&example(row.statement), in_track);
            let checked = check(&text, &registry, Plugins::Unsupported);
            let misplaced: Vec<_> = checked
                .diagnostics
                .iter()
                .filter(|d| d.code == Code::Structure && d.label.as_deref().is_some_and(|l| MISPLACED.contains(&l)))
                .collect();
            let allowed = row.scope.allows(in_track);
            assert_eq!(
                misplaced.is_empty(),
                allowed,
                "`{}` {} (scope {:?}):\n{text}\n{misplaced:#?}",
                row.keyword,
                if in_track { "in a track" } else { "at the top level" },
                row.scope
            );
        }
    }
    assert!(STATEMENTS.iter().any(|s| s.scope == Scope::Both), "the test sees each scope");
}
