//! The JSON of every command that writes it: `tvl check --format json`
//! (check.schema.json), `tvl solve --format json`
//! (docs/schema/solve.schema.json), `tvl optimize --format json`
//! (optimize.schema.json) and `tvl damping --format json`
//! (damping.schema.json). Numbers are JSON numbers, written by serde to full
//! precision; a non-finite one is `null`.

use std::collections::BTreeMap;
use std::io::{self, Write};

use serde::Serialize;
use tvl_parser::ir::Model;
use tvl_solver::levels::{Excited, LimitReport};
use tvl_solver::{Complex64, ModelSolution, SweepSolution, TrackSolution};

use tvl_parser::render::JsonDiagnostic;

use super::Solved;
use crate::damping::Point;
use crate::optimize::{Design, Outcome, Sensitivity};

#[derive(Serialize)]
struct JsonExcited<'a> {
    track: &'a str,
    kind: &'a str,
    /// `name=…` of the excitation, else its kind.
    name: &'a str,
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
        name: &x.name,
        component: &x.component,
        nominal_hz: &sol.tracks[x.track].bands.layout.nominal_hz,
        force_db: x.force_db(),
        floor_velocity_db: lv,
        floor_velocity_db_re_5e8: din,
    }
}

#[derive(Serialize)]
struct JsonLimit<'a> {
    /// The receiver's name (the limit's, else its transfer's).
    receiver: &'a str,
    /// The dB(A) limit; null for a per-band limit alone.
    limit_dba: Option<f64>,
    /// The per-band limits on the unweighted room L_p, dB re 20 µPa (empty: none).
    band_limits: Vec<JsonBandLimit>,
    /// The safety margin, dB: pass is every level ≤ its limit − this.
    safety_margin_db: f64,
    transfer: &'a str,
    transfer_method: &'a str,
    all_pass: bool,
    /// The cheapest track that meets the limit, among those with a cost.
    cheapest_passing: Option<&'a str>,
    tracks: Vec<JsonAssessment<'a>>,
}

#[derive(Serialize)]
struct JsonBandLimit {
    nominal_hz: f64,
    limit_db: f64,
}

#[derive(Serialize)]
struct JsonUnder<'a> {
    /// The excitation's name; null: the track's loads as given.
    excitation: Option<&'a str>,
    total_dba: f64,
    margin_db: f64,
    pass: bool,
}

#[derive(Serialize)]
struct JsonAssessment<'a> {
    track: &'a str,
    /// The track's cost per metre (`null` without `cost` statements).
    cost_per_m: Option<f64>,
    /// The governing excitation (null: the track's loads as given).
    excitation: Option<&'a str>,
    total_dba: f64,
    /// limit − level of the criterion nearest to failing, dB.
    margin_db: f64,
    /// The dB(A) limit − total (null without a dB(A) limit).
    dba_margin_db: Option<f64>,
    pass: bool,
    /// Each excitation's verdict, file order.
    under: Vec<JsonUnder<'a>>,
    nominal_hz: &'a [f64],
    floor_velocity_db: &'a [f64],
    floor_velocity_db_re_5e8: &'a [f64],
    transfer_db: &'a [f64],
    room_db: &'a [f64],
    a_weighting_db: &'a [f64],
    room_dba: &'a [f64],
    /// Per band, the band's limit − L_p, dB (absent without per-band limits).
    #[serde(skip_serializing_if = "<[f64]>::is_empty")]
    band_margin_db: &'a [f64],
}

