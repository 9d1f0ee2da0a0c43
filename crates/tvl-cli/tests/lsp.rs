//! `tvl lsp` end to end: the built binary as a child process, spoken to in
//! JSON-RPC over its standard input and output with `Content-Length` framing,
//! as an editor would. Every wait has a timeout, so a broken server fails the
//! test instead of hanging it.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

const TIMEOUT: Duration = Duration::from_secs(20);
const URI: &str = "file:///tmp/tvl-lsp-test/pr%C3%BCfung.tvl";

struct Server {
    child: Child,
    stdin: Option<ChildStdin>,
    messages: Receiver<Value>,
    /// Notifications that arrived while waiting for something else.
    pending: Vec<Value>,
    next_id: i64,
}

impl Server {
    fn start() -> Server {
        Server::start_with(Stdio::inherit())
    }

    /// With the server's standard error on `stderr` (a pipe that the test
    /// never reads stays in the child handle, open and unread).
    fn start_with(stderr: Stdio) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tvl"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(stderr)
            .spawn()
            .expect("start tvl lsp");
        let stdout = child.stdout.take().unwrap();
        let stdin = child.stdin.take();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut len = None;
                loop {
                    let mut header = String::new();
                    if r.read_line(&mut header).unwrap_or(0) == 0 {
                        return;
                    }
                    let header = header.trim_end();
                    if header.is_empty() {
                        break;
                    }
                    if let Some(v) = header.strip_prefix("Content-Length: ") {
                        len = v.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; len.expect("a Content-Length header")];
                if r.read_exact(&mut body).is_err() {
                    return;
                }
                let msg: Value = serde_json::from_slice(&body).expect("the server sends JSON");
                if tx.send(msg).is_err() {
                    return;
                }
            }
        });
        Server { child, stdin, messages: rx, pending: Vec::new(), next_id: 1 }
    }

    fn send(&mut self, msg: Value) {
        let body = serde_json::to_string(&msg).unwrap();
        let stdin = self.stdin.as_mut().expect("stdin open");
        write!(stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        stdin.flush().unwrap();
    }

    fn next(&mut self) -> Value {
        self.messages.recv_timeout(TIMEOUT).expect("the server answers within the timeout")
    }

    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let msg = self.next();
            if msg.get("id") == Some(&json!(id)) {
                assert!(msg.get("error").is_none(), "{method} failed: {msg}");
                return msg["result"].clone();
            }
            self.pending.push(msg);
        }
    }

    /// A request whose whole reply (result or error) is returned.
    fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let msg = self.next();
            if msg.get("id") == Some(&json!(id)) {
                return msg;
            }
            self.pending.push(msg);
        }
    }

    /// Wait for the process to end after `exit`; its status.
    fn exit_status(mut self) -> i32 {
        drop(self.stdin.take());
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code().unwrap_or(-1);
            }
            assert!(start.elapsed() < TIMEOUT, "the server did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    fn notification(&mut self, method: &str) -> Value {
        if let Some(i) = self.pending.iter().position(|m| m["method"] == method) {
            return self.pending.remove(i)["params"].clone();
        }
        loop {
            let msg = self.next();
            if msg["method"] == method {
                return msg["params"].clone();
            }
            self.pending.push(msg);
        }
    }

    fn initialize(&mut self, capabilities: Value, options: Value) -> Value {
        let result = self.request(
            "initialize",
            json!({"processId": null, "rootUri": null, "capabilities": capabilities, "initializationOptions": options}),
        );
        self.notify("initialized", json!({}));
        result
    }

    fn open(&mut self, text: &str) -> Value {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": URI, "languageId": "tvl", "version": 1, "text": text}}),
        );
        self.notification("textDocument/publishDiagnostics")
    }

    fn change(&mut self, version: i32, text: &str) -> Value {
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": URI, "version": version}, "contentChanges": [{"text": text}]}),
        );
        self.notification("textDocument/publishDiagnostics")
    }

    fn at(&mut self, method: &str, line: u32, character: u32) -> Value {
        self.request(method, json!({"textDocument": {"uri": URI}, "position": {"line": line, "character": character}}))
    }

    /// `shutdown`, `exit`, and the exit status.
    fn stop(mut self) -> i32 {
        assert_eq!(self.request("shutdown", Value::Null), Value::Null);
        self.notify("exit", Value::Null);
        drop(self.stdin.take());
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code().unwrap_or(-1);
            }
            assert!(start.elapsed() < TIMEOUT, "the server did not exit");
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Errors after multi-byte text: `kg🚆` (the emoji is 4 bytes, 2 UTF-16
/// units) before `dump`, and `°` (2 bytes, 1 unit) before `2.6m³`.
const BROKEN: &str = "# Prüfung — Schotter über Fels\n\
track t {\n\
\x20 mass sleeper mass=300kg🚆 dump=1\n\
\x20 spread angle=26.6° length=2.6m³ width=0.3m\n\
\x20 layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%\n\
\x20 rock floor rho=2700kg/m3 cp=5000m/s\n\
\x20 load sleeper 1kN\n\
}\n";

const FIXED: &str = "# Prüfung — Schotter über Fels\n\
track t {\n\
\x20 mass sleeper mass=300kg\n\
\x20 spread angle=26.6° length=2.6m width=0.3m\n\
\x20 layer ballast thickness=0.6m rho=1800kg/m3 E=150MPa damp=15%\n\
\x20 rock floor rho=2700kg/m3 cp=5000m/s\n\
\x20 load sleeper 1kN\n\
}\n";

fn diagnostic<'a>(published: &'a Value, code: &str) -> &'a Value {
    published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == code)
        .unwrap_or_else(|| panic!("no {code} in {published:#}"))
}

