//! `layer NAME thickness=… rho=… E=… | cp=… [sublayers=n]`: a geolayer as a
//! 1-D wave-equation rod (the paper's eq. 3), split in equal slices each with
//! the area at its mid-depth; under `spread shape=cone` each slice is an
//! exact frustum.

use tvl_ir::schema::{
    Alternative, Bound, Caution, CautionCode, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Params,
    Rejection, RejectionKind,
};
use tvl_ir::{Dimension, SpreadShape, Track};

use super::{damping_params, sig, sources, units, Kind, Limits, Site, Static};
use crate::element::{damped, Frustum, Rod};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

/// Below this thickness (1 µm) a layer cannot be solved: its stiffness E·A/h
/// would swamp the rest of the track beyond 64-bit precision.
pub const MIN_THICKNESS: f64 = 1e-6;

/// The data of a `layer`.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// m.
    pub thickness: f64,
    /// kg/m³.
    pub rho: f64,
    /// Young's modulus, Pa (the mean of `slice_e` when it has a profile).
    pub e: f64,
    /// Damping ratio ξ.
    pub damping: f64,
    pub sublayers: u32,
    /// Young's modulus of each slice, top down (`sublayers` values), from an
    /// `E=PROFILE`; `None` when every slice has `e`.
    pub slice_e: Option<Vec<f64>>,
}

impl Layer {
    /// ρ·h·A summed over the slices, each with the area at its mid-depth.
    pub fn mass(&self, site: &Site<'_>) -> Option<f64> {
        let z0 = site.top_depth?;
        let n = self.sublayers.max(1) as usize;
        let h = self.thickness / n as f64;
        (0..n).map(|k| site.area_at(Some(z0 + (k as f64 + 0.5) * h)).map(|a| self.rho * h * a)).sum()
    }
}

/// The rejection of a layer thinner than [`MIN_THICKNESS`] (`None` when it
/// is thick enough).
pub fn too_thin(h: f64) -> Option<Rejection> {
    (h < MIN_THICKNESS).then(|| Rejection {
        parameter: Some("thickness"),
        error: RejectionKind::Range,
        message: "a layer thinner than 1 µm cannot be solved".into(),
        label: "too thin".into(),
        help: "its stiffness E·A/h would swamp the rest of the track beyond 64-bit precision: write the thickness \
               with its unit (e.g. `thickness=25mm`), or leave the layer out"
            .into(),
        found: Some((h, Dimension::LENGTH)),
    })
}

pub struct LayerKind;

impl Kind for LayerKind {
    type Data = Layer;

    fn schema(&self) -> Option<KindSchema> {
        let [damp, loss] = damping_params();
        Some(KindSchema {
            name: "layer".into(),
            doc: "a geolayer (ballast, fill, LECA, levelling) as a 1-D wave-equation rod".into(),
            reference: Some("eq. (3), Fig. 2(c)".into()),
            params: vec![
                ParamSchema::q("thickness", Dimension::LENGTH, "layer thickness").positive().typical(
                    0.02,
                    5.0,
                    "m",
                    units::M,
                    "the paper's Tables 1 and 2 (0.1–1.6 m) and Esveld, Modern Railway Track",
                ),
                ParamSchema::q("rho", Dimension::DENSITY, "mass density")
                    .positive()
                    .caution(Caution {
                        above: None,
                        below: Some(1.0),
                        code: CautionCode::NearlyMassless,
                        message: "a density below 1 kg/m3 makes the layer nearly massless (a spring)".into(),
                    })
                    .typical(
                        10.0,
                        3000.0,
                        "kg/m3",
                        units::KG_PER_M3,
                        "the paper's Table 1 (2100 kg/m3) and Esveld, Modern Railway Track (LECA, fills, concrete)",
                    ),
                ParamSchema::q("E", Dimension::PRESSURE, "Young's modulus").positive().typical(
                    1.0,
                    50_000.0,
                    "MPa",
                    units::MPA,
                    "the paper's Table 1 (160, 200 MPa) and Esveld, Modern Railway Track (soils to concrete)",
                ),
                ParamSchema::q("cp", Dimension::VELOCITY, "compressional wave speed: E = ρ cp²").positive().typical(
                    50.0,
                    5000.0,
                    "m/s",
                    units::M_PER_S,
                    sources::ESVELD,
                ),
                damp,
                loss,
                ParamSchema::new("sublayers", ParamType::Integer, "number of equal slices, each with its own area")
                    .min(Bound::incl(1.0))
                    .max(Bound::incl(10000.0))
                    .default(1.0)
                    .typical(
                        1.0,
                        200.0,
                        "",
                        units::PLAIN,
                        "tvl's own advice: slices thinner than a tenth of a wavelength",
                    ),
            ],
            alternatives: vec![
                Alternative::of(&[&["E"], &["cp"]], true),
                Alternative::of(&[&["damp"], &["loss"]], false),
            ],
            has_thickness: true,
            needs_spread: NeedsSpread::Always,
            origin: Origin::Builtin,
        })
    }