fn json_limit<'a>(model: &Model, sol: &'a ModelSolution, l: &'a LimitReport) -> JsonLimit<'a> {
    JsonLimit {
        receiver: &l.receiver,
        limit_dba: l.limit_dba,
        band_limits: l
            .band_limits
            .iter()
            .map(|&(n, v)| JsonBandLimit { nominal_hz: tvl_parser::ir::Bands::nominal(n), limit_db: v })
            .collect(),
        safety_margin_db: l.safety_margin_db,
        transfer: &l.transfer,
        transfer_method: l.method.as_str(),
        all_pass: l.all_pass(),
        cheapest_passing: super::cheapest_passing(model, l).map(|(a, _)| sol.tracks[a.track].name.as_str()),
        tracks: l
            .tracks
            .iter()
            .map(|a| JsonAssessment {
                track: &sol.tracks[a.track].name,
                cost_per_m: model.track_cost(a.track),
                excitation: a.excitation.as_deref(),
                total_dba: a.levels.total_dba,
                margin_db: a.margin_db,
                dba_margin_db: a.dba_margin_db,
                pass: a.pass,
                under: a
                    .under
                    .iter()
                    .map(|j| JsonUnder {
                        excitation: j.excitation.as_deref(),
                        total_dba: j.levels.total_dba,
                        margin_db: j.margin_db,
                        pass: j.pass,
                    })
                    .collect(),
                band_margin_db: &a.band_margin_db,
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
    sweeps: Vec<JsonSweep<'a>>,
    /// The first receiver's limit (as `limits[0]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    limit: Option<JsonLimit<'a>>,
    /// Every receiver's limit, file order, when the file has several (the
    /// first is `limit`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    limits: Vec<JsonLimit<'a>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    excitations: Vec<JsonExcited<'a>>,
    /// The `require` statements per track, evaluated on the track as written.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    requirements: Vec<JsonRequirements<'a>>,
}

#[derive(Serialize)]
struct JsonRequirements<'a> {
    track: &'a str,
    requirements: &'a [crate::requirements::Met],
}

#[derive(Serialize)]
struct JsonTrack<'a> {
    name: &'a str,
    frequency_hz: &'a [f64],
    footprint_area_m2: f64,
    nodes: Vec<JsonNode<'a>>,
    floor: JsonFloor,
    bands: JsonTrackBands<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rail: Option<JsonRail<'a>>,
}

#[derive(Serialize)]
struct JsonRail<'a> {
    component: &'a str,
    beam: &'static str,
    support: &'static str,
    sleepers: Option<usize>,
    at: Option<&'static str>,
    receptance_m_n: Vec<C>,
    mobility_m_s_n: Vec<C>,
    accelerance_m_s2_n: Vec<C>,
    support_stiffness_n_m: Vec<C>,
    wheel_force_n: Vec<C>,
    sleeper_force_n: Vec<C>,
    sleeper_force_sum_n: Vec<C>,
    floor_under_wheel: JsonFloor,
    bands: JsonRailBands<'a>,
}

#[derive(Serialize)]
struct JsonRailBands<'a> {
    nominal_hz: &'a [f64],
    decay_db_per_m: &'a [f64],
    receptance_m_n: &'a [f64],
    sleeper_share: &'a [f64],
    floor_velocity_under_wheel_db: &'a [f64],
}

fn json_rail<'a>(t: &'a TrackSolution, r: &'a tvl_solver::rail_track::RailSolution) -> JsonRail<'a> {
    use tvl_solver::rail::{At, Beam, Support};
    // Per frequency of the grid (none when the spectra were not kept).
    let kept = !t.frequency_hz.is_empty();
    let cs = |v: &[Complex64]| if kept { cs(v) } else { Vec::new() };
    let times = |f: &dyn Fn(f64) -> Complex64| -> Vec<C> {
        t.frequency_hz.iter().zip(&r.receptance).map(|(hz, a)| C(a * f(std::f64::consts::TAU * hz))).collect()
    };
    let (support, sleepers, at) = match r.rail.support {
        Support::Continuous => ("continuous", None, None),
        Support::Discrete { sleepers, at } => {
            ("discrete", Some(sleepers), Some(if at == At::Midspan { "midspan" } else { "sleeper" }))
        }
    };
    JsonRail {
        component: &r.component,
        beam: if matches!(r.rail.section.beam, Beam::Euler) { "euler" } else { "timoshenko" },
        support,
        sleepers,
        at,
        receptance_m_n: cs(&r.receptance),
        mobility_m_s_n: times(&|w| Complex64::new(0.0, w)),
        accelerance_m_s2_n: times(&|w| Complex64::new(-w * w, 0.0)),
        support_stiffness_n_m: cs(&r.support_stiffness),
        wheel_force_n: cs(&r.wheel_force),
        sleeper_force_n: cs(&r.sleeper_force),
        sleeper_force_sum_n: cs(&r.sleeper_force_sum),
        floor_under_wheel: JsonFloor {
            force_n: cs(&r.floor_under_wheel.force),
            velocity_m_s: cs(&r.floor_under_wheel.velocity),
            acceleration_m_s2: cs(&r.floor_under_wheel.acceleration),
        },
        bands: JsonRailBands {
            nominal_hz: &t.bands.layout.nominal_hz,
            decay_db_per_m: &r.decay_db_per_m,
            receptance_m_n: &r.receptance_band,
            sleeper_share: &r.sleeper_share_band,
            floor_velocity_under_wheel_db: &r.under_wheel_velocity_db,
        },
    }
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
        rail: t.rail.as_ref().map(|r| json_rail(t, r)),
    }
}

fn json_model<'a>(s: &Solved<'a>) -> JsonModel<'a> {
    let (sol, model) = (s.solution, s.model);
    JsonModel {
        limit: s.limits.first().map(|l| json_limit(model, sol, l)),
        limits: if s.limits.len() > 1 {
            s.limits.iter().map(|l| json_limit(model, sol, l)).collect()
        } else {
            Vec::new()
        },
        excitations: s.excited.iter().map(|x| json_excited(sol, x)).collect(),
        requirements: s
            .requirements
            .iter()
            .map(|(ti, m)| JsonRequirements { track: &sol.tracks[*ti].name, requirements: m })
            .collect(),
        sweeps: sweeps(model, s.sweeps),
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

/// `tvl solve --format json` (docs/schema/solve.schema.json).
pub fn solve(w: &mut dyn Write, s: &Solved) -> io::Result<()> {
    serde_json::to_writer(&mut *w, &json_model(s)).map_err(io::Error::other)?;
    writeln!(w)
}

/// The JSON of one sweep (docs/outputs.md, `sweeps` in docs/schema/solve.schema.json).
#[derive(Serialize)]
struct JsonSweep<'a> {
    track: &'a str,
    parameters: &'a [String],
    values: &'a [Vec<f64>],
    bands: JsonSweepBands<'a>,
}

