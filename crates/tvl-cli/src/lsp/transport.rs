//! The server's standard input and output: the LSP base protocol
//! (`Content-Length: N` headers, then N bytes of JSON) read with limits, so that
//! no input can make the server allocate without bound or stop on one bad
//! message.
//!
//! - A header line longer than [`MAX_HEADER_LINE`], a missing or unreadable
//!   `Content-Length`, or a length above [`MAX_MESSAGE`] leaves the stream
//!   impossible to resynchronise: the reader says so on standard error and
//!   stops, and the server ends as on end of input (exit status 1).
//! - A body that is not a JSON-RPC message is reported on standard error and
//!   skipped, and answered with an error as JSON-RPC 2.0 asks (through the
//!   notification [`INVALID`], which only this reader sends): `-32700` (parse
//!   error) for a body that is not JSON, `-32600` (invalid request) otherwise,
//!   to the message's `id` when it has a valid one and to `id: null` when the
//!   id is missing or invalid (neither an integer nor a string: `null`, a
//!   fraction, an object, a number out of range).
//!
//! Nothing here writes to standard error directly: lines go through
//! [`log`](super::log), which cannot block.

use std::io::{self, BufRead, Read, Write};
use std::thread::JoinHandle;

use lsp_server::{Connection, Message, Notification};

use super::log::log;

/// Longest header line accepted, bytes.
pub const MAX_HEADER_LINE: u64 = 8 << 10;

/// Largest message accepted, bytes (a .tvl file sent whole is at most 256 MB
/// on the command line; an editor buffer of 64 MB is far beyond any track).
pub const MAX_MESSAGE: usize = 64 << 20;

/// The method of the notification the reader sends to the server for a body
/// that is not a message: `{"id": …, "message": "…"}`.
pub const INVALID: &str = "$/tvl/invalidMessage";

/// The method of a notification from the server to the writer whose params
/// are a whole JSON-RPC object, written as they are (an error reply to
/// `id: null`, which `lsp_server::Response` cannot express).
pub const RAW: &str = "$/tvl/raw";

/// JSON-RPC 2.0's code for a body that is not JSON.
pub const PARSE_ERROR: i32 = -32700;

/// A connection over standard input and output, and the writer thread (join it
/// after dropping the connection). The reader thread is left to end with the
/// input or the process.
pub fn stdio() -> (Connection, JoinHandle<io::Result<()>>) {
    let (server, client) = Connection::memory();
    let Connection { sender: to_server, receiver: from_server } = client;
    let writer = std::thread::Builder::new()
        .name("tvl-lsp-writer".into())
        .spawn(move || {
            let stdout = io::stdout();
            let mut out = stdout.lock();
            for msg in from_server {
                match msg {
                    Message::Notification(n) if n.method == RAW => {
                        let body = serde_json::to_string(&n.params)?;
                        write!(out, "Content-Length: {}\r\n\r\n{body}", body.len())?;
                    }
                    msg => msg.write(&mut out)?,
                }
                out.flush()?;
            }
            Ok(())
        })
        .expect("the writer thread starts");
    std::thread::Builder::new()
        .name("tvl-lsp-reader".into())
        .spawn(move || {
            let stdin = io::stdin();
            let mut input = stdin.lock();
            loop {
                let body = match read_frame(&mut input) {
                    Ok(Some(body)) => body,
                    Ok(None) => break,
                    Err(e) => {
                        log!("tvl lsp: {e}; the input cannot be read further");
                        break;
                    }
                };
                let msg = parse(&body);
                let exit = matches!(&msg, Message::Notification(n) if n.method == "exit");
                if to_server.send(msg).is_err() || exit {
                    break;
                }
            }
        })
        .expect("the reader thread starts");
    (server, writer)
}

/// A body as a message, or as the [`INVALID`] notification that says why it
/// is not one.
fn parse(body: &[u8]) -> Message {
    let value = match serde_json::from_slice::<serde_json::Value>(body) {
        Ok(value) => value,
        Err(e) => return invalid(body, serde_json::Value::Null, PARSE_ERROR, format!("not JSON: {e}")),
    };
    let id = value.get("id").cloned();
    let valid_id = id.as_ref().filter(|id| serde_json::from_value::<lsp_server::RequestId>((*id).clone()).is_ok());
    if let (Some(id), None) = (&id, valid_id) {
        let message = format!("the id {} is neither an integer nor a string", short(id.to_string().as_bytes()));
        return invalid(body, serde_json::Value::Null, lsp_server::ErrorCode::InvalidRequest as i32, message);
    }
    let reply_to = valid_id.cloned().unwrap_or(serde_json::Value::Null);
    match serde_json::from_value::<Message>(value) {
        Ok(msg) => msg,
        Err(e) => invalid(
            body,
            reply_to,
            lsp_server::ErrorCode::InvalidRequest as i32,
            format!("not a JSON-RPC message: {e}"),
        ),
    }
}

