//! Room noise levels from floor vibration (docs/model.md, "Noise levels"):
//! band velocity levels re 1e-9 m/s and re 5e-8 m/s, the file's per-band
//! transfer to room sound pressure level, A-weighting (IEC 61672-1) and the
//! energy sum in dB(A), assessed against each receiver's `limit` under each
//! of a track's excitations (the worst governs).

use num_complex::Complex64;
use tvl_ir::{Bands, Excitation, ExcitationKind, Limit, Model, Transfer, TransferMethod};

use crate::bands::{level_db, FORCE_REFERENCE, VELOCITY_REFERENCE};
use crate::solution::{ModelSolution, TrackBands, TrackSolution};

/// Reference of velocity levels in German practice (DIN 4150, DIN 45669), m/s.
pub const VELOCITY_REFERENCE_DIN: f64 = 5e-8;

/// The pole frequencies of the A-weighting (IEC 61672-1:2013, eq. E.1–E.6), Hz.
const F1: f64 = 20.598_997_057_568_145;
const F2: f64 = 107.652_648_643_046_27;
const F3: f64 = 737.862_230_736_289_9;
const F4: f64 = 12_194.217_147_998_6;

/// The unnormalised A-weighting 20 lg of the response at `f`.
fn a_raw(f: f64) -> f64 {
    let f2 = f * f;
    let num = F4 * F4 * f2 * f2;
    let den = (f2 + F1 * F1) * ((f2 + F2 * F2) * (f2 + F3 * F3)).sqrt() * (f2 + F4 * F4);
    20.0 * (num / den).log10()
}

/// The A-weighting in dB at frequency `f` (Hz), IEC 61672-1 eq. (E.6), with the
/// normalisation constant A₁₀₀₀ computed from the same formula so that
/// A(1 kHz) = 0 exactly (A₁₀₀₀ ≈ −2.000 dB).
pub fn a_weighting_db(f: f64) -> f64 {
    a_raw(f) - a_raw(1000.0)
}

/// Per-band levels of one track on the way to the room.
#[derive(Debug, Clone, PartialEq)]
pub struct RoomLevels {
    pub nominal_hz: Vec<f64>,
    /// Floor velocity level, dB re 1e-9 m/s.
    pub velocity_db: Vec<f64>,
    /// Floor velocity level, dB re 5e-8 m/s (DIN practice): `velocity_db` − 33.98 dB.
    pub velocity_db_din: Vec<f64>,
    /// The transfer per band, dB.
    pub transfer_db: Vec<f64>,
    /// Room sound pressure level L_p = L_v(re 1e-9 m/s) + transfer, dB re 20 µPa.
    pub room_db: Vec<f64>,
    /// The A-weighting at each band's exact centre 10^(n/10) Hz, dB.
    pub a_weighting_db: Vec<f64>,
    /// L_p + A, dB(A).
    pub room_dba: Vec<f64>,
    /// 10 lg Σ 10^(L_pA/10) over the bands, dB(A).
    pub total_dba: f64,
}

/// The floor velocity levels of a track, re 1e-9 m/s and re 5e-8 m/s.
pub fn velocity_levels(bands: &TrackBands) -> (Vec<f64>, Vec<f64>) {
    let v = &bands.floor_velocity_rms;
    (
        v.iter().map(|&x| level_db(x, VELOCITY_REFERENCE)).collect(),
        v.iter().map(|&x| level_db(x, VELOCITY_REFERENCE_DIN)).collect(),
    )
}

/// The energy sum 10 lg Σ 10^(L/10) of levels in dB.
pub fn energy_sum_db(levels: &[f64]) -> f64 {
    10.0 * levels.iter().map(|l| 10f64.powf(l / 10.0)).sum::<f64>().log10()
}

/// The room levels of a track's bands through `transfer`; `None` if the
/// transfer lacks a band (a checked model never does).
pub fn room_levels(bands: &TrackBands, transfer: &Transfer) -> Option<RoomLevels> {
    room_levels_of(&bands.layout.number, &bands.layout.nominal_hz, &bands.floor_velocity_rms, transfer)
}

