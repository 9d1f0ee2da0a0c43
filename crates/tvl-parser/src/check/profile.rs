//! `profile NAME …`: Young's modulus against depth (paper §3.1, Fig. 3), used by
//! a layer's `E=NAME`. A profile is a table (linear interpolation, constant
//! beyond its ends) or the confining-stress law E = E_ref·(p/p_ref)^n, p the
//! mean stress from the self-weight of the layers above plus a static axle load
//! spread like the track's `spread`. The layer's slices each get the E at their
//! mid-depth (`ir::ComponentKind::Layer::slice_e`); `sublayers=auto` picks the
//! number of equal slices so that E changes by at most [`AUTO_TOLERANCE`]
//! across any slice.

use std::borrow::Cow;

use super::{closest, quantity_of, validate, Code, Cx, Diagnostic, Ident, Span, Stmt, StmtKind};
use crate::ir::{self, ComponentKind};
use crate::registry::{Bound, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType};
use crate::syntax::{Opt, Quantity, Value};
use crate::units::Dimension;
use tvl_solver::kinds::layer::Layer;
use tvl_solver::kinds::KindExt;

/// Gravity for the self-weight, m/s².
pub const G: f64 = 9.81;
/// `sublayers=auto`: the largest relative change of E, (max − min)/min, within
/// any slice.
pub const AUTO_TOLERANCE: f64 = 0.05;
/// `sublayers=auto` gives up beyond this many slices.
pub const AUTO_MAX_SLICES: u32 = 200;

/// A lowered `profile` statement.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// (depth m, E Pa), depths strictly increasing.
    Table(Vec<(f64, f64)>),
    /// E = max(E_min, E_ref·(p/p_ref)^n), p = σ_v(1 + 2K₀)/3,
    /// σ_v = Σ ρ g h (layers above and the layer above the point) + Q/A(z).
    Law { e_ref: f64, p_ref: f64, n: f64, k0: f64, axle: f64, e_min: f64 },
}

/// What a layer's depth gives a profile: its top depth (below the `spread`),
/// the vertical stress from the layers above it, its density and the spread.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    pub z_top: f64,
    pub sigma_top: f64,
    pub rho: f64,
    pub spread: Option<ir::Spread>,
}

impl Profile {
    /// E in Pa at depth `z` (metres below the track's `spread`).
    pub fn e_at(&self, col: &Column, z: f64) -> f64 {
        match self {
            Profile::Table(pts) => interpolate(pts, z),
            Profile::Law { e_ref, p_ref, n, k0, axle, e_min } => {
                let mut sigma = col.sigma_top + col.rho * G * (z - col.z_top).max(0.0);
                if *axle > 0.0 {
                    if let Some(s) = &col.spread {
                        sigma += axle / s.area_at(z);
                    }
                }
                let p = sigma * (1.0 + 2.0 * k0) / 3.0;
                (e_ref * (p / p_ref).max(0.0).powf(*n)).max(*e_min)
            }
        }
    }

    /// A value for the layer's own checks before the depth is known.
    fn hint(&self) -> f64 {
        match self {
            Profile::Table(pts) => pts[0].1,
            Profile::Law { e_ref, e_min, .. } => e_ref.max(*e_min),
        }
    }

    /// The depths inside (a, b) where E has a kink (table points).
    fn knots(&self, a: f64, b: f64) -> Vec<f64> {
        match self {
            Profile::Table(pts) => pts.iter().map(|p| p.0).filter(|z| *z > a && *z < b).collect(),
            Profile::Law { .. } => Vec::new(),
        }
    }

    /// (max − min)/min of E over [a, b] (sampled at 9 points and the knots);
    /// infinite where E reaches 0.
    pub fn variation(&self, col: &Column, a: f64, b: f64) -> f64 {
        let mut zs: Vec<f64> = (0..=8).map(|k| a + (b - a) * k as f64 / 8.0).collect();
        zs.extend(self.knots(a, b));
        let es: Vec<f64> = zs.iter().map(|z| self.e_at(col, *z)).collect();
        let lo = es.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = es.iter().copied().fold(0.0, f64::max);
        if lo <= 0.0 {
            f64::INFINITY
        } else {
            (hi - lo) / lo
        }
    }

    /// The E of each of `n` equal slices of a layer `thickness` thick, at each
    /// slice's mid-depth.
    pub fn slices(&self, col: &Column, thickness: f64, n: u32) -> Vec<f64> {
        let h = thickness / n as f64;
        (0..n).map(|i| self.e_at(col, col.z_top + (i as f64 + 0.5) * h)).collect()
    }