/// The [`INVALID`] notification for a body that is not a message: the error
/// to answer, and to which id (`null` when it had no valid one).
fn invalid(body: &[u8], id: serde_json::Value, code: i32, message: String) -> Message {
    log!("tvl lsp: skipped a message that is not JSON-RPC ({message}): {}", short(body));
    Message::Notification(Notification::new(
        INVALID.into(),
        serde_json::json!({ "id": id, "code": code, "message": message }),
    ))
}

/// The start of a body, for the log: at most 200 bytes, control characters
/// escaped.
fn short(body: &[u8]) -> String {
    String::from_utf8_lossy(&body[..body.len().min(200)]).escape_debug().to_string()
}

/// One message body; `None` at the end of the input.
pub fn read_frame(input: &mut impl BufRead) -> io::Result<Option<Vec<u8>>> {
    let bad = |m: String| io::Error::new(io::ErrorKind::InvalidData, m);
    let mut length: Option<usize> = None;
    let mut first = true;
    loop {
        let mut line = Vec::new();
        let n = input.by_ref().take(MAX_HEADER_LINE + 1).read_until(b'\n', &mut line)?;
        if n == 0 {
            return if first { Ok(None) } else { Err(bad("the input ended inside a header".into())) };
        }
        first = false;
        if line.len() as u64 > MAX_HEADER_LINE {
            return Err(bad(format!("a header line is longer than {MAX_HEADER_LINE} bytes")));
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            break;
        }
        let Some((name, value)) = text.split_once(':') else {
            return Err(bad(format!("`{text}` is not a header (`Name: value`)")));
        };
        if name.trim().eq_ignore_ascii_case("Content-Length") {
            let v = value.trim();
            let size: usize = v.parse().map_err(|_| bad(format!("Content-Length `{v}` is not a byte count")))?;
            if size > MAX_MESSAGE {
                return Err(bad(format!("a message of {size} bytes is larger than the limit of {MAX_MESSAGE}")));
            }
            length = Some(size);
        }
    }
    let size = length.ok_or_else(|| bad("a message without Content-Length".into()))?;
    let mut body = vec![0; size];
    input.read_exact(&mut body)?;
    Ok(Some(body))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(input: &[u8]) -> Vec<io::Result<Option<Vec<u8>>>> {
        let mut r = io::BufReader::new(input);
        let mut out = Vec::new();
        loop {
            let f = read_frame(&mut r);
            let done = !matches!(f, Ok(Some(_)));
            out.push(f);
            if done {
                return out;
            }
        }
    }

    #[test]
    fn frames_are_read_and_bad_headers_stop_the_stream() {
        let ok = frames(b"Content-Length: 2\r\n\r\n{}Content-Type: x\r\ncontent-length: 3\r\n\r\n[1]");
        assert_eq!(ok.len(), 3);
        assert_eq!(ok[0].as_ref().unwrap().as_deref(), Some(&b"{}"[..]));
        assert_eq!(ok[1].as_ref().unwrap().as_deref(), Some(&b"[1]"[..]));
        assert!(matches!(ok[2], Ok(None)));
        for bad in [
            &b"Content-Length: 99999999999999\r\n\r\n{}"[..],
            b"Content-Length: 4000000000\r\n\r\n",
            b"Content-Length: -1\r\n\r\n",
            b"Content-Length: 2\r\n",
            b"garbage\r\n\r\n",
            b"\r\n{}",
        ] {
            let f = frames(bad);
            assert!(f.last().unwrap().is_err(), "{:?}: {:?}", String::from_utf8_lossy(bad), f);
        }
        let long = [b"X-Long: ".as_slice(), &vec![b'a'; 10_000], b"\r\n\r\n"].concat();
        assert!(frames(&long)[0].is_err());
    }
}