/// The room levels of band RMS floor velocities `velocity_rms` (m/s) in bands
/// `numbers` (nominal labels `nominal_hz`) through `transfer`.
pub fn room_levels_of(
    numbers: &[i32],
    nominal_hz: &[f64],
    velocity_rms: &[f64],
    transfer: &Transfer,
) -> Option<RoomLevels> {
    let velocity_db: Vec<f64> = velocity_rms.iter().map(|&x| level_db(x, VELOCITY_REFERENCE)).collect();
    let velocity_db_din: Vec<f64> = velocity_rms.iter().map(|&x| level_db(x, VELOCITY_REFERENCE_DIN)).collect();
    let transfer_db: Vec<f64> = numbers.iter().map(|&n| transfer.at(n)).collect::<Option<_>>()?;
    let room_db: Vec<f64> = velocity_db.iter().zip(&transfer_db).map(|(l, t)| l + t).collect();
    let a: Vec<f64> = numbers.iter().map(|&n| a_weighting_db(Bands::centre(n))).collect();
    let room_dba: Vec<f64> = room_db.iter().zip(&a).map(|(l, a)| l + a).collect();
    let total_dba = energy_sum_db(&room_dba);
    Some(RoomLevels {
        nominal_hz: nominal_hz.to_vec(),
        velocity_db,
        velocity_db_din,
        transfer_db,
        room_db,
        a_weighting_db: a,
        room_dba,
        total_dba,
    })
}

/// One track under one excitation against one receiver's limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// The excitation's name; `None`: the track's loads as given.
    pub excitation: Option<String>,
    pub levels: RoomLevels,
    /// The dB(A) limit − the total, dB, if the limit has a dB(A) level.
    pub dba_margin_db: Option<f64>,
    /// Per band of `levels`, the band's limit − its room level L_p, dB
    /// (empty when the limit has no per-band levels).
    pub band_margin_db: Vec<f64>,
    /// The smallest of `dba_margin_db` and `band_margin_db`: the margin of
    /// the criterion nearest to failing, dB (positive: to spare).
    pub margin_db: f64,
    /// Every criterion holds with the safety margin: L ≤ limit − margin.
    pub pass: bool,
}

/// One track against one receiver's limit: assessed under each of its
/// excitations, the worst (the smallest margin; the first of equals) governs.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// Index of the track in the model.
    pub track: usize,
    /// The governing excitation's name; `None`: the track's loads as given.
    pub excitation: Option<String>,
    /// The room levels under the governing excitation.
    pub levels: RoomLevels,
    /// limit − level of the criterion nearest to failing (the dB(A) total or
    /// a band) under the governing excitation, dB: positive passes with that
    /// much to spare before the safety margin.
    pub margin_db: f64,
    /// The governing excitation's dB(A) limit − total, if the limit has a level.
    pub dba_margin_db: Option<f64>,
    /// The governing excitation's per-band limit − L_p (empty without per-band limits).
    pub band_margin_db: Vec<f64>,
    /// Every criterion holds under every excitation with the safety margin.
    pub pass: bool,
    /// Each excitation's result, in file order (one, `None`-named, without).
    pub under: Vec<Judged>,
}

/// One receiver's limit, its transfer, and every track's assessment.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitReport {
    /// The receiver's name.
    pub receiver: String,
    /// The dB(A) limit, if given.
    pub limit_dba: Option<f64>,
    /// Per band (number, limit on the unweighted L_p in dB), if given.
    pub band_limits: Vec<(i32, f64)>,
    /// The safety margin, dB.
    pub safety_margin_db: f64,
    pub transfer: String,
    pub method: TransferMethod,
    pub tracks: Vec<Assessment>,
}

impl LimitReport {
    pub fn all_pass(&self) -> bool {
        self.tracks.iter().all(|a| a.pass)
    }
}

