//! A track with a `rail` (docs/model.md, "A track with a rail"): the chain
//! is cut at the rail's node into
//!
//! - the **support** of one sleeper — the pad and every component below it,
//!   spreading and the floor coupling included — condensed into its dynamic
//!   stiffness at its top node, K_s(ω) = F/U₀ under a force at that node
//!   (the existing chain solve, [`Plan`]);
//! - the **rail** on a row of such supports (continuous or discrete,
//!   [`crate::rail`]): its point receptance α_R(ω) at the wheel, the force
//!   into the sleeper under the wheel and into all sleepers per newton at
//!   the wheel, and its decay rate;
//! - the **vehicle** — every component above the rail — as a chain ending on
//!   the rail's point dynamic stiffness 1/α_R(ω) at the rail's node.
//!
//! The floor responses are those of the support chain driven by the sleeper
//! forces: the column under the wheel by the force into its sleeper, and the
//! sum over the columns by the sum of the forces into all sleepers (the
//! columns are taken not to interact: no coupling through the ground between
//! neighbouring sleepers). The track's `floor` is the sum over the columns.

use std::f64::consts::TAU;

use num_complex::Complex64;
use tvl_ir::{Component, ComponentKind, Load, SourceId, Spread, SpreadShape, Track};

use crate::bands::{level_db, BandLayout, FORCE_REFERENCE, VELOCITY_REFERENCE};
use crate::error::SolveError;
use crate::kinds::rail::Rail;
use crate::kinds::rock::{Coupling, Rock};
use crate::kinds::{self, Static};
use crate::plan::{Floor, Plan, Work};
use crate::rail::decay::{band_decay_rates, en15461_positions};
use crate::rail::{RailError, RailSolver};
use crate::solution::{applied_load, FloorSpectra, NodeSolution, TrackBands, TrackSolution};
use crate::tridiagonal::{self, LuWork};

const ZERO: Complex64 = Complex64 { re: 0.0, im: 0.0 };

/// Standard gravity, m/s², for the static axle load of the vehicle's masses.
pub const GRAVITY: f64 = 9.806_65;

/// The quasi-static frequency at which the hover's static support stiffness
/// is evaluated, Hz (layers and the floor have no exact ω = 0 form here).
pub const STATIC_HZ: f64 = 0.01;

/// The rail's component in a track: (index, data), `None` without one.
pub fn of(track: &Track) -> Option<(usize, &Rail)> {
    track.components.iter().enumerate().find_map(|(i, c)| c.kind.get::<Rail>().map(|r| (i, r)))
}

/// What the rail solve adds to a track's solution.
#[derive(Debug, Clone, PartialEq)]
pub struct RailSolution {
    /// The rail's name.
    pub component: String,
    pub source: SourceId,
    /// The rail's data as written.
    pub rail: Rail,
    /// K_s(ω) of one sleeper's support at each frequency, N/m.
    pub support_stiffness: Vec<Complex64>,
    /// α_R(ω): the rail's point receptance at the wheel, m/N (mobility iωα,
    /// accelerance −ω²α).
    pub receptance: Vec<Complex64>,
    /// The force into the rail at the wheel, N.
    pub wheel_force: Vec<Complex64>,
    /// The force into the sleeper under the wheel (the nearest one at
    /// midspan), N.
    pub sleeper_force: Vec<Complex64>,
    /// The sum of the forces into all sleepers, N.
    pub sleeper_force_sum: Vec<Complex64>,
    /// The floor of the column under the wheel (driven by `sleeper_force`).
    pub floor_under_wheel: FloorSpectra,
    /// Band velocity level of the column under the wheel, dB re 1e-9 m/s.
    pub under_wheel_velocity_db: Vec<f64>,
    /// The decay rate along the rail per band of the track, dB/m (EN 15461).
    pub decay_db_per_m: Vec<f64>,
    /// Band value of |α_R|, m/N.
    pub receptance_band: Vec<f64>,
    /// Band value of the force into the sleeper under the wheel over that of
    /// the wheel force: the share of the wheel force the sleeper takes.
    pub sleeper_share_band: Vec<f64>,
}

