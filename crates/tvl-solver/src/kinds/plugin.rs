//! The adapter through which plugin kinds go: their schemas come from the
//! plugin libraries, their data is an [`External`] (the plugin's stiffness
//! function and the parameter values in SI), and they stamp one function
//! element. A plugin kind and a built-in one differ only in where their
//! functions live.

use std::sync::Arc;

use tvl_ir::schema::{KindSchema, Origin, Params, Rejection, RejectionKind};
use tvl_ir::{External, Track};

use super::{Kind, Limits, Site, Static};
use crate::element::{Element, ExternalElement};
use crate::error::SolveError;
use crate::plan::Stamps;
use crate::spreading::Geometry;

pub struct PluginKind;

impl Kind for PluginKind {
    type Data = External;

    fn schema(&self) -> Option<KindSchema> {
        None
    }

    fn lower(&self, p: &Params<'_>) -> Result<External, Rejection> {
        let Origin::Plugin { stiffness, .. } = &p.schema.origin else {
            return Err(Rejection {
                parameter: None,
                error: RejectionKind::MissingParam,
                message: format!("kind `{}` has no loaded plugin", p.schema.name),
                label: "not loaded".into(),
                help: "load the plugin that defines it".into(),
                found: None,
            });
        };
        let values: Vec<f64> = p.values.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
        let thickness = p.schema.has_thickness.then(|| p.get("thickness").unwrap_or(0.0));
        Ok(External { kind: stiffness.clone(), values, thickness })
    }

    fn thickness(&self, d: &External) -> f64 {
        d.thickness.unwrap_or(0.0)
    }

    fn added_nodes(&self, _: &External) -> usize {
        1
    }

    /// Called with the area and depth at its mid-thickness (NaN above the spread).
    fn stamp(&self, d: &External, site: &Site<'_>, plan: &mut Stamps) -> Result<(), SolveError> {
        let depth = site.top_depth.map(|z| z + 0.5 * d.thickness.unwrap_or(0.0));
        let area = site.area_at(depth).unwrap_or(f64::NAN);
        let element =
            ExternalElement { kind: d.kind.clone(), values: d.values.clone(), area, depth: depth.unwrap_or(f64::NAN) };
        plan.element(site.node, Element::Function(Arc::new(element)));
        Ok(())
    }

    fn statics(&self, _: &External, _: &Site<'_>, _: Option<&Geometry>) -> Static {
        Static::End
    }

    fn facts(&self, d: &External, _: &Site<'_>, _: &Track, _: Option<&Geometry>) -> Vec<String> {
        vec![format!("plugin kind `{}` of `{}`", d.kind.kind_name(), d.kind.plugin_name())]
    }

    fn values_si(&self, d: &External) -> Vec<(String, f64)> {
        d.values.iter().enumerate().map(|(i, v)| (format!("#{i}"), *v)).collect()
    }

    fn limits(&self, _: &External) -> Limits {
        Limits::default()
    }
}