    /// The fewest equal slices (from `from`) meeting [`AUTO_TOLERANCE`], or
    /// `None` beyond [`AUTO_MAX_SLICES`].
    pub fn auto_slices(&self, col: &Column, thickness: f64, from: u32) -> Option<u32> {
        (from.max(1)..=AUTO_MAX_SLICES).find(|&n| {
            let h = thickness / n as f64;
            (0..n).all(|i| {
                let a = col.z_top + i as f64 * h;
                self.variation(col, a, a + h) <= AUTO_TOLERANCE
            })
        })
    }
}

/// Linear interpolation, constant beyond the ends.
pub fn interpolate(pts: &[(f64, f64)], z: f64) -> f64 {
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    if z <= first.0 {
        return first.1;
    }
    if z >= last.0 {
        return last.1;
    }
    for w in pts.windows(2) {
        let ((z0, e0), (z1, e1)) = (w[0], w[1]);
        if z <= z1 {
            return e0 + (e1 - e0) * (z - z0) / (z1 - z0);
        }
    }
    last.1
}

/// A layer that takes its E from a profile, until its depth is known.
#[derive(Debug, Clone)]
pub struct Pending {
    pub profile: String,
    pub span: Span,
    pub auto: bool,
}

fn q(name: &str, dim: Dimension, doc: &str, default: Option<f64>, min: Option<Bound>) -> ParamSchema {
    ParamSchema {
        name: name.into(),
        ty: ParamType::Quantity(dim),
        default,
        min,
        max: None,
        caution: None,
        typical: None,
        doc: doc.into(),
    }
}

/// The options of `profile NAME law …`.
pub fn law_schema() -> KindSchema {
    KindSchema {
        name: "profile".into(),
        doc: "Young's modulus from the confining stress: E = E_ref·(p/p_ref)^n".into(),
        reference: Some("§3.1, Fig. 3".into()),
        params: vec![
            q(
                "E_ref",
                Dimension::PRESSURE,
                "Young's modulus at the reference mean stress p_ref",
                None,
                Bound::excl(0.0),
            ),
            q("p_ref", Dimension::PRESSURE, "reference mean stress", Some(100e3), Bound::excl(0.0)),
            q(
                "n",
                Dimension::NONE,
                "stress exponent (0 = constant E; 0.5 typical of granular soil)",
                Some(0.5),
                Bound::incl(0.0),
            ),
            q(
                "K0",
                Dimension::NONE,
                "earth pressure coefficient at rest: p = σ_v(1 + 2K₀)/3",
                Some(0.5),
                Bound::incl(0.0),
            ),
            q(
                "axle",
                Dimension::FORCE,
                "static load Q spread like the track's `spread`: σ_v += Q/A(z)",
                Some(0.0),
                Bound::incl(0.0),
            ),
            q(
                "E_min",
                Dimension::PRESSURE,
                "lower bound of E (where the mean stress is near zero)",
                Some(0.0),
                Bound::incl(0.0),
            ),
        ],
        alternatives: vec![],
        has_thickness: false,
        needs_spread: NeedsSpread::Never,
        origin: Origin::Builtin,
    }
}

fn empty_schema() -> KindSchema {
    KindSchema { params: vec![], reference: None, ..law_schema() }
}

/// Lower one top-level `profile` statement into `cx.profiles`.
pub fn lower_profile(s: &Stmt, cx: &mut Cx) {
    let StmtKind::Profile { name, .. } = &s.kind else {
        return;
    };
    let profile = build(s, cx);
    if let Some((_, first)) = cx.profiles.get(&name.text) {
        let first = *first;
        cx.push(
            Diagnostic::new(
                Code::DuplicateName,
                name.span,
                format!("a profile named `{}` is already defined", name.text),
            )
            .with_label("second definition")
            .with_related(first, "first defined here")
            .with_help("profile names are unique in a file: rename one of them"),
        );
        return;
    }
    // A profile that did not check is kept as `None`: a layer naming it is not
    // also an unknown name.
    cx.profiles.insert(name.text.clone(), (profile, name.span));
}