/// A rail track cut into its parts, ready to solve at any frequency.
#[derive(Debug, Clone)]
pub struct RailPlan {
    /// Index of the rail among the track's components, and its node.
    pub rail_index: usize,
    pub rail_node: usize,
    pub rail: Rail,
    /// The rail statement.
    pub source: SourceId,
    /// The positions along the rail of the decay rate, m from the wheel
    /// (EN 15461's, up to the ends of a finite rail model).
    positions: Vec<f64>,
    /// The vehicle: the components above the rail, ending on a fixed node
    /// at the rail's node (the rail's point stiffness is added there).
    vehicle: Plan,
    /// The support of one sleeper under a unit force at its top node.
    support: Plan,
}

/// Work vectors for [`RailPlan::solve_at`], and the rail's solver.
pub struct RailWork {
    rail: RailSolver,
    /// The rail's deflection per newton at the wheel at each of the plan's
    /// positions, after [`RailPlan::solve_at`].
    pub deflection: Vec<Complex64>,
    vehicle: Work,
    support: Work,
    /// The support's node displacements per newton at its top.
    column: Vec<Complex64>,
    diag: Vec<Complex64>,
    x: Vec<Complex64>,
    lu: LuWork,
}

impl RailWork {
    /// The rail's static solve on supports of static stiffness `ks` (N/m):
    /// its deflection under the wheel per newton and the sleeper's share.
    pub fn rail_static(&mut self, ks: f64) -> Result<crate::rail::RailStatic, String> {
        self.rail.solve_static(ks).map_err(|e| e.to_string())
    }
}

/// One frequency of a rail track.
#[derive(Debug, Clone, PartialEq)]
pub struct RailPoint {
    pub support_stiffness: Complex64,
    pub receptance: Complex64,
    pub wheel_force: Complex64,
    pub sleeper_force: Complex64,
    pub sleeper_force_sum: Complex64,
    /// The floor of the column under the wheel and of the sum over columns.
    pub floor_under_wheel: Floor,
    pub floor_sum: Floor,
}

impl RailPlan {
    /// Cuts a checked track with a rail into its vehicle and its support.
    /// `None` for a track without a rail.
    pub fn new(track: &Track) -> Result<Option<RailPlan>, SolveError> {
        let Some((ri, &rail)) = of(track) else { return Ok(None) };
        let invalid = |message: String| SolveError::InvalidModel { track: track.name.clone(), message };
        let rc = &track.components[ri];
        let r = rc.node;
        if ri + 1 >= track.components.len() {
            return Err(invalid("the rail is the last component: nothing supports it".into()));
        }
        if track.spread.is_some_and(|s| s.before_component <= ri) {
            return Err(invalid("the spread stands above the rail".into()));
        }
        if let Some(l) = track.loads.iter().find(|l| l.node > r) {
            return Err(invalid(format!("a load acts on node {} below the rail's node {r}", l.node)));
        }

        // The support: the components below the rail, renumbered from the
        // rail's node, under a unit force at its top.
        let support_track = Track {
            name: track.name.clone(),
            source: track.source,
            grid: track.grid,
            bands: track.bands,
            spread: track.spread.map(|s| Spread { before_component: s.before_component - ri - 1, ..s }),
            components: track.components[ri + 1..]
                .iter()
                .map(|c| Component { node: c.node - r, ..c.clone() })
                .collect(),
            nodes: track.nodes[r..].to_vec(),
            loads: vec![Load { component: 0, node: 0, amplitude: 1.0, phase: 0.0, source: rc.source }],
        };
        let support = Plan::new(&support_track)?;

        // The vehicle: the components above the rail, on a fixed end at the
        // rail's node (a rigid rock of unit impedance over a unit area: it
        // adds nothing to the node's stiffness), with the track's loads.
        let mut components: Vec<Component> = track.components[..ri].to_vec();
        components.push(Component {
            name: rc.name.clone(),
            source: rc.source,
            node: r,
            kind: ComponentKind::new(Rock { rho: 1.0, cp: 1.0, coupling: Coupling::Rigid }),
        });
        let vehicle_track = Track {
            name: track.name.clone(),
            source: track.source,
            grid: track.grid,
            bands: track.bands,
            spread: Some(Spread {
                angle: 0.0,
                length: 1.0,
                width: 1.0,
                before_component: ri,
                shape: SpreadShape::Prism,
                source: rc.source,
            }),
            components,
            nodes: track.nodes[..=r].to_vec(),
            loads: track.loads.clone(),
        };
        let vehicle = Plan::new(&vehicle_track)?;
        let mut plan =
            RailPlan { rail_index: ri, rail_node: r, rail, source: rc.source, positions: vec![], vehicle, support };
        // EN 15461's positions, those on the modelled rail.
        let all = en15461_positions(rail.section.spacing);
        let half = plan.solver(&[0.0])?.half_length();
        plan.positions = all.into_iter().filter(|&x| x <= half).collect();
        Ok(Some(plan))
    }