#[derive(Serialize)]
struct JsonSweepBands<'a> {
    nominal_hz: &'a [f64],
    floor_velocity_db: &'a [Vec<f64>],
    floor_force_db: &'a [Vec<f64>],
    il_acceleration_db: BTreeMap<&'a str, &'a [Vec<f64>]>,
    il_force_db: BTreeMap<&'a str, &'a [Vec<f64>]>,
}

fn sweeps<'a>(model: &'a Model, sweeps: &'a [SweepSolution]) -> Vec<JsonSweep<'a>> {
    sweeps
        .iter()
        .map(|s| JsonSweep {
            track: &model.tracks[s.track].name,
            parameters: &s.parameters,
            values: &s.values,
            bands: JsonSweepBands {
                nominal_hz: &s.nominal_hz,
                floor_velocity_db: &s.floor_velocity_db,
                floor_force_db: &s.floor_force_db,
                il_acceleration_db: s
                    .comparisons
                    .iter()
                    .map(|c| (model.tracks[c.reference].name.as_str(), c.il_acceleration_db.as_slice()))
                    .collect(),
                il_force_db: s
                    .comparisons
                    .iter()
                    .map(|c| (model.tracks[c.reference].name.as_str(), c.il_force_db.as_slice()))
                    .collect(),
            },
        })
        .collect()
}

#[derive(Serialize)]
struct JsonOptimize<'a> {
    /// The first receiver's dB(A) limit (null: none).
    limit_dba: f64,
    /// Every receiver's limit, file order.
    receivers: &'a [crate::optimize::ReceiverLimit],
    designs: u64,
    compliant: u64,
    cheapest: Option<&'a Design>,
    shortlist: &'a [Design],
    pareto: &'a [Design],
    sensitivity: &'a [Sensitivity],
    #[serde(skip_serializing_if = "Option::is_none")]
    all: Option<&'a [Design]>,
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    continuous: &'a [crate::optimize::Continuous],
}

/// `tvl optimize --format json`: the limit, the number of designs and of
/// compliant ones, the cheapest that meets it, the shortlist, the Pareto
/// front, the sensitivity table and (with `--all`) every design.
pub fn optimize(w: &mut dyn Write, o: &Outcome) -> io::Result<()> {
    let j = JsonOptimize {
        limit_dba: o.limit_dba,
        receivers: &o.receivers,
        designs: o.designs,
        compliant: o.compliant,
        cheapest: o.cheapest.as_ref(),
        shortlist: &o.shortlist,
        pareto: &o.pareto,
        sensitivity: &o.sensitivity,
        all: o.all.as_deref(),
        continuous: &o.continuous,
    };
    serde_json::to_writer(&mut *w, &j).map_err(io::Error::other)?;
    writeln!(w)
}

#[derive(Serialize)]
struct JsonDamping<'a> {
    schema_version: u32,
    subsystems: usize,
    seed: u64,
    material_damping: f64,
    points: Vec<JsonPoint>,
    plot: Option<&'a str>,
}

#[derive(Serialize)]
struct JsonPoint {
    cov: f64,
    half_power_damping: f64,
    least_squares_damping: f64,
    resonance_ratio: f64,
}

/// `tvl damping --format json`: every point of the curve, and the figure's
/// file when one was drawn.
pub fn damping(
    w: &mut dyn Write,
    subsystems: usize,
    seed: u64,
    damp: f64,
    points: &[Point],
    plot: Option<&str>,
) -> io::Result<()> {
    let json = JsonDamping {
        schema_version: 1,
        subsystems,
        seed,
        material_damping: damp,
        points: points
            .iter()
            .map(|p| JsonPoint {
                cov: p.cov,
                half_power_damping: p.half_power,
                least_squares_damping: p.least_squares,
                resonance_ratio: p.resonance_ratio,
            })
            .collect(),
        plot,
    };
    serde_json::to_writer(&mut *w, &json).map_err(io::Error::other)?;
    writeln!(w)
}

/// `tvl check --format json`: the diagnostics of every file, pretty-printed.
pub fn check(w: &mut dyn Write, diagnostics: &[JsonDiagnostic]) -> io::Result<()> {
    let out = serde_json::json!({ "diagnostics": diagnostics });
    serde_json::to_writer_pretty(&mut *w, &out).map_err(io::Error::other)?;
    writeln!(w)
}
