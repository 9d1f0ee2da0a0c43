//! `tvl lsp`: a language server over standard input and output.
//!
//! Built on rust-analyzer's synchronous `lsp-server` scaffold and `lsp-types`:
//! one thread reads messages, this one handles them in order. Documents are
//! synchronised in full; each change re-checks the document with the same front
//! end as `tvl check` and publishes its diagnostics. Requests are answered from
//! the last check ([`world`]), one module per request kind ([`handlers`]).
//!
//! A half-typed file must never bring the server down: every handler runs
//! under `catch_unwind`, and a panic becomes an error response and a line on
//! standard error. Plugins are never loaded unless the client sets the
//! initialization option `{"loadPlugins": true}`.

mod analysis;
mod handlers;
mod line_index;
mod transport;
mod world;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, Notification as _, PublishDiagnostics,
};
use lsp_types::request::{Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest, Request as _};
use lsp_types::{
    CompletionOptions, InitializeParams, InitializeResult, OneOf, PositionEncodingKind, PublishDiagnosticsParams,
    ServerCapabilities, ServerInfo, TextDocumentSyncCapability, TextDocumentSyncKind, Uri,
};

use line_index::Encoding;
use world::World;

#[derive(clap::Args, Debug)]
pub struct LspArgs {
    /// Talk over standard input and output (the only transport; accepted
    /// because some clients pass it).
    #[arg(long, hide = true)]
    pub stdio: bool,
}

/// Serve one client until it says `exit`. The exit status is 0 after an
/// orderly `shutdown` + `exit`, 1 otherwise (as LSP asks). `plugins` are the
/// `--plugin` libraries: loaded only once the client enables `loadPlugins`,
/// never with `no_plugins`.
pub fn run(_args: &LspArgs, plugins: &[PathBuf], no_plugins: bool) -> u8 {
    let (connection, writer) = transport::stdio();
    let code = match serve(&connection, plugins, no_plugins) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("tvl lsp: {e}");
            1
        }
    };
    drop(connection);
    match writer.join() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => eprintln!("tvl lsp: cannot write to standard output: {e}"),
        Err(_) => eprintln!("tvl lsp: the writer thread failed"),
    }
    code
}

fn serve(connection: &Connection, plugins: &[PathBuf], no_plugins: bool) -> Result<u8, String> {
    let (id, params) = connection.initialize_start().map_err(|e| e.to_string())?;
    let params: InitializeParams =
        serde_json::from_value(params).map_err(|e| format!("bad initialize request: {e}"))?;
    let utf8 = params
        .capabilities
        .general
        .as_ref()
        .and_then(|g| g.position_encodings.as_ref())
        .is_some_and(|encs| encs.contains(&PositionEncodingKind::UTF8));
    let encoding = if utf8 { Encoding::Utf8 } else { Encoding::Utf16 };
    let load_plugins = params
        .initialization_options
        .as_ref()
        .and_then(|o| o.get("loadPlugins"))
        .and_then(serde_json::Value::as_bool)
        .unwrap_or(false);
    let load_plugins = load_plugins && !no_plugins;
    let result = InitializeResult {
        capabilities: capabilities(encoding),
        server_info: Some(ServerInfo { name: "tvl".into(), version: Some(env!("CARGO_PKG_VERSION").into()) }),
    };
    let result = serde_json::to_value(result).map_err(|e| e.to_string())?;
    connection.initialize_finish(id, result).map_err(|e| e.to_string())?;
    eprintln!(
        "tvl lsp: ready (positions in {}, plugins {})",
        if utf8 { "UTF-8" } else { "UTF-16" },
        if load_plugins { "enabled" } else { "not loaded" }
    );

    let mut world = World::new(encoding, load_plugins, plugins);
    if no_plugins {
        world.skip_reason = world::NO_PLUGINS_REASON;
    }
    for msg in &connection.receiver {
        match msg {
            Message::Request(req) => {
                if connection.handle_shutdown(&req).map_err(|e| e.to_string())? {
                    return Ok(0);
                }
                let resp = request(&world, req);
                connection.sender.send(resp.into()).map_err(|e| e.to_string())?;
            }
            Message::Notification(n) if n.method == "exit" => return Ok(1),
            Message::Notification(n) if n.method == transport::INVALID => {
                // A body that was not a message; answer its id if it had one.
                if let Some(id) = n.params.get("id").and_then(|id| serde_json::from_value(id.clone()).ok()) {
                    let message = n.params.get("message").and_then(|m| m.as_str()).unwrap_or("invalid message");
                    let resp = Response::new_err(id, ErrorCode::InvalidRequest as i32, message.to_string());
                    connection.sender.send(resp.into()).map_err(|e| e.to_string())?;
                }
            }
            Message::Notification(n) => {
                for publish in notification(&mut world, n) {
                    let n = Notification::new(PublishDiagnostics::METHOD.to_string(), publish);
                    connection.sender.send(n.into()).map_err(|e| e.to_string())?;
                }
            }
            Message::Response(_) => {}
        }
    }
    // The client went away without `exit`.
    Ok(1)
}

