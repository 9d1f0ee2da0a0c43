//! The server's log on standard error, which must never stop the server.
//!
//! An editor that starts `tvl lsp` with its standard error on a pipe it never
//! reads fills that pipe after about 64 KiB; a plain `eprintln!` would then
//! block the thread that logs (the reader or the handler) for good. Here every
//! line goes through a bounded queue to one logging thread, and only that
//! thread writes to standard error. When the queue is full — standard error is
//! not being read, or not fast enough — new lines are dropped and counted, and
//! the count is written once the queue drains. Nothing that handles messages
//! ever waits on standard error.

use std::io::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{sync_channel, SyncSender, TrySendError};
use std::sync::OnceLock;

/// Lines queued for standard error at most; more are dropped.
const QUEUE: usize = 1024;

/// Longest line written, bytes (a longer one is cut at a character boundary).
const MAX_LINE: usize = 4096;

static SENDER: OnceLock<SyncSender<String>> = OnceLock::new();
static DROPPED: AtomicU64 = AtomicU64::new(0);
/// Lines queued and not yet written.
static PENDING: AtomicU64 = AtomicU64::new(0);

/// Start the logging thread (once; later calls do nothing) and route panic
/// messages through it, so that a caught panic in a handler cannot block on
/// standard error either.
pub fn start() {
    SENDER.get_or_init(|| {
        let (tx, rx) = sync_channel::<String>(QUEUE);
        let spawned = std::thread::Builder::new().name("tvl-lsp-log".into()).spawn(move || {
            let stderr = std::io::stderr();
            for line in rx {
                let mut err = stderr.lock();
                let dropped = DROPPED.swap(0, Ordering::Relaxed);
                if dropped > 0 {
                    let _ = writeln!(err, "tvl lsp: {dropped} log line(s) dropped: standard error was not read");
                }
                let _ = writeln!(err, "{line}");
                drop(err);
                PENDING.fetch_sub(1, Ordering::Relaxed);
            }
        });
        if spawned.is_err() {
            // No thread: every line is dropped (the channel's receiver is gone).
            DROPPED.fetch_add(1, Ordering::Relaxed);
        }
        tx
    });
    std::panic::set_hook(Box::new(|info| {
        let place = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into());
        line(format!("tvl lsp: panic{place}: {what}"));
    }));
}

/// Queue one line for standard error, or drop it when the queue is full.
/// Before [`start`] (in unit tests), the line is dropped.
pub fn line(mut text: String) {
    if text.len() > MAX_LINE {
        let mut cut = MAX_LINE;
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        text.truncate(cut);
        text.push('…');
    }
    let Some(tx) = SENDER.get() else {
        DROPPED.fetch_add(1, Ordering::Relaxed);
        return;
    };
    PENDING.fetch_add(1, Ordering::Relaxed);
    if let Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) = tx.try_send(text) {
        PENDING.fetch_sub(1, Ordering::Relaxed);
        DROPPED.fetch_add(1, Ordering::Relaxed);
    }
}

/// Before the process ends: give the logging thread up to `patience` to write
/// what is queued (it may be blocked on a full pipe; then the rest is lost).
pub fn flush(patience: std::time::Duration) {
    let start = std::time::Instant::now();
    while PENDING.load(Ordering::Relaxed) > 0 && start.elapsed() < patience {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
}

/// `log!("…", args)`: [`line`] with `format!` arguments.
macro_rules! log {
    ($($arg:tt)*) => {
        $crate::lsp::log::line(format!($($arg)*))
    };
}
pub(crate) use log;
