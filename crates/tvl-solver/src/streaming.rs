//! Band values without spectra: every frequency of the grid is solved (so a
//! singular frequency is still found), but each result is folded into the
//! weighted sums of |F|², |v|², |a|² of its third-octave band (or bands: a
//! cell across a band edge counts in both, by its share of each) and dropped. Memory is
//! independent of the grid size — a 10^6-point table needs no more than a
//! 491-point one. This is what `tvl solve --format table` and `--bands` use.

use std::collections::BTreeSet;
use std::f64::consts::TAU;

use tvl_ir::{Bands, Model, Track};

use crate::bands::{level_db, BandCells, BandLayout, FORCE_REFERENCE, VELOCITY_REFERENCE};
use crate::cache::{BandKey, BandWeights, StampCache};
use crate::error::SolveError;
use crate::plan::Plan;
use crate::solution::{
    applied_load, insertion_loss_db, ComparisonBands, ComparisonSolution, FloorSpectra, ModelSolution, NodeSolution,
    SolveOptions, TrackBands, TrackSolution,
};
use crate::sweep::RESEED_POINTS;

/// Frequencies handed to the solver at once (a whole number of reseed periods,
/// so chunking does not change the fast path's phasor seeds).
const CHUNK: usize = 16 * RESEED_POINTS;

/// Weighted sums Σ wᵢ|F|², Σ wᵢ|v|², Σ wᵢ|a|² per band, in `numbers` order
/// (the weights of [`BandLayout`]: each band's sum is its mean energy).
type Sums = Vec<[f64; 3]>;

/// The lean layout of bands `numbers` (ascending, consecutive or not) on the
/// track's grid, or the empty-band error.
fn layout_of(track: &Track, numbers: &[i32]) -> Result<Vec<BandCells>, SolveError> {
    let len = track.grid.len();
    let mut cells = Vec::with_capacity(numbers.len());
    for &n in numbers {
        let one = Bands { first: n, last: n };
        let layout =
            BandLayout::lean(&one, |i| track.grid.frequency(i), len, true).map_err(|band| SolveError::EmptyBand {
                track: track.name.clone(),
                band,
                nominal_hz: Bands::nominal(band),
                source: track.source,
            })?;
        cells.extend(layout.cells);
    }
    Ok(cells)
}

/// The weights of every point of `track`'s grid in the bands `numbers`, and
/// the layout of its own bands, for a family's solves ([`BandWeights`]).
fn band_weights(track: &Track, numbers: &[i32]) -> Result<BandWeights, SolveError> {
    let len = track.grid.len();
    let cells = layout_of(track, numbers)?;
    let hz: Vec<f64> = (0..len).map(|i| track.grid.frequency(i)).collect();
    let f = |i: usize| hz[i];
    let mut offsets = Vec::with_capacity(len + 1);
    let mut entries = Vec::new();
    let mut k = 0;
    for i in 0..len {
        offsets.push(entries.len() as u32);
        while k < cells.len() && cells[k].points.end <= i {
            k += 1;
        }
        let mut j = k;
        while j < cells.len() && cells[j].points.start <= i {
            if cells[j].points.contains(&i) {
                entries.push((j as u32, cells[j].weight(f, len, i)));
            }
            j += 1;
        }
    }
    offsets.push(entries.len() as u32);
    let layout = own_layout(track)?;
    Ok(BandWeights { hz, offsets, entries, layout })
}

/// The lean layout of the track's own bands.
fn own_layout(t: &Track) -> Result<BandLayout, SolveError> {
    BandLayout::lean(&t.bands, |i| t.grid.frequency(i), t.grid.len(), true).map_err(|band| SolveError::EmptyBand {
        track: t.name.clone(),
        band,
        nominal_hz: Bands::nominal(band),
        source: t.source,
    })
}

