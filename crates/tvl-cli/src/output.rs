//! Writing outputs whole or not at all: a temporary file beside the target,
//! flushed and synced, then renamed over it. On any error the temporary file is
//! removed, so a reader sees the old file or the new one, never a truncated one.
//!
//! The temporary file cannot be turned against the user: its name is random
//! (`.tvl-tmp-` and 16 hex digits) and it is created exclusively — an entry
//! already at that name, a symbolic link planted there included, makes the
//! creation fail (it is never followed) and another name is drawn.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Most symbolic links followed from an output path to the file it names
/// (as Linux's `MAXSYMLINKS`); more is taken for a loop.
const MAX_LINKS: usize = 40;

/// Most temporary names tried before giving up (each taken name costs one).
const TEMP_ATTEMPTS: usize = 64;

/// The file an output path names: `path` itself, or for a symbolic link the
/// file at the end of its chain of links (which may not exist yet). A loop, or
/// a chain longer than [`MAX_LINKS`], is an error.
fn link_target(path: &Path) -> Result<PathBuf, String> {
    let shown = path.display();
    let mut at = path.to_path_buf();
    for _ in 0..=MAX_LINKS {
        match fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = fs::read_link(&at).map_err(|e| format!("cannot write `{shown}`: {e}"))?;
                at = match at.parent() {
                    Some(dir) => dir.join(next),
                    None => next,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(format!(
        "cannot write `{shown}`: it is a symbolic link that leads to itself (a loop, or more than {MAX_LINKS} links)"
    ))
}

/// Write `path` atomically with the bytes `fill` produces.
///
/// A symbolic link is followed (the file it points to is replaced, the link
/// kept; a loop of links is an error); a path that exists and is not a regular
/// file (`/dev/null`, a fifo, a terminal) is written straight through, since
/// it cannot be replaced; a read-only file is refused; a replaced file keeps
/// its permissions.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), String> {
    let shown = path.display();
    let path = link_target(path)?;
    let existing = fs::metadata(&path).ok();
    if let Some(m) = &existing {
        if m.is_dir() {
            return Err(format!("cannot write `{shown}`: it is a folder"));
        }
        if !m.is_file() {
            // A device, fifo or socket: write through it.
            let result = (|| -> io::Result<()> {
                let mut w = BufWriter::with_capacity(1 << 16, fs::OpenOptions::new().write(true).open(&path)?);
                fill(&mut w)?;
                w.flush()
            })();
            return result.map_err(|e| format!("cannot write `{shown}`: {e}"));
        }
        if m.permissions().readonly() {
            return Err(format!("cannot write `{shown}`: the file is read-only"));
        }
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(format!("cannot write `{shown}`: the folder `{}` does not exist", dir.display()));
    }
    let (tmp, file) = create_temp(&dir, &mut random_name).map_err(|e| format!("cannot write `{shown}`: {e}"))?;
    cleanup::arm(&tmp);
    let result = (|| -> io::Result<()> {
        if let Some(m) = &existing {
            file.set_permissions(m.permissions())?;
        }
        let mut w = BufWriter::with_capacity(1 << 16, file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, &path)
    })();
    cleanup::disarm();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        format!("cannot write `{shown}`: {e}")
    })
}

/// Create a new file in `dir` under the first free name `next` gives, never
/// opening an entry that is already there: the creation is exclusive
/// (`O_CREAT | O_EXCL`, plus `O_NOFOLLOW` on Unix), so a file, folder or
/// symbolic link at a name — planted by someone else or left by a killed run
/// — makes that name fail, and the next one is tried.
fn create_temp(dir: &Path, next: &mut dyn FnMut() -> String) -> io::Result<(PathBuf, File)> {
    for _ in 0..TEMP_ATTEMPTS {
        let tmp = dir.join(next());
        let mut options = fs::OpenOptions::new();
        options.write(true).create_new(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            options.custom_flags(libc::O_NOFOLLOW);
        }
        match options.open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            // A link at the name with `O_NOFOLLOW` on systems that report it so.
            #[cfg(unix)]
            Err(e) if e.raw_os_error() == Some(libc::ELOOP) => continue,
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other(format!(
        "no free name for a temporary file in `{}` after {TEMP_ATTEMPTS} tries (the folder holds many `.tvl-tmp-*` entries)",
        dir.display()
    )))
}

/// A fresh temporary name, `.tvl-tmp-` and 16 hex digits (short, so that an
/// output name at the length limit still works). The digits hash, with the
/// standard library's randomly keyed SipHash, the process id, the time and a
/// counter: not guessable in advance by another user, and different on every
/// call. Guessing would gain nothing anyway, since creation is exclusive.
fn random_name() -> String {
    use std::hash::{BuildHasher, Hasher};
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u32(std::process::id());
    h.write_u64(COUNTER.fetch_add(1, Ordering::Relaxed));
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
    h.write_u128(now.as_nanos());
    format!(".tvl-tmp-{:016x}", h.finish())
}

