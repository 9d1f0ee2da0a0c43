//! `tvl solve`: check, solve every track and comparison, and write a table,
//! CSV or JSON (docs/outputs.md, docs/schema/solve.schema.json).

use std::io::{self, Write};
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;
use tvl_parser::ir::Model;
use tvl_parser::{Code, Diagnostic};
use tvl_solver::levels::{Excited, LimitReport};
use tvl_solver::{Complex64, ModelSolution, SolveError, SweepSolution, TrackSolution};

use crate::files::{self, Source};
use crate::output;
use crate::sweeps;

#[derive(Args, Debug)]
pub struct SolveArgs {
    /// The .tvl file to solve.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// `table`: a readable summary (band levels per track, band IL per
    /// comparison); `csv` and `json`: everything, for tools.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write to this file (atomically: the old file or the new one, never half)
    /// instead of standard output.
    #[arg(long, short, value_name = "PATH")]
    pub output: Option<PathBuf>,
    /// The node quantity in CSV columns: displacement (m), velocity (m/s) or
    /// acceleration (m/s²).
    #[arg(long, value_enum, default_value_t = Quantity::Disp)]
    pub quantity: Quantity,
    /// CSV of third-octave band values instead of one row per frequency.
    #[arg(long)]
    pub bands: bool,
    /// Exit with status 1 when any track exceeds the file's `limit` (status 2
    /// when the file has no `limit` statement).
    #[arg(long)]
    pub require_limit: bool,
    /// Treat warnings as errors: exit with status 1 when any warning is
    /// reported (for scripts and CI): nothing is solved or written then.
    #[arg(long)]
    pub deny_warnings: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Table,
    Csv,
    Json,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Quantity {
    Disp,
    Vel,
    Acc,
}

/// Refuses a solve that would keep more than
/// [`tvl_parser::budget::MAX_SPECTRA_VALUES`] node values, naming what asked
/// for them, the memory they take and what to do instead.
pub fn spectra_fit(model: &tvl_parser::ir::Model, what: &str) -> Result<(), String> {
    use tvl_parser::budget;
    let values = budget::spectra_values(model);
    if values <= budget::MAX_SPECTRA_VALUES {
        return Ok(());
    }
    Err(format!(
        "{what} keeps every node at every frequency: {} values (about {} in memory), above the limit of {}; \
         write the band table (`--format table`, or `--format csv --bands`), or use fewer frequencies or sublayers",
        budget::count(values),
        budget::bytes(values * budget::JSON_BYTES_PER_VALUE),
        budget::count(budget::MAX_SPECTRA_VALUES)
    ))
}

pub fn run(args: &SolveArgs, env: &crate::Env) -> u8 {
    if args.bands && args.format != Format::Csv {
        eprintln!("tvl: warning: --bands applies to --format csv only; ignored");
    }
    if args.quantity != Quantity::Disp && (args.format != Format::Csv || args.bands) {
        eprintln!(
            "tvl: warning: --quantity applies to the per-frequency CSV (--format csv without --bands) only; ignored"
        );
    }
    let outputs: Vec<(&str, &std::path::Path)> = args.output.iter().map(|p| ("--output", p.as_path())).collect();
    if let Err(msg) = output::check_outputs(&outputs, &[&args.file]) {
        eprintln!("tvl: {msg}");
        return 2;
    }
    let src = match env.load_model_denying(&args.file, "solved", args.deny_warnings) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let model = src.checked.model.as_ref().expect("load_model returns a checked model");
    if env.verbose {
        // The E of each slice of a layer with `E=PROFILE`.
        for t in &model.tracks {
            for c in &t.components {
                if let tvl_parser::ir::ComponentKind::Layer { thickness, slice_e: Some(es), .. } = &c.kind {
                    let h = thickness / es.len() as f64;
                    let list: Vec<String> = es
                        .iter()
                        .enumerate()
                        .map(|(i, e)| format!("{:.3}m {:.1}MPa", (i as f64 + 0.5) * h, e / 1e6))
                        .collect();
                    eprintln!(
                        "{}: layer `{}`: {} slices, E at mid-slice depth in the layer: {}",
                        t.name,
                        c.name,
                        es.len(),
                        list.join(", ")
                    );
                }
            }
        }
    }
    // The table and the band CSV need band values only: they stream, holding
    // no spectrum, so memory does not grow with the grid.
    // A `roughness` needs every frequency's driving-point receptance: no streaming.
    let roughness =
        model.excitations.iter().any(|e| matches!(e.kind, tvl_parser::ir::ExcitationKind::Roughness { .. }));
    let bands_only = !roughness && (args.format == Format::Table || (args.format == Format::Csv && args.bands));
    if !bands_only {
        let what = match args.format {
            Format::Json => "`--format json`",
            Format::Csv => "`--format csv`",
            Format::Table => "a `roughness` excitation",
        };
        if let Err(msg) = spectra_fit(model, what) {
            eprintln!("tvl: {}: {msg}", src.name);
            return 2;
        }
    }
    let solved = if bands_only {
        tvl_solver::solve_model_bands(model, tvl_solver::SolveOptions::default())
    } else {
        tvl_solver::solve_model(model)
    };
    let solved = solved.and_then(|s| Ok((s, sweeps::solve_all(model)?)));
    if args.require_limit && model.limit.is_none() {
        eprintln!("tvl: --require-limit: {} has no `limit` statement (e.g. `limit 32dBA transfer=NAME`)", src.name);
        return 2;
    }
    let (solution, sweeps) = match solved {
        Ok(s) => s,
        Err(e) => {
            let d = solve_diagnostic(&src, &e);
            files::report(&src, std::slice::from_ref(&d));
            return 1;
        }
    };
    if warn_non_finite(&src, &solution) && args.deny_warnings {
        eprintln!("{}: warnings and --deny-warnings: nothing written", src.name);
        return 1;
    }
    let limit = tvl_solver::levels::assess_model(model, &solution);
    let excited = tvl_solver::levels::excited_model(model, &solution);
    let result = output::emit(args.output.as_deref(), |w| match args.format {
        Format::Table => {
            write_table(w, &src, model, &solution)?;
            write_excited_table(w, &solution, &excited)?;
            if let Some(l) = &limit {
                write_limit_table(w, model, &solution, l, &excited)?;
            }
            sweeps::write_table(w, model, &src.checked.tree, &sweeps)
        }
        Format::Json => write_json(w, &solution, model, &sweeps, limit.as_ref(), &excited),
        Format::Csv if args.bands => {
            write_csv_bands(w, &solution)?;
            write_excited_csv(w, &solution, &excited)?;
            if let Some(l) = &limit {
                write_limit_csv(w, &solution, l)?;
            }
            sweeps::write_csv(w, model, &sweeps)
        }
        Format::Csv => {
            write_csv(w, &solution, args.quantity)?;
            sweeps::write_csv(w, model, &sweeps)
        }
    });
    match result {
        Ok(()) if args.require_limit && limit.as_ref().is_some_and(|l| !l.all_pass()) => {
            let l = limit.as_ref().expect("checked above");
            let failed: Vec<&str> =
                l.tracks.iter().filter(|a| !a.pass).map(|a| solution.tracks[a.track].name.as_str()).collect();
            eprintln!(
                "tvl: --require-limit: over the limit of {} dB(A): {} ({} of {} tracks)",
                fmt_db(l.limit_dba),
                failed.join(", "),
                failed.len(),
                l.tracks.len()
            );
            1
        }
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("tvl: {msg}");
            2
        }
    }
}