fn capabilities(encoding: Encoding) -> ServerCapabilities {
    ServerCapabilities {
        position_encoding: Some(match encoding {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
        }),
        text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
        hover_provider: Some(lsp_types::HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![" ".into(), "=".into()]),
            ..CompletionOptions::default()
        }),
        definition_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        ..ServerCapabilities::default()
    }
}

/// Answer one request; a panic in a handler becomes an internal error.
fn request(world: &World, req: Request) -> Response {
    let id = req.id.clone();
    let method = req.method.clone();
    match catch_unwind(AssertUnwindSafe(|| dispatch(world, req))) {
        Ok(Ok(value)) => Response::new_ok(id, value),
        Ok(Err((code, message))) => Response::new_err(id, code as i32, message),
        Err(panic) => {
            eprintln!("tvl lsp: internal error in {method}: {}", panic_message(&panic));
            Response::new_err(id, ErrorCode::InternalError as i32, format!("tvl lsp: internal error in {method}"))
        }
    }
}

type Answer = Result<serde_json::Value, (ErrorCode, String)>;

fn dispatch(world: &World, req: Request) -> Answer {
    match req.method.as_str() {
        HoverRequest::METHOD => answer::<HoverRequest>(world, req, handlers::hover::hover),
        Completion::METHOD => answer::<Completion>(world, req, handlers::completion::completion),
        GotoDefinition::METHOD => answer::<GotoDefinition>(world, req, handlers::definition::definition),
        DocumentSymbolRequest::METHOD => {
            answer::<DocumentSymbolRequest>(world, req, handlers::document_symbol::document_symbol)
        }
        Formatting::METHOD => answer::<Formatting>(world, req, handlers::formatting::formatting),
        other => Err((ErrorCode::MethodNotFound, format!("tvl lsp does not handle `{other}`"))),
    }
}

fn answer<R: lsp_types::request::Request>(
    world: &World,
    req: Request,
    f: fn(&World, R::Params) -> R::Result,
) -> Answer {
    let params: R::Params =
        serde_json::from_value(req.params).map_err(|e| (ErrorCode::InvalidParams, format!("{}: {e}", R::METHOD)))?;
    serde_json::to_value(f(world, params)).map_err(|e| (ErrorCode::InternalError, e.to_string()))
}

/// Handle a notification; returns the diagnostics to publish.
fn notification(world: &mut World, n: Notification) -> Vec<PublishDiagnosticsParams> {
    let method = n.method.clone();
    match catch_unwind(AssertUnwindSafe(|| document_event(world, n))) {
        Ok(Ok(out)) => out,
        Ok(Err(e)) => {
            eprintln!("tvl lsp: {method}: {e}");
            Vec::new()
        }
        Err(panic) => {
            eprintln!("tvl lsp: internal error in {method}: {}", panic_message(&panic));
            Vec::new()
        }
    }
}

fn document_event(world: &mut World, n: Notification) -> Result<Vec<PublishDiagnosticsParams>, String> {
    let publish = |world: &World, uri: &Uri| {
        world.documents.get(uri).map(|d| handlers::diagnostics::publish(uri, d)).into_iter().collect()
    };
    match n.method.as_str() {
        DidOpenTextDocument::METHOD => {
            let p: lsp_types::DidOpenTextDocumentParams = params(n)?;
            let uri = p.text_document.uri;
            world.update(uri.clone(), p.text_document.version, p.text_document.text);
            Ok(publish(world, &uri))
        }
        DidChangeTextDocument::METHOD => {
            let p: lsp_types::DidChangeTextDocumentParams = params(n)?;
            let uri = p.text_document.uri;
            // Full sync: the last change holds the whole text.
            let Some(change) = p.content_changes.into_iter().last() else {
                return Ok(Vec::new());
            };
            if change.range.is_some() {
                return Err("incremental changes are not supported (the server asked for full sync)".into());
            }
            world.update(uri.clone(), p.text_document.version, change.text);
            Ok(publish(world, &uri))
        }
        DidCloseTextDocument::METHOD => {
            let p: lsp_types::DidCloseTextDocumentParams = params(n)?;
            world.documents.remove(&p.text_document.uri);
            Ok(vec![PublishDiagnosticsParams { uri: p.text_document.uri, diagnostics: Vec::new(), version: None }])
        }
        _ => Ok(Vec::new()),
    }
}

fn params<P: serde::de::DeserializeOwned>(n: Notification) -> Result<P, String> {
    serde_json::from_value(n.params).map_err(|e| format!("bad parameters: {e}"))
}

fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}
