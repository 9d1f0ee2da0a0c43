//! The results of a command as one long table of values: every number that
//! `tvl solve` (or `tvl optimize`) computed is one [`Row`], labelled with what
//! it is of — its table, track, reference track, node, load, frequency or
//! band, sweep point or design — and its quantity and unit. The CSV writer
//! ([`super::csv`]) writes these rows as they come; the spreadsheet writer
//! ([`super::xlsx`]) lays each table on a sheet of its own, one column per
//! quantity. Neither knows the quantities: a new result becomes new rows
//! here and appears in both (docs/outputs.md, "CSV and Excel").
//!
//! Rows are produced by a visitor ([`solve`], [`optimize`]) that hands each to
//! a sink, so that the CSV of a large grid streams and holds no copy.

use std::collections::{BTreeMap, BTreeSet};
use std::io;

use tvl_solver::Complex64;

use super::csv::Quantity;
use super::Solved;
use crate::optimize::{Design, Outcome};

/// The tables of the long format, in the order they are written. Their
/// names are the values of the `table` column and the names of the sheets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Table {
    /// Per track its footprint area.
    Tracks,
    /// Per node its depth and area below the `spread` (empty above it).
    Nodes,
    /// Per track, third-octave band levels of the floor per the loads as written.
    Bands,
    /// Per comparison, band insertion losses.
    IlBands,
    /// Per excited track, band levels under its `spectrum` or `roughness`.
    Excitations,
    /// The file's `limit`: the limit, and per track its total, margin, verdict, cost.
    Limit,
    /// Per assessed track and band: the chain from floor level to room level.
    LimitBands,
    /// Per sweep point and band: floor levels.
    Sweeps,
    /// Per sweep point, reference track and band: insertion losses.
    IlSweeps,
    /// `tvl solve`: per track and `require` statement its value, bounds and
    /// verdict (`node` its node).
    Requirements,
    /// Per track, node and grid frequency: the complex amplitude of the node.
    NarrowBand,
    /// Per track and grid frequency: the complex force, velocity and acceleration of the floor.
    FloorNarrowBand,
    /// Per comparison and grid frequency: narrow-band insertion losses.
    IlNarrowBand,
    /// Per track with a `rail` and band: its decay rate (EN 15461), band
    /// receptance, the sleeper's share, the column under the wheel.
    RailBands,
    /// Per track with a `rail` and grid frequency: its complex receptance,
    /// support stiffness and forces, the floor velocity under the wheel.
    RailNarrowBand,
    /// `tvl optimize`: per design its cost, total, margin and verdict.
    Designs,
}

impl Table {
    pub const ALL: [Table; 16] = [
        Table::Tracks,
        Table::Nodes,
        Table::Bands,
        Table::IlBands,
        Table::Excitations,
        Table::Limit,
        Table::LimitBands,
        Table::Sweeps,
        Table::IlSweeps,
        Table::Requirements,
        Table::NarrowBand,
        Table::FloorNarrowBand,
        Table::IlNarrowBand,
        Table::RailBands,
        Table::RailNarrowBand,
        Table::Designs,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Table::Tracks => "tracks",
            Table::Nodes => "nodes",
            Table::Bands => "bands",
            Table::IlBands => "il_bands",
            Table::Excitations => "excitations",
            Table::Limit => "limit",
            Table::LimitBands => "limit_bands",
            Table::Sweeps => "sweeps",
            Table::IlSweeps => "il_sweeps",
            Table::NarrowBand => "narrow_band",
            Table::FloorNarrowBand => "floor_narrow_band",
            Table::IlNarrowBand => "il_narrow_band",
            Table::RailBands => "rail_bands",
            Table::RailNarrowBand => "rail_narrow_band",
            Table::Designs => "designs",
            Table::Requirements => "requirements",
        }
    }
}

/// One value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A real number (not finite: written as an empty cell, as JSON's `null`).
    Real(f64),
    /// A complex amplitude: real and imaginary part.
    Complex(Complex64),
    /// A yes/no answer (CSV `1`/`0`, a spreadsheet's TRUE/FALSE).
    Flag(bool),
}

/// The values of a row's parameter columns.
#[derive(Clone, Copy, Debug)]
pub enum Parameters<'a> {
    None,
    /// A sweep point: `COMPONENT.PARAM` names and their values, SI.
    Swept(&'a [String], &'a [f64]),
    /// A design: `(COMPONENT.PARAM or COMPONENT, value as written)` per `choose`.
    Chosen(&'a [(String, String)]),
}

