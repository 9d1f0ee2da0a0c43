//! `tvl report`: check and solve a file and write one self-contained HTML
//! page of it ([`crate::report::html`]): the model as written, its
//! components and derived facts, every band table and every figure
//! `tvl plot` draws of it, inline.

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use clap::Args;
use tvl_solver::Geometry;

use crate::figure::frequency::render_sized;
use crate::figure::style;
use crate::plot::{self, Il, Show, SweepView};
use crate::report::html::{self, PageFigure, Section};
use crate::report::Assessed;
use crate::{optimize, output, solve_error, sweeps};
use tvl_parser::syntax::{Item, Stmt, StmtKind};

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// The .tvl file to report on.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Write the page here (`….html`), atomically: the old file or the new
    /// one, never half.
    #[arg(long, short, value_name = "PATH.html")]
    pub output: PathBuf,
    /// Treat warnings as errors: exit with status 1 when any warning is
    /// reported; nothing is written then.
    #[arg(long)]
    pub deny_warnings: bool,
}

pub fn run(args: &ReportArgs, env: &crate::Env) -> u8 {
    if let Err(msg) = output::check_outputs(&[("--output", &args.output)], &[&args.file]) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    let ext = args.output.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !matches!(ext.as_deref(), Some("html" | "htm")) {
        eprintln!("tvl: --output `{}`: the report is an HTML page: name it `….html`", args.output.display());
        return 2;
    }
    let src = match env.load_model_denying(&args.file, "reported", args.deny_warnings) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let model = src.checked.model.as_ref().expect("load_model returns a checked model");
    if let Err(msg) = crate::solve::spectra_fit(model, "`tvl report` (its figures)") {
        eprintln!("tvl: {}: {msg}", src.name);
        return 2;
    }
    let solved = tvl_solver::solve_model(model).and_then(|s| Ok((s, sweeps::solve_all(model)?)));
    let (solution, sweeps) = match solved {
        Ok(s) => s,
        Err(e) => {
            solve_error::report(&src, &e);
            return 1;
        }
    };
    let requirements = match crate::requirements::of_model(model) {
        Ok(r) => r,
        Err(e) => {
            solve_error::report(&src, &e);
            return 1;
        }
    };
    let assessed = Assessed::new(model, &solution, requirements);
    let solved = assessed.solved(&src.name, model, &src.checked.tree, &solution, &sweeps);
    let file = Path::new(&src.name).file_name().map_or(src.name.clone(), |n| n.to_string_lossy().into_owned());

    // Every figure `tvl plot` draws of the file.
    let size = (style::WIDTH, style::HEIGHT);
    let mut figures = vec![];
    let mut add = |section: Section, caption: String, svg: Result<String, String>| match svg {
        Ok(svg) => {
            figures.push(PageFigure { section, caption, svg });
            Ok(())
        }
        Err(msg) => Err(msg),
    };
    let mut drawn = add(
        Section::Levels,
        "Floor velocity level of every track: narrow band (thin) and third-octave bands (thick).".into(),
        render_sized(&plot::floor(model, &solution, None, Show::Both, &file), size),
    );
    for (ti, t) in solution.tracks.iter().enumerate() {
        drawn = drawn.and_then(|()| {
            add(
                Section::Levels,
                format!("Accelerations |a| at the interfaces of track {} (the paper's Fig. 5(a)).", t.name),
                render_sized(&plot::accelerations(t, &plot::loads(model, ti), &file), size),
            )
        });
    }
    if !solution.comparisons.is_empty() {
        drawn = drawn.and_then(|()| {
            add(
                Section::InsertionLoss,
                "Insertion loss of every comparison: IL_a solid, IL_F dashed; positive means less transmitted.".into(),
                render_sized(&plot::insertion_loss(&solution, None, Il::Both, Show::Both, &file), size),
            )
        });
    }
    for (si, sw) in sweeps.iter().enumerate() {
        let mut fig = plot::sweep_figure(model, &src.checked.tree, sw, Il::Both, &file);
        // A page has no command line: drop the hint at `--il`.
        fig.notes.retain(|n| !n.contains("--il"));
        let view = if fig.parameters.len() == 1 { SweepView::Lines } else { SweepView::Map };
        let svg = match view {
            SweepView::Lines => crate::figure::sweep::lines(&fig, size),
            SweepView::Map => crate::figure::sweep::heat_map(&fig, size),
        };
        drawn = drawn.and_then(|()| add(Section::Sweep(si), format!("{} ({}).", fig.title, fig.quantity), svg));
    }
    // With `choose` and a `limit`: the designs of `tvl optimize` and its figure.
    let has_choose = src.checked.tree.items.iter().any(|i| match i {
        Item::Track(b) => b
            .body
            .iter()
            .any(|i| matches!(i, Item::Stmt(Stmt { kind: StmtKind::Choose { .. } | StmtKind::ChooseAs { .. }, .. }))),
        Item::Stmt(_) => false,
    });
    let designs = if has_choose && !model.limits.is_empty() {
        match optimize::search_with(&src, model, optimize::Keep { top: 10, all: false }, &|_, _, _| {}) {
            Ok(d) => Some(d),
            Err(_) => {
                eprintln!(
                    "tvl: warning: {}: its designs could not all be evaluated, so the page has no designs section; \
                     `tvl optimize` says why",
                    src.name
                );
                None
            }
        }
    } else {
        None
    };
    if let Some(o) = &designs {
        let title = format!("Designs: cost against room level — {file}");
        let data = optimize::FigureData::of(o);
        let fig = data.pareto(&title, size);
        drawn = drawn.and_then(|()| {
            add(
                Section::Designs,
                "The designs (grey; a regular sample of at most a few thousand), the Pareto front as a step line, the limit, the cheapest design that meets it."
                    .into(),
                crate::figure::pareto::draw(&fig),
            )
        });
    }
    if let Err(msg) = drawn {
        eprintln!("tvl: cannot draw a figure: {msg}");
        return 2;
    }

    // The kind table's facts of every component (as the editor's hover shows them).
    let facts: Vec<Vec<Vec<String>>> = model
        .tracks
        .iter()
        .map(|t| {
            let g = Geometry::of(t).ok();
            (0..t.components.len())
                .map(|ci| {
                    let mut s = String::new();
                    crate::lsp::handlers::hover::facts(&mut s, t, ci, g.as_ref());
                    s.lines().map(str::to_string).collect()
                })
                .collect()
        })
        .collect();
    let date = date_now();
    let page = html::Page {
        solved: &solved,
        text: &src.text,
        registry: &env.registry,
        facts: &facts,
        figures: &figures,
        designs: designs.as_ref(),
        version: env!("CARGO_PKG_VERSION"),
        date: &date,
    };
    match output::write_atomic(&args.output, |w| html::write(w, &page)) {
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("tvl: {msg}");
            2
        }
    }
}

/// The date and time now in UTC (`2026-12-17 22:45 UTC`), or at
/// `SOURCE_DATE_EPOCH` (seconds) when set, for a page that a rerun
/// reproduces byte for byte.
fn date_now() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|v| v.trim().parse::<i64>().ok())
        .unwrap_or_else(|| SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64));
    utc(secs)
}

/// Seconds since 1970 as a UTC date and time (the proleptic Gregorian
/// calendar, days counted from 1 March to put the leap day last).
fn utc(secs: i64) -> String {
    let (days, rest) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02} UTC", rest / 3600, rest % 3600 / 60)
}

#[cfg(test)]
mod tests {
    use super::utc;

    #[test]
    fn dates_in_utc() {
        assert_eq!(utc(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc(1_797_547_500), "2026-12-17 22:45 UTC");
    }
}
