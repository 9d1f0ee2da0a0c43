//! `mass NAME mass=…`: a lumped mass on the current node; adds no node.

use tvl_ir::schema::{KindSchema, NeedsSpread, Origin, ParamSchema, Params, Rejection};
use tvl_ir::{Dimension, Track};

use super::{sig, sources, units, Kind, Limits, Site, Static};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

/// The data of a `mass`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mass {
    /// kg.
    pub mass: f64,
}

pub struct MassKind;

impl Kind for MassKind {
    type Data = Mass;

    fn schema(&self) -> Option<KindSchema> {
        Some(KindSchema {
            name: "mass".into(),
            doc: "a lumped mass on the current node (a sleeper, a rail); adds no node".into(),
            reference: None,
            params: vec![ParamSchema::q("mass", Dimension::MASS, "mass").non_negative().typical(
                10.0,
                10_000.0,
                "kg",
                units::KG,
                sources::ESVELD,
            )],
            alternatives: vec![],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<Mass, Rejection> {
        Ok(Mass { mass: p.require("mass")? })
    }

    fn thickness(&self, _: &Mass) -> f64 {
        0.0
    }

    fn added_nodes(&self, _: &Mass) -> usize {
        0
    }

    fn stamp(&self, d: &Mass, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        plan.mass(site.node, d.mass);
        Ok(())
    }

    fn statics(&self, d: &Mass, _: &Site<'_>, _: Option<&Geometry>) -> Static {
        Static::Rigid { mass: d.mass }
    }

    fn facts(&self, d: &Mass, _: &Site<'_>, _: &Track, _: Option<&Geometry>) -> Vec<String> {
        vec![format!("mass m = {} kg", sig(d.mass))]
    }

    fn values_si(&self, d: &Mass) -> Vec<(String, f64)> {
        vec![("mass".into(), d.mass)]
    }

    fn limits(&self, _: &Mass) -> Limits {
        Limits::default()
    }
}