/// One value and what it is of. Empty text and `None` are empty cells.
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    pub table: Table,
    pub track: &'a str,
    /// The reference track of an insertion loss.
    pub reference: &'a str,
    /// The node (an interface, named by the component above it) of a
    /// per-node value, or the component an excitation acts at.
    pub node: &'a str,
    /// What the value is per: `written` (the track's `load` statements),
    /// `spectrum` or `roughness` (its excitation); empty where no load applies.
    pub load: &'a str,
    /// The `transfer` of a `limit` row, and its method.
    pub transfer: &'a str,
    pub transfer_method: &'a str,
    /// The receiver (the `limit`) a limit or design row is of; empty on a
    /// design's rows of all receivers together.
    pub receiver: &'a str,
    pub frequency_hz: Option<f64>,
    /// A third-octave band's nominal centre.
    pub band_hz: Option<f64>,
    /// The index of a sweep point in the sweep's `values` (from 0).
    pub sweep_point: Option<usize>,
    /// The index of a design in `all` of `tvl optimize --format json` (from 0).
    pub design: Option<usize>,
    pub parameters: Parameters<'a>,
    pub quantity: &'static str,
    pub value: Value,
    pub unit: &'static str,
}

impl<'a> Row<'a> {
    fn new(table: Table, track: &'a str, quantity: &'static str, value: Value, unit: &'static str) -> Self {
        Row {
            table,
            track,
            reference: "",
            node: "",
            load: "",
            transfer: "",
            transfer_method: "",
            receiver: "",
            frequency_hz: None,
            band_hz: None,
            sweep_point: None,
            design: None,
            parameters: Parameters::None,
            quantity,
            value,
            unit,
        }
    }
}

/// The fixed columns of every CSV that tvl writes, in order; the parameter
/// columns ([`parameter_columns`]) follow them.
pub const COLUMNS: [&str; 16] = [
    "table",
    "track",
    "reference",
    "node",
    "load",
    "transfer",
    "transfer_method",
    "frequency_hz",
    "band_hz",
    "sweep_point",
    "design",
    "quantity",
    "value",
    "value_im",
    "unit",
    "receiver",
];

/// The units of the [`Value`]s, as the `unit` column writes them (ASCII, so
/// that a spreadsheet reads them whatever its encoding).
pub mod unit {
    pub const M: &str = "m";
    pub const M2: &str = "m^2";
    pub const M_S: &str = "m/s";
    pub const M_S2: &str = "m/s^2";
    pub const N: &str = "N";
    pub const DB: &str = "dB";
    pub const DB_V: &str = "dB re 1e-9 m/s";
    pub const DB_V_DIN: &str = "dB re 5e-8 m/s";
    pub const DB_F: &str = "dB re 1 N";
    pub const DB_P: &str = "dB re 20 uPa";
    pub const DBA: &str = "dB(A)";
    pub const PER_M: &str = "per m";
    pub const M_N: &str = "m/N";
    pub const N_M: &str = "N/m";
    pub const DB_M: &str = "dB/m";
    pub const RATIO: &str = "1";
    pub const FLAG: &str = "";
    pub const HZ: &str = "Hz";
}

/// What [`solve`] writes.
#[derive(Clone, Copy, Debug)]
pub struct SolveRows {
    /// The node quantity of the narrow-band rows.
    pub quantity: Quantity,
    /// Band values only: no per-frequency rows (they need the full solution).
    pub bands_only: bool,
}