/// Says on standard error which band levels are not finite numbers: a floor
/// response that died out below the floating-point range (−∞ dB, `null` in
/// JSON), or an insertion loss between two such responses (NaN). Returns
/// whether it said anything.
fn warn_non_finite(src: &Source, sol: &tvl_solver::ModelSolution) -> bool {
    let mut warned = false;
    // "the 125, 160 Hz bands" where `v` is not finite, if anywhere.
    let bad = |v: &[f64], layout: &tvl_solver::BandLayout| -> Option<String> {
        let bands: Vec<String> =
            v.iter().zip(&layout.nominal_hz).filter(|(x, _)| !x.is_finite()).map(|(_, n)| fmt_hz(*n)).collect();
        let plural = if bands.len() == 1 { "" } else { "s" };
        (!bands.is_empty()).then(|| format!("the {} Hz band{plural}", bands.join(", ")))
    };
    for t in &sol.tracks {
        if let Some(bands) = bad(&t.bands.floor_velocity_db, &t.bands.layout) {
            warned = true;
            eprintln!(
                "tvl: {}: warning: track `{}`: the floor velocity is zero or below the floating-point range (−∞ dB) \
                 in {bands}: nothing measurable reaches the floor there",
                src.name, t.name
            );
        }
    }
    for c in &sol.comparisons {
        if let Some(bands) = bad(&c.bands.il_acceleration_db, &c.bands.layout) {
            warned = true;
            eprintln!(
                "tvl: {}: warning: insertion loss of `{}` against `{}` is not a number in {bands}: \
                 a floor response there is below the floating-point range",
                src.name, sol.tracks[c.track].name, sol.tracks[c.reference].name
            );
        }
    }
    warned
}