fn range(d: &Value) -> (u64, u64, u64, u64) {
    let r = &d["range"];
    let n = |v: &Value| v.as_u64().unwrap();
    (n(&r["start"]["line"]), n(&r["start"]["character"]), n(&r["end"]["line"]), n(&r["end"]["character"]))
}

fn labels(items: &Value) -> Vec<String> {
    let items = if items.is_array() { items } else { &items["items"] };
    items.as_array().unwrap().iter().map(|i| i["label"].as_str().unwrap().to_string()).collect()
}

#[test]
fn a_session_in_utf16() {
    let mut s = Server::start();
    let init = s.initialize(json!({}), Value::Null);
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-16");
    assert_eq!(init["capabilities"]["textDocumentSync"], 1, "full sync");

    // Diagnostics on open, in UTF-16 code units.
    let published = s.open(BROKEN);
    assert_eq!(published["uri"], URI);
    let unknown = diagnostic(&published, "tvl::unknown_param");
    assert_eq!(range(unknown), (2, 28, 2, 32), "{unknown:#}");
    assert!(unknown["message"].as_str().unwrap().contains("`dump`"));
    assert!(unknown["message"].as_str().unwrap().contains("\nhelp: "), "help is part of the message: {unknown:#}");
    assert_eq!(unknown["severity"], 1);
    assert_eq!(unknown["source"], "tvl");
    let dim = diagnostic(&published, "tvl::dimension");
    assert_eq!(range(dim), (3, 28, 3, 33), "{dim:#}");
    assert!(dim["message"].as_str().unwrap().starts_with("expected a length"), "{dim:#}");

    // Fixed: no diagnostics at all.
    let published = s.change(2, FIXED);
    assert_eq!(published["diagnostics"], json!([]), "{published:#}");
    assert_eq!(published["version"], 2);

    // Hover on a kind: its doc and the paper's equation.
    let hover = s.at("textDocument/hover", 4, 3);
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("**`layer`**") && text.contains("eq. (3)") && text.contains("cot κh"), "{text}");
    assert_eq!(hover["range"], json!({"start": {"line": 4, "character": 2}, "end": {"line": 4, "character": 7}}));

    // Hover on a layer name: the wave speed √(150 MPa / 1800 kg/m³) = 288.7 m/s.
    let hover = s.at("textDocument/hover", 4, 10);
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("`ballast`") && text.contains("C = √(E/ρ) = 288.7 m/s"), "{text}");
    assert!(text.contains("wavelength at 100 Hz λ = C/f = 2.887 m"), "{text}");

    // Hover on a parameter: doc, dimension, range, the value in SI.
    let hover = s.at("textDocument/hover", 4, 50);
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(
        text.contains("Young's modulus") && text.contains("(0 Pa, ∞)") && text.contains("`150MPa` = 1.5e8 Pa"),
        "{text}"
    );

    // Go to definition: `load sleeper` → the `mass sleeper` line.
    let def = s.at("textDocument/definition", 6, 9);
    assert_eq!(def["uri"], URI);
    assert_eq!(def["range"], json!({"start": {"line": 2, "character": 7}, "end": {"line": 2, "character": 14}}));

    // Document symbols: the track and its components.
    let symbols = s.request("textDocument/documentSymbol", json!({"textDocument": {"uri": URI}}));
    assert_eq!(symbols[0]["name"], "t");
    let children: Vec<&str> =
        symbols[0]["children"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(children, ["sleeper", "ballast", "floor"]);
    assert_eq!(symbols[0]["children"][1]["detail"], "layer");

    // Completion while typing: parameters after `layer x `, units after
    // `E=200`, component names after `load `, kinds at the start of a line.
    let typing = FIXED.replace("  load sleeper 1kN\n", "  layer x thickness=1m \n  load \n  layer y E=200\n  ma\n");
    s.change(3, &typing);
    let items = s.at("textDocument/completion", 6, 23);
    let names = labels(&items);
    for p in ["thickness", "rho", "E", "cp", "damp", "loss", "sublayers"] {
        assert!(names.contains(&p.to_string()), "{p} missing from {names:?}");
    }
    let sort = |label: &str| {
        items.as_array().unwrap().iter().find(|i| i["label"] == label).unwrap()["sortText"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert!(sort("rho") < sort("thickness"), "parameters not yet given come first");
    assert_eq!(items[0]["textEdit"]["newText"].as_str().unwrap().chars().last(), Some('='));

    let names = labels(&s.at("textDocument/completion", 7, 7));
    assert_eq!(names, ["sleeper", "ballast", "floor", "x", "y"], "component names after `load `");

    let items = s.at("textDocument/completion", 8, 15);
    let names = labels(&items);
    assert_eq!(&names[..4], ["Pa", "kPa", "MPa", "GPa"], "pressure units after E=200");
    assert!(!names.contains(&"m".to_string()));
    assert_eq!(items[0]["textEdit"]["range"]["start"], json!({"line": 8, "character": 15}));

    let names = labels(&s.at("textDocument/completion", 9, 4));
    assert!(names.contains(&"mass_spring".to_string()) && names.contains(&"spread".to_string()), "{names:?}");

    // Formatting: one edit of the whole document.
    let messy = "track t {\n mass   sleeper mass=300kg\n  rock floor  cp=5000m/s rho=2700kg/m3\n load sleeper 1kN\n}\n";
    s.change(4, messy);
    let edits = s.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert_eq!(edits.as_array().unwrap().len(), 1);
    assert_eq!(
        edits[0]["newText"],
        "track t {\n  mass sleeper mass=300kg\n  rock floor   rho=2700kg/m3 cp=5000m/s\n  load sleeper 1kN\n}\n"
    );
    assert_eq!(edits[0]["range"]["end"], json!({"line": 5, "character": 0}));

    // A half-typed file: answers, never a crash.
    s.change(5, "track t {\n  layer x thick=");
    for (line, ch) in [(1, 16), (1, 2), (0, 0), (1, 99), (40, 3)] {
        s.at("textDocument/hover", line, ch);
        s.at("textDocument/completion", line, ch);
        s.at("textDocument/definition", line, ch);
    }
    assert_eq!(
        s.request(
            "textDocument/formatting",
            json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": true}})
        ),
        Value::Null
    );

    assert_eq!(s.stop(), 0, "the server exits 0 after shutdown and exit");
}

#[test]
fn bed_moduli_complete_to_n_per_mm3() {
    let mut s = Server::start();
    s.initialize(json!({}), Value::Null);
    // A bed modulus offers N/mm3, the unit of mat datasheets.
    s.open(&FIXED.replace("  rock floor", "  mat m thickness=40mm s=0.02\n  rock floor"));
    let names = labels(&s.at("textDocument/completion", 5, 29));
    assert!(names.contains(&"N/mm3".to_string()) && names.contains(&"MN/m3".to_string()), "{names:?}");
    assert_eq!(s.stop(), 0);
}

#[test]
fn utf8_positions_when_the_client_offers_them() {
    let mut s = Server::start();
    let init = s.initialize(json!({"general": {"positionEncodings": ["utf-8", "utf-16"]}}), Value::Null);
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-8");
    let published = s.open(BROKEN);
    assert_eq!(range(diagnostic(&published, "tvl::unknown_param")), (2, 30, 2, 34));
    assert_eq!(range(diagnostic(&published, "tvl::dimension")), (3, 29, 3, 35));
    assert_eq!(s.stop(), 0);
}

#[test]
fn plugins_are_not_loaded_without_consent() {
    let mut s = Server::start();
    s.initialize(json!({}), json!({"loadPlugins": false}));
    let published = s.open(&format!("plugin \"plugins/libnothing.so\"\n{FIXED}"));
    let w = diagnostic(&published, "tvl::warning::plugin_not_loaded");
    assert_eq!(w["severity"], 2);
    assert!(w["message"].as_str().unwrap().contains("loadPlugins"), "{w:#}");
    assert_eq!(s.stop(), 0);
}

/// Raw bytes into `tvl lsp`; its exit status, standard output and error.
fn raw_session(input: &[u8]) -> (Option<i32>, String, String) {
    use std::io::Write as _;
    let mut child = Command::new(env!("CARGO_BIN_EXE_tvl"))
        .arg("lsp")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn frame(body: &str) -> Vec<u8> {
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

/// A length no one could send, or a header that is no header, stops the
/// reader with a message (the stream cannot be resynchronised): exit 1, not an
/// allocation failure.
#[test]
fn broken_framing_ends_the_session_cleanly() {
    for input in
        [&b"Content-Length: 99999999999999\r\n\r\n{}"[..], b"Content-Length: 4000000000\r\n\r\n", b"hello\r\n\r\n"]
    {
        let (code, _, err) = raw_session(input);
        assert_eq!(code, Some(1), "{err}");
        assert!(err.contains("the input cannot be read further"), "{err}");
        assert!(!err.contains("panicked") && !err.contains("memory allocation"), "{err}");
    }
}

/// Bodies that are not JSON-RPC messages are skipped (answered with an error
/// when they carry an id) and the session goes on to an orderly shutdown.
#[test]
fn a_malformed_message_does_not_end_the_session() {
    let mut input = Vec::new();
    for body in [
        r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#,
        r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#,
        "{not json",
        "[1,2,3]",
        r#"{"jsonrpc":"2.0","id":7,"method":5}"#,
        r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#,
        r#"{"jsonrpc":"2.0","method":"exit"}"#,
    ] {
        input.extend(frame(body));
    }
    let (code, out, err) = raw_session(&input);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains(r#""id":7,"error":{"code":-32600"#), "{out}");
    assert!(out.contains(r#""id":2,"result":null"#), "{out}");
    assert_eq!(err.matches("skipped a message that is not JSON-RPC").count(), 3, "{err}");
}

/// After `shutdown` the server answers every request with InvalidRequest
/// (-32600), a second `shutdown` too, and still ends with status 0 on `exit`.
#[test]
fn requests_after_shutdown_are_invalid() {
    let mut s = Server::start();
    s.initialize(json!({}), Value::Null);
    s.open(FIXED);
    assert_eq!(s.call("shutdown", Value::Null)["result"], Value::Null);
    let reply =
        s.call("textDocument/hover", json!({"textDocument": {"uri": URI}, "position": {"line": 2, "character": 3}}));
    assert_eq!(reply["error"]["code"], -32600, "{reply}");
    assert!(reply.get("result").is_none_or(Value::is_null), "{reply}");
    let again = s.call("shutdown", Value::Null);
    assert_eq!(again["error"]["code"], -32600, "{again}");
    s.notify("exit", Value::Null);
    assert_eq!(s.exit_status(), 0);
}

/// `exit` without `shutdown` ends with status 1 (as LSP asks).
#[test]
fn exit_without_shutdown_is_status_1() {
    let mut s = Server::start();
    s.initialize(json!({}), Value::Null);
    s.notify("exit", Value::Null);
    assert_eq!(s.exit_status(), 1);
}

/// The replies on standard output of a raw session, as JSON.
fn replies(out: &str) -> Vec<Value> {
    let mut rest = out;
    let mut all = Vec::new();
    while let Some(at) = rest.find("\r\n\r\n") {
        let len: usize = rest[..at].trim().strip_prefix("Content-Length: ").unwrap().parse().unwrap();
        let body = &rest[at + 4..at + 4 + len];
        all.push(serde_json::from_str(body).unwrap());
        rest = &rest[at + 4 + len..];
    }
    all
}

/// A message whose id is neither an integer nor a string is answered, as
/// JSON-RPC 2.0 asks, with an error to `id: null` (InvalidRequest), and a body
/// that is not JSON with a parse error (-32700) to `id: null`: never silence.
#[test]
fn invalid_ids_get_an_error_reply() {
    let bad = [
        r#"{"jsonrpc":"2.0","id":{"a":1},"method":"textDocument/hover","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":[3],"method":"textDocument/hover","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":1.5,"method":"textDocument/hover","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":null,"method":"textDocument/hover","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":true,"method":"shutdown"}"#,
        r#"{"jsonrpc":"2.0","id":99999999999999,"method":"textDocument/hover","params":{}}"#,
        "[1,2,3]",
    ];
    let mut input = Vec::new();
    input.extend(frame(r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#));
    input.extend(frame(r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#));
    for body in bad {
        input.extend(frame(body));
    }
    input.extend(frame("{not json"));
    input.extend(frame(r#"{"jsonrpc":"2.0","id":"s-2","method":"shutdown"}"#));
    input.extend(frame(r#"{"jsonrpc":"2.0","method":"exit"}"#));
    let (code, out, err) = raw_session(&input);
    assert_eq!(code, Some(0), "{err}");
    let replies = replies(&out);
    let to_null: Vec<&Value> = replies.iter().filter(|r| r.get("id") == Some(&Value::Null)).collect();
    assert_eq!(to_null.len(), bad.len() + 1, "one error to id null per invalid message: {replies:#?}");
    for r in &to_null[..bad.len()] {
        assert_eq!(r["error"]["code"], -32600, "{r}");
        assert_eq!(r["jsonrpc"], "2.0", "{r}");
    }
    assert_eq!(to_null[bad.len()]["error"]["code"], -32700, "{:#}", to_null[bad.len()]);
    assert!(replies.iter().any(|r| r["id"] == "s-2" && r["result"].is_null()), "{replies:#?}");
}

/// A document of about 100 KB: `n` tracks like FIXED.
fn big_document(last: bool) -> String {
    let mut text = String::new();
    let mut i = 0;
    while text.len() < 100_000 {
        text.push_str(&FIXED.replace("track t {", &format!("track t{i} {{")));
        i += 1;
    }
    if last {
        // Only the last version has an error, so its diagnostics are known.
        text.push_str(&FIXED.replace("track t {", "track last {").replace("mass=300kg", "mass=300kg dump=1"));
    }
    text
}

/// A burst of 1000 full-text edits of a 100 KB document is coalesced: the
/// diagnostics of the last version arrive (within a generous timeout, no
/// speed assertion), and far from every intermediate version is analysed.
#[test]
fn a_burst_of_edits_is_coalesced() {
    let mut s = Server::start();
    s.initialize(json!({}), Value::Null);
    let text = big_document(false);
    assert!(text.len() >= 100_000);
    let first = s.open(&text);
    assert_eq!(first["diagnostics"], json!([]), "the document checks clean");
    let last_text = big_document(true);
    const EDITS: i32 = 1000;
    for version in 2..=EDITS + 1 {
        let t = if version == EDITS + 1 { &last_text } else { &text };
        s.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": URI, "version": version}, "contentChanges": [{"text": t}]}),
        );
    }
    let deadline = Instant::now() + Duration::from_secs(120);
    let mut published = Vec::new();
    let last = loop {
        assert!(Instant::now() < deadline, "no diagnostics for the last version; {} published", published.len());
        let p = s.notification("textDocument/publishDiagnostics");
        let version = p["version"].as_i64().unwrap();
        published.push(version);
        if version == i64::from(EDITS + 1) {
            break p;
        }
    };
    assert!(published.windows(2).all(|w| w[0] < w[1]), "versions are published in order: {published:?}");
    eprintln!("{} of {EDITS} versions analysed", published.len());
    assert!(
        published.len() < (EDITS as usize) / 2,
        "{} of {EDITS} versions were analysed: the burst was not coalesced",
        published.len()
    );
    let unknown = diagnostic(&last, "tvl::unknown_param");
    assert!(unknown["message"].as_str().unwrap().contains("`dump`"), "{unknown:#}");
    // A request after the burst sees the last text.
    let hover = s.at("textDocument/hover", 2, 3);
    assert!(hover["contents"]["value"].as_str().unwrap().contains("mass"), "{hover}");
    assert_eq!(s.stop(), 0);
}

/// The server never blocks on its own standard error: with stderr a pipe that
/// nobody reads, thousands of log lines (one per malformed message, ~1 MB in
/// all, far beyond a pipe's buffer) do not stop it from answering, nor from
/// an orderly exit.
#[test]
fn a_full_stderr_pipe_does_not_block_the_server() {
    let mut s = Server::start_with(Stdio::piped());
    s.initialize(json!({}), Value::Null);
    let junk = format!("{{not json {}", "x".repeat(300));
    // Written from a thread: a server stuck on its stderr stops reading its
    // input, and the writes would block this test instead of failing it.
    let mut stdin = s.stdin.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for _ in 0..3000 {
            if write!(stdin, "Content-Length: {}\r\n\r\n{junk}", junk.len()).is_err() {
                return;
            }
        }
        if stdin.flush().is_ok() {
            let _ = tx.send(stdin);
        }
    });
    s.stdin = Some(rx.recv_timeout(TIMEOUT).expect("the server keeps reading its input"));
    // Every junk body is answered (a parse error to id null), then the session goes on.
    for _ in 0..3000 {
        let reply = s.next();
        assert_eq!(reply["error"]["code"], -32700, "{reply}");
    }
    let published = s.open(BROKEN);
    assert!(!published["diagnostics"].as_array().unwrap().is_empty());
    let hover = s.at("textDocument/hover", 4, 3);
    assert!(hover["contents"]["value"].as_str().unwrap().contains("layer"), "{hover}");
    assert_eq!(s.stop(), 0);
}

/// `profile` is offered at the top level and explained by hover, with its
/// two forms after the name and the parameters of `law`.
#[test]
fn profile_in_hover_and_completion() {
    let mut s = Server::start();
    s.initialize(json!({}), Value::Null);
    let text = format!("profile fill_E law E_ref=100MPa n=0.5\n\n{FIXED}profile p \nprofile q law \n");
    s.open(&text);
    let top = labels(&s.at("textDocument/completion", 1, 0));
    assert!(top.contains(&"profile".to_string()), "{top:?}");
    let in_track = labels(&s.at("textDocument/completion", 4, 2));
    assert!(!in_track.contains(&"profile".to_string()), "a profile stands at the top level: {in_track:?}");
    let forms = labels(&s.at("textDocument/completion", 10, 10));
    assert_eq!(forms, ["table", "law"]);
    let params = labels(&s.at("textDocument/completion", 11, 14));
    for p in ["E_ref", "p_ref", "n", "K0", "axle", "E_min"] {
        assert!(params.contains(&p.to_string()), "{p} missing from {params:?}");
    }
    let hover = s.at("textDocument/hover", 0, 3);
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("`profile NAME table") && text.contains("depth"), "{text}");
    let hover = s.at("textDocument/hover", 0, 16);
    assert!(hover["contents"]["value"].as_str().unwrap().contains("confining-stress law"), "{hover}");
    let hover = s.at("textDocument/hover", 0, 21);
    let text = hover["contents"]["value"].as_str().unwrap();
    assert!(text.contains("`E_ref`") && text.contains("1e8 Pa"), "{text}");
    assert_eq!(s.stop(), 0);
}

/// Before `initialize` a request is answered ServerNotInitialized (-32002);
/// a malformed message between `initialize` and `initialized` is answered and
/// does not end the session; a second `initialize` is InvalidRequest.
#[test]
fn the_handshake_tolerates_what_comes_around_it() {
    let mut input = Vec::new();
    for body in [
        r#"{"jsonrpc":"2.0","id":"early","method":"textDocument/hover","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":{"bad":1},"method":"textDocument/hover"}"#,
        r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#,
        "{not json",
        r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":2,"method":"initialize","params":{"capabilities":{}}}"#,
        r#"{"jsonrpc":"2.0","id":3,"method":"shutdown"}"#,
        r#"{"jsonrpc":"2.0","method":"exit"}"#,
    ] {
        input.extend(frame(body));
    }
    let (code, out, err) = raw_session(&input);
    assert_eq!(code, Some(0), "{err}");
    let replies = replies(&out);
    let by_id =
        |id: Value| replies.iter().find(|r| r["id"] == id).unwrap_or_else(|| panic!("no reply to {id}: {replies:#?}"));
    assert_eq!(by_id(json!("early"))["error"]["code"], -32002);
    assert!(by_id(json!(1))["result"]["capabilities"].is_object());
    assert_eq!(by_id(json!(2))["error"]["code"], -32600);
    assert!(by_id(json!(3))["result"].is_null());
    let nulls: Vec<i64> =
        replies.iter().filter(|r| r["id"].is_null()).map(|r| r["error"]["code"].as_i64().unwrap()).collect();
    assert_eq!(nulls, [-32600, -32700], "{replies:#?}");
}