type Sink<'s, 'a> = dyn FnMut(&Row<'a>) -> io::Result<()> + 's;

/// Every value of a solved file, table by table, to `sink`.
pub fn solve<'a>(s: &Solved<'a>, what: SolveRows, sink: &mut Sink<'_, 'a>) -> io::Result<()> {
    use unit::*;
    let sol = s.solution;
    const WRITTEN: &str = "written";
    // Tracks: footprint, node depths and areas.
    for t in &sol.tracks {
        sink(&Row::new(Table::Tracks, &t.name, "footprint_area_m2", Value::Real(t.footprint_area_m2), M2))?;
        for n in &t.nodes {
            for (q, v, u) in [("depth_m", n.depth_m, M), ("area_m2", n.area_m2, M2)] {
                let v = v.unwrap_or(f64::NAN);
                sink(&Row { node: &n.name, ..Row::new(Table::Nodes, &t.name, q, Value::Real(v), u) })?;
            }
        }
    }
    // Band levels per the loads as written.
    for t in &sol.tracks {
        let (_, din) = tvl_solver::levels::velocity_levels(&t.bands);
        let b = &t.bands;
        for (i, &nom) in b.layout.nominal_hz.iter().enumerate() {
            let row = |q, v, u| Row {
                load: WRITTEN,
                band_hz: Some(nom),
                ..Row::new(Table::Bands, &t.name, q, Value::Real(v), u)
            };
            sink(&row("floor_velocity_db", b.floor_velocity_db[i], DB_V))?;
            sink(&row("floor_velocity_db_re_5e8", din[i], DB_V_DIN))?;
            sink(&row("floor_force_db", b.floor_force_db[i], DB_F))?;
        }
    }
    for c in &sol.comparisons {
        let (track, reference) = (sol.tracks[c.track].name.as_str(), sol.tracks[c.reference].name.as_str());
        for (i, &nom) in c.bands.layout.nominal_hz.iter().enumerate() {
            let row = |q, v| Row {
                reference,
                load: WRITTEN,
                band_hz: Some(nom),
                ..Row::new(Table::IlBands, track, q, Value::Real(v), DB)
            };
            sink(&row("il_force_db", c.bands.il_force_db[i]))?;
            sink(&row("il_acceleration_db", c.bands.il_acceleration_db[i]))?;
        }
    }
    for x in s.excited {
        let t = &sol.tracks[x.track];
        let (lv, din) = x.velocity_db();
        let f = x.force_db();
        for (i, &nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            let row = |q, v, u| Row {
                node: &x.component,
                load: &x.name,
                band_hz: Some(nom),
                ..Row::new(Table::Excitations, &t.name, q, Value::Real(v), u)
            };
            sink(&row("force_db", f[i], DB_F))?;
            sink(&row("floor_velocity_db", lv[i], DB_V))?;
            sink(&row("floor_velocity_db_re_5e8", din[i], DB_V_DIN))?;
        }
    }
    for l in s.limits {
        let (transfer, transfer_method) = (l.transfer.as_str(), l.method.as_str());
        let receiver = l.receiver.as_str();
        let cheapest = super::cheapest_passing(s.model, l).map(|(a, _)| a.track);
        let file = |q, v, u| Row { transfer, transfer_method, receiver, ..Row::new(Table::Limit, "", q, v, u) };
        sink(&file("limit_dba", Value::Real(l.limit_dba.unwrap_or(f64::NAN)), DBA))?;
        sink(&file("safety_margin_db", Value::Real(l.safety_margin_db), DB))?;
        sink(&file("all_pass", Value::Flag(l.all_pass()), FLAG))?;
        for a in &l.tracks {
            let track = sol.tracks[a.track].name.as_str();
            let load = a.excitation.as_deref().unwrap_or(WRITTEN);
            let row =
                |q, v, u| Row { load, transfer, transfer_method, receiver, ..Row::new(Table::Limit, track, q, v, u) };
            sink(&row("cost_per_m", Value::Real(s.model.track_cost(a.track).unwrap_or(f64::NAN)), PER_M))?;
            sink(&row("total_dba", Value::Real(a.levels.total_dba), DBA))?;
            sink(&row("margin_db", Value::Real(a.margin_db), DB))?;
            sink(&row("pass", Value::Flag(a.pass), FLAG))?;
            sink(&row("cheapest_passing", Value::Flag(cheapest == Some(a.track)), FLAG))?;
        }
        for a in &l.tracks {
            let track = sol.tracks[a.track].name.as_str();
            let load = a.excitation.as_deref().unwrap_or(WRITTEN);
            let lv = &a.levels;
            for (i, &nom) in lv.nominal_hz.iter().enumerate() {
                let row = |q, v, u| Row {
                    load,
                    transfer,
                    transfer_method,
                    receiver,
                    band_hz: Some(nom),
                    ..Row::new(Table::LimitBands, track, q, Value::Real(v), u)
                };
                sink(&row("floor_velocity_db", lv.velocity_db[i], DB_V))?;
                sink(&row("floor_velocity_db_re_5e8", lv.velocity_db_din[i], DB_V_DIN))?;
                sink(&row("transfer_db", lv.transfer_db[i], DB))?;
                sink(&row("room_db", lv.room_db[i], DB_P))?;
                sink(&row("a_weighting_db", lv.a_weighting_db[i], DB))?;
                sink(&row("room_dba", lv.room_dba[i], DBA))?;
                if let Some(&m) = a.band_margin_db.get(i) {
                    sink(&row("band_limit_db", lv.room_db[i] + m, DB_P))?;
                    sink(&row("band_margin_db", m, DB))?;
                }
            }
        }
    }
    for sw in s.sweeps {
        let track = s.model.tracks[sw.track].name.as_str();
        for (p, vals) in sw.values.iter().enumerate() {
            let at = |table, q, v, u, reference, b: f64| Row {
                reference,
                load: WRITTEN,
                band_hz: Some(b),
                sweep_point: Some(p),
                parameters: Parameters::Swept(&sw.parameters, vals),
                ..Row::new(table, track, q, Value::Real(v), u)
            };
            for (i, &nom) in sw.nominal_hz.iter().enumerate() {
                sink(&at(Table::Sweeps, "floor_velocity_db", sw.floor_velocity_db[p][i], DB_V, "", nom))?;
                sink(&at(Table::Sweeps, "floor_force_db", sw.floor_force_db[p][i], DB_F, "", nom))?;
            }
        }
        for c in &sw.comparisons {
            let r = s.model.tracks[c.reference].name.as_str();
            for (p, vals) in sw.values.iter().enumerate() {
                for (i, &nom) in sw.nominal_hz.iter().enumerate() {
                    let at = |q, v| Row {
                        reference: r,
                        load: WRITTEN,
                        band_hz: Some(nom),
                        sweep_point: Some(p),
                        parameters: Parameters::Swept(&sw.parameters, vals),
                        ..Row::new(Table::IlSweeps, track, q, Value::Real(v), DB)
                    };
                    sink(&at("il_force_db", c.il_force_db[p][i]))?;
                    sink(&at("il_acceleration_db", c.il_acceleration_db[p][i]))?;
                }
            }
        }
    }
    // The rail of a track with one, per band: `node` is the rail.
    for t in &sol.tracks {
        let Some(r) = &t.rail else { continue };
        for (i, &nom) in t.bands.layout.nominal_hz.iter().enumerate() {
            let row = |q, v: &[f64], u| Row {
                node: &r.component,
                load: WRITTEN,
                band_hz: Some(nom),
                ..Row::new(Table::RailBands, &t.name, q, Value::Real(v.get(i).copied().unwrap_or(f64::NAN)), u)
            };
            sink(&row("decay_db_per_m", &r.decay_db_per_m, DB_M))?;
            sink(&row("receptance_m_n", &r.receptance_band, M_N))?;
            sink(&row("sleeper_share", &r.sleeper_share_band, RATIO))?;
            sink(&row("floor_velocity_under_wheel_db", &r.under_wheel_velocity_db, DB_V))?;
        }
    }
    for (ti, list) in s.requirements {
        let track = s.model.tracks[*ti].name.as_str();
        for m in list {
            for (q, v, u) in requirement_values(m) {
                sink(&Row { node: m.node.as_str(), ..Row::new(Table::Requirements, track, q, v, u) })?;
            }
        }
    }
    if what.bands_only {
        return Ok(());
    }
    let (node_quantity, node_unit) = match what.quantity {
        Quantity::Disp => ("displacement_m", M),
        Quantity::Vel => ("velocity_m_s", M_S),
        Quantity::Acc => ("acceleration_m_s2", M_S2),
    };
    for t in &sol.tracks {
        for (i, &f) in t.frequency_hz.iter().enumerate() {
            let omega = 2.0 * std::f64::consts::PI * f;
            let factor = match what.quantity {
                Quantity::Disp => Complex64::new(1.0, 0.0),
                Quantity::Vel => Complex64::new(0.0, omega),
                Quantity::Acc => Complex64::new(-omega * omega, 0.0),
            };
            let row = |table, q, v, u, node| Row {
                node,
                load: WRITTEN,
                frequency_hz: Some(f),
                ..Row::new(table, &t.name, q, Value::Complex(v), u)
            };
            for n in &t.nodes {
                let x = if what.quantity == Quantity::Disp { n.displacement[i] } else { n.displacement[i] * factor };
                sink(&row(Table::NarrowBand, node_quantity, x, node_unit, &n.name))?;
            }
            let (fl, floor) = (&t.floor, Table::FloorNarrowBand);
            sink(&row(floor, "floor_force_n", fl.force[i], N, ""))?;
            sink(&row(floor, "floor_velocity_m_s", fl.velocity[i], M_S, ""))?;
            sink(&row(floor, "floor_acceleration_m_s2", fl.acceleration[i], M_S2, ""))?;
        }
    }
    for t in &sol.tracks {
        let Some(r) = &t.rail else { continue };
        for (i, &f) in t.frequency_hz.iter().enumerate() {
            let row = |q, v: &[Complex64], u| Row {
                node: &r.component,
                load: WRITTEN,
                frequency_hz: Some(f),
                ..Row::new(Table::RailNarrowBand, &t.name, q, Value::Complex(v[i]), u)
            };
            if i >= r.receptance.len() {
                break;
            }
            sink(&row("receptance_m_n", &r.receptance, M_N))?;
            sink(&row("support_stiffness_n_m", &r.support_stiffness, N_M))?;
            sink(&row("wheel_force_n", &r.wheel_force, N))?;
            sink(&row("sleeper_force_n", &r.sleeper_force, N))?;
            sink(&row("sleeper_force_sum_n", &r.sleeper_force_sum, N))?;
            sink(&row("floor_velocity_under_wheel_m_s", &r.floor_under_wheel.velocity, M_S))?;
        }
    }
    for c in &sol.comparisons {
        let (track, reference) = (sol.tracks[c.track].name.as_str(), sol.tracks[c.reference].name.as_str());
        for (i, &f) in sol.tracks[c.track].frequency_hz.iter().enumerate() {
            let row = |q, v| Row {
                reference,
                load: WRITTEN,
                frequency_hz: Some(f),
                ..Row::new(Table::IlNarrowBand, track, q, Value::Real(v), DB)
            };
            if let (Some(&fo), Some(&a)) = (c.il_force_db.get(i), c.il_acceleration_db.get(i)) {
                sink(&row("il_force_db", fo))?;
                sink(&row("il_acceleration_db", a))?;
            }
        }
    }
    Ok(())
}