    fn solver(&self, positions: &[f64]) -> Result<RailSolver, SolveError> {
        let solver = match self.rail.support {
            crate::rail::Support::Discrete { sleepers, at } if self.rail.free_ends => {
                RailSolver::finite(&self.rail.section, sleepers, at, positions)
            }
            _ => RailSolver::new(&self.rail.section, &self.rail.support, positions),
        };
        solver.map_err(|e| self.rail_error(e, None))
    }

    /// A rail error as the solve's: a singular rail at its frequency, else
    /// the rail's values.
    fn rail_error(&self, e: RailError, hz: Option<f64>) -> SolveError {
        let track = self.vehicle.track.clone();
        match (e, hz) {
            (RailError::Singular { .. }, Some(frequency_hz)) => {
                SolveError::Singular { track, frequency_hz, source: self.source }
            }
            // A checked rail's values are finite and positive: what else fails
            // at a frequency is beyond the floating-point range.
            (_, Some(frequency_hz)) => SolveError::Overflow { track, frequency_hz, source: self.source },
            (e, None) => SolveError::InvalidModel { track, message: format!("the rail: {e}") },
        }
    }

    /// The positions of the decay rate along the rail, m from the wheel.
    pub fn positions(&self) -> &[f64] {
        &self.positions
    }

    /// The support chain (nodes from the rail's down, under a unit force).
    pub fn support(&self) -> &Plan {
        &self.support
    }

    pub fn work(&self) -> Result<RailWork, SolveError> {
        let n = self.vehicle.len();
        Ok(RailWork {
            rail: self.solver(&self.positions)?,
            deflection: vec![ZERO; self.positions.len()],
            vehicle: self.vehicle.work(),
            support: self.support.work(),
            column: vec![ZERO; self.support.len()],
            diag: vec![ZERO; n],
            x: vec![ZERO; n],
            lu: LuWork::new(n),
        })
    }

    /// K_s(ω) and the support's node displacements per newton at its top
    /// (in `work.support`), and its floor per newton.
    fn support_at(
        &self,
        omega: f64,
        hz: f64,
        work: &mut Work,
        column: &mut [Complex64],
    ) -> Result<(Complex64, Floor), SolveError> {
        let r = self.support.solve_at_hz(omega, hz, work)?;
        column.copy_from_slice(r.displacement);
        let u0 = r.displacement[0];
        if u0 == ZERO || !(u0.re.is_finite() && u0.im.is_finite()) {
            return Err(SolveError::Singular {
                track: self.support.track.clone(),
                frequency_hz: hz,
                source: self.support.source,
            });
        }
        Ok((1.0 / u0, r.floor))
    }

    /// The support stiffness K_s(ω) of one sleeper, N/m.
    pub fn support_stiffness(&self, omega: f64, work: &mut RailWork) -> Result<Complex64, SolveError> {
        Ok(self.support_at(omega, omega / TAU, &mut work.support, &mut work.column)?.0)
    }