/// A solve error as a diagnostic on the statement it names.
pub fn solve_diagnostic(src: &Source, e: &SolveError) -> Diagnostic {
    solve_error_diagnostic(&src.checked, e)
}

/// A solve error as a diagnostic on the statement it names, in the checked
/// file `checked` (the file itself, or one design of `tvl optimize`): the one
/// mapping of [`SolveError`] to codes and messages.
pub fn solve_error_diagnostic(checked: &tvl_parser::Checked, e: &SolveError) -> Diagnostic {
    let span = e.source().map(|id| checked.span_of(id)).unwrap_or_default();
    // The component a source names, as the user wrote it. Source ids are
    // unique in a file, so this also finds it when the track's name carries a
    // sweep point.
    let component = |id: tvl_parser::ir::SourceId| {
        checked.model.iter().flat_map(|m| &m.tracks).flat_map(|t| &t.components).find(|c| c.source == id)
    };
    match e {
        SolveError::Singular { track, frequency_hz, .. } => Diagnostic::new(
            Code::Singular,
            span,
            format!("the dynamic stiffness of track `{track}` is singular at {} Hz", fmt_hz(*frequency_hz)),
        )
        .with_label("singular here")
        .with_help("an undamped resonance falls exactly on a grid frequency: add damping (`damp=…`) or move the grid"),
        SolveError::IllConditioned { track, frequency_hz, source, ratio } => {
            let what = component(*source).map_or_else(String::new, |c| format!(": `{}` is the stiffest part", c.name));
            Diagnostic::new(
                Code::Singular,
                span,
                format!(
                    "the dynamic stiffness of track `{track}` cannot be solved at {} Hz: its stiffnesses differ by a \
                     factor of {ratio:.1e}, beyond the precision of 64-bit numbers",
                    fmt_hz(*frequency_hz)
                ),
            )
            .with_label(format!("ill-conditioned{what}"))
            .with_help(
                "this is no resonance but rounding: a thickness, modulus, density or stiffness in this track is \
                 out of all proportion to the others: check the values and their units",
            )
        }
        SolveError::Overflow { track, frequency_hz, source } => match component(*source) {
            // A damped component whose own stiffness left the floating-point range.
            Some(c) => Diagnostic::new(
                Code::Overflow,
                span,
                format!(
                    "the dynamic stiffness of `{}` in track `{track}` at {} Hz is beyond the range of \
                     floating-point numbers",
                    c.name,
                    fmt_hz(*frequency_hz)
                ),
            )
            .with_label("overflows here")
            .with_help(format!(
                "`{}` is damped, so this is no resonance: one of its values (a density, mass, modulus or size \
                 near 1e308, or a thickness near 1e-308) is out of range: check the values and their units",
                c.name
            )),
            None => Diagnostic::new(
                Code::Overflow,
                span,
                format!(
                    "the response of track `{track}` at {} Hz is beyond the range of floating-point numbers",
                    fmt_hz(*frequency_hz)
                ),
            )
            .with_label("overflows here")
            .with_help(
                "a load, mass, modulus or size in this track is near 1e308 (or a thickness near 1e-308): \
                 check the values and their units",
            ),
        },
        SolveError::Plugin { track, plugin, kind, component: id, frequency_hz, message } => {
            // Drop the solver's "the plugin reported:" when the host's text
            // already says "the plugin …".
            let name = component(*id).map_or("?", |c| c.name.as_str());
            let message = message.strip_prefix("the plugin reported: ").unwrap_or(message);
            Diagnostic::new(
                Code::Plugin,
                span,
                format!(
                    "plugin `{plugin}`, kind `{kind}`, component `{name}` of track `{track}` failed at {} Hz: {message}",
                    fmt_hz(*frequency_hz)
                ),
            )
            .with_label(format!("this `{kind}` component"))
            .with_help(
                "nothing was written. A panic, a non-finite or a non-symmetric stiffness is a bug in the \
                 plugin; another status means it cannot evaluate this component here (its message says why)",
            )
        }
        SolveError::EmptyBand { .. } | SolveError::GridMismatch { .. } => {
            Diagnostic::new(Code::Frequency, span, e.to_string())
        }
        _ => Diagnostic::new(Code::Structure, span, e.to_string()),
    }
}

