//! `spring NAME k=… | s=… [damp=… | loss=…]`: a massless spring–damper
//! between two nodes, `[[k*, −k*], [−k*, k*]]`.

use tvl_ir::schema::{Alternative, KindSchema, NeedsSpread, Origin, ParamSchema, Params, Rejection};
use tvl_ir::{Dimension, Track};

use super::{damping_params, sig, sources, units, Kind, Limits, Site, Static};
use crate::element::{damped, Element};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

/// How a spring-like component's stiffness was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stiffness {
    /// `k`: total stiffness, N/m.
    Total(f64),
    /// `s`: bed modulus, N/m³, multiplied by the area at the component.
    PerArea(f64),
}

impl Stiffness {
    /// `s` when given, else `k`.
    pub fn from_params(p: &Params<'_>) -> Stiffness {
        if p.given("s") {
            Stiffness::PerArea(p.get("s").unwrap_or(0.0))
        } else {
            Stiffness::Total(p.get("k").unwrap_or(0.0))
        }
    }

    /// The static stiffness with `area` (needed for a bed modulus), N/m.
    pub fn with_area(self, area: Option<f64>) -> Option<f64> {
        match self {
            Stiffness::Total(k) => Some(k),
            Stiffness::PerArea(s) => area.map(|a| s * a),
        }
    }
}

/// The data of a `spring`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    pub stiffness: Stiffness,
    /// Damping ratio ξ.
    pub damping: f64,
}

pub struct SpringKind;

impl Kind for SpringKind {
    type Data = Spring;

    fn schema(&self) -> Option<KindSchema> {
        let [damp, loss] = damping_params();
        Some(KindSchema {
            name: "spring".into(),
            doc: "a massless spring–damper between two nodes".into(),
            reference: None,
            params: vec![
                ParamSchema::q("k", Dimension::STIFFNESS, "stiffness").positive().typical(
                    1.0,
                    10_000.0,
                    "MN/m",
                    units::MN_PER_M,
                    sources::PADS,
                ),
                ParamSchema::q(
                    "s",
                    Dimension::BED_MODULUS,
                    "bed modulus, multiplied by the area at the spring's depth",
                )
                .positive()
                .typical(2.0, 1000.0, "MN/m3", units::MN_PER_M3, sources::MATS),
                damp,
                loss,
            ],
            alternatives: vec![
                Alternative::of(&[&["k"], &["s"]], true),
                Alternative::of(&[&["damp"], &["loss"]], false),
            ],
            has_thickness: false,
            needs_spread: NeedsSpread::When(vec!["s".into()]),
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<Spring, Rejection> {
        Ok(Spring { stiffness: Stiffness::from_params(p), damping: p.damping() })
    }

    fn thickness(&self, _: &Spring) -> f64 {
        0.0
    }

    fn added_nodes(&self, _: &Spring) -> usize {
        1
    }

    fn stamp(&self, d: &Spring, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        let k = d.stiffness.with_area(site.area_below_top(0.0)).ok_or_else(|| site.needs_spread())?;
        plan.element(site.node, Element::Spring { k: damped(k, d.damping) });
        Ok(())
    }

    fn statics(&self, d: &Spring, site: &Site<'_>, _: Option<&Geometry>) -> Static {
        Static::Spring { stiffness: d.stiffness.with_area(site.area_below_top(0.0)), mass: 0.0 }
    }

    fn facts(&self, d: &Spring, site: &Site<'_>, _: &Track, _: Option<&Geometry>) -> Vec<String> {
        d.stiffness
            .with_area(site.area_below_top(0.0))
            .map(|k| format!("stiffness k = {} MN/m", sig(k / 1e6)))
            .into_iter()
            .collect()
    }

    fn values_si(&self, d: &Spring) -> Vec<(String, f64)> {
        let k = match d.stiffness {
            Stiffness::Total(k) => ("k", k),
            Stiffness::PerArea(s) => ("s", s),
        };
        vec![(k.0.into(), k.1), ("damp".into(), d.damping)]
    }

    fn limits(&self, _: &Spring) -> Limits {
        Limits::default()
    }
}
