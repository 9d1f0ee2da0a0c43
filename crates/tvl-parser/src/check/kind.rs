//! Validated parameter values of a component → the IR of its kind, through
//! the kind's entry in the solver's kind table (its module holds the
//! lowering and its rejections; this file turns a rejection into a
//! diagnostic).

use super::{format_value, Cx, Values};
use crate::diagnostic::{Code, Diagnostic, Span};
use crate::ir::schema::{Params, Rejection, RejectionKind};
use crate::ir::ComponentKind;
use crate::registry::KindSchema;

/// Lowers validated values of a kind through its entry in the kind table;
/// a rejection becomes a diagnostic with the kind's code, text and place.
pub(super) fn build_kind(schema: &KindSchema, v: &Values, cx: &mut Cx, at: Span) -> Option<ComponentKind> {
    let given: Vec<bool> = v.given.iter().map(Option::is_some).collect();
    let params = Params { schema, values: &v.values, given: &given, tables: &v.tables };
    let Some(lowered) = tvl_solver::kinds::lower(&params) else {
        // A plugin kind whose library was not loaded: nothing to lower.
        cx.unloaded_kinds = true;
        return None;
    };
    let r = match lowered {
        Ok(kind) => return Some(kind),
        Err(r) => r,
    };
    use RejectionKind as R;
    let code = match r.error {
        R::Incomplete => return None,
        R::Range => Code::Range,
        R::ConflictingParams => Code::ConflictingParams,
        R::MissingParam => Code::MissingParam,
        R::Unit => Code::Unit,
    };
    let span = r.parameter.and_then(|p| schema.param_index(p)).and_then(|i| v.given[i]).unwrap_or(at);
    cx.push(rejection_diagnostic(code, r, span));
    None
}

/// The diagnostic of a kind's rejection at `span`.
pub(super) fn rejection_diagnostic(code: Code, r: Rejection, span: Span) -> Diagnostic {
    let message = match r.found {
        Some((x, d)) => format!("{}, found {}", r.message, format_value(x, Some(d))),
        None => r.message,
    };
    Diagnostic::new(code, span, message).with_label(r.label).with_help(r.help)
}
