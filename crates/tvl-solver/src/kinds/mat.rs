//! `mat NAME thickness=… s=… | k=… [rho=… | mass=…]`: a resilient (ballast)
//! mat, spring–mass–spring with its mass at mid-thickness (the paper's eq. 1).

use std::f64::consts::PI;

use tvl_ir::schema::{Alternative, KindSchema, NeedsSpread, Origin, ParamSchema, Params, Rejection};
use tvl_ir::{Dimension, Track};

use super::spring::Stiffness;
use super::{damping_params, mass_above, sig, sources, units, Kind, Limits, Site, Static};
use crate::element::{damped, Element};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

/// How a mat's mass was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MatMass {
    /// `rho`, kg/m³: mass = ρ · thickness · A.
    Density(f64),
    /// `mass`, kg (the default is 0: a massless double spring).
    Total(f64),
}

impl MatMass {
    /// The mass with `area` at mid-thickness (needed for a density), kg.
    pub fn with_area(self, thickness: f64, area: Option<f64>) -> Option<f64> {
        match self {
            MatMass::Total(m) => Some(m),
            MatMass::Density(rho) => area.map(|a| rho * thickness * a),
        }
    }
}

/// The data of a `mat`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat {
    /// m.
    pub thickness: f64,
    pub stiffness: Stiffness,
    pub mass: MatMass,
    /// Damping ratio ξ.
    pub damping: f64,
}

pub struct MatKind;

impl Mat {
    /// The area at mid-thickness.
    fn mid_area(&self, site: &Site<'_>) -> Option<f64> {
        site.area_below_top(0.5 * self.thickness)
    }
}

impl Kind for MatKind {
    type Data = Mat;

    fn schema(&self) -> Option<KindSchema> {
        let [damp, loss] = damping_params();
        let d = Dimension::MASS;
        Some(KindSchema {
            name: "mat".into(),
            doc: "a resilient (ballast) mat: spring–mass–spring with its mass at mid-thickness".into(),
            reference: Some("eq. (1), Fig. 2(a)".into()),
            params: vec![
                ParamSchema::q("thickness", Dimension::LENGTH, "mat thickness").positive().typical(
                    5.0,
                    200.0,
                    "mm",
                    units::MM,
                    sources::MATS,
                ),
                ParamSchema::q("s", Dimension::BED_MODULUS, "bed modulus (static stiffness per area)")
                    .positive()
                    .typical(2.0, 500.0, "MN/m3", units::MN_PER_M3, sources::MATS),
                ParamSchema::q("k", Dimension::STIFFNESS, "total static stiffness").positive().typical(
                    1.0,
                    10_000.0,
                    "MN/m",
                    units::MN_PER_M,
                    sources::MATS,
                ),
                ParamSchema::q("rho", Dimension::DENSITY, "mass density").positive().typical(
                    5.0,
                    2000.0,
                    "kg/m3",
                    units::KG_PER_M3,
                    "the paper's Table 1 (10 kg/m3) and elastomer datasheets (300–1200 kg/m3)",
                ),
                ParamSchema::q("mass", d, "total mass").default(0.0).non_negative().typical(
                    0.0,
                    1000.0,
                    "kg",
                    units::KG,
                    sources::MATS,
                ),
                damp,
                loss,
            ],
            alternatives: vec![
                Alternative::of(&[&["s"], &["k"]], true),
                Alternative::of(&[&["rho"], &["mass"]], false),
                Alternative::of(&[&["damp"], &["loss"]], false),
            ],
            has_thickness: true,
            needs_spread: NeedsSpread::When(vec!["s".into(), "rho".into()]),
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<Mat, Rejection> {
        Ok(Mat {
            thickness: p.require("thickness")?,
            stiffness: Stiffness::from_params(p),
            mass: if p.given("rho") {
                MatMass::Density(p.require("rho")?)
            } else {
                MatMass::Total(p.get("mass").unwrap_or(0.0))
            },
            damping: p.damping(),
        })
    }

    fn thickness(&self, d: &Mat) -> f64 {
        d.thickness
    }

    fn added_nodes(&self, _: &Mat) -> usize {
        1
    }

    /// kᵢ = 2·k_static*, the mass between the two springs.
    fn stamp(&self, d: &Mat, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        let mid_area = d.mid_area(site);
        let k_static = d.stiffness.with_area(mid_area).ok_or_else(|| site.needs_spread())?;
        let m = d.mass.with_area(d.thickness, mid_area).ok_or_else(|| site.needs_spread())?;
        let ki = 2.0 * damped(k_static, d.damping);
        plan.element(site.node, Element::Mat { ki, mass: m });
        Ok(())
    }

    fn statics(&self, d: &Mat, site: &Site<'_>, _: Option<&Geometry>) -> Static {
        let a = d.mid_area(site);
        Static::Spring { stiffness: d.stiffness.with_area(a), mass: d.mass.with_area(d.thickness, a).unwrap_or(0.0) }
    }

    fn facts(&self, d: &Mat, site: &Site<'_>, track: &Track, geometry: Option<&Geometry>) -> Vec<String> {
        let mut f = Vec::new();
        let a_mid = d.mid_area(site);
        let Some(k) = d.stiffness.with_area(a_mid) else {
            return f;
        };
        match d.stiffness {
            Stiffness::PerArea(bed) => f.push(format!(
                "static stiffness s·A = {} MN/m³ × {} m² = {} MN/m",
                sig(bed / 1e6),
                sig(a_mid.unwrap_or(f64::NAN)),
                sig(k / 1e6)
            )),
            Stiffness::Total(_) => f.push(format!("static stiffness k = {} MN/m", sig(k / 1e6))),
        }
        if let Some(m) = d.mass.with_area(d.thickness, a_mid) {
            f.push(format!("mass of the mat {} kg", sig(m)));
        }
        let above = mass_above(track, site.component, k, geometry);
        if above > 0.0 {
            f.push(format!(
                "mass–spring resonance on the mass above it ({} kg, down to the first spring softer than the mat): f = √(k/m)/2π = {} Hz",
                sig(above),
                sig((k / above).sqrt() / (2.0 * PI))
            ));
        }
        f
    }

    fn values_si(&self, d: &Mat) -> Vec<(String, f64)> {
        let mut v = vec![("thickness".to_string(), d.thickness)];
        v.push(match d.stiffness {
            Stiffness::Total(k) => ("k".into(), k),
            Stiffness::PerArea(s) => ("s".into(), s),
        });
        v.push(match d.mass {
            MatMass::Total(m) => ("mass".into(), m),
            MatMass::Density(r) => ("rho".into(), r),
        });
        v.push(("damp".into(), d.damping));
        v
    }

    fn limits(&self, _: &Mat) -> Limits {
        Limits::default()
    }
}
