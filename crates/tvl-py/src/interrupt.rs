//! Long work without holding the GIL, interruptible by Ctrl-C.
//!
//! The solver has no cancellation hook, so the work runs on a thread of its
//! own while the calling thread waits for it without the GIL, waking every
//! 50 ms to let Python handle its signals. On `KeyboardInterrupt` (or any
//! exception a signal handler raises) the call returns it at once; the
//! abandoned work finishes in the background and its result is dropped.

use std::sync::mpsc;
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting thread checks for signals.
const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on its own thread, the GIL released, returning its result or
/// the exception a signal raised meanwhile.
pub fn run<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce() -> T + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("tvl-work".into())
        .spawn(move || {
            // The receiver may be gone (the caller was interrupted): nothing to do then.
            let _ = tx.send(work());
        })
        .map_err(|e| PyRuntimeError::new_err(format!("tvl: cannot start a thread: {e}")))?;
    let mut rx = rx;
    loop {
        // The receiver moves into the GIL-free wait and back (it is not `Sync`).
        let (back, got) = py.detach(move || {
            let got = rx.recv_timeout(POLL);
            (rx, got)
        });
        rx = back;
        match got {
            Ok(v) => return Ok(v),
            Err(mpsc::RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "tvl: the solver stopped without a result (an internal error: please report it)",
                ))
            }
        }
    }
}
