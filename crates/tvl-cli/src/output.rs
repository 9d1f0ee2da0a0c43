//! Writing outputs whole or not at all: a temporary file beside the target,
//! flushed and synced, then renamed over it. On any error the temporary file is
//! removed, so a reader sees the old file or the new one, never a truncated one.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Write `path` atomically with the bytes `fill` produces.
///
/// A symbolic link is followed (the file it points to is replaced, the link
/// kept); a path that exists and is not a regular file (`/dev/null`, a fifo, a
/// terminal) is written straight through, since it cannot be replaced; a
/// read-only file is refused; a replaced file keeps its permissions.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), String> {
    let shown = path.display();
    let path = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => match fs::canonicalize(path) {
            Ok(target) => target,
            // A link to a file not there yet: create the file it names.
            Err(_) => {
                let target = fs::read_link(path).map_err(|e| format!("cannot write `{shown}`: {e}"))?;
                path.parent().unwrap_or(Path::new(".")).join(target)
            }
        },
        _ => path.to_path_buf(),
    };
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
    // A short name, so that an output name at the length limit still works.
    let tmp = dir.join(format!(".tvl-tmp-{}", std::process::id()));
    cleanup::arm(&tmp);
    let result = (|| -> io::Result<()> {
        let file = File::create(&tmp)?;
        if let Some(m) = &existing {
            file.set_permissions(m.permissions())?;
        }
        let mut w = BufWriter::with_capacity(1 << 16, file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, &path)
    })();
    cleanup::disarm();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        format!("cannot write `{shown}`: {e}")
    })
}

/// Removing the temporary file when the run is interrupted (Ctrl-C, `kill`):
/// a handler for SIGINT, SIGTERM and SIGHUP unlinks the file being written,
/// then lets the signal end the process as it would have. (SIGKILL cannot be
/// caught; the temporary file then stays, beside the untouched old output.)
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

    extern "C" fn on_signal(sig: libc::c_int) {
        let p = TEMP.swap(std::ptr::null_mut(), Ordering::SeqCst);
        // SAFETY: only async-signal-safe calls; `p` is null or a C string that
        // is never freed (see `arm`).
        unsafe {
            if !p.is_null() {
                libc::unlink(p);
            }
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

/// Whether two paths name the same existing file (after links).
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (fs::metadata(a), fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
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
