//! The HTML report of `tvl report`: one self-contained page — no script, no
//! network, no file beside it — holding the model as written (comments
//! included), every component with its parameters as written and in SI,
//! the derived facts of the kind table (the editor's hover), the band
//! tables, insertion losses, room levels and sweeps, every figure inline as
//! SVG, and tvl's version and the date. A print stylesheet lays it out for
//! paper (a browser's "print to PDF").
//!
//! All text from the file (names, comments, values) is HTML-escaped: the
//! page shows it and never runs it.

use std::fmt::Write as _;
use std::io::{self, Write};

use tvl_parser::ir::Track;
use tvl_parser::registry::ParamType;
use tvl_parser::syntax::{Item, Opt, Stmt, StmtKind, Value};
use tvl_parser::Registry;

use super::Solved;
use crate::number::{self, db, hz};

/// A figure of the page: the section it belongs to, its caption and SVG.
pub struct PageFigure {
    pub section: Section,
    pub caption: String,
    pub svg: String,
}

/// Where a figure goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// The band levels of the tracks.
    Levels,
    /// The insertion losses.
    InsertionLoss,
    /// The sweep of the i-th `sweep` grid.
    Sweep(usize),
    /// The designs of the file's `choose` alternatives.
    Designs,
}

/// What the page is made of besides the solution.
pub struct Page<'a> {
    pub solved: &'a Solved<'a>,
    /// The file's text as written.
    pub text: &'a str,
    pub registry: &'a Registry,
    /// Per track, per component, the kind table's facts (one line each, in
    /// the hover's Markdown: `code` in backticks).
    pub facts: &'a [Vec<Vec<String>>],
    pub figures: &'a [PageFigure],
    /// With `choose` and a `limit`: every design, the cheapest that meets
    /// the limit and the Pareto front (indices), as `tvl optimize` finds them.
    pub designs: Option<&'a crate::optimize::Outcome>,
    pub version: &'a str,
    /// The date and time the page was made, as text.
    pub date: &'a str,
}

/// `text` with `&`, `<`, `>`, `"` and `'` escaped.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&#39;"),
            c => s.push(c),
        }
    }
    s
}

/// A hover line in HTML: escaped, `code` spans as `<code>`, `**bold**` dropped to text.
fn markdown_line(line: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(&line.replace("**", "")).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            out.push_str(part);
        }
    }
    out
}

const STYLE: &str = r#"
:root { --ink: #1a1a1a; --muted: #555; --rule: #c8c8c8; --band: #f3f5f8; --accent: #0072b2; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", "Segoe UI", Helvetica, Arial, sans-serif; color: var(--ink);
  max-width: 1000px; margin: 2rem auto; padding: 0 1.2rem; line-height: 1.45; font-size: 15px; }
h1 { font-size: 1.7rem; margin: 0 0 .2rem; }
h2 { font-size: 1.3rem; border-bottom: 2px solid var(--accent); padding-bottom: .2rem; margin-top: 2.2rem; }
h3 { font-size: 1.08rem; margin: 1.4rem 0 .4rem; }
.meta { color: var(--muted); margin: 0 0 1rem; }
nav ol { columns: 2; margin: .3rem 0; }
pre.model { background: var(--band); border: 1px solid var(--rule); padding: .8rem 1rem; overflow-x: auto;
  font-size: 13px; line-height: 1.35; white-space: pre; }
