//! `rock NAME rho=… cp=… | E=… [coupling=rigid|dashpot|cone]`: the tunnel
//! floor that ends the chain, impedance ρ C A over the footprint (the paper's
//! eq. 7), or Wolf's cone model of the footprint on a half-space.

use tvl_ir::schema::{
    Alternative, Bound, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Params, Rejection, RejectionKind,
};
use tvl_ir::{Dimension, Track};

use super::{sig, sources, units, Kind, Limits, Site, Static};
use crate::error::SolveError;
use crate::plan::{FloorSpec, Stamps};
use crate::spreading::Geometry;

/// How the chain meets the rock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coupling {
    /// The paper's partition: U_N = 0, then v = F / (ρ C A) (eq. 6–7).
    Rigid,
    /// iωρCA added to K_NN and all N+1 nodes solved (docs/model.md).
    Dashpot,
    /// Wolf's cone model of a disk of the footprint's area on a half-space with
    /// Poisson's ratio `nu` (the rock's `cp` is its P-wave speed): S(ω) = K +
    /// iωC − ω²ΔM added to K_NN, all N+1 nodes solved.
    Cone { nu: f64 },
}

/// The data of a `rock`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rock {
    /// kg/m³.
    pub rho: f64,
    /// Compressional wave speed, m/s.
    pub cp: f64,
    pub coupling: Coupling,
}

/// The rock at the end of a checked track, if it ends with one.
pub fn of(track: &Track) -> Option<&Rock> {
    track.components.last().and_then(|c| c.kind.get::<Rock>())
}

pub struct RockKind;

impl Kind for RockKind {
    type Data = Rock;

    fn schema(&self) -> Option<KindSchema> {
        Some(KindSchema {
            name: "rock".into(),
            doc: "the tunnel floor that ends the chain (impedance ρ C A over the footprint)".into(),
            reference: Some("eq. (7)".into()),
            params: vec![
                ParamSchema::q("rho", Dimension::DENSITY, "mass density of the rock").positive().typical(
                    1500.0,
                    3500.0,
                    "kg/m3",
                    units::KG_PER_M3,
                    sources::ROCK,
                ),
                ParamSchema::q("cp", Dimension::VELOCITY, "compressional wave speed of the rock").positive().typical(
                    1000.0,
                    7000.0,
                    "m/s",
                    units::M_PER_S,
                    sources::ROCK,
                ),
                ParamSchema::q("E", Dimension::PRESSURE, "Young's modulus of the rock: cp = √(E/ρ)").positive().typical(
                    1.0,
                    150.0,
                    "GPa",
                    units::GPA,
                    sources::ROCK,
                ),
                ParamSchema::new(
                    "coupling",
                    ParamType::Choice(vec!["rigid".into(), "dashpot".into(), "cone".into()]),
                    "how the chain meets the rock: `rigid` (the paper's, U_N = 0), `dashpot` (iωρCA at node N) or `cone` (Wolf's cone model of the footprint on a half-space)",
                )
                .default(0.0),
                ParamSchema::q("nu", Dimension::RATIO, "Poisson's ratio of the rock, with `coupling=cone`")
                    .non_negative()
                    .max(Bound::excl(0.5))
                    .typical(0.1, 0.45, "", units::PLAIN, sources::ROCK),
                ParamSchema::q("cs", Dimension::VELOCITY, "shear wave speed of the rock, with `coupling=cone` (ν from cp/cs)")
                    .positive()
                    .typical(500.0, 4000.0, "m/s", units::M_PER_S, sources::ROCK),
            ],
            alternatives: vec![Alternative::of(&[&["cp"], &["E"]], true), Alternative::of(&[&["nu"], &["cs"]], false)],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<Rock, Rejection> {
        let rho = p.require("rho")?;
        let cp = if p.given("E") { (p.require("E")? / rho).sqrt() } else { p.require("cp")? };
        let choice = p.get("coupling").unwrap_or(0.0) as usize;
        let cone_param = ["nu", "cs"].into_iter().find(|q| p.given(q));
        if choice != 2 {
            if let Some(q) = cone_param {
                return Err(Rejection {
                    parameter: Some(q),
                    error: RejectionKind::ConflictingParams,
                    message: format!("`{q}` is a parameter of the cone coupling only"),
                    label: format!("`{q}` without `coupling=cone`"),
                    help: "add `coupling=cone` (Wolf's cone model of the floor), or remove it".into(),
                    found: None,
                });
            }
        }
        let coupling = match choice {
            1 => Coupling::Dashpot,
            2 => {
                let nu = if p.given("cs") {
                    let r2 = (cp / p.require("cs")?).powi(2);
                    let nu = (r2 - 2.0) / (2.0 * (r2 - 1.0));
                    if !(0.0..0.5).contains(&nu) {
                        return Err(Rejection {
                            parameter: Some("cs"),
                            error: RejectionKind::Range,
                            message: "`cs` must be below cp/√2 (Poisson's ratio in [0, 0.5))".into(),
                            label: format!("cp/cs = {:.4} gives ν = {nu:.4}", r2.sqrt()),
                            help: "a solid has cp/cs ≥ √2; check the two wave speeds, or give `nu`".into(),
                            found: None,
                        });
                    }
                    nu
                } else if p.given("nu") {
                    p.require("nu")?
                } else {
                    return Err(Rejection {
                        parameter: None,
                        error: RejectionKind::MissingParam,
                        message: "`coupling=cone` needs Poisson's ratio".into(),
                        label: "neither `nu` nor `cs`".into(),
                        help: "give `nu=0.25` (Poisson's ratio) or `cs=…` (the shear wave speed)".into(),
                        found: None,
                    });
                };
                Coupling::Cone { nu }
            }
            _ => Coupling::Rigid,
        };
        Ok(Rock { rho, cp, coupling })
    }

    fn thickness(&self, _: &Rock) -> f64 {
        0.0
    }

    fn added_nodes(&self, _: &Rock) -> usize {
        0
    }

    fn stamp(&self, d: &Rock, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        plan.floor(FloorSpec { source: site.source, rho: d.rho, cp: d.cp, coupling: d.coupling });
        Ok(())
    }

    fn statics(&self, _: &Rock, _: &Site<'_>, _: Option<&Geometry>) -> Static {
        Static::End
    }

    fn facts(&self, d: &Rock, _: &Site<'_>, _: &Track, geometry: Option<&Geometry>) -> Vec<String> {
        let coupling = match d.coupling {
            Coupling::Rigid => "rigid (the paper's: U_N = 0)",
            Coupling::Dashpot => "dashpot (iωρCA at node N)",
            Coupling::Cone { .. } => "cone (Wolf's cone model: K + iωC − ω²ΔM at node N)",
        };
        let mut f = vec![format!("coupling {coupling}")];
        match geometry.and_then(|g| g.footprint) {
            Some(a) => {
                f.push(format!("footprint A_t = {} m²", sig(a)));
                f.push(format!("impedance ρ·C·A_t = {} N·s/m", sig(d.rho * d.cp * a)));
            }
            None => f.push("no `spread` in this track: no footprint area".into()),
        }
        f
    }

    fn values_si(&self, d: &Rock) -> Vec<(String, f64)> {
        let mut v = vec![("rho".to_string(), d.rho), ("cp".to_string(), d.cp)];
        if let Coupling::Cone { nu } = d.coupling {
            v.push(("nu".into(), nu));
        }
        v
    }

    fn limits(&self, _: &Rock) -> Limits {
        Limits::default()
    }
}