fn fmt_hz(f: f64) -> String {
    let s = format!("{f:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

// ---------------------------------------------------------------------------
// Table

fn write_table(w: &mut dyn Write, src: &Source, model: &Model, sol: &ModelSolution) -> io::Result<()> {
    writeln!(w, "{}", src.name)?;
    for (ti, (t, track)) in sol.tracks.iter().zip(&model.tracks).enumerate() {
        let g = &track.grid;
        let cost =
            model.track_cost(ti).map(|c| format!(", cost {} per m", crate::cost::display(c))).unwrap_or_default();
        writeln!(w)?;
        writeln!(
            w,
            "track {} — {} node{}, {} frequenc{} {}–{} Hz, footprint {:.3} m²{cost}",
            t.name,
            t.nodes.len(),
            if t.nodes.len() == 1 { "" } else { "s" },
            g.len(),
            if g.len() == 1 { "y" } else { "ies" },
            fmt_hz(g.frequency(0)),
            fmt_hz(g.frequency(g.len() - 1)),
            t.footprint_area_m2
        )?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "band Hz", "L_v dB", "L_v dB", "L_F dB")?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "", "re 1e-9 m/s", "re 5e-8 m/s", "re 1 N")?;
        let (_, din) = tvl_solver::levels::velocity_levels(&t.bands);
        for (i, nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(
                w,
                "  {:>8}  {:>12.2}  {:>12.2}  {:>12.2}",
                fmt_hz(*nom),
                t.bands.floor_velocity_db[i],
                din[i],
                t.bands.floor_force_db[i]
            )?;
        }
    }
    for c in &sol.comparisons {
        let (t, r) = (&sol.tracks[c.track].name, &sol.tracks[c.reference].name);
        writeln!(w)?;
        writeln!(w, "insertion loss of {t} against {r} (positive: {t} transmits less)")?;
        writeln!(w, "  {:>8}  {:>10}  {:>10}", "band Hz", "IL_F dB", "IL_a dB")?;
        for (i, nom) in c.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(
                w,
                "  {:>8}  {:>10.2}  {:>10.2}",
                fmt_hz(*nom),
                c.bands.il_force_db[i],
                c.bands.il_acceleration_db[i]
            )?;
        }
    }
    Ok(())
}

fn fmt_db(x: f64) -> String {
    format!("{x:.1}")
}