    fn lower(&self, p: &Params<'_>) -> Result<Layer, Rejection> {
        let rho = p.require("rho")?;
        let e = if p.given("cp") { rho * p.require("cp")?.powi(2) } else { p.require("E")? };
        let thickness = p.require("thickness")?;
        if let Some(r) = too_thin(thickness) {
            return Err(r);
        }
        Ok(Layer {
            thickness,
            rho,
            e,
            damping: p.damping(),
            sublayers: p.get("sublayers").unwrap_or(1.0) as u32,
            slice_e: None,
        })
    }

    fn thickness(&self, d: &Layer) -> f64 {
        d.thickness
    }

    fn added_nodes(&self, d: &Layer) -> usize {
        d.sublayers as usize
    }

    fn stamp(&self, d: &Layer, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        let z_layer = site.top_depth.ok_or_else(|| site.needs_spread())?;
        let n_all = d.sublayers.max(1) as usize;
        let h = d.thickness / n_all as f64;
        // One group of equal slices of one material; with a profile
        // (`slice_e`), one group per slice, each with its own E.
        let groups: Vec<(usize, usize, f64)> = match &d.slice_e {
            Some(es) if es.len() == n_all => (0..n_all).map(|i| (i, 1, es[i])).collect(),
            _ => vec![(0, n_all, d.e)],
        };
        for (first, ns, e) in groups {
            let z0 = z_layer + first as f64 * h;
            let top = site.node + first;
            let rod = Rod::new(h, d.rho, e, d.damping);
            if let Some(sp) = site.spread.filter(|s| s.shape == SpreadShape::Cone) {
                let (tan, e_star) = (sp.angle.tan(), damped(e, d.damping));
                let frusta = (0..ns)
                    .map(|i| {
                        let r1 = sp.radius_at(z0 + i as f64 * h);
                        let r2 = sp.radius_at(z0 + (i + 1) as f64 * h);
                        Frustum::new(r1, r2, tan, e_star)
                    })
                    .collect();
                plan.frustum_slices(top, rod, frusta);
                continue;
            }
            let slice_area = (0..ns)
                .map(|i| site.area_at(Some(z0 + (i as f64 + 0.5) * h)).ok_or_else(|| site.needs_spread()))
                .collect::<Result<Vec<f64>, SolveError>>()?;
            plan.rod_slices(top, rod, slice_area);
        }
        Ok(())
    }

    fn statics(&self, d: &Layer, site: &Site<'_>, _: Option<&Geometry>) -> Static {
        Static::Rigid { mass: d.mass(site).unwrap_or(0.0) }
    }

    fn facts(&self, d: &Layer, site: &Site<'_>, _: &Track, _: Option<&Geometry>) -> Vec<String> {
        let mut f = Vec::new();
        if let Some(es) = &d.slice_e {
            // From an `E=PROFILE`: the E of each slice, top down.
            let h = d.thickness / es.len() as f64;
            let list: Vec<String> = es
                .iter()
                .enumerate()
                .map(|(i, x)| format!("{} MPa at {} m", sig(x / 1e6), sig((i as f64 + 0.5) * h)))
                .collect();
            f.push(format!("E from the profile, per slice (mid-slice depth in the layer): {}", list.join(", ")));
            f.push(format!("the figures below use the mean E = {} MPa", sig(d.e / 1e6)));
        }
        let c = (d.e / d.rho).sqrt();
        let lambda = c / 100.0;
        f.push(format!("wave speed C = √(E/ρ) = {} m/s", sig(c)));
        f.push(format!(
            "wavelength at 100 Hz λ = C/f = {} m (the layer is {} λ thick)",
            sig(lambda),
            sig(d.thickness / lambda)
        ));
        f.push(format!("first thickness resonance (free–fixed) C/4h = {} Hz", sig(c / (4.0 * d.thickness))));
        if let Some(m) = d.mass(site) {
            f.push(format!("mass ρ·h·A = {} kg", sig(m)));
        }
        if d.sublayers > 1 {
            f.push(format!("{} slices of {} m", d.sublayers, sig(d.thickness / d.sublayers as f64)));
        }
        f
    }

    fn values_si(&self, d: &Layer) -> Vec<(String, f64)> {
        vec![
            ("thickness".into(), d.thickness),
            ("rho".into(), d.rho),
            ("E".into(), d.e),
            ("damp".into(), d.damping),
            ("sublayers".into(), d.sublayers as f64),
        ]
    }

    fn limits(&self, _: &Layer) -> Limits {
        Limits::default()
    }
}
