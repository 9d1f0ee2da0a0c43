//! What several end-to-end test files share: waiting for a child process
//! under a wall clock, and the checks that it ended by itself. (A folder
//! module, so Cargo does not build it as a test of its own; each test file
//! that needs it says `mod common;`.)

use std::process::{Child, Command, Output};
use std::time::Duration;

/// Wait for `child`, its pipes drained on another thread (a full pipe would
/// block it), at most `limit`; past it the child is killed and the test fails
/// naming `what`.
pub fn finish_within(child: Child, limit: Duration, what: &str) -> Output {
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(limit) {
        Ok(out) => out.expect("the child's output"),
        Err(_) => {
            kill(pid);
            panic!("`{what}` did not finish within {limit:?}");
        }
    }
}

/// End the process `pid` at once (the child itself was moved to the waiting
/// thread, so by its id).
fn kill(pid: u32) {
    #[cfg(unix)]
    let _ = Command::new("kill").arg("-9").arg(pid.to_string()).status();
    #[cfg(not(unix))]
    let _ = Command::new("taskkill").args(["/F", "/PID", &pid.to_string()]).status();
}

/// The run ended by itself: with an exit status (no signal), and without
/// any of `crashes` (`panicked`, `overflow`, …) on standard error.
pub fn assert_ended_cleanly(out: &Output, what: &str, crashes: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    for c in crashes {
        assert!(!err.contains(c), "`{what}`: {err}");
    }
    assert!(out.status.code().is_some(), "`{what}` died by a signal: {err}");
}