/// Judge room levels of bands `numbers` against `limit`: `None` if the limit
/// lacks a band (a checked model never does).
pub fn judge(excitation: Option<String>, levels: RoomLevels, numbers: &[i32], limit: &Limit) -> Option<Judged> {
    let m = limit.margin_db;
    let dba_margin_db = limit.level_dba.map(|l| l - levels.total_dba);
    let mut pass = limit.level_dba.is_none_or(|l| levels.total_dba <= l - m);
    let mut margin_db = dba_margin_db.unwrap_or(f64::INFINITY);
    let mut band_margin_db = Vec::new();
    if !limit.bands.is_empty() {
        for (&n, &lp) in numbers.iter().zip(&levels.room_db) {
            let b = limit.band(n)?;
            pass &= lp <= b - m;
            margin_db = margin_db.min(b - lp);
            band_margin_db.push(b - lp);
        }
    }
    Some(Judged { excitation, levels, dba_margin_db, band_margin_db, margin_db, pass })
}

/// The assessment of judged excitations (at least one): the one with the
/// smallest margin governs (the first of equals); it passes if all do.
pub fn worst(track: usize, under: Vec<Judged>) -> Option<Assessment> {
    let mut g = 0;
    for (i, j) in under.iter().enumerate() {
        if j.margin_db < under[g].margin_db {
            g = i;
        }
    }
    let w = under.get(g)?.clone();
    Some(Assessment {
        track,
        excitation: w.excitation,
        levels: w.levels,
        margin_db: w.margin_db,
        dba_margin_db: w.dba_margin_db,
        band_margin_db: w.band_margin_db,
        pass: under.iter().all(|j| j.pass),
        under,
    })
}

/// Assess one track's bands (its loads as given) against a limit.
pub fn assess(track: usize, bands: &TrackBands, transfer: &Transfer, limit: &Limit) -> Option<Assessment> {
    let levels = room_levels(bands, transfer)?;
    worst(track, vec![judge(None, levels, &bands.layout.number, limit)?])
}

/// Every track of a solved model against each receiver's `limit`, in file
/// order. A track with `spectrum` or `roughness` statements is assessed under
/// each (a roughness needs the full spectra: [`crate::solve_model`]) and the
/// worst governs; one without, under its loads as given.
pub fn assess_model(model: &Model, solution: &ModelSolution) -> Vec<LimitReport> {
    model.limits.iter().map(|limit| assess_limit(model, solution, limit)).collect()
}

/// Every track of a solved model against one receiver's limit.
pub fn assess_limit(model: &Model, solution: &ModelSolution, limit: &Limit) -> LimitReport {
    let transfer = &model.transfers[limit.transfer];
    let tracks = solution
        .tracks
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let layout = &t.bands.layout;
            let mut under = Vec::new();
            let mut any = false;
            for e in model.excitations.iter().filter(|e| e.track == i) {
                any = true;
                let Some(x) = excited(model, e, t) else { continue };
                let levels = room_levels_of(&layout.number, &layout.nominal_hz, &x.velocity_rms, transfer)?;
                under.push(judge(Some(e.name.clone()), levels, &layout.number, limit)?);
            }
            if !any {
                return assess(i, &t.bands, transfer, limit);
            }
            worst(i, under)
        })
        .collect();
    LimitReport {
        receiver: limit.name.clone(),
        limit_dba: limit.level_dba,
        band_limits: limit.bands.clone(),
        safety_margin_db: limit.margin_db,
        transfer: transfer.name.clone(),
        method: transfer.method,
        tracks,
    }
}

/// A track's band values under its excitation.
#[derive(Debug, Clone, PartialEq)]
pub struct Excited {
    /// Index of the track.
    pub track: usize,
    /// `spectrum` or `roughness`.
    pub kind: &'static str,
    /// The excitation's name (`name=…`, else the keyword).
    pub name: String,
    /// Name of the component the excitation acts on.
    pub component: String,
    /// Band RMS of the force at the loaded node, N.
    pub force_rms: Vec<f64>,
    /// Band RMS floor velocity, m/s.
    pub velocity_rms: Vec<f64>,
}