/// Removing the temporary file when the run is interrupted (Ctrl-C, `kill`)
/// or ended early by `exit()` (from a plugin: see [`guard`]): a handler for
/// SIGINT, SIGTERM and SIGHUP unlinks the file being written, then lets the
/// signal end the process as it would have; an `atexit` handler does the same
/// for `exit()`. (SIGKILL cannot be caught; the temporary file then stays,
/// beside the untouched old output.)
#[cfg(unix)]
mod cleanup {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    use std::path::Path;
    use std::sync::atomic::{AtomicPtr, Ordering};
    use std::sync::Once;

    /// The temporary file being written, as a C string, or null.
    static TEMP: AtomicPtr<libc::c_char> = AtomicPtr::new(std::ptr::null_mut());
    static INSTALL: Once = Once::new();
    const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

    /// Unlink the armed temporary file, if any (async-signal-safe).
    pub fn remove_now() {
        let p = TEMP.swap(std::ptr::null_mut(), Ordering::SeqCst);
        if !p.is_null() {
            // SAFETY: `p` is a C string that is never freed (see `arm`);
            // unlink is async-signal-safe.
            unsafe {
                libc::unlink(p);
            }
        }
    }

    extern "C" fn on_signal(sig: libc::c_int) {
        remove_now();
        // SAFETY: only async-signal-safe calls.
        unsafe {
            libc::signal(sig, libc::SIG_DFL);
            libc::raise(sig);
        }
    }

    /// From now until [`disarm`], an interrupting signal removes `tmp`.
    pub fn arm(tmp: &Path) {
        INSTALL.call_once(|| {
            for sig in SIGNALS {
                // SAFETY: installs a handler that is async-signal-safe.
                unsafe {
                    libc::signal(sig, on_signal as *const () as libc::sighandler_t);
                }
            }
        });
        let Ok(c) = CString::new(tmp.as_os_str().as_bytes()) else { return };
        // Leaked on purpose: a handler running on another thread may still
        // read the previous path, so no path is ever freed (one per output).
        TEMP.store(c.into_raw(), Ordering::SeqCst);
    }

    pub fn disarm() {
        TEMP.store(std::ptr::null_mut(), Ordering::SeqCst);
    }
}

/// Without Unix signals there is no handler: an interrupted run leaves its
/// temporary file beside the untouched old output.
#[cfg(not(unix))]
mod cleanup {
    pub fn arm(_tmp: &std::path::Path) {}
    pub fn disarm() {}
}

/// A run that ends by `exit()` before it finished — a plugin calling `exit(0)`
/// in the middle of a solve — must not look like success. [`start`] arms an
/// `atexit` handler; [`finish`], called by `main` as the last thing before it
/// returns, disarms it. If the process exits in between, the handler removes
/// any half-written temporary output, says so on standard error and ends the
/// process with [`EXIT_ABORTED`] (by `_exit`, so no other code runs).
pub mod guard {
    use std::sync::atomic::{AtomicBool, Ordering};

    /// The exit status of a run ended from inside (by a plugin's `exit`).
    /// (Unix only: elsewhere there is no handler, and an `exit` from inside
    /// keeps its status.)
    #[cfg_attr(not(unix), allow(dead_code))]
    pub const EXIT_ABORTED: u8 = 70;

    static RUNNING: AtomicBool = AtomicBool::new(false);
    static INSTALLED: std::sync::Once = std::sync::Once::new();

    #[cfg(unix)]
    extern "C" fn at_exit() {
        if !RUNNING.swap(false, Ordering::SeqCst) {
            return;
        }
        super::cleanup::remove_now();
        const MESSAGE: &[u8] = b"tvl: error: the process was ended by exit() before tvl finished \
(a plugin called exit?): the run is incomplete and no output was written\n";
        // SAFETY: write(2) and _exit(2) on a static buffer; nothing else runs.
        unsafe {
            libc::write(2, MESSAGE.as_ptr().cast(), MESSAGE.len());
            libc::_exit(EXIT_ABORTED as libc::c_int);
        }
    }

    /// Register the handler (once per process).
    pub fn install() {
        INSTALLED.call_once(|| {
            #[cfg(unix)]
            // SAFETY: registers a plain `extern "C" fn()`.
            unsafe {
                libc::atexit(at_exit);
            }
        });
    }

    /// The run starts: an `exit()` from now on is an aborted run.
    pub fn start() {
        install();
        RUNNING.store(true, Ordering::SeqCst);
    }

    /// The run is over, its outputs written and its status known.
    pub fn finish() {
        RUNNING.store(false, Ordering::SeqCst);
    }
}

/// Whether two paths name the same existing file (after links).
fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::metadata(a), fs::metadata(b)) {
        #[cfg(unix)]
        (Ok(x), Ok(y)) => {
            use std::os::unix::fs::MetadataExt;
            x.dev() == y.dev() && x.ino() == y.ino()
        }
        #[cfg(not(unix))]
        (Ok(_), Ok(_)) => matches!((fs::canonicalize(a), fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y),
        // Not there yet (or one of them): the same name in the same folder.
        _ => {
            let dir = |p: &Path| match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => fs::canonicalize(d),
                _ => fs::canonicalize("."),
            };
            matches!((dir(a), dir(b)), (Ok(x), Ok(y)) if x == y) && a.file_name() == b.file_name()
        }
    }
}