fn build(s: &Stmt, cx: &mut Cx) -> Option<Profile> {
    let StmtKind::Profile { name, values, options } = &s.kind else {
        return None;
    };
    let owner = format!("`profile {}`", name.text);
    let flag = |w: &str| options.iter().any(|o| o.value.is_none() && o.key.text == w);
    let (table, law) = (flag("table"), flag("law"));
    let profile = match (table, law) {
        (true, false) => {
            let _ = validate(&empty_schema(), options, &owner, s.span, &["table"], None, cx);
            if values.is_empty() {
                cx.push(
                    Diagnostic::new(Code::MissingParam, s.span, format!("{owner} has no DEPTH=E point"))
                        .with_label("empty table")
                        .with_help("write e.g. `profile ballast_E table 0m=120MPa 0.5m=160MPa 1m=190MPa`"),
                );
                return None;
            }
            let mut pts: Vec<(f64, f64)> = Vec::new();
            let mut ok = true;
            for b in values {
                let z = quantity_of(&b.band, "a depth", Dimension::LENGTH, cx);
                let e = quantity_of(&b.value, "Young's modulus", Dimension::PRESSURE, cx);
                let (Some(z), Some(e)) = (z, e) else {
                    ok = false;
                    continue;
                };
                if z < 0.0 || e <= 0.0 {
                    cx.push(
                        Diagnostic::new(Code::Range, b.span, "a profile point needs a depth ≥ 0 and E > 0")
                            .with_label("out of range")
                            .with_help("depths are metres below the track's `spread`, e.g. `0.5m=160MPa`"),
                    );
                    ok = false;
                    continue;
                }
                if pts.last().is_some_and(|p| z <= p.0) {
                    cx.push(
                        Diagnostic::new(Code::Range, b.band.span, "the depths of a profile table must increase")
                            .with_label("not deeper than the point before")
                            .with_help("list the points from the top down, each depth once"),
                    );
                    ok = false;
                    continue;
                }
                pts.push((z, e));
            }
            if !ok {
                return None;
            }
            Profile::Table(pts)
        }
        (false, true) => {
            if let Some(b) = values.first() {
                cx.push(
                    Diagnostic::new(Code::ConflictingParams, b.span, "a `law` profile takes no DEPTH=E points")
                        .with_label("table point in a law")
                        .with_help("write `table` instead of `law` for a table, or remove the points"),
                );
                return None;
            }
            let schema = law_schema();
            let v = validate(&schema, options, &owner, s.span, &["law"], None, cx);
            if !v.complete {
                return None;
            }
            let g = |n: &str| v.get(&schema, n).unwrap_or(0.0);
            Profile::Law {
                e_ref: g("E_ref"),
                p_ref: g("p_ref"),
                n: g("n"),
                k0: g("K0"),
                axle: g("axle"),
                e_min: g("E_min"),
            }
        }
        _ => {
            cx.push(
                Diagnostic::new(Code::Syntax, s.span, format!("{owner} needs one of the words `table` or `law`"))
                    .with_label(if table { "both `table` and `law`" } else { "neither `table` nor `law`" })
                    .with_help(
                        "write `profile NAME table 0m=120MPa 1m=190MPa` or `profile NAME law E_ref=100MPa p_ref=100kPa n=0.5`",
                    ),
            );
            return None;
        }
    };
    Some(profile)
}

fn stand_in(number: String, unit: Option<&str>, span: Span) -> Value {
    Value::Quantity(Quantity { number, number_span: span, unit: unit.map(|u| Ident { text: u.into(), span }), span })
}

/// A layer's `E=PROFILE` and `sublayers=auto`: the options with stand-in
/// values for the layer's own checks, and what to resolve once the depth is
/// known.
pub fn layer_params<'a>(kind: &str, params: &'a [Opt], cx: &mut Cx) -> (Cow<'a, [Opt]>, Option<Pending>) {
    let named = |key: &str| {
        params.iter().find_map(|o| match &o.value {
            Some(Value::Name(n)) if o.key.text == key => Some(n.clone()),
            _ => None,
        })
    };
    let (e_name, auto) = (named("E"), named("sublayers").filter(|n| n.text == "auto"));
    if kind != "layer" || (e_name.is_none() && auto.is_none()) {
        return (Cow::Borrowed(params), None);
    }
    let mut out = params.to_vec();
    let mut pending = None;
    if let Some(n) = &e_name {
        let e0 = match cx.profiles.get(&n.text) {
            Some((Some(p), _)) => {
                pending = Some(Pending { profile: n.text.clone(), span: n.span, auto: auto.is_some() });
                p.hint()
            }
            // Its own error is given.
            Some((None, _)) => 1.0,
            None => {
                let help = closest(&n.text, cx.profiles.keys().map(String::as_str))
                    .map(|c| format!("did you mean `{c}`?"))
                    .unwrap_or_else(|| {
                        "`E` is a modulus such as `E=200MPa`, or the name of a `profile NAME table 0m=120MPa …` \
                         statement at the top of the file"
                            .into()
                    });
                cx.push(
                    Diagnostic::new(Code::UnknownName, n.span, format!("no profile named `{}`", n.text))
                        .with_label("unknown profile")
                        .with_help(help),
                );
                1.0
            }
        };
        for o in out.iter_mut().filter(|o| o.key.text == "E") {
            o.value = Some(stand_in(format!("{e0:e}"), Some("Pa"), n.span));
        }
    }
    if let Some(a) = &auto {
        if e_name.is_none() {
            cx.push(
                Diagnostic::new(Code::ConflictingParams, a.span, "`sublayers=auto` needs `E=PROFILE`")
                    .with_label("auto without a profile")
                    .with_help("give the number of slices, e.g. `sublayers=4`, or `E=` the name of a `profile`"),
            );
        }
        for o in out.iter_mut().filter(|o| o.key.text == "sublayers") {
            o.value = Some(stand_in("1".into(), None, a.span));
        }
    }
    (Cow::Owned(out), pending)
}