impl Excited {
    /// Band force levels, dB re 1 N.
    pub fn force_db(&self) -> Vec<f64> {
        self.force_rms.iter().map(|&x| level_db(x, FORCE_REFERENCE)).collect()
    }
    /// Band floor velocity levels, dB re 1e-9 m/s and re 5e-8 m/s.
    pub fn velocity_db(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.velocity_rms.iter().map(|&x| level_db(x, VELOCITY_REFERENCE)).collect(),
            self.velocity_rms.iter().map(|&x| level_db(x, VELOCITY_REFERENCE_DIN)).collect(),
        )
    }
}

/// The contact force of the moving-irregularity model for a roughness
/// amplitude `r` (m) at angular frequency ω: |F| = r / |α_wheel + α_track +
/// α_contact|, α_wheel = −1/(m_w ω²), α_contact = 1/k_H.
pub fn contact_force(r: f64, omega: f64, alpha_track: Complex64, wheel_mass: f64, contact: f64) -> f64 {
    let alpha = Complex64::new(-1.0 / (wheel_mass * omega * omega) + 1.0 / contact, 0.0) + alpha_track;
    r / alpha.norm()
}

/// Band values of track solution `sol` under excitation `e`. A force spectrum
/// scales the band response: v_b · F_b / |F_load| (L = L_unit + 20 lg(F_b /
/// F_unit)). A roughness needs the full spectra of `sol` (`None` when it was
/// solved for bands only): at every grid frequency the contact force from the
/// track's driving-point receptance α_track = U_node / F_load, then the band
/// RMS of that force and of |v_floor| · F / |F_load| (each point weighted by
/// its share of the band, as every band value).
pub fn excited(model: &Model, e: &Excitation, sol: &TrackSolution) -> Option<Excited> {
    let track = &model.tracks[e.track];
    let load = &track.loads[e.load];
    let (re, im) = load.complex();
    let f_load = Complex64::new(re, im);
    let numbers = &sol.bands.layout.number;
    let (force_rms, velocity_rms) = match &e.kind {
        ExcitationKind::Force(_) => {
            let f: Vec<f64> = numbers.iter().map(|&n| e.kind.at(n)).collect::<Option<_>>()?;
            let v = sol.bands.floor_velocity_rms.iter().zip(&f).map(|(v, f)| v * f / f_load.norm()).collect();
            (f, v)
        }
        ExcitationKind::Roughness { wheel_mass, contact, .. } => {
            if sol.frequency_hz.is_empty() {
                return None;
            }
            let u = &sol.nodes[load.node].displacement;
            let mut fs = Vec::with_capacity(numbers.len());
            let mut vs = Vec::with_capacity(numbers.len());
            for (k, &n) in numbers.iter().enumerate() {
                let r = e.kind.at(n)?;
                let (mut f2, mut v2) = (0.0, 0.0);
                let layout = &sol.bands.layout;
                let points = layout.cells[k].points.clone();
                for (i, w) in points.zip(&layout.weights[k]) {
                    let omega = std::f64::consts::TAU * sol.frequency_hz[i];
                    let force = contact_force(r, omega, u[i] / f_load, *wheel_mass, *contact);
                    f2 += w * force * force;
                    let v = sol.floor.velocity[i].norm() * force / f_load.norm();
                    v2 += w * v * v;
                }
                fs.push(f2.sqrt());
                vs.push(v2.sqrt());
            }
            (fs, vs)
        }
    };
    let kind = if matches!(e.kind, ExcitationKind::Force(_)) { "spectrum" } else { "roughness" };
    Some(Excited {
        track: e.track,
        kind,
        name: e.name.clone(),
        component: track.components[load.component].name.clone(),
        force_rms,
        velocity_rms,
    })
}