/// Σ wᵢ|F|², Σ wᵢ|v|², Σ wᵢ|a|² of the bands `numbers` over the track's grid.
/// With `weights` (a family's, for a grid of at most
/// [`StampCache::MAX_POINTS`]) the points' weights are read from there and
/// the layers' stiffnesses from `cache`; without, they are computed as the
/// points come (memory independent of the grid). Both add the same terms in
/// the same order.
fn band_sums(
    track: &Track,
    plan: &Plan,
    numbers: &[i32],
    threads: usize,
    cache: Option<(&StampCache, &BandWeights)>,
) -> Result<Sums, SolveError> {
    let len = track.grid.len();
    let cells = match cache {
        Some(_) => Vec::new(),
        None => layout_of(track, numbers)?,
    };
    let d_omega =
        if len > 1 { TAU * (track.grid.frequency(len - 1) - track.grid.frequency(0)) / (len - 1) as f64 } else { 0.0 };
    // Contiguous parts of whole chunks, one per thread.
    let chunks = len.div_ceil(CHUNK);
    let per = chunks.div_ceil(threads.max(1)).max(1);
    let part = |c0: usize, c1: usize| -> Result<Sums, SolveError> {
        let mut sums = vec![[0.0; 3]; numbers.len()];
        let mut work = plan.sweep_work();
        let mut hz = Vec::new();
        for c in c0..c1 {
            let start = c * CHUNK;
            let end = (start + CHUNK).min(len);
            if let Some((cache, w)) = cache {
                let hz_ref = &w.hz[start..end];
                let lookup = cache.prepare(plan, hz_ref, d_omega, &mut work);
                let swept = plan.sweep_with_step::<false>(hz_ref, d_omega, &mut work, |b| {
                    for l in 0..b.len {
                        let i = start + b.first + l;
                        let (e0, e1) = (w.offsets[i] as usize, w.offsets[i + 1] as usize);
                        if e0 == e1 {
                            continue;
                        }
                        let x = b.floor(l);
                        for &(j, w) in &w.entries[e0..e1] {
                            let s = &mut sums[j as usize];
                            s[0] += w * x.force.norm_sqr();
                            s[1] += w * x.velocity.norm_sqr();
                            s[2] += w * x.acceleration.norm_sqr();
                        }
                    }
                });
                cache.keep(plan, lookup, hz_ref.len(), &mut work);
                swept?;
                continue;
            }
            hz.clear();
            hz.extend((start..end).map(|i| track.grid.frequency(i)));
            // A point's neighbours from the chunk when they are in it.
            let hz_ref = &hz;
            let f = |i: usize| if (start..end).contains(&i) { hz_ref[i - start] } else { track.grid.frequency(i) };
            // Bands are in ascending order and each overlaps only its
            // neighbours' edge cells: a cursor finds the bands of each point
            // (if any) in amortised constant time.
            let mut k = 0;
            plan.sweep_with_step::<false>(hz_ref, d_omega, &mut work, |b| {
                for l in 0..b.len {
                    let i = start + b.first + l;
                    while k < cells.len() && cells[k].points.end <= i {
                        k += 1;
                    }
                    let mut j = k;
                    while j < cells.len() && cells[j].points.start <= i {
                        if cells[j].points.contains(&i) {
                            let w = cells[j].weight(f, len, i);
                            let x = b.floor(l);
                            let s = &mut sums[j];
                            s[0] += w * x.force.norm_sqr();
                            s[1] += w * x.velocity.norm_sqr();
                            s[2] += w * x.acceleration.norm_sqr();
                        }
                        j += 1;
                    }
                }
            })?;
        }
        Ok(sums)
    };
    let parts: Vec<Result<Sums, SolveError>> = if threads <= 1 || chunks <= 1 {
        vec![part(0, chunks)]
    } else {
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..chunks)
                .step_by(per)
                .map(|c0| {
                    let part = &part;
                    s.spawn(move || part(c0, (c0 + per).min(chunks)))
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
        })
    };
    // The error at the lowest frequency wins: parts are in grid order.
    let mut total = vec![[0.0; 3]; numbers.len()];
    for p in parts {
        for (t, s) in total.iter_mut().zip(p?) {
            for q in 0..3 {
                t[q] += s[q];
            }
        }
    }
    Ok(total)
}

/// Every track's band values and every comparison's band IL, without keeping
/// any spectrum: `frequency_hz`, the floor spectra, node displacements and the
/// narrow-band IL are left empty.
pub fn solve_model_bands(model: &Model, options: SolveOptions) -> Result<ModelSolution, SolveError> {
    solve_model_bands_in(model, options, None)
}