/// The noise-limit section: per track the room levels per band, the total in
/// dB(A), pass/fail and the margin.
fn write_excited_table(w: &mut dyn Write, sol: &ModelSolution, excited: &[Excited]) -> io::Result<()> {
    for x in excited {
        let t = &sol.tracks[x.track];
        let (lv, din) = x.velocity_db();
        let f = x.force_db();
        writeln!(w)?;
        writeln!(w, "track {} under its {} at {} (band force replaces the unit load)", t.name, x.kind, x.component)?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "band Hz", "F dB", "L_v dB", "L_v dB")?;
        writeln!(w, "  {:>8}  {:>12}  {:>12}  {:>12}", "", "re 1 N", "re 1e-9 m/s", "re 5e-8 m/s")?;
        for (i, nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(w, "  {:>8}  {:>12.2}  {:>12.2}  {:>12.2}", fmt_hz(*nom), f[i], lv[i], din[i])?;
        }
    }
    Ok(())
}

fn write_excited_csv(w: &mut dyn Write, sol: &ModelSolution, excited: &[Excited]) -> io::Result<()> {
    for x in excited {
        let t = &sol.tracks[x.track];
        let (lv, din) = x.velocity_db();
        let f = x.force_db();
        writeln!(w)?;
        writeln!(w, "# track {} under its {} at {}", t.name, x.kind, x.component)?;
        writeln!(w, "nominal_hz,force_db,floor_velocity_db,floor_velocity_db_re_5e8")?;
        for (i, nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(w, "{nom},{},{},{}", f[i], lv[i], din[i])?;
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct JsonExcited<'a> {
    track: &'a str,
    kind: &'a str,
    component: &'a str,
    nominal_hz: &'a [f64],
    force_db: Vec<f64>,
    floor_velocity_db: Vec<f64>,
    floor_velocity_db_re_5e8: Vec<f64>,
}

fn json_excited<'a>(sol: &'a ModelSolution, x: &'a Excited) -> JsonExcited<'a> {
    let (lv, din) = x.velocity_db();
    JsonExcited {
        track: &sol.tracks[x.track].name,
        kind: x.kind,
        component: &x.component,
        nominal_hz: &sol.tracks[x.track].bands.layout.nominal_hz,
        force_db: x.force_db(),
        floor_velocity_db: lv,
        floor_velocity_db_re_5e8: din,
    }
}

fn write_limit_table(
    w: &mut dyn Write,
    model: &Model,
    sol: &ModelSolution,
    l: &LimitReport,
    excited: &[Excited],
) -> io::Result<()> {
    writeln!(w)?;
    writeln!(
        w,
        "noise limit {} dB(A) in the room, transfer {} ({} method): L_p = L_v(re 1e-9 m/s) + transfer",
        fmt_db(l.limit_dba),
        l.transfer,
        l.method.as_str()
    )?;
    for a in &l.tracks {
        let r = &a.levels;
        writeln!(w)?;
        let under = match excited.iter().find(|x| x.track == a.track) {
            Some(x) => format!(" (under its {} at {})", x.kind, x.component),
            None => String::new(),
        };
        let cost =
            model.track_cost(a.track).map(|c| format!(", cost {} per m", crate::cost::display(c))).unwrap_or_default();
        writeln!(
            w,
            "track {}{under} — {:.1} dB(A): {}, margin {:+.1} dB{cost}",
            sol.tracks[a.track].name,
            r.total_dba,
            if a.pass { "PASS" } else { "FAIL" },
            a.margin_db
        )?;
        writeln!(
            w,
            "  {:>8}  {:>9}  {:>9}  {:>9}  {:>9}  {:>9}",
            "band Hz", "L_v dB", "transfer", "L_p dB", "A dB", "L_pA dBA"
        )?;
        for i in 0..r.nominal_hz.len() {
            writeln!(
                w,
                "  {:>8}  {:>9.2}  {:>9.2}  {:>9.2}  {:>9.2}  {:>9.2}",
                fmt_hz(r.nominal_hz[i]),
                r.velocity_db[i],
                r.transfer_db[i],
                r.room_db[i],
                r.a_weighting_db[i],
                r.room_dba[i]
            )?;
        }
    }
    let failed = l.tracks.iter().filter(|a| !a.pass).count();
    writeln!(w)?;
    let (met, n) = (l.tracks.len() - failed, l.tracks.len());
    let verb = if met == 1 { "meets" } else { "meet" };
    writeln!(w, "{met} of {n} tracks {verb} the limit")?;
    if let Some((a, c)) = cheapest_passing(model, l) {
        writeln!(
            w,
            "cheapest track that meets the limit: {} (cost {} per m, {:.1} dB(A))",
            sol.tracks[a.track].name,
            crate::cost::display(c),
            a.levels.total_dba
        )?;
    }
    Ok(())
}

/// Among the tracks that meet the limit and have a cost, the cheapest (costs
/// compared to the cent, so the quieter one on a tie).
fn cheapest_passing<'a>(model: &Model, l: &'a LimitReport) -> Option<(&'a tvl_solver::levels::Assessment, f64)> {
    l.tracks
        .iter()
        .filter(|a| a.pass)
        .filter_map(|a| Some((a, model.track_cost(a.track)?)))
        .min_by(|x, y| crate::cost::cmp(x.1, y.1).then(x.0.levels.total_dba.total_cmp(&y.0.levels.total_dba)))
}

fn write_limit_csv(w: &mut dyn Write, sol: &ModelSolution, l: &LimitReport) -> io::Result<()> {
    writeln!(w)?;
    writeln!(w, "# noise limit {} dB(A), transfer {} ({} method)", l.limit_dba, l.transfer, l.method.as_str())?;
    writeln!(w, "track,total_dba,limit_dba,margin_db,pass")?;
    for a in &l.tracks {
        writeln!(w, "{},{},{},{},{}", sol.tracks[a.track].name, a.levels.total_dba, l.limit_dba, a.margin_db, a.pass)?;
    }
    Ok(())
}

#[derive(Serialize)]
struct JsonLimit<'a> {
    limit_dba: f64,
    transfer: &'a str,
    transfer_method: &'a str,
    all_pass: bool,
    /// The cheapest track that meets the limit, among those with a cost.
    cheapest_passing: Option<&'a str>,
    tracks: Vec<JsonAssessment<'a>>,
}