    /// Everything at angular frequency `omega`: the support stiffness, the
    /// rail's point receptance, the wheel force (the vehicle on the rail's
    /// point stiffness, with the track's loads), the sleeper forces and the
    /// floors. The vehicle's node displacements are left in `work.x`, the
    /// support's per newton in the support work.
    pub fn solve_at(&self, omega: f64, hz: f64, work: &mut RailWork) -> Result<RailPoint, SolveError> {
        let (ks, floor_unit) = self.support_at(omega, hz, &mut work.support, &mut work.column)?;
        let at = work.rail.solve(omega, ks).map_err(|e| self.rail_error(e, Some(hz)))?;
        let (alpha, per_sleeper, per_support) = (at.receptance, at.sleeper_force, at.support_force);
        work.deflection.copy_from_slice(&at.deflection);
        // The vehicle on the rail: K_vehicle + 1/α_R at the rail's node.
        let a = self.vehicle.assemble(omega, &mut work.vehicle)?;
        let n = a.diag.len();
        work.diag.copy_from_slice(a.diag);
        work.diag[n - 1] += 1.0 / alpha;
        work.x.copy_from_slice(a.loads);
        tridiagonal::solve(&work.diag, a.off, &mut work.x, &mut work.lu).map_err(|_| SolveError::Singular {
            track: self.vehicle.track.clone(),
            frequency_hz: hz,
            source: self.vehicle.source,
        })?;
        let u_rail = work.x[n - 1];
        let wheel_force = u_rail / alpha;
        let sleeper_force = wheel_force * per_sleeper;
        let sleeper_force_sum = wheel_force * per_support;
        let scale = |f: Complex64| Floor {
            force: floor_unit.force * f,
            velocity: floor_unit.velocity * f,
            acceleration: floor_unit.acceleration * f,
        };
        let point = RailPoint {
            support_stiffness: ks,
            receptance: alpha,
            wheel_force,
            sleeper_force,
            sleeper_force_sum,
            floor_under_wheel: scale(sleeper_force),
            floor_sum: scale(sleeper_force_sum),
        };
        let check = [point.wheel_force, point.sleeper_force_sum, point.floor_sum.velocity]
            .iter()
            .map(|c| c.re + c.im)
            .sum::<f64>();
        if !check.is_finite() {
            return Err(SolveError::Overflow {
                track: self.vehicle.track.clone(),
                frequency_hz: hz,
                source: self.vehicle.source,
            });
        }
        Ok(point)
    }
}

/// Solves a track with a rail over its grid (`displacements`: keep every
/// node's spectrum). `None` for a track without a rail.
pub(crate) fn solve(track: &Track, displacements: bool) -> Result<Option<TrackSolution>, SolveError> {
    let Some(plan) = RailPlan::new(track)? else { return Ok(None) };
    let frequency_hz = track.grid.frequencies();
    let layout = BandLayout::new(&track.bands, &frequency_hz).map_err(|band| SolveError::EmptyBand {
        track: track.name.clone(),
        band,
        nominal_hz: tvl_ir::Bands::nominal(band),
        source: track.source,
    })?;
    let nf = frequency_hz.len();
    let (nv, ns) = (plan.vehicle.len(), plan.support.len());
    let kept = if displacements { nf } else { 0 };
    let mut nodes: Vec<Vec<Complex64>> = (0..nv + ns - 1).map(|_| vec![ZERO; kept]).collect();
    let spectra = || FloorSpectra { force: vec![ZERO; nf], velocity: vec![ZERO; nf], acceleration: vec![ZERO; nf] };
    let (mut floor, mut under) = (spectra(), spectra());
    let mut ks = vec![ZERO; nf];
    let mut alpha = vec![ZERO; nf];
    let mut wheel = vec![ZERO; nf];
    let mut sleeper = vec![ZERO; nf];
    let mut sum = vec![ZERO; nf];
    let mut work = plan.work()?;
    let mut along: Vec<Vec<Complex64>> = plan.positions.iter().map(|_| vec![ZERO; nf]).collect();
    for (i, &hz) in frequency_hz.iter().enumerate() {
        let p = plan.solve_at(TAU * hz, hz, &mut work)?;
        for (a, d) in along.iter_mut().zip(&work.deflection) {
            a[i] = *d;
        }
        if displacements {
            for (j, node) in nodes.iter_mut().enumerate().take(nv) {
                node[i] = work.x[j];
            }
            // The column under the wheel, below the rail's node.
            for (j, node) in nodes.iter_mut().enumerate().skip(nv) {
                node[i] = work.column[j - nv + 1] * p.sleeper_force;
            }
        }
        ks[i] = p.support_stiffness;
        alpha[i] = p.receptance;
        wheel[i] = p.wheel_force;
        sleeper[i] = p.sleeper_force;
        sum[i] = p.sleeper_force_sum;
        for (s, f) in [(&mut floor, p.floor_sum), (&mut under, p.floor_under_wheel)] {
            s.force[i] = f.force;
            s.velocity[i] = f.velocity;
            s.acceleration[i] = f.acceleration;
        }
    }
    let responses: Vec<&[Complex64]> = along.iter().map(|a| &a[..]).collect();
    let bands: Vec<_> = layout.cells.iter().zip(&layout.weights).map(|(c, w)| (c.points.clone(), &w[..])).collect();
    let decay =
        band_decay_rates(&plan.positions, &responses, &bands).into_iter().map(|d| d.unwrap_or(f64::NAN)).collect();
    let geometry = track_geometry(track, &plan);
    let names = &track.nodes;
    let node_solutions = nodes
        .into_iter()
        .enumerate()
        .map(|(j, displacement)| NodeSolution {
            name: names[j].clone(),
            depth_m: geometry[j].0,
            area_m2: geometry[j].1,
            displacement,
        })
        .collect();
    let floor_force_rms = layout.rms(&floor.force);
    let floor_velocity_rms = layout.rms(&floor.velocity);
    let floor_acceleration_rms = layout.rms(&floor.acceleration);
    let receptance_band = layout.rms(&alpha);
    let sleeper_share_band = layout.rms(&sleeper).iter().zip(layout.rms(&wheel)).map(|(s, w)| s / w).collect();
    let under_wheel_velocity_db =
        layout.rms(&under.velocity).iter().map(|&x| level_db(x, VELOCITY_REFERENCE)).collect();
    let bands = TrackBands {
        floor_force_db: floor_force_rms.iter().map(|&x| level_db(x, FORCE_REFERENCE)).collect(),
        floor_velocity_db: floor_velocity_rms.iter().map(|&x| level_db(x, VELOCITY_REFERENCE)).collect(),
        floor_force_rms,
        floor_velocity_rms,
        floor_acceleration_rms,
        layout,
    };
    let rc = &track.components[plan.rail_index];
    Ok(Some(TrackSolution {
        name: track.name.clone(),
        source: track.source,
        frequency_hz,
        footprint_area_m2: plan.support.footprint(),
        applied_load_n: applied_load(track),
        nodes: node_solutions,
        floor,
        bands,
        rail: Some(RailSolution {
            component: rc.name.clone(),
            source: rc.source,
            rail: plan.rail,
            support_stiffness: ks,
            receptance: alpha,
            wheel_force: wheel,
            sleeper_force: sleeper,
            sleeper_force_sum: sum,
            floor_under_wheel: under,
            under_wheel_velocity_db,
            decay_db_per_m: decay,
            receptance_band,
            sleeper_share_band,
        }),
    }))
}