/// Give each pending layer its slices' E, once the track's chain and spread are
/// known. `false` when a profile cannot be used.
pub fn resolve(components: &mut [(ir::Component, Span, Span)], spread: Option<&ir::Spread>, cx: &mut Cx) -> bool {
    let mut ok = true;
    let mut z: Option<f64> = None;
    let mut sigma = 0.0;
    let start = spread.map(|s| s.before_component);
    for (i, (c, _, _)) in components.iter_mut().enumerate() {
        if start == Some(i) {
            z = Some(0.0);
        }
        let t = c.kind.thickness();
        let pending = cx.profile_layers.iter().find(|(src, _)| *src == c.source).map(|(_, p)| p.clone());
        if let (Some(p), Some(z0), Some(mut layer)) = (pending, z, c.kind.get::<Layer>().cloned()) {
            let Layer { thickness, rho, e, sublayers, slice_e, .. } = &mut layer;
            let Some(profile) = cx.profiles[&p.profile].0.clone() else {
                continue;
            };
            let col = Column { z_top: z0, sigma_top: sigma, rho: *rho, spread: spread.copied() };
            let n = if p.auto {
                match profile.auto_slices(&col, *thickness, 1) {
                    Some(n) => n,
                    None => {
                        cx.push(
                            Diagnostic::new(
                                Code::Range,
                                p.span,
                                format!(
                                    "`sublayers=auto` needs more than {AUTO_MAX_SLICES} slices to keep E within {}% \
                                     across each slice of `{}`",
                                    AUTO_TOLERANCE * 100.0,
                                    c.name
                                ),
                            )
                            .with_label("E varies too fast here")
                            .with_help("E reaches zero or jumps: give the law an `E_min=`, or `sublayers=N`"),
                        );
                        ok = false;
                        continue;
                    }
                }
            } else {
                *sublayers
            };
            let es = profile.slices(&col, *thickness, n);
            if let Some(bad) = es.iter().position(|e| e.is_nan() || *e <= 0.0) {
                cx.push(
                    Diagnostic::new(
                        Code::Range,
                        p.span,
                        format!("profile `{}` gives E = 0 in slice {} of `{}`", p.profile, bad + 1, c.name),
                    )
                    .with_label("no stiffness")
                    .with_help("without self-weight or axle load above, the mean stress is 0: add `axle=` or `E_min=`"),
                );
                ok = false;
                continue;
            }
            *sublayers = n;
            if es.iter().all(|x| *x == es[0]) {
                *e = es[0];
                *slice_e = None;
            } else {
                *e = es.iter().sum::<f64>() / es.len() as f64;
                *slice_e = Some(es);
            }
            c.kind = ComponentKind::new(layer);
        }
        if let Some(Layer { thickness, rho, .. }) = c.kind.get::<Layer>() {
            sigma += rho * G * thickness;
        }
        z = z.map(|z| z + t);
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_and_constant_beyond_the_ends() {
        let pts = [(0.2, 100.0), (0.4, 200.0), (1.0, 260.0)];
        assert_eq!(interpolate(&pts, 0.0), 100.0);
        assert_eq!(interpolate(&pts, 0.2), 100.0);
        assert!((interpolate(&pts, 0.3) - 150.0).abs() < 1e-12);
        assert!((interpolate(&pts, 0.7) - 230.0).abs() < 1e-12);
        assert_eq!(interpolate(&pts, 1.0), 260.0);
        assert_eq!(interpolate(&pts, 5.0), 260.0);
        assert_eq!(interpolate(&[(0.5, 7.0)], 0.0), 7.0);
    }

    #[test]
    fn every_law_parameter_is_documented() {
        let doc = include_str!("../../../../docs/language.md");
        let start = doc.find("### `profile`").expect("a `profile` section");
        let end = doc[start..].find("\n## ").map_or(doc.len(), |e| start + e);
        let section = &doc[start..end];
        for p in law_schema().params {
            assert!(section.contains(&format!("`{}`", p.name)), "`{}` is not documented", p.name);
        }
        assert!(section.contains("5 %") && section.contains("9.81"));
    }
}