/// Refuses output paths that would overwrite an input or each other. Special
/// files (`/dev/null`, …) may take any number of outputs.
pub fn check_outputs(outputs: &[(&str, &Path)], inputs: &[&Path]) -> Result<(), String> {
    for (i, (flag, out)) in outputs.iter().enumerate() {
        if fs::metadata(out).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            continue;
        }
        if let Some(input) = inputs.iter().find(|input| same_file(out, input)) {
            return Err(format!("`{flag} {}` would overwrite the input `{}`", out.display(), input.display()));
        }
        if let Some((other, _)) = outputs[..i].iter().find(|(_, o)| same_file(out, o)) {
            return Err(format!(
                "`{flag} {}` is also the file of `{other}`: give each output its own file",
                out.display()
            ));
        }
    }
    Ok(())
}

/// Write to `path` atomically, or to standard output when `path` is `None`.
pub fn emit(path: Option<&Path>, fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), String> {
    match path {
        Some(p) => write_atomic(p, fill),
        None => {
            let stdout = io::stdout();
            let mut lock = BufWriter::with_capacity(1 << 16, stdout.lock());
            match fill(&mut lock).and_then(|_| lock.flush()) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
                Err(e) => Err(format!("cannot write to standard output: {e}")),
            }
        }
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tvl-output-unit-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A generator of fixed names, `n0`, `n1`, …: the names a run could use
    /// are known, so a link can be planted at each of them.
    fn fixed() -> impl FnMut() -> String {
        let mut i = 0;
        move || {
            i += 1;
            format!("n{}", i - 1)
        }
    }

    #[test]
    fn a_planted_link_at_a_temporary_name_is_never_followed() {
        let dir = scratch("planted");
        let victim = dir.join("victim");
        fs::write(&victim, "precious").unwrap();
        // Links at the first names, to an existing file and to a missing one
        // (which plain `open(O_CREAT)` would create), and a regular file.
        std::os::unix::fs::symlink(&victim, dir.join("n0")).unwrap();
        std::os::unix::fs::symlink(dir.join("created-through-link"), dir.join("n1")).unwrap();
        fs::write(dir.join("n2"), "left by a killed run").unwrap();
        let (tmp, mut file) = create_temp(&dir, &mut fixed()).unwrap();
        assert_eq!(tmp, dir.join("n3"));
        file.write_all(b"new").unwrap();
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
        assert!(!dir.join("created-through-link").exists());
        assert_eq!(fs::read_to_string(dir.join("n2")).unwrap(), "left by a killed run");
        assert!(fs::symlink_metadata(dir.join("n0")).unwrap().file_type().is_symlink());
    }

    #[test]
    fn every_name_taken_is_an_error_not_a_followed_link() {
        let dir = scratch("all-taken");
        let victim = dir.join("victim");
        fs::write(&victim, "precious").unwrap();
        let mut names = fixed();
        for _ in 0..TEMP_ATTEMPTS {
            std::os::unix::fs::symlink(&victim, dir.join(names())).unwrap();
        }
        let err = create_temp(&dir, &mut fixed()).unwrap_err();
        assert!(err.to_string().contains("no free name"), "{err}");
        assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
    }

    #[test]
    fn random_names_differ_and_are_short() {
        let a = random_name();
        let b = random_name();
        assert_ne!(a, b);
        assert_eq!(a.len(), ".tvl-tmp-".len() + 16);
        assert!(a.starts_with(".tvl-tmp-"));
    }

    #[test]
    fn a_link_loop_is_an_error() {
        let dir = scratch("loop");
        std::os::unix::fs::symlink(dir.join("b"), dir.join("a")).unwrap();
        std::os::unix::fs::symlink(dir.join("a"), dir.join("b")).unwrap();
        let err = write_atomic(&dir.join("a"), |w| w.write_all(b"x")).unwrap_err();
        assert!(err.contains("loop"), "{err}");
        assert!(fs::symlink_metadata(dir.join("a")).unwrap().file_type().is_symlink());
        let self_link = dir.join("self");
        std::os::unix::fs::symlink("self", &self_link).unwrap();
        assert!(write_atomic(&self_link, |w| w.write_all(b"x")).unwrap_err().contains("loop"));
    }

    #[test]
    fn a_dangling_link_creates_the_file_it_names() {
        let dir = scratch("dangling");
        std::os::unix::fs::symlink("target.txt", dir.join("link")).unwrap();
        write_atomic(&dir.join("link"), |w| w.write_all(b"x")).unwrap();
        assert_eq!(fs::read_to_string(dir.join("target.txt")).unwrap(), "x");
        assert!(fs::symlink_metadata(dir.join("link")).unwrap().file_type().is_symlink());
    }
}