/// Depth and area of every node of the track: the vehicle's (above the
/// spread: none) and the support's.
fn track_geometry(track: &Track, plan: &RailPlan) -> Vec<(Option<f64>, Option<f64>)> {
    let g = plan.support.geometry();
    (0..track.nodes.len())
        .map(|j| {
            if j < plan.rail_node {
                (None, None)
            } else {
                (g.node_depth[j - plan.rail_node], g.node_area[j - plan.rail_node])
            }
        })
        .collect()
}

/// The hover's static facts of the rail at component `ci` of a checked
/// track: the support's quasi-static stiffness, the static rail deflection
/// under the axle load (the weight of the vehicle's masses above the rail)
/// and the share of it the sleeper below takes.
pub fn static_facts(track: &Track, ci: usize) -> Vec<String> {
    let Ok(Some(plan)) = RailPlan::new(track) else { return vec![] };
    if plan.rail_index != ci {
        return vec![];
    }
    let mut f = Vec::new();
    if kinds::rock::of(track).is_some_and(|r| r.coupling == Coupling::Dashpot) {
        f.push("no static support: a dashpot floor carries no static load".into());
        return f;
    }
    let Ok(mut work) = plan.work() else { return f };
    let Ok(ks) = plan.support_stiffness(TAU * STATIC_HZ, &mut work) else { return f };
    let ks = ks.re;
    f.push(format!("support of one sleeper, quasi-static ({STATIC_HZ} Hz): K_s = {} MN/m", kinds::sig(ks / 1e6)));
    let mass: f64 = (0..ci)
        .filter_map(|j| {
            let kind = &track.components[j].kind;
            let e = kinds::entry_of(kind)?;
            match e.statics(kind, &kinds::site(track, j, None), None) {
                Static::Rigid { mass } | Static::Spring { mass, .. } => Some(mass),
                Static::End => None,
            }
        })
        .sum();
    let (load, what) = if mass > 0.0 {
        (mass * GRAVITY, format!("the axle load {} kN (the masses above the rail)", kinds::sig(mass * GRAVITY / 1e3)))
    } else {
        (1e5, "a 100 kN axle load (no vehicle mass above the rail)".to_string())
    };
    if let Ok(s) = work.rail.solve_static(ks) {
        f.push(format!("static rail deflection under {what}: {} mm", kinds::sig(s.deflection * load * 1e3)));
        f.push(format!("share of the static load on the sleeper below: {} %", kinds::sig(100.0 * s.sleeper_share)));
    }
    f
}
