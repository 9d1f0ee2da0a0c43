//! Validated parameter values of a component → the IR of its kind.

use std::f64::consts::PI;

use super::{track, Cx, Values};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::{self, ComponentKind, Coupling, MatMass, Stiffness};
use crate::registry::{KindSchema, Origin};

fn damping_of(schema: &KindSchema, v: &Values) -> f64 {
    if v.given(schema, "loss") {
        v.get(schema, "loss").unwrap_or(0.0) / 2.0
    } else {
        v.get(schema, "damp").unwrap_or(0.0)
    }
}

/// Map validated values of a kind onto its IR.
pub(super) fn build_kind(schema: &KindSchema, v: &Values, cx: &mut Cx, at: Span) -> Option<ComponentKind> {
    let g = |n: &str| v.get(schema, n);
    let given = |n: &str| v.given(schema, n);
    let stiffness = || {
        if given("s") {
            Stiffness::PerArea(g("s").unwrap_or(0.0))
        } else {
            Stiffness::Total(g("k").unwrap_or(0.0))
        }
    };
    match &schema.origin {
        Origin::Builtin => {}
        Origin::Plugin { stiffness, .. } => {
            let values: Vec<f64> = v.values.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
            let thickness = schema.has_thickness.then(|| g("thickness").unwrap_or(0.0));
            return Some(ComponentKind::External(ir::External { kind: stiffness.clone(), values, thickness }));
        }
        Origin::Unloaded => {
            cx.unloaded_kinds = true;
            let _ = at;
            return None;
        }
    }
    let damping = damping_of(schema, v);
    Some(match schema.name.as_str() {
        "mass" => ComponentKind::Mass { mass: g("mass")? },
        "spring" => ComponentKind::Spring { stiffness: stiffness(), damping },
        "mass_spring" => {
            let m = g("mass")?;
            let k = if given("f0") { m * (2.0 * PI * g("f0")?).powi(2) } else { g("k")? };
            if k <= 0.0 {
                cx.push(
                    Diagnostic::new(Code::Range, at, "`f0` with a zero mass gives no stiffness")
                        .with_label("k = m(2πf0)² = 0")
                        .with_help("give `k` directly, or a mass > 0"),
                );
                return None;
            }
            ComponentKind::MassSpring { mass: m, k, damping }
        }
        "mat" => ComponentKind::Mat {
            thickness: g("thickness")?,
            stiffness: stiffness(),
            mass: if given("rho") { MatMass::Density(g("rho")?) } else { MatMass::Total(g("mass").unwrap_or(0.0)) },
            damping,
        },
        "layer" => {
            let rho = g("rho")?;
            let e = if given("cp") { rho * g("cp")?.powi(2) } else { g("E")? };
            let thickness = g("thickness")?;
            let thickness_at = schema.param_index("thickness").and_then(|i| v.given[i]).unwrap_or(at);
            if !track::layer_thick_enough(thickness, thickness_at, cx) {
                return None;
            }
            ComponentKind::Layer {
                thickness,
                rho,
                e,
                damping,
                sublayers: g("sublayers").unwrap_or(1.0) as u32,
                slice_e: None,
            }
        }
        "rock" => {
            let rho = g("rho")?;
            let cp = if given("E") { (g("E")? / rho).sqrt() } else { g("cp")? };
            let choice = g("coupling").unwrap_or(0.0) as usize;
            let cone_param = ["nu", "cs"].into_iter().find(|p| given(p));
            let span_of = |p: &str| schema.param_index(p).and_then(|i| v.given[i]).unwrap_or(at);
            if choice != 2 {
                if let Some(p) = cone_param {
                    cx.push(
                        Diagnostic::new(
                            Code::ConflictingParams,
                            span_of(p),
                            format!("`{p}` is a parameter of the cone coupling only"),
                        )
                        .with_label(format!("`{p}` without `coupling=cone`"))
                        .with_help("add `coupling=cone` (Wolf's cone model of the floor), or remove it"),
                    );
                    return None;
                }
            }
            let coupling = match choice {
                1 => Coupling::Dashpot,
                2 => {
                    let nu = if given("cs") {
                        let r2 = (cp / g("cs")?).powi(2);
                        let nu = (r2 - 2.0) / (2.0 * (r2 - 1.0));
                        if !(0.0..0.5).contains(&nu) {
                            cx.push(
                                Diagnostic::new(
                                    Code::Range,
                                    span_of("cs"),
                                    "`cs` must be below cp/√2 (Poisson's ratio in [0, 0.5))",
                                )
                                .with_label(format!("cp/cs = {:.4} gives ν = {nu:.4}", r2.sqrt()))
                                .with_help("a solid has cp/cs ≥ √2; check the two wave speeds, or give `nu`"),
                            );
                            return None;
                        }
                        nu
                    } else if given("nu") {
                        g("nu")?
                    } else {
                        cx.push(
                            Diagnostic::new(Code::MissingParam, at, "`coupling=cone` needs Poisson's ratio")
                                .with_label("neither `nu` nor `cs`")
                                .with_help("give `nu=0.25` (Poisson's ratio) or `cs=…` (the shear wave speed)"),
                        );
                        return None;
                    };
                    Coupling::Cone { nu }
                }
                _ => Coupling::Rigid,
            };
            ComponentKind::Rock { rho, cp, coupling }
        }
        other => unreachable!("built-in kind `{other}` without IR mapping"),
    })
}