/// Every value of `tvl optimize`: the limit, then per design its cost,
/// total, margin, verdict and whether it is on the Pareto front, in the
/// shortlist or the cheapest that passes. The designs are every design with
/// `--all` (`all` in the JSON), else those of the shortlist, the front and
/// the cheapest, each once, in the search order; `design` is the design's
/// `index` in the search order.
pub fn optimize<'a>(o: &'a Outcome, sink: &mut Sink<'_, 'a>) -> io::Result<()> {
    use unit::*;
    for r in &o.receivers {
        let row = |q, v, u| Row {
            transfer: &r.transfer,
            transfer_method: &r.transfer_method,
            receiver: &r.receiver,
            ..Row::new(Table::Limit, "", q, v, u)
        };
        sink(&row("limit_dba", Value::Real(r.limit_dba.unwrap_or(f64::NAN)), DBA))?;
        sink(&row("safety_margin_db", Value::Real(r.safety_margin_db), DB))?;
        for &(hz, v) in &r.band_limits {
            sink(&Row { band_hz: Some(hz), ..row("band_limit_db", Value::Real(v), DB_P) })?;
        }
    }
    // A design by its place in the search order and its track.
    let key = |d: &'a Design| (d.index, d.track.as_str());
    let front: BTreeSet<_> = o.pareto.iter().map(key).collect();
    let short: BTreeSet<_> = o.shortlist.iter().map(key).collect();
    let cheapest = o.cheapest.as_ref().map(key);
    let listed: Vec<&Design> = match &o.all {
        Some(all) => all.iter().collect(),
        None => {
            let mut seen: BTreeMap<(u64, &str), &Design> = BTreeMap::new();
            for d in o.shortlist.iter().chain(&o.pareto).chain(o.cheapest.as_ref()) {
                seen.entry(key(d)).or_insert(d);
            }
            seen.into_values().collect()
        }
    };
    for d in listed {
        let row = |q, v, u| Row {
            design: Some(d.index as usize),
            parameters: Parameters::Chosen(&d.choices),
            ..Row::new(Table::Designs, &d.track, q, v, u)
        };
        sink(&row("cost_per_m", Value::Real(d.cost_per_m.unwrap_or(f64::NAN)), PER_M))?;
        sink(&row("total_dba", Value::Real(d.total_dba), DBA))?;
        sink(&row("margin_db", Value::Real(d.margin_db), DB))?;
        sink(&row("pass", Value::Flag(d.pass), FLAG))?;
        sink(&row("exceedance_db", Value::Real(d.exceedance_db), DB))?;
        sink(&row("pareto", Value::Flag(front.contains(&key(d))), FLAG))?;
        sink(&row("shortlist", Value::Flag(short.contains(&key(d))), FLAG))?;
        sink(&row("cheapest", Value::Flag(cheapest == Some(key(d))), FLAG))?;
        for m in &d.requirements {
            let node = m.node.as_str();
            for (q, v, u) in requirement_values(m) {
                sink(&Row { node, ..row(q, v, u) })?;
            }
        }
        // Per receiver, under its governing excitation (the `load` column).
        for r in &d.receivers {
            let row = |q, v, u| Row {
                receiver: &r.receiver,
                load: r.excitation.as_deref().unwrap_or(""),
                design: Some(d.index as usize),
                parameters: Parameters::Chosen(&d.choices),
                ..Row::new(Table::Designs, &d.track, q, v, u)
            };
            sink(&row("total_dba", Value::Real(r.total_dba), DBA))?;
            sink(&row("margin_db", Value::Real(r.margin_db), DB))?;
            sink(&row("pass", Value::Flag(r.pass), FLAG))?;
        }
    }
    Ok(())
}

