//! Design sweeps (`sweep COMPONENT.PARAM FROM..TO steps=N`): every grid point
//! is solved as its own variant of the track, and of every comparison the
//! track is in, keeping only band values. Points run in parallel on rayon's
//! pool; each point is a floor-only solve on one thread, so the work divides
//! evenly whatever the grid.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use tvl_ir::{Comparison, Model, Sweep};

use crate::error::SolveError;
use crate::solution::{insertion_loss_db, solve_track_floor, SolveOptions, TrackSolution};

/// Band results of one sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSolution {
    /// Index of the swept track in the model.
    pub track: usize,
    /// `COMPONENT.PARAM` per axis.
    pub parameters: Vec<String>,
    /// Per point, the value of each parameter (SI).
    pub values: Vec<Vec<f64>>,
    /// Nominal band centres, Hz.
    pub nominal_hz: Vec<f64>,
    /// Per point, the floor velocity level per band, dB re 1e-9 m/s.
    pub floor_velocity_db: Vec<Vec<f64>>,
    /// Per point, the floor force level per band, dB re 1 N.
    pub floor_force_db: Vec<Vec<f64>>,
    /// Per comparison the swept track is in: the reference's index, and per
    /// point the band IL_F and IL_a of the variant against it, dB (as
    /// [`crate::compare`] computes them).
    pub comparisons: Vec<SweepComparison>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SweepComparison {
    pub reference: usize,
    pub il_force_db: Vec<Vec<f64>>,
    pub il_acceleration_db: Vec<Vec<f64>>,
}

/// Solve every point of a sweep. `progress` is called (from any thread) with
/// the number of points finished so far. With a thread count of 1 the points
/// are solved one after another on the calling thread.
pub fn solve_sweep(
    model: &Model,
    sweep: &Sweep,
    options: SolveOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepSolution, SolveError> {
    let one = SolveOptions::threads(1);
    let comparisons: Vec<&Comparison> = model.comparisons.iter().filter(|c| c.track == sweep.track).collect();
    let mut references: Vec<usize> = comparisons.iter().map(|c| c.reference).collect();
    references.sort_unstable();
    references.dedup();
    let reference_solutions: Vec<TrackSolution> =
        references.iter().map(|&r| solve_track_floor(&model.tracks[r], one)).collect::<Result<_, _>>()?;
    let done = AtomicUsize::new(0);
    // An error at a point names the point's values and the sweep statement.
    let at_point = |i: usize, e: SolveError| -> SolveError {
        let values: Vec<String> = sweep
            .parameters
            .iter()
            .zip(sweep.point(i))
            .map(|(p, v)| format!("{p} = {}", crate::error::si(v)))
            .collect();
        e.at_sweep_point(&values.join(", "), model.tracks[sweep.track].source, sweep.source)
    };
    let base = &model.tracks[sweep.track];
    // Each point's track is made when it is solved, and dropped after.
    let point = |i: usize| -> Result<PointResult, SolveError> {
        let variant = sweep.variant(base, i).ok_or_else(|| SolveError::InvalidModel {
            track: base.name.clone(),
            message: format!("sweep point {i} cannot be made"),
        })?;
        let sol = solve_track_floor(&variant, one).map_err(|e| at_point(i, e))?;
        let mut ils = Vec::with_capacity(comparisons.len());
        for c in &comparisons {
            let ri = references.binary_search(&c.reference).expect("every reference was solved");
            ils.push(band_insertion_loss(&sol, &reference_solutions[ri]));
        }
        progress(done.fetch_add(1, Ordering::Relaxed) + 1);
        Ok(PointResult {
            nominal_hz: sol.bands.layout.nominal_hz.clone(),
            floor_velocity_db: sol.bands.floor_velocity_db,
            floor_force_db: sol.bands.floor_force_db,
            ils,
        })
    };
    let results: Vec<PointResult> = if options.threads.get() == 1 {
        (0..sweep.len()).map(point).collect::<Result<_, _>>()?
    } else if options.threads.get() == rayon::current_num_threads() {
        // The global pool already has that many threads: no pool to build.
        (0..sweep.len()).into_par_iter().with_min_len(4).map(point).collect::<Result<_, _>>()?
    } else {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(options.threads.get())
            .build()
            .map_err(|e| SolveError::InvalidModel { track: String::new(), message: e.to_string() })?;
        pool.install(|| (0..sweep.len()).into_par_iter().map(point).collect::<Result<_, _>>())?
    };
    let nominal_hz = results.first().map(|r| r.nominal_hz.clone()).unwrap_or_default();
    let mut out = SweepSolution {
        track: sweep.track,
        parameters: sweep.parameters.clone(),
        values: sweep.points().collect(),
        nominal_hz,
        floor_velocity_db: Vec::with_capacity(results.len()),
        floor_force_db: Vec::with_capacity(results.len()),
        comparisons: comparisons
            .iter()
            .map(|c| SweepComparison { reference: c.reference, il_force_db: vec![], il_acceleration_db: vec![] })
            .collect(),
    };
    for r in results {
        out.floor_velocity_db.push(r.floor_velocity_db);
        out.floor_force_db.push(r.floor_force_db);
        for (k, (f, a)) in r.ils.into_iter().enumerate() {
            out.comparisons[k].il_force_db.push(f);
            out.comparisons[k].il_acceleration_db.push(a);
        }
    }
    Ok(out)
}

/// Band IL_F and IL_a of `t` against `r` on `t`'s bands, per newton of each
/// track's applied load (as [`crate::compare`] does).
fn band_insertion_loss(t: &TrackSolution, r: &TrackSolution) -> (Vec<f64>, Vec<f64>) {
    let layout = &t.bands.layout;
    let (rf, ra) = if r.bands.layout == *layout {
        (r.bands.floor_force_rms.clone(), r.bands.floor_acceleration_rms.clone())
    } else {
        (layout.rms(&r.floor.force), layout.rms(&r.floor.acceleration))
    };
    let (pr, pt) = (r.applied_load_n, t.applied_load_n);
    let il = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(&x, &y)| insertion_loss_db(x, pr, y, pt)).collect();
    (il(&rf, &t.bands.floor_force_rms), il(&ra, &t.bands.floor_acceleration_rms))
}

struct PointResult {
    nominal_hz: Vec<f64>,
    floor_velocity_db: Vec<f64>,
    floor_force_db: Vec<f64>,
    ils: Vec<(Vec<f64>, Vec<f64>)>,
}