#[derive(Serialize)]
struct JsonAssessment<'a> {
    track: &'a str,
    /// The track's cost per metre (`null` without `cost` statements).
    cost_per_m: Option<f64>,
    total_dba: f64,
    margin_db: f64,
    pass: bool,
    nominal_hz: &'a [f64],
    floor_velocity_db: &'a [f64],
    floor_velocity_db_re_5e8: &'a [f64],
    transfer_db: &'a [f64],
    room_db: &'a [f64],
    a_weighting_db: &'a [f64],
    room_dba: &'a [f64],
}

fn json_limit<'a>(model: &Model, sol: &'a ModelSolution, l: &'a LimitReport) -> JsonLimit<'a> {
    JsonLimit {
        limit_dba: l.limit_dba,
        transfer: &l.transfer,
        transfer_method: l.method.as_str(),
        all_pass: l.all_pass(),
        cheapest_passing: cheapest_passing(model, l).map(|(a, _)| sol.tracks[a.track].name.as_str()),
        tracks: l
            .tracks
            .iter()
            .map(|a| JsonAssessment {
                track: &sol.tracks[a.track].name,
                cost_per_m: model.track_cost(a.track),
                total_dba: a.levels.total_dba,
                margin_db: a.margin_db,
                pass: a.pass,
                nominal_hz: &a.levels.nominal_hz,
                floor_velocity_db: &a.levels.velocity_db,
                floor_velocity_db_re_5e8: &a.levels.velocity_db_din,
                transfer_db: &a.levels.transfer_db,
                room_db: &a.levels.room_db,
                a_weighting_db: &a.levels.a_weighting_db,
                room_dba: &a.levels.room_dba,
            })
            .collect(),
    }
}

// ---------------------------------------------------------------------------
// JSON (docs/outputs.md, docs/schema/solve.schema.json)

/// A complex number as `[re, im]`.
struct C(Complex64);

impl Serialize for C {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.0.re, self.0.im].serialize(s)
    }
}

fn cs(v: &[Complex64]) -> Vec<C> {
    v.iter().copied().map(C).collect()
}