/// The rows of one evaluated requirement: its value, its bounds and its
/// verdict, as quantities named after it (`deflection`, `deflection_upper`,
/// `deflection_lower`, `deflection_pass`); a bound that is not given has no row.
fn requirement_values(m: &crate::requirements::Met) -> Vec<(&'static str, Value, &'static str)> {
    let unit = match m.unit {
        "m" => unit::M,
        "N/m" => unit::N_M,
        _ => unit::HZ,
    };
    let [value, lower, upper, pass] = match m.quantity {
        "deflection" => ["deflection", "deflection_lower", "deflection_upper", "deflection_pass"],
        "stiffness" => ["stiffness", "stiffness_lower", "stiffness_upper", "stiffness_pass"],
        "dynamic_stiffness" => {
            ["dynamic_stiffness", "dynamic_stiffness_lower", "dynamic_stiffness_upper", "dynamic_stiffness_pass"]
        }
        "resonance" => ["resonance", "resonance_lower", "resonance_upper", "resonance_pass"],
        _ => ["height", "height_lower", "height_upper", "height_pass"],
    };
    let mut out = vec![(value, Value::Real(m.value), unit)];
    if let Some(l) = m.lower {
        out.push((lower, Value::Real(l), unit));
    }
    if let Some(u) = m.upper {
        out.push((upper, Value::Real(u), unit));
    }
    out.push((pass, Value::Flag(m.pass), unit::FLAG));
    out
}

