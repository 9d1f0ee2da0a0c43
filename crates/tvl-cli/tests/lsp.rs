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
        let mut child = Command::new(env!("CARGO_BIN_EXE_tvl"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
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