#[derive(Serialize)]
struct JsonModel<'a> {
    schema_version: u32,
    tracks: Vec<JsonTrack<'a>>,
    comparisons: Vec<JsonComparison<'a>>,
    sweeps: Vec<sweeps::JsonSweep<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    limit: Option<JsonLimit<'a>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    excitations: Vec<JsonExcited<'a>>,
}

#[derive(Serialize)]
struct JsonTrack<'a> {
    name: &'a str,
    frequency_hz: &'a [f64],
    footprint_area_m2: f64,
    nodes: Vec<JsonNode<'a>>,
    floor: JsonFloor,
    bands: JsonTrackBands<'a>,
}

#[derive(Serialize)]
struct JsonNode<'a> {
    name: &'a str,
    depth_m: Option<f64>,
    area_m2: Option<f64>,
    displacement_m: Vec<C>,
}

#[derive(Serialize)]
struct JsonFloor {
    force_n: Vec<C>,
    velocity_m_s: Vec<C>,
    acceleration_m_s2: Vec<C>,
}

#[derive(Serialize)]
struct JsonTrackBands<'a> {
    nominal_hz: &'a [f64],
    floor_velocity_db: &'a [f64],
    floor_velocity_db_re_5e8: Vec<f64>,
    floor_force_db: &'a [f64],
}

#[derive(Serialize)]
struct JsonComparison<'a> {
    track: &'a str,
    reference: &'a str,
    il_force_db: &'a [f64],
    il_acceleration_db: &'a [f64],
    bands: JsonComparisonBands<'a>,
}

#[derive(Serialize)]
struct JsonComparisonBands<'a> {
    nominal_hz: &'a [f64],
    il_force_db: &'a [f64],
    il_acceleration_db: &'a [f64],
}

fn json_track(t: &TrackSolution) -> JsonTrack<'_> {
    JsonTrack {
        name: &t.name,
        frequency_hz: &t.frequency_hz,
        footprint_area_m2: t.footprint_area_m2,
        nodes: t
            .nodes
            .iter()
            .map(|n| JsonNode {
                name: &n.name,
                depth_m: n.depth_m,
                area_m2: n.area_m2,
                displacement_m: cs(&n.displacement),
            })
            .collect(),
        floor: JsonFloor {
            force_n: cs(&t.floor.force),
            velocity_m_s: cs(&t.floor.velocity),
            acceleration_m_s2: cs(&t.floor.acceleration),
        },
        bands: JsonTrackBands {
            nominal_hz: &t.bands.layout.nominal_hz,
            floor_velocity_db: &t.bands.floor_velocity_db,
            floor_velocity_db_re_5e8: tvl_solver::levels::velocity_levels(&t.bands).1,
            floor_force_db: &t.bands.floor_force_db,
        },
    }
}

fn json_model<'a>(
    sol: &'a ModelSolution,
    model: &'a Model,
    sweeps: &'a [SweepSolution],
    limit: Option<&'a LimitReport>,
    excited: &'a [Excited],
) -> JsonModel<'a> {
    JsonModel {
        limit: limit.map(|l| json_limit(model, sol, l)),
        excitations: excited.iter().map(|x| json_excited(sol, x)).collect(),
        sweeps: sweeps::json(model, sweeps),
        schema_version: 1,
        tracks: sol.tracks.iter().map(json_track).collect(),
        comparisons: sol
            .comparisons
            .iter()
            .map(|c| JsonComparison {
                track: &sol.tracks[c.track].name,
                reference: &sol.tracks[c.reference].name,
                il_force_db: &c.il_force_db,
                il_acceleration_db: &c.il_acceleration_db,
                bands: JsonComparisonBands {
                    nominal_hz: &c.bands.layout.nominal_hz,
                    il_force_db: &c.bands.il_force_db,
                    il_acceleration_db: &c.bands.il_acceleration_db,
                },
            })
            .collect(),
    }
}