/// The parameter columns that follow [`COLUMNS`]: the names of every swept
/// parameter and every `choose`, in the order they first appear. A name that
/// is also a fixed column's (a whole-component `choose` of a component called
/// `node`) gets the suffix `.choice`.
pub fn parameter_columns<'a>(
    mut each: impl FnMut(&mut dyn FnMut(&Row<'a>) -> io::Result<()>) -> io::Result<()>,
) -> io::Result<Vec<String>> {
    let mut names: Vec<String> = Vec::new();
    let mut last: Option<*const ()> = None;
    each(&mut |r: &Row| {
        // Rows of one point or design share their slice: look at it once.
        let (ptr, list): (*const (), Vec<&str>) = match r.parameters {
            Parameters::None => return Ok(()),
            Parameters::Swept(p, _) => (p.as_ptr().cast(), p.iter().map(String::as_str).collect()),
            Parameters::Chosen(c) => (c.as_ptr().cast(), c.iter().map(|(n, _)| n.as_str()).collect()),
        };
        if last == Some(ptr) {
            return Ok(());
        }
        last = Some(ptr);
        for n in list {
            let name = column_name(n);
            if !names.contains(&name) {
                names.push(name);
            }
        }
        Ok(())
    })?;
    Ok(names)
}

/// The column of a parameter named `n`.
pub fn column_name(n: &str) -> String {
    if COLUMNS.contains(&n) {
        format!("{n}.choice")
    } else {
        n.to_string()
    }
}