/// Every excited track's band values (skipping those that need spectra the
/// solution does not hold).
pub fn excited_model(model: &Model, solution: &ModelSolution) -> Vec<Excited> {
    model.excitations.iter().filter_map(|e| excited(model, e, &solution.tracks[e.track])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// IEC 61672-1:2013 Table 3, A-weighting at the nominal third-octave
    /// frequencies 10 Hz … 500 Hz (the table's values are the formula at the
    /// exact base-10 centres, rounded to 0.1 dB).
    const IEC_A: [(i32, f64, f64); 18] = [
        (10, 10.0, -70.4),
        (11, 12.5, -63.4),
        (12, 16.0, -56.7),
        (13, 20.0, -50.5),
        (14, 25.0, -44.7),
        (15, 31.5, -39.4),
        (16, 40.0, -34.6),
        (17, 50.0, -30.2),
        (18, 63.0, -26.2),
        (19, 80.0, -22.5),
        (20, 100.0, -19.1),
        (21, 125.0, -16.1),
        (22, 160.0, -13.4),
        (23, 200.0, -10.9),
        (24, 250.0, -8.6),
        (25, 315.0, -6.6),
        (26, 400.0, -4.8),
        (27, 500.0, -3.2),
    ];

    #[test]
    fn pole_frequencies_follow_iec_61672_design_formulas() {
        // IEC 61672-1:2013 Annex E: f_r = 1 kHz, f_L = 10^1.5 Hz, f_H = 10^3.9 Hz,
        // D² = 1/2 give f1 and f4 (E.2–E.4); f_A = 10^2.45 Hz gives f2 and f3 (E.5).
        let (fr, fl, fh, d) = (1000f64, 10f64.powf(1.5), 10f64.powf(3.9), 0.5f64.sqrt());
        let b = (fr * fr + fl * fl * fh * fh / (fr * fr) - d * (fl * fl + fh * fh)) / (1.0 - d);
        let c = fl * fl * fh * fh;
        let f1 = ((-b - (b * b - 4.0 * c).sqrt()) / 2.0).sqrt();
        let f4 = ((-b + (b * b - 4.0 * c).sqrt()) / 2.0).sqrt();
        let fa = 10f64.powf(2.45);
        let f2 = (3.0 - 5f64.sqrt()) / 2.0 * fa;
        let f3 = (3.0 + 5f64.sqrt()) / 2.0 * fa;
        for (name, ours, formula) in [("f1", F1, f1), ("f2", F2, f2), ("f3", F3, f3), ("f4", F4, f4)] {
            assert!((ours - formula).abs() <= 1e-11 * formula, "{name}: {ours} against {formula}");
        }
    }

    #[test]
    fn a_weighting_matches_iec_61672_table() {
        assert!(a_weighting_db(1000.0).abs() < 1e-12);
        // The normalisation constant of IEC 61672-1 eq. (E.6) is −2.000 dB.
        assert!((a_raw(1000.0) - -2.0).abs() < 5e-4, "{}", a_raw(1000.0));
        for (n, nominal, table) in IEC_A {
            assert_eq!(Bands::nominal(n), nominal);
            let a = a_weighting_db(Bands::centre(n));
            // Within the table's rounding (the brief asks ±0.1 dB). Evaluated at
            // the nominal label instead, the steep low-frequency slope would
            // miss by up to 0.25 dB (12.5 Hz vs 12.589 Hz): tvl uses the exact centre.
            assert!((a - table).abs() <= 0.05 + 1e-9, "{nominal} Hz: {a:.3} dB, IEC {table} dB");
        }
    }

    #[test]
    fn energy_sum() {
        assert!((energy_sum_db(&[30.0, 30.0]) - 33.0103).abs() < 1e-4);
        assert!((energy_sum_db(&[40.0]) - 40.0).abs() < 1e-12);
    }

    #[test]
    fn din_reference_is_34_db_below() {
        let d = 20.0 * (VELOCITY_REFERENCE_DIN / VELOCITY_REFERENCE).log10();
        assert!((d - 33.979_400_086_720_375).abs() < 1e-12);
    }
}