/// As [`solve_model_bands`], reading and keeping layer stiffnesses in
/// `cache` (the same results, bit for bit; see [`StampCache`]).
pub fn solve_model_bands_in(
    model: &Model,
    options: SolveOptions,
    cache: Option<&StampCache>,
) -> Result<ModelSolution, SolveError> {
    if model.tracks.iter().any(|t| crate::rail_track::of(t).is_some()) {
        // A rail track is solved frequency by frequency through its parts:
        // the floor-only solve, its spectra then dropped as here.
        let mut m = crate::solution::solve_model_floor(model, options)?;
        for t in &mut m.tracks {
            t.frequency_hz.clear();
            t.floor = FloorSpectra::default();
            if let Some(r) = &mut t.rail {
                for v in [&mut r.support_stiffness, &mut r.receptance, &mut r.wheel_force, &mut r.sleeper_force] {
                    v.clear();
                }
                r.sleeper_force_sum.clear();
                r.floor_under_wheel = FloorSpectra::default();
            }
        }
        for c in &mut m.comparisons {
            c.il_force_db.clear();
            c.il_acceleration_db.clear();
        }
        return Ok(m);
    }
    let threads = options.threads.get();
    // Each track's own bands, plus those of the tracks compared against it.
    let mut needed: Vec<BTreeSet<i32>> = model.tracks.iter().map(|t| t.bands.numbers().collect()).collect();
    for c in &model.comparisons {
        let own: Vec<i32> = model.tracks[c.track].bands.numbers().collect();
        needed[c.reference].extend(own);
    }
    let mut tracks = Vec::with_capacity(model.tracks.len());
    let mut rms: Vec<(Vec<i32>, Vec<[f64; 3]>)> = Vec::with_capacity(model.tracks.len());
    for (t, numbers) in model.tracks.iter().zip(&needed) {
        let numbers: Vec<i32> = numbers.iter().copied().collect();
        // One plan for the sums and the nodes' geometry.
        let plan = Plan::new(t)?;
        // A family's solves of a small grid share its band weights and layers.
        let family = match cache.filter(|_| t.grid.len() <= StampCache::MAX_POINTS) {
            Some(c) => {
                c.band_weights(BandKey::new(&t.grid, &numbers, t.bands), || band_weights(t, &numbers))?.map(|w| (c, w))
            }
            None => None,
        };
        let sums = band_sums(t, &plan, &numbers, threads, family.as_ref().map(|(c, w)| (*c, &**w)))?;
        let values: Vec<[f64; 3]> = sums.iter().map(|s| [s[0].sqrt(), s[1].sqrt(), s[2].sqrt()]).collect();
        let own: Vec<i32> = t.bands.numbers().collect();
        let pick = |q: usize| -> Vec<f64> {
            own.iter().map(|n| values[numbers.binary_search(n).expect("own bands are needed")][q]).collect()
        };
        let (force, velocity, acceleration) = (pick(0), pick(1), pick(2));
        let geometry = plan.geometry();
        let layout = match &family {
            Some((_, w)) => w.layout.clone(),
            None => own_layout(t)?,
        };
        tracks.push(TrackSolution {
            name: t.name.clone(),
            source: t.source,
            frequency_hz: Vec::new(),
            footprint_area_m2: plan.footprint(),
            applied_load_n: applied_load(t),
            nodes: plan
                .node_names()
                .iter()
                .enumerate()
                .map(|(j, name)| NodeSolution {
                    name: name.clone(),
                    depth_m: geometry.node_depth[j],
                    area_m2: geometry.node_area[j],
                    displacement: Vec::new(),
                })
                .collect(),
            floor: FloorSpectra { force: Vec::new(), velocity: Vec::new(), acceleration: Vec::new() },
            bands: TrackBands {
                floor_force_db: force.iter().map(|&x| level_db(x, FORCE_REFERENCE)).collect(),
                floor_velocity_db: velocity.iter().map(|&x| level_db(x, VELOCITY_REFERENCE)).collect(),
                floor_force_rms: force,
                floor_velocity_rms: velocity,
                floor_acceleration_rms: acceleration,
                layout,
            },
            rail: None,
        });
        rms.push((numbers, values));
    }
    let mut comparisons = Vec::with_capacity(model.comparisons.len());
    for c in &model.comparisons {
        let (t, r) = (&model.tracks[c.track], &model.tracks[c.reference]);
        if !t.grid.same_points(&r.grid) {
            return Err(SolveError::GridMismatch {
                track: t.name.clone(),
                reference: r.name.clone(),
                source: c.source,
            });
        }
        let ts = &tracks[c.track];
        let (rn, rv) = &rms[c.reference];
        let reference = |n: &i32| rv[rn.binary_search(n).expect("compared bands are needed")];
        let numbers = &ts.bands.layout.number;
        let (pr, pt) = (tracks[c.reference].applied_load_n, ts.applied_load_n);
        let il = |a: f64, b: f64| insertion_loss_db(a, pr, b, pt);
        comparisons.push(ComparisonSolution {
            track: c.track,
            reference: c.reference,
            source: c.source,
            il_force_db: Vec::new(),
            il_acceleration_db: Vec::new(),
            bands: ComparisonBands {
                il_force_db: numbers
                    .iter()
                    .zip(&ts.bands.floor_force_rms)
                    .map(|(n, &x)| il(reference(n)[0], x))
                    .collect(),
                il_acceleration_db: numbers
                    .iter()
                    .zip(&ts.bands.floor_acceleration_rms)
                    .map(|(n, &x)| il(reference(n)[2], x))
                    .collect(),
                layout: ts.bands.layout.clone(),
            },
        });
    }
    Ok(ModelSolution { tracks, comparisons })
}
