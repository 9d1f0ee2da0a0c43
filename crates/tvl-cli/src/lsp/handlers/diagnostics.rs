//! `textDocument/publishDiagnostics`: the diagnostics of `tvl check`, with the
//! same codes, messages and help, placed in the negotiated encoding.

use lsp_types::{
    Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, PublishDiagnosticsParams,
    Uri,
};
use tvl_parser::Severity;

use crate::lsp::world::Document;

pub fn publish(uri: &Uri, doc: &Document) -> PublishDiagnosticsParams {
    let diagnostics = doc.checked.diagnostics.iter().map(|d| convert(uri, doc, d)).collect();
    PublishDiagnosticsParams { uri: uri.clone(), diagnostics, version: Some(doc.version) }
}

pub fn convert(uri: &Uri, doc: &Document, d: &tvl_parser::Diagnostic) -> Diagnostic {
    let mut message = d.message.clone();
    if let Some(help) = &d.help {
        message.push_str("\nhelp: ");
        message.push_str(help);
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .related
        .iter()
        .map(|(span, text)| DiagnosticRelatedInformation {
            location: Location::new(uri.clone(), doc.index.range(&doc.text, *span)),
            message: text.clone(),
        })
        .collect();
    Diagnostic {
        range: doc.index.range(&doc.text, d.span),
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.as_str().to_string())),
        source: Some("tvl".into()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..Diagnostic::default()
    }
}