pre.model .comment { color: #3b7a3b; font-style: italic; }
table { border-collapse: collapse; margin: .4rem 0 1rem; font-size: 13.5px; }
th, td { border-bottom: 1px solid var(--rule); padding: .22rem .6rem; text-align: left; vertical-align: top; }
th { background: var(--band); font-weight: 600; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.sweep { display: block; overflow-x: auto; max-width: 100%; }
tr.pass td.verdict { color: #00734a; font-weight: 600; }
tr.fail td.verdict { color: #b03a00; font-weight: 600; }
code { font-family: "DejaVu Sans Mono", Consolas, monospace; font-size: .92em; }
ul.facts { margin: .2rem 0 .8rem; padding-left: 1.3rem; }
ul.facts li { margin: .1rem 0; }
figure { margin: 1rem 0 1.6rem; }
figure svg { max-width: 100%; height: auto; display: block; border: 1px solid var(--rule); }
figcaption { color: var(--muted); font-size: .92rem; margin-top: .3rem; }
.note { color: var(--muted); font-size: .92rem; }
footer { color: var(--muted); border-top: 1px solid var(--rule); margin-top: 2.5rem; padding-top: .5rem; font-size: .9rem; }
@media print {
  @page { size: A4; margin: 16mm 14mm; }
  body { max-width: none; margin: 0; padding: 0; font-size: 10.5pt; }
  nav { display: none; }
  h2 { break-before: auto; break-after: avoid; }
  h3 { break-after: avoid; }
  table, figure, pre.model { break-inside: avoid; }
  pre.model { white-space: pre-wrap; font-size: 8.5pt; }
  table { font-size: 8.5pt; }
  table.sweep { display: table; font-size: 6.5pt; }
  table.sweep th, table.sweep td { padding: .1rem .25rem; }
  figure svg { border: none; max-height: 120mm; width: auto; }
  a { color: inherit; text-decoration: none; }
}
"#;

/// Write the page.
pub fn write(w: &mut dyn Write, p: &Page) -> io::Result<()> {
    let mut h = String::new();
    page(&mut h, p).map_err(io::Error::other)?;
    w.write_all(h.as_bytes())
}

fn page(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    let name = escape(s.name);
    writeln!(h, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">")?;
    writeln!(h, "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">")?;
    writeln!(h, "<meta name=\"generator\" content=\"tvl {}\">", escape(p.version))?;
    writeln!(h, "<title>tvl report — {name}</title>\n<style>{STYLE}</style>\n</head>\n<body>")?;
    writeln!(h, "<header>\n<h1>Track vibration report — {name}</h1>")?;
    writeln!(
        h,
        "<p class=\"meta\">Made by <span id=\"tvl-version\">tvl {}</span> on <span id=\"report-date\">{}</span> \
         from <code>{name}</code>: {} track{}, {} comparison{}{}.</p>\n</header>",
        escape(p.version),
        escape(p.date),
        s.model.tracks.len(),
        plural(s.model.tracks.len()),
        s.model.comparisons.len(),
        plural(s.model.comparisons.len()),
        if s.sweeps.is_empty() {
            String::new()
        } else {
            format!(", {} sweep{}", s.sweeps.len(), plural(s.sweeps.len()))
        }
    )?;
    let mut toc = vec![("model", "The model as written"), ("components", "Components and derived facts")];
    toc.push(("levels", "Floor levels per band"));
    if !s.solution.comparisons.is_empty() {
        toc.push(("insertion-loss", "Insertion loss"));
    }
    if !s.excited.is_empty() {
        toc.push(("excitations", "Levels under the excitations"));
    }
    if !s.limits.is_empty() {
        toc.push(("room", "Room levels and the limit"));
    }
    if !s.sweeps.is_empty() {
        toc.push(("sweeps", "Sweeps"));
    }
    if p.designs.is_some() {
        toc.push(("designs", "Designs"));
    }
    writeln!(h, "<nav><strong>Contents</strong><ol>")?;
    for (id, title) in &toc {
        writeln!(h, "<li><a href=\"#{id}\">{title}</a></li>")?;
    }
    writeln!(h, "</ol></nav>")?;

    model(h, p)?;
    components(h, p)?;
    levels(h, p)?;
    if !s.solution.comparisons.is_empty() {
        insertion_loss(h, p)?;
    }
    excitations(h, p)?;
    room(h, p)?;
    sweeps(h, p)?;
    designs(h, p)?;
    writeln!(
        h,
        "<footer>Levels are band values of the steady-state response to the file's loads as written (a unit load \
         in every band unless a force spectrum is given): transfer levels per that load, not a prediction of a \
         pass-by. Made by tvl {} on {}.</footer>\n</body>\n</html>",
        escape(p.version),
        escape(p.date)
    )
}

/// An SI value: the shortest text that reads back as the same number, in
/// exponent notation outside 0.001 … 1e6 (`8e6`, `3.95e11`, `0.15`).
fn si_text(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-3..1e6).contains(&a) {
        number::exact_sci(v)
    } else {
        number::exact(v)
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// The file as written, its comments set apart.
fn model(h: &mut String, p: &Page) -> std::fmt::Result {
    writeln!(h, "<section id=\"model\">\n<h2>The model as written</h2>\n<pre class=\"model\">")?;
    for line in p.text.lines() {
        match comment_start(line) {
            Some(i) => {
                writeln!(h, "{}<span class=\"comment\">{}</span>", escape(&line[..i]), escape(&line[i..]))?;
            }
            None => writeln!(h, "{}", escape(line))?,
        }
    }
    writeln!(h, "</pre>\n</section>")
}

/// Where a `#` comment starts in a line (outside a quoted string).
fn comment_start(line: &str) -> Option<usize> {
    let mut quoted = false;
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '#' if !quoted => return Some(i),
            _ => {}
        }
    }
    None
}

/// A value as written: `0.6m`, `rigid`, `"pad.csv"`.
fn written(v: &Option<Value>) -> String {
    match v {
        Some(Value::Quantity(q)) => format!("{}{}", q.number, q.unit.as_ref().map_or("", |u| u.text.as_str())),
        Some(Value::Name(i)) => i.text.clone(),
        Some(Value::Str(i)) => format!("\"{}\"", i.text),
        None => String::new(),
    }
}

/// Per track: each component, its parameters as written and in SI, and its facts.
fn components(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    writeln!(h, "<section id=\"components\">\n<h2>Components and derived facts</h2>")?;
    writeln!(
        h,
        "<p class=\"note\">Each parameter as the file writes it and in SI; parameters the file leaves out take \
         their default (marked). The facts are those tvl derives from the checked track: depth and loaded area, \
         resonances, static stiffness and deflection.</p>"
    )?;
    for (ti, track) in s.model.tracks.iter().enumerate() {
        let sol = &s.solution.tracks[ti];
        let tid = format!("track-{}", slug(&track.name));
        writeln!(h, "<h3 id=\"{tid}\">Track <code>{}</code></h3>", escape(&track.name))?;
        writeln!(h, "<ul class=\"facts\">")?;
        writeln!(h, "<li>{} nodes: {}</li>", track.nodes.len(), escape(&track.nodes.join(", ")))?;
        writeln!(
            h,
            "<li>footprint on the rock A_t = <span class=\"footprint\">{}</span> m²</li>",
            number::fixed(sol.footprint_area_m2, 3)
        )?;
        let g = &track.grid;
        writeln!(
            h,
            "<li>grid: {} frequencies, {}–{} Hz</li>",
            g.len(),
            hz(g.frequency(0)),
            hz(g.frequency(g.len().saturating_sub(1)))
        )?;
        if let Some(c) = s.model.track_cost(ti) {
            writeln!(h, "<li>cost {} per m of track</li>", number::money(c))?;
        }
        for l in &track.loads {
            writeln!(
                h,
                "<li>load {} N at <code>{}</code> (node <code>{}</code>)</li>",
                number::value(l.amplitude),
                escape(&track.components[l.component].name),
                escape(&track.nodes[l.node])
            )?;
        }
        writeln!(h, "</ul>")?;
        writeln!(
            h,
            "<table class=\"components\" id=\"{tid}-components\">\n<thead><tr><th>component</th><th>kind</th>\
             <th>parameter</th><th class=\"num\">as written</th><th class=\"num\">SI</th><th>SI unit</th></tr></thead>\n<tbody>"
        )?;
        let written_params = written_params(s.tree, &track.name);
        for (ci, c) in track.components.iter().enumerate() {
            let kind_name = written_params.iter().find(|w| w.0 == c.name).map(|w| w.1.clone()).unwrap_or_default();
            let params: Vec<(String, String)> =
                written_params.iter().find(|w| w.0 == c.name).map(|w| w.2.clone()).unwrap_or_default();
            let si = tvl_solver::kinds::values_si(&c.kind);
            let schema = p.registry.get(&kind_name);
            let unit = |key: &str| {
                schema.and_then(|k| k.params.iter().find(|q| q.name == key)).map(|q| match &q.ty {
                    ParamType::Quantity(d) => d.si_unit(),
                    _ => String::new(),
                })
            };
            let mut rows: Vec<(String, String, String, String)> = vec![];
            for (key, text) in &params {
                let si_value = si.iter().find(|(k, _)| k == key).map(|(_, v)| si_text(*v)).unwrap_or_default();
                rows.push((key.clone(), text.clone(), si_value, unit(key).unwrap_or_default()));
            }
            for (key, v) in &si {
                if !params.iter().any(|(k, _)| k == key) {
                    rows.push((key.clone(), "(default)".into(), si_text(*v), unit(key).unwrap_or_default()));
                }
            }
            if rows.is_empty() {
                rows.push((String::new(), String::new(), String::new(), String::new()));
            }
            let n = rows.len();
            for (i, (key, text, si_value, u)) in rows.iter().enumerate() {
                write!(h, "<tr>")?;
                if i == 0 {
                    write!(
                        h,
                        "<td rowspan=\"{n}\"><code>{}</code></td><td rowspan=\"{n}\">{}</td>",
                        escape(&c.name),
                        escape(&kind_name)
                    )?;
                }
                writeln!(
                    h,
                    "<td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                    escape(key),
                    escape(text),
                    escape(si_value),
                    escape(u)
                )?;
            }
            let facts = p.facts.get(ti).and_then(|f| f.get(ci));
            if let Some(facts) = facts.filter(|f| !f.is_empty()) {
                write!(h, "<tr class=\"facts\"><td></td><td colspan=\"5\"><ul class=\"facts\">")?;
                for f in facts {
                    write!(h, "<li>{}</li>", markdown_line(f.trim_start_matches("- ")))?;
                }
                writeln!(h, "</ul></td></tr>")?;
            }
        }
        writeln!(h, "</tbody>\n</table>")?;
    }
    writeln!(h, "</section>")
}

/// Per component statement of a track: its name, kind and `(key, value as
/// written)` parameters.
type Written = (String, String, Vec<(String, String)>);

fn written_params(tree: &tvl_parser::syntax::SyntaxTree, track: &str) -> Vec<Written> {
    let Some(block) = tree.items.iter().find_map(|i| match i {
        Item::Track(b) if b.name.as_ref().is_some_and(|n| n.text == track) => Some(b),
        _ => None,
    }) else {
        return vec![];
    };
    block
        .body
        .iter()
        .filter_map(|i| match i {
            Item::Stmt(Stmt { kind: StmtKind::Component { kind, name, params }, .. }) => Some((
                name.text.clone(),
                kind.text.clone(),
                params.iter().map(|o: &Opt| (o.key.text.clone(), written(&o.value))).collect(),
            )),
            _ => None,
        })
        .collect()
}

/// An id-safe form of a name.
fn slug(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '-' }).collect()
}

fn figures(h: &mut String, p: &Page, section: Section) -> std::fmt::Result {
    for f in p.figures.iter().filter(|f| f.section == section) {
        writeln!(h, "<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>", f.svg, escape(&f.caption))?;
    }
    Ok(())
}

/// A table of band values: the header cells (with their units) and per band the cells.
fn band_table(h: &mut String, id: &str, heads: &[&str], bands: &[f64], columns: &[&[f64]]) -> std::fmt::Result {
    write!(h, "<table class=\"bands\" id=\"{id}\">\n<thead><tr><th class=\"num\">band (Hz)</th>")?;
    for head in heads {
        write!(h, "<th class=\"num\">{head}</th>")?;
    }
    writeln!(h, "</tr></thead>\n<tbody>")?;
    for (i, f) in bands.iter().enumerate() {
        write!(h, "<tr data-band=\"{}\"><td class=\"num\">{}</td>", hz(*f), hz(*f))?;
        for col in columns {
            write!(h, "<td class=\"num\">{}</td>", col.get(i).map_or(String::new(), |v| cell(*v)))?;
        }
        writeln!(h, "</tr>")?;
    }
    writeln!(h, "</tbody>\n</table>")
}

/// A level in a cell: two decimals as the text table, `−∞` for a response below the float range.
fn cell(v: f64) -> String {
    if v == f64::NEG_INFINITY {
        "−∞".into()
    } else if v.is_nan() {
        "NaN".into()
    } else {
        db(v)
    }
}

fn levels(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    writeln!(h, "<section id=\"levels\">\n<h2>Floor levels per band</h2>")?;
    writeln!(
        h,
        "<p class=\"note\">Third-octave band values at the tunnel floor under each track's loads as written: the \
         floor velocity level L_v and the force on the floor L_F.</p>"
    )?;
    for (ti, t) in s.solution.tracks.iter().enumerate() {
        writeln!(h, "<h3>Track <code>{}</code> — {}</h3>", escape(&t.name), escape(&loads(&s.model.tracks[ti])))?;
        let (_, din) = tvl_solver::levels::velocity_levels(&t.bands);
        band_table(
            h,
            &format!("levels-{}", slug(&t.name)),
            &["L_v (dB re 1e-9 m/s)", "L_v (dB re 5e-8 m/s)", "L_F (dB re 1 N)"],
            &t.bands.layout.nominal_hz,
            &[&t.bands.floor_velocity_db, &din, &t.bands.floor_force_db],
        )?;
    }
    figures(h, p, Section::Levels)?;
    writeln!(h, "</section>")
}

/// A track's loads in words.
fn loads(t: &Track) -> String {
    let list: Vec<String> = t
        .loads
        .iter()
        .map(|l| format!("per load {} N at {}", number::value(l.amplitude), t.components[l.component].name))
        .collect();
    list.join(", ")
}

fn insertion_loss(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    writeln!(h, "<section id=\"insertion-loss\">\n<h2>Insertion loss</h2>")?;
    writeln!(
        h,
        "<p class=\"note\">IL_F = 20 lg|F_R/F_T| from the floor force, IL_a = 20 lg|a_R/a_T| from the floor \
         acceleration (which also counts the footprint). Positive: the track transmits less than its reference.</p>"
    )?;
    for c in &s.solution.comparisons {
        let (t, r) = (s.track(c.track), s.track(c.reference));
        writeln!(h, "<h3><code>{}</code> against <code>{}</code></h3>", escape(t), escape(r))?;
        band_table(
            h,
            &format!("il-{}-{}", slug(t), slug(r)),
            &["IL_F (dB)", "IL_a (dB)"],
            &c.bands.layout.nominal_hz,
            &[&c.bands.il_force_db, &c.bands.il_acceleration_db],
        )?;
    }
    figures(h, p, Section::InsertionLoss)?;
    writeln!(h, "</section>")
}

fn excitations(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    if s.excited.is_empty() {
        return Ok(());
    }
    writeln!(h, "<section id=\"excitations\">\n<h2>Levels under the excitations</h2>")?;
    for x in s.excited {
        let t = &s.solution.tracks[x.track];
        let (lv, din) = x.velocity_db();
        let f = x.force_db();
        writeln!(
            h,
            "<h3>Track <code>{}</code> under its {} at <code>{}</code></h3>\n<p class=\"note\">The band force \
             replaces the unit load.</p>",
            escape(&t.name),
            escape(x.kind),
            escape(&x.component)
        )?;
        band_table(
            h,
            &format!("excited-{}", slug(&t.name)),
            &["F (dB re 1 N)", "L_v (dB re 1e-9 m/s)", "L_v (dB re 5e-8 m/s)"],
            &t.bands.layout.nominal_hz,
            &[&f, &lv, &din],
        )?;
    }
    writeln!(h, "</section>")
}

fn room(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    if s.limits.is_empty() {
        return Ok(());
    }
    writeln!(h, "<section id=\"room\">\n<h2>Room levels and the limit</h2>")?;
    for (k, l) in s.limits.iter().enumerate() {
        // The first receiver keeps the ids of a file with one limit.
        let suffix = if k == 0 { String::new() } else { format!("-{}", slug(&l.receiver)) };
        if s.limits.len() > 1 {
            writeln!(h, "<h3 id=\"receiver{suffix}\">Receiver <code>{}</code></h3>", escape(&l.receiver))?;
        }
        let what = match l.limit_dba {
            Some(x) => format!("Limit <strong id=\"limit{suffix}\">{} dB(A)</strong>", number::level(x)),
            None => format!("<strong id=\"limit{suffix}\">Per-band limit</strong>"),
        };
        let bands = if l.band_limits.is_empty() {
            String::new()
        } else {
            " Per band, the unweighted L_p must not exceed the band's limit.".to_string()
        };
        let margin = if l.safety_margin_db == 0.0 {
            String::new()
        } else {
            format!(
                " Safety margin {} dB: a track passes when every level is at most its limit − {} dB; the margins \
                 shown are limit − level.",
                number::level(l.safety_margin_db),
                number::level(l.safety_margin_db)
            )
        };
        writeln!(
            h,
            "<p>{what} in the room, transfer <code>{}</code> ({} method): \
             L_p = L_v (re 1e-9 m/s) + transfer, A-weighted and summed over the bands.{bands}{margin}</p>",
            escape(&l.transfer),
            escape(l.method.as_str())
        )?;
        writeln!(
            h,
            "<table class=\"verdicts\" id=\"room-totals{suffix}\">\n<thead><tr><th>track</th>\
             <th class=\"num\">L_pA (dB(A))</th><th class=\"num\">margin (dB)</th><th>verdict</th>\
             <th class=\"num\">cost per m</th><th>governing excitation</th></tr></thead>\n<tbody>"
        )?;
        for a in &l.tracks {
            let cost = s.model.track_cost(a.track).map(number::money).unwrap_or_default();
            writeln!(
                h,
                "<tr class=\"{}\" data-track=\"{}\"><td><code>{}</code></td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td class=\"verdict\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                if a.pass { "pass" } else { "fail" },
                escape(s.track(a.track)),
                escape(s.track(a.track)),
                number::level(a.levels.total_dba),
                number::signed(a.margin_db),
                if a.pass { "meets the limit" } else { "over the limit" },
                cost,
                escape(a.excitation.as_deref().unwrap_or("its loads"))
            )?;
        }
        writeln!(h, "</tbody>\n</table>")?;
        if let Some((a, c)) = super::cheapest_passing(s.model, l) {
            writeln!(
                h,
                "<p>Cheapest track that meets the limit: <code>{}</code> (cost {} per m, {} dB(A)).</p>",
                escape(s.track(a.track)),
                number::money(c),
                number::level(a.levels.total_dba)
            )?;
        }
        for a in &l.tracks {
            let r = &a.levels;
            writeln!(h, "<h3>Track <code>{}</code> per band</h3>", escape(s.track(a.track)))?;
            let id = format!("room-{}{suffix}", slug(s.track(a.track)));
            if a.band_margin_db.is_empty() {
                band_table(
                    h,
                    &id,
                    &["L_v (dB)", "transfer (dB)", "L_p (dB)", "A (dB)", "L_pA (dB(A))"],
                    &r.nominal_hz,
                    &[&r.velocity_db, &r.transfer_db, &r.room_db, &r.a_weighting_db, &r.room_dba],
                )?;
            } else {
                let limit: Vec<f64> = r.room_db.iter().zip(&a.band_margin_db).map(|(l, m)| l + m).collect();
                band_table(
                    h,
                    &id,
                    &["L_v (dB)", "transfer (dB)", "L_p (dB)", "limit (dB)", "margin (dB)", "A (dB)", "L_pA (dB(A))"],
                    &r.nominal_hz,
                    &[
                        &r.velocity_db,
                        &r.transfer_db,
                        &r.room_db,
                        &limit,
                        &a.band_margin_db,
                        &r.a_weighting_db,
                        &r.room_dba,
                    ],
                )?;
            }
        }
    }
    writeln!(h, "</section>")
}

fn sweeps(h: &mut String, p: &Page) -> std::fmt::Result {
    let s = p.solved;
    if s.sweeps.is_empty() {
        return Ok(());
    }
    writeln!(h, "<section id=\"sweeps\">\n<h2>Sweeps</h2>")?;
    for (si, sw) in s.sweeps.iter().enumerate() {
        let track = s.model.tracks[sw.track].name.as_str();
        let units = super::table::written_units(s.tree, track);
        let unit = |i: usize| units.get(i).cloned().flatten();
        let heads: Vec<String> = sw
            .parameters
            .iter()
            .enumerate()
            .map(|(i, p)| match unit(i) {
                Some((u, _)) => format!("{} ({})", escape(p), escape(&u)),
                None => escape(p),
            })
            .collect();
        let table = |h: &mut String, id: String, title: String, data: &[Vec<f64>]| -> std::fmt::Result {
            writeln!(h, "<h3>{title}</h3>")?;
            write!(h, "<table class=\"sweep\" id=\"{id}\">\n<thead><tr>")?;
            for head in &heads {
                write!(h, "<th class=\"num\">{head}</th>")?;
            }
            for f in &sw.nominal_hz {
                write!(h, "<th class=\"num\">{} Hz</th>", hz(*f))?;
            }
            writeln!(h, "</tr></thead>\n<tbody>")?;
            for (vals, row) in sw.values.iter().zip(data) {
                write!(h, "<tr>")?;
                for (i, &x) in vals.iter().enumerate() {
                    write!(h, "<td class=\"num\">{}</td>", number::value(unit(i).map_or(x, |(_, f)| x / f)))?;
                }
                for &v in row {
                    write!(h, "<td class=\"num\">{}</td>", cell(v))?;
                }
                writeln!(h, "</tr>")?;
            }
            writeln!(h, "</tbody>\n</table>")
        };
        table(
            h,
            format!("sweep-{si}-floor"),
            format!(
                "Sweep of <code>{}</code> over {} ({} points): floor velocity L_v (dB re 1e-9 m/s)",
                escape(track),
                escape(&sw.parameters.join(" × ")),
                sw.values.len()
            ),
            &sw.floor_velocity_db,
        )?;
        for c in &sw.comparisons {
            table(
                h,
                format!("sweep-{si}-il-{}", slug(&s.model.tracks[c.reference].name)),
                format!(
                    "Sweep of <code>{}</code> against <code>{}</code>: insertion loss IL_a (dB, positive: less \
                     transmitted)",
                    escape(track),
                    escape(&s.model.tracks[c.reference].name)
                ),
                &c.il_acceleration_db,
            )?;
        }
        figures(h, p, Section::Sweep(si))?;
    }
    writeln!(h, "</section>")
}

/// The designs of `tvl optimize`: the cheapest that meets the limit, the
/// Pareto front, the figure.
fn designs(h: &mut String, p: &Page) -> std::fmt::Result {
    let Some(o) = p.designs else { return Ok(()) };
    writeln!(h, "<section id=\"designs\">\n<h2>Designs</h2>")?;
    writeln!(
        h,
        "<p>{} designs: every combination of the file's <code>choose</code> alternatives, each solved and \
         assessed against the limit (as <code>tvl optimize</code>); {} meet it.</p>",
        o.designs, o.compliant
    )?;
    match &o.cheapest {
        Some(d) => writeln!(
            h,
            "<p id=\"cheapest-design\">Cheapest design that meets the limit: <code>{}</code> — cost {} per m, {} \
             dB(A), margin {} dB.</p>",
            escape(&super::table::describe(d)),
            d.cost_per_m.map(number::money).unwrap_or_default(),
            number::level(d.total_dba),
            number::signed(d.margin_db)
        )?,
        None => writeln!(h, "<p id=\"cheapest-design\">No design with a cost meets the limit.</p>")?,
    }
    writeln!(
        h,
        "<h3>Pareto front (cheapest first)</h3>\n<table class=\"designs\" id=\"pareto\">\n<thead><tr>\
         <th>design</th><th class=\"num\">cost per m</th><th class=\"num\">L_pA (dB(A))</th>\
         <th class=\"num\">margin (dB)</th><th>verdict</th></tr></thead>\n<tbody>"
    )?;
    for d in &o.pareto {
        writeln!(
            h,
            "<tr class=\"{}\"><td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
             <td class=\"num\">{}</td><td class=\"verdict\">{}</td></tr>",
            if d.pass { "pass" } else { "fail" },
            escape(&super::table::describe(d)),
            d.cost_per_m.map(number::money).unwrap_or_default(),
            number::level(d.total_dba),
            number::signed(d.margin_db),
            if d.pass { "meets the limit" } else { "over the limit" }
        )?;
    }
    writeln!(h, "</tbody>\n</table>")?;
    figures(h, p, Section::Designs)?;
    writeln!(h, "</section>")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_text_is_escaped() {
        assert_eq!(escape(r#"<a href="x">&'"#), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
        assert_eq!(markdown_line("- area `mat` <b>"), "- area <code>mat</code> &lt;b&gt;");
    }

    #[test]
    fn comments_start_outside_strings() {
        assert_eq!(comment_start("track a { # the reference"), Some(10));
        assert_eq!(comment_start("measured p file=\"a#b.csv\" # c"), Some(26));
        assert_eq!(comment_start("no comment"), None);
    }
}
