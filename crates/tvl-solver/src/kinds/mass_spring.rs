//! `mass_spring NAME mass=… k=… | f0=…`: a mass on the upper node on a
//! spring to the next node (the paper's eq. 2), `[[k* − mω², −k*], [−k*, k*]]`.

use std::f64::consts::PI;

use tvl_ir::schema::{Alternative, KindSchema, NeedsSpread, Origin, ParamSchema, Params, Rejection, RejectionKind};
use tvl_ir::{Dimension, Track};

use super::{damping_params, sig, sources, units, Kind, Limits, Site, Static};
use crate::element::{damped, Element};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

/// The data of a `mass_spring`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSpring {
    /// kg, on the upper node.
    pub mass: f64,
    /// N/m.
    pub k: f64,
    /// Damping ratio ξ.
    pub damping: f64,
}

pub struct MassSpringKind;

impl Kind for MassSpringKind {
    type Data = MassSpring;

    fn schema(&self) -> Option<KindSchema> {
        let [damp, loss] = damping_params();
        Some(KindSchema {
            name: "mass_spring".into(),
            doc: "a mass on the upper node on a spring to the next node: a wagon on its suspension, an axle on its rail pad".into(),
            reference: Some("eq. (2), Fig. 2(b)".into()),
            params: vec![
                ParamSchema::q("mass", Dimension::MASS, "mass on the upper node")
                    .non_negative()
                    .typical(10.0, 100_000.0, "kg", units::KG, sources::T1_T2),
                ParamSchema::q("k", Dimension::STIFFNESS, "spring stiffness").positive().typical(
                    0.1,
                    1_000_000.0,
                    "MN/m",
                    units::MN_PER_M,
                    "the paper's Table 1 (8 MN/m, 395 GN/m) and Thompson, Railway Noise and Vibration",
                ),
                ParamSchema::q("f0", Dimension::FREQUENCY, "natural frequency of the mass on the spring: k = m(2πf0)²")
                    .positive()
                    .typical(
                        0.5,
                        500.0,
                        "Hz",
                        units::HZ,
                        "the paper's §4 (3 Hz wagon) and Thompson, Railway Noise and Vibration",
                    ),
                damp,
                loss,
            ],
            alternatives: vec![Alternative::of(&[&["k"], &["f0"]], true), Alternative::of(&[&["damp"], &["loss"]], false)],
            has_thickness: false,
            needs_spread: NeedsSpread::Never,
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<MassSpring, Rejection> {
        let mass = p.require("mass")?;
        let k = if p.given("f0") { mass * (2.0 * PI * p.require("f0")?).powi(2) } else { p.require("k")? };
        if k <= 0.0 {
            return Err(Rejection {
                parameter: None,
                error: RejectionKind::Range,
                message: "`f0` with a zero mass gives no stiffness".into(),
                label: "k = m(2πf0)² = 0".into(),
                help: "give `k` directly, or a mass > 0".into(),
                found: None,
            });
        }
        Ok(MassSpring { mass, k, damping: p.damping() })
    }

    fn thickness(&self, _: &MassSpring) -> f64 {
        0.0
    }

    fn added_nodes(&self, _: &MassSpring) -> usize {
        1
    }

    fn stamp(&self, d: &MassSpring, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        plan.element(site.node, Element::MassSpring { k: damped(d.k, d.damping), mass: d.mass });
        Ok(())
    }

    fn statics(&self, d: &MassSpring, _: &Site<'_>, _: Option<&Geometry>) -> Static {
        Static::Spring { stiffness: Some(d.k), mass: d.mass }
    }

    fn facts(&self, d: &MassSpring, _: &Site<'_>, _: &Track, _: Option<&Geometry>) -> Vec<String> {
        let mut f = vec![format!("stiffness k = {} MN/m", sig(d.k / 1e6))];
        if d.mass > 0.0 {
            f.push(format!("natural frequency f0 = √(k/m)/2π = {} Hz", sig((d.k / d.mass).sqrt() / (2.0 * PI))));
        }
        f
    }

    fn values_si(&self, d: &MassSpring) -> Vec<(String, f64)> {
        vec![("mass".into(), d.mass), ("k".into(), d.k), ("damp".into(), d.damping)]
    }

    fn limits(&self, _: &MassSpring) -> Limits {
        Limits::default()
    }
}