/// The text of `tvl solve --format json` (with its final newline) for a
/// model, its full solution ([`tvl_solver::solve_model`]) and its sweeps
/// ([`sweeps::solve_all`]): the noise limit and the excitations are assessed
/// here, as the command does. The Python package's `Result.to_json()` is this.
pub fn json(model: &Model, sol: &ModelSolution, sweeps: &[SweepSolution]) -> String {
    let limit = tvl_solver::levels::assess_model(model, sol);
    let excited = tvl_solver::levels::excited_model(model, sol);
    let mut out = Vec::new();
    write_json(&mut out, sol, model, sweeps, limit.as_ref(), &excited).expect("writing to memory does not fail");
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

fn write_json(
    w: &mut dyn Write,
    sol: &ModelSolution,
    model: &Model,
    sweeps: &[SweepSolution],
    limit: Option<&LimitReport>,
    excited: &[Excited],
) -> io::Result<()> {
    serde_json::to_writer(&mut *w, &json_model(sol, model, sweeps, limit, excited)).map_err(io::Error::other)?;
    writeln!(w)
}

// ---------------------------------------------------------------------------
// CSV

fn write_csv(w: &mut dyn Write, sol: &ModelSolution, q: Quantity) -> io::Result<()> {
    let unit = match q {
        Quantity::Disp => "displacement_m",
        Quantity::Vel => "velocity_m_s",
        Quantity::Acc => "acceleration_m_s2",
    };
    for (ti, t) in sol.tracks.iter().enumerate() {
        if ti > 0 {
            writeln!(w)?;
        }
        writeln!(w, "# track {}: node {unit}, floor force N and velocity m/s", t.name)?;
        write!(w, "frequency_hz")?;
        for n in &t.nodes {
            write!(w, ",{0}_re,{0}_im", n.name)?;
        }
        writeln!(w, ",floor_force_re,floor_force_im,floor_velocity_re,floor_velocity_im")?;
        for (i, &f) in t.frequency_hz.iter().enumerate() {
            let omega = 2.0 * std::f64::consts::PI * f;
            let factor = match q {
                Quantity::Disp => Complex64::new(1.0, 0.0),
                Quantity::Vel => Complex64::new(0.0, omega),
                Quantity::Acc => Complex64::new(-omega * omega, 0.0),
            };
            write!(w, "{f}")?;
            for n in &t.nodes {
                let x = n.displacement[i] * factor;
                write!(w, ",{:e},{:e}", x.re, x.im)?;
            }
            let (fo, v) = (t.floor.force[i], t.floor.velocity[i]);
            writeln!(w, ",{:e},{:e},{:e},{:e}", fo.re, fo.im, v.re, v.im)?;
        }
    }
    for c in &sol.comparisons {
        let t = &sol.tracks[c.track];
        writeln!(w)?;
        writeln!(w, "# comparison {} against {}", t.name, sol.tracks[c.reference].name)?;
        writeln!(w, "frequency_hz,il_force_db,il_acceleration_db")?;
        for (i, f) in t.frequency_hz.iter().enumerate() {
            writeln!(w, "{f},{},{}", c.il_force_db[i], c.il_acceleration_db[i])?;
        }
    }
    Ok(())
}

fn write_csv_bands(w: &mut dyn Write, sol: &ModelSolution) -> io::Result<()> {
    for (ti, t) in sol.tracks.iter().enumerate() {
        if ti > 0 {
            writeln!(w)?;
        }
        writeln!(w, "# track {}: third-octave band levels", t.name)?;
        writeln!(w, "nominal_hz,floor_velocity_db,floor_velocity_db_re_5e8,floor_force_db")?;
        let (_, din) = tvl_solver::levels::velocity_levels(&t.bands);
        for (i, nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(w, "{nom},{},{},{}", t.bands.floor_velocity_db[i], din[i], t.bands.floor_force_db[i])?;
        }
    }
    for c in &sol.comparisons {
        writeln!(w)?;
        writeln!(w, "# comparison {} against {}", sol.tracks[c.track].name, sol.tracks[c.reference].name)?;
        writeln!(w, "nominal_hz,il_force_db,il_acceleration_db")?;
        for (i, nom) in c.bands.layout.nominal_hz.iter().enumerate() {
            writeln!(w, "{nom},{},{}", c.bands.il_force_db[i], c.bands.il_acceleration_db[i])?;
        }
    }
    Ok(())
}
