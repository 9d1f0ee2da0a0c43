//! Loading component plugins into the registry: the `plugin "path"`
//! statement (resolved relative to the .tvl file, then along
//! `TVL_PLUGIN_PATH`), and `tvl --plugin PATH`. Only libraries the user names
//! are loaded, and only when asked: `--plugin PATH` loads that library,
//! `--plugins` lets the file's `plugin` statements load theirs, `--no-plugins`
//! loads none whatever else is given.
//!
//! A library runs in this process by default. With `--isolate-plugins` it is
//! loaded by a worker — this same executable re-run as `tvl __plugin-worker
//! LIB` — that answers stiffness requests over pipes, so a plugin that
//! crashes or calls `exit` ends the worker, which becomes a diagnostic.

use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use tvl_parser::ir::{ExternalStiffness, RawStiffness};
use tvl_parser::registry::{Bound, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Typical};
use tvl_parser::render::escape_controls;
use tvl_parser::units::Dimension;
use tvl_parser::{PluginHost, Registry};
use tvl_plugin::abi;
use tvl_plugin::host::{self, KindInfo, LoadedPlugin, ParamInfo, TypicalRange};

/// Evaluate plugin kinds in a worker process (`--isolate-plugins`).
static ISOLATE: AtomicBool = AtomicBool::new(false);

/// From now on, libraries are loaded by a worker process, not in this one.
pub fn isolate() {
    ISOLATE.store(true, Ordering::SeqCst);
}

/// What the host knows of a plugin kind, wherever its code runs.
#[derive(Debug, Clone)]
struct KindMeta {
    plugin: String,
    name: String,
    doc: String,
    params: Vec<ParamInfo>,
    has_thickness: bool,
}

impl KindMeta {
    fn of(k: &KindInfo) -> Self {
        KindMeta {
            plugin: k.plugin.clone(),
            name: k.name.clone(),
            doc: k.doc.clone(),
            params: k.params.clone(),
            has_thickness: k.has_thickness,
        }
    }
}

/// A plugin kind loaded in this process, as the solver sees it.
#[derive(Debug)]
struct PluginKind(KindInfo);

impl ExternalStiffness for PluginKind {
    fn plugin_name(&self) -> &str {
        &self.0.plugin
    }
    fn kind_name(&self) -> &str {
        &self.0.name
    }
    fn stiffness(&self, values: &[f64], omega: f64, area: f64, depth: f64) -> Result<RawStiffness, String> {
        let k =
            self.0.stiffness(values, omega, area, depth).map_err(|e| escape_controls(&e.to_string()).into_owned())?;
        Ok([[k[0].0, k[0].1], [k[1].0, k[1].1], [k[2].0, k[2].1], [k[3].0, k[3].1]])
    }
}

/// The schema of a plugin kind, so its parameters get exactly the checks of
/// built-in kinds. A dimensionless parameter is a ratio: a bare number, or `%`.
fn schema(kind: &KindMeta, stiffness: Arc<dyn ExternalStiffness>) -> KindSchema {
    let params = kind
        .params
        .iter()
        .map(|p| {
            let d = p.dimension;
            let dim = Dimension { mass: d.mass, length: d.length, time: d.time, angle: 0, ratio: 0 };
            let ty = if p.integer {
                ParamType::Integer
            } else if dim == Dimension::NONE {
                ParamType::Quantity(Dimension::RATIO)
            } else {
                ParamType::Quantity(dim)
            };
            let shown = match &ty {
                ParamType::Quantity(d) => *d,
                _ => Dimension::NONE,
            };
            ParamSchema {
                name: p.name.clone(),
                ty,
                default: p.default,
                min: p.min.is_finite().then_some(Bound { value: p.min, inclusive: !p.min_exclusive }),
                max: p.max.is_finite().then_some(Bound { value: p.max, inclusive: !p.max_exclusive }),
                caution: None,
                typical: p.typical.as_ref().map(|t| typical(t, shown, &kind.plugin)),
                doc: if p.doc.is_empty() { p.name.clone() } else { p.doc.clone() },
            }
        })
        .collect();
    KindSchema {
        name: kind.name.clone(),
        doc: if kind.doc.is_empty() {
            format!("a component kind of plugin `{}`", kind.plugin)
        } else {
            kind.doc.clone()
        },
        reference: Some(format!("plugin `{}`", kind.plugin)),
        params,
        alternatives: Vec::new(),
        has_thickness: kind.has_thickness,
        needs_spread: NeedsSpread::Never,
        origin: Origin::Plugin { plugin: kind.plugin.clone(), stiffness },
    }
}

/// A library loaded once: its name, version and kinds, each with the code
/// that computes it (in this process or in a worker).
#[derive(Clone)]
struct Library {
    name: String,
    version: String,
    kinds: Vec<(KindMeta, Arc<dyn ExternalStiffness>)>,
}

impl Library {
    fn in_process(plugin: LoadedPlugin) -> Self {
        let kinds = plugin
            .kinds
            .into_iter()
            .map(|k| (KindMeta::of(&k), Arc::new(PluginKind(k)) as Arc<dyn ExternalStiffness>))
            .collect();
        Library { name: plugin.name, version: plugin.version, kinds }
    }
}

/// A plugin's typical range as the registry holds it: shown in its unit
/// when that is a unit tvl reads of the parameter's dimension, else in SI.
fn typical(t: &tvl_plugin::host::TypicalRange, dim: Dimension, plugin: &str) -> Typical {
    let unit = tvl_parser::units::parse_unit(&t.unit).ok().filter(|u| u.dim == dim);
    Typical {
        lo: t.min,
        hi: t.max,
        unit: if unit.is_some() { t.unit.clone() } else { dim.si_unit() },
        factor: unit.map_or(1.0, |u| u.to_si(1.0)),
        source: if t.source.is_empty() { format!("the plugin `{plugin}`") } else { t.source.clone() },
    }
}

/// The libraries loaded so far in this process, by canonical path. A library
/// is never unloaded, so a second `dlopen` of the same path would return the
/// same code: reuse what was read (an editor checks a file at every change).
static LOADED: Mutex<Vec<(PathBuf, Library)>> = Mutex::new(Vec::new());

/// Why `path` cannot be a shared library, when it exists but is not a regular
/// file: a folder, a named pipe (which `dlopen` would wait on forever), a
/// device or a socket.
pub fn not_a_library(path: &Path) -> Option<&'static str> {
    let meta = std::fs::metadata(path).ok()?;
    if meta.is_file() {
        return None;
    }
    if meta.is_dir() {
        return Some("it is a folder, not a shared library");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return Some("it is a named pipe (FIFO), not a shared library");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("it is a device, not a shared library");
        }
        if t.is_socket() {
            return Some("it is a socket, not a shared library");
        }
    }
    Some("it is not a regular file, so not a shared library")
}

/// The names a plugin kind may not take: the built-in kinds and the statement
/// keywords (documented in docs/plugins.md and the C header).
fn reserved() -> Vec<&'static str> {
    let mut reserved = tvl_parser::registry::builtin_kinds();
    reserved.extend(tvl_parser::syntax::KEYWORDS);
    reserved
}

/// Load one library and add its kinds to `registry`. A library whose kinds
/// `registry` already has from it (named by `--plugin` and by a `plugin`
/// statement, or by two statements) is not added again; a kind that another
/// library already defines is an error that names that library.
pub fn load_into(path: &Path, registry: &mut Registry, verbose: bool) -> Result<Vec<String>, String> {
    if let Some(why) = not_a_library(path) {
        return Err(why.to_owned());
    }
    let shown = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let cached =
        LOADED.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(p, _)| *p == shown).map(|(_, l)| l.clone());
    let plugin = match cached {
        Some(plugin) => {
            let from_it = |k: &KindMeta| matches!(registry.get(&k.name).map(|s| &s.origin), Some(Origin::Plugin { plugin: p, .. }) if *p == plugin.name);
            if plugin.kinds.iter().all(|(k, _)| from_it(k)) {
                if verbose {
                    eprintln!(
                        "tvl: plugin `{}` from {} is already loaded",
                        escape_controls(&plugin.name),
                        shown.display()
                    );
                }
                return Ok(plugin.kinds.iter().map(|(k, _)| k.name.clone()).collect());
            }
            plugin
        }
        None => {
            let plugin = if ISOLATE.load(Ordering::SeqCst) {
                worker::spawn(&shown)?
            } else {
                Library::in_process(
                    host::load(path, &reserved()).map_err(|e| escape_controls(&e.to_string()).into_owned())?,
                )
            };
            LOADED.lock().unwrap_or_else(|e| e.into_inner()).push((shown.clone(), plugin.clone()));
            plugin
        }
    };
    // Two libraries defining one kind: say which one came first.
    for (k, _) in &plugin.kinds {
        if let Some(existing) = registry.get(&k.name) {
            let by = match &existing.origin {
                Origin::Plugin { plugin, .. } => format!("plugin `{}`", escape_controls(plugin)),
                _ => "a kind already known".to_owned(),
            };
            return Err(format!(
                "kind `{}` of plugin `{}` is already defined by {by}, already loaded from another library: \
                 two plugins cannot define the same kind (load only one of them)",
                k.name,
                escape_controls(&plugin.name)
            ));
        }
    }
    let mut names = Vec::new();
    for (kind, code) in &plugin.kinds {
        registry.add(schema(kind, code.clone()))?;
        names.push(kind.name.clone());
    }
    if verbose {
        eprintln!(
            "tvl: loaded plugin `{}` {} from {}{} (kinds: {})",
            escape_controls(&plugin.name),
            escape_controls(&plugin.version),
            shown.display(),
            if ISOLATE.load(Ordering::SeqCst) { " in a worker process" } else { "" },
            names.join(", ")
        );
    }
    Ok(names)
}

/// The host for the `plugin` statements of one file.
pub struct FileHost {
    /// The folder of the .tvl file: relative paths start here.
    pub base: PathBuf,
    pub verbose: bool,
}

impl FileHost {
    /// Where a `plugin "path"` statement's library is: relative to the file,
    /// else in each folder of `TVL_PLUGIN_PATH`. A name without extension also
    /// tries the platform's library naming (`libNAME.so`). The first entry
    /// that exists is the library; one that is not a regular file (a folder, a
    /// FIFO, a device) is an error that says what it is.
    fn resolve(&self, written: &str) -> Result<PathBuf, String> {
        let p = Path::new(written);
        let mut candidates = Vec::new();
        let mut push_named = |dir: &Path| {
            candidates.push(dir.join(p));
            if p.extension().is_none() {
                if let Some(name) = p.file_name().and_then(|n| n.to_str()) {
                    let parent = p.parent().unwrap_or(Path::new(""));
                    let lib = format!("{}{name}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
                    candidates.push(dir.join(parent).join(lib));
                }
            }
        };
        if p.is_absolute() {
            push_named(Path::new("/"));
        } else {
            push_named(&self.base);
            if let Some(paths) = std::env::var_os("TVL_PLUGIN_PATH") {
                for dir in std::env::split_paths(&paths) {
                    if !dir.as_os_str().is_empty() {
                        push_named(&dir);
                    }
                }
            }
        }
        if let Some(found) = candidates.iter().find(|c| std::fs::metadata(c).is_ok_and(|m| m.is_file())) {
            return Ok(found.clone());
        }
        if let Some((c, why)) = candidates.iter().find_map(|c| not_a_library(c).map(|why| (c, why))) {
            return Err(format!("`{}`: {why}", c.display()));
        }
        let tried: Vec<String> = candidates.iter().map(|c| c.display().to_string()).collect();
        Err(format!("no such file (looked at {})", tried.join(", ")))
    }
}

impl PluginHost for FileHost {
    fn load(&mut self, path: &str, registry: &mut Registry) -> Result<Vec<String>, String> {
        let resolved = self.resolve(path)?;
        load_into(&resolved, registry, self.verbose)
    }
}

/// The plugin worker: a child process that loads one library and computes
/// its kinds' stiffness on request, so that the plugin's crash or `exit` ends
/// only the worker.
///
/// The protocol, little-endian over the worker's stdin and stdout: the worker
/// first sends a status byte — 0 and the plugin (name, version, kinds with
/// their parameters), or 1 and a message; then, per request (kind index `u32`,
/// value count `u32`, the values, ω, area and depth as `f64`), a status byte —
/// 0 and the 8 `f64` of K11, K12, K21, K22, or 1 and a message. A string is a
/// `u32` length and UTF-8 bytes.
pub mod worker {
    use super::*;

    /// The hidden subcommand that runs a worker.
    pub const SUBCOMMAND: &str = "__plugin-worker";

    /// Longest string or list the host accepts from a worker (the plugin's
    /// own limits are far below).
    const MAX_LEN: u32 = 1 << 20;

    fn put_u32(w: &mut dyn Write, v: u32) -> io::Result<()> {
        w.write_all(&v.to_le_bytes())
    }
    fn put_f64(w: &mut dyn Write, v: f64) -> io::Result<()> {
        w.write_all(&v.to_le_bytes())
    }
    fn put_str(w: &mut dyn Write, s: &str) -> io::Result<()> {
        put_u32(w, s.len() as u32)?;
        w.write_all(s.as_bytes())
    }
    fn get_u8(r: &mut dyn Read) -> io::Result<u8> {
        let mut b = [0; 1];
        r.read_exact(&mut b)?;
        Ok(b[0])
    }
    fn get_u32(r: &mut dyn Read) -> io::Result<u32> {
        let mut b = [0; 4];
        r.read_exact(&mut b)?;
        Ok(u32::from_le_bytes(b))
    }
    fn get_i8(r: &mut dyn Read) -> io::Result<i8> {
        Ok(get_u8(r)? as i8)
    }
    fn get_f64(r: &mut dyn Read) -> io::Result<f64> {
        let mut b = [0; 8];
        r.read_exact(&mut b)?;
        Ok(f64::from_le_bytes(b))
    }
    fn get_len(r: &mut dyn Read) -> io::Result<usize> {
        let n = get_u32(r)?;
        if n > MAX_LEN {
            return Err(io::Error::new(io::ErrorKind::InvalidData, format!("a length of {n} from the worker")));
        }
        Ok(n as usize)
    }
    fn get_str(r: &mut dyn Read) -> io::Result<String> {
        let n = get_len(r)?;
        let mut b = vec![0; n];
        r.read_exact(&mut b)?;
        String::from_utf8(b).map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "a string not UTF-8"))
    }

    fn put_plugin(w: &mut dyn Write, p: &LoadedPlugin) -> io::Result<()> {
        put_str(w, &p.name)?;
        put_str(w, &p.version)?;
        put_u32(w, p.kinds.len() as u32)?;
        for k in &p.kinds {
            put_str(w, &k.name)?;
            put_str(w, &k.doc)?;
            w.write_all(&[k.has_thickness as u8])?;
            put_u32(w, k.params.len() as u32)?;
            for q in &k.params {
                put_str(w, &q.name)?;
                put_str(w, &q.doc)?;
                let d = q.dimension;
                w.write_all(&[d.mass as u8, d.length as u8, d.time as u8])?;
                w.write_all(&[
                    q.default.is_some() as u8,
                    q.min_exclusive as u8,
                    q.max_exclusive as u8,
                    q.integer as u8,
                ])?;
                put_f64(w, q.default.unwrap_or(0.0))?;
                put_f64(w, q.min)?;
                put_f64(w, q.max)?;
                match &q.typical {
                    None => w.write_all(&[0])?,
                    Some(t) => {
                        w.write_all(&[1])?;
                        put_f64(w, t.min)?;
                        put_f64(w, t.max)?;
                        put_str(w, &t.unit)?;
                        put_str(w, &t.source)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// A plugin as a worker describes it: name, version, kinds.
    type Described = (String, String, Vec<KindMeta>);

    fn get_plugin(r: &mut dyn Read) -> io::Result<Described> {
        let name = get_str(r)?;
        let version = get_str(r)?;
        let n = get_len(r)?;
        let mut kinds = Vec::new();
        for _ in 0..n {
            let kname = get_str(r)?;
            let doc = get_str(r)?;
            let has_thickness = get_u8(r)? != 0;
            let m = get_len(r)?;
            let mut params = Vec::new();
            for _ in 0..m {
                let pname = get_str(r)?;
                let pdoc = get_str(r)?;
                let dimension = abi::Dimension::new(get_i8(r)?, get_i8(r)?, get_i8(r)?);
                let (has_default, min_exclusive, max_exclusive, integer) =
                    (get_u8(r)? != 0, get_u8(r)? != 0, get_u8(r)? != 0, get_u8(r)? != 0);
                let default = get_f64(r)?;
                let (min, max) = (get_f64(r)?, get_f64(r)?);
                let typical = if get_u8(r)? != 0 {
                    let (min, max) = (get_f64(r)?, get_f64(r)?);
                    Some(TypicalRange { min, max, unit: get_str(r)?, source: get_str(r)? })
                } else {
                    None
                };
                params.push(ParamInfo {
                    name: pname,
                    doc: pdoc,
                    dimension,
                    default: has_default.then_some(default),
                    min,
                    max,
                    min_exclusive,
                    max_exclusive,
                    integer,
                    typical,
                });
            }
            kinds.push(KindMeta { plugin: name.clone(), name: kname, doc, params, has_thickness });
        }
        Ok((name, version, kinds))
    }

    /// The worker's side: load `path`, describe it, answer until stdin ends.
    /// The exit status is 0 when the host closed the pipe, 1 otherwise.
    pub fn serve(path: &Path) -> u8 {
        let (input, output) = match protocol_pipes() {
            Ok(pipes) => pipes,
            Err(e) => {
                eprintln!("tvl: plugin worker: {e}");
                return 1;
            }
        };
        let mut out = BufWriter::new(output);
        let mut input = BufReader::new(input);
        let plugin = match host::load(path, &reserved()) {
            Ok(p) => p,
            Err(e) => {
                let _ = out.write_all(&[1]).and_then(|_| put_str(&mut out, &e.to_string())).and_then(|_| out.flush());
                return 1;
            }
        };
        if out.write_all(&[0]).and_then(|_| put_plugin(&mut out, &plugin)).and_then(|_| out.flush()).is_err() {
            return 1;
        }
        let mut values = Vec::new();
        loop {
            let kind = match get_u32(&mut input) {
                Ok(k) => k as usize,
                Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return 0,
                Err(_) => return 1,
            };
            let answer = (|| -> io::Result<()> {
                let n = get_len(&mut input)?;
                values.clear();
                for _ in 0..n {
                    values.push(get_f64(&mut input)?);
                }
                let (omega, area, depth) = (get_f64(&mut input)?, get_f64(&mut input)?, get_f64(&mut input)?);
                let result = match plugin.kinds.get(kind) {
                    Some(k) => k.stiffness(&values, omega, area, depth).map_err(|e| e.to_string()),
                    None => Err(format!("no kind number {kind}")),
                };
                match result {
                    Ok(k) => {
                        out.write_all(&[0])?;
                        for (re, im) in k {
                            put_f64(&mut out, re)?;
                            put_f64(&mut out, im)?;
                        }
                    }
                    Err(msg) => {
                        out.write_all(&[1])?;
                        put_str(&mut out, &msg)?;
                    }
                }
                out.flush()
            })();
            if answer.is_err() {
                return 1;
            }
        }
    }

    /// The worker's ends of the protocol: its original standard input and
    /// output, moved to new descriptors, while descriptors 0 and 1 become
    /// `/dev/null` and standard error — so a plugin that prints (or reads)
    /// cannot corrupt the protocol with its own bytes.
    #[cfg(unix)]
    fn protocol_pipes() -> io::Result<(std::fs::File, std::fs::File)> {
        use std::os::fd::FromRawFd;
        // SAFETY: dup and dup2 on the process's own standard descriptors; the
        // new descriptors are owned by the returned files alone.
        unsafe {
            let input = libc::dup(0);
            let output = libc::dup(1);
            if input < 0 || output < 0 {
                return Err(io::Error::last_os_error());
            }
            let null = std::fs::File::open("/dev/null")?;
            use std::os::fd::AsRawFd;
            if libc::dup2(null.as_raw_fd(), 0) < 0 || libc::dup2(2, 1) < 0 {
                return Err(io::Error::last_os_error());
            }
            for fd in [input, output] {
                libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC);
            }
            Ok((std::fs::File::from_raw_fd(input), std::fs::File::from_raw_fd(output)))
        }
    }

    /// Elsewhere the protocol uses standard input and output as they are (a
    /// plugin that prints to standard output breaks the protocol, which the
    /// host then reports as a failed worker).
    #[cfg(not(unix))]
    fn protocol_pipes() -> io::Result<(io::Stdin, io::Stdout)> {
        Ok((io::stdin(), io::stdout()))
    }

    /// The host's end of one worker.
    struct Pipe {
        child: Child,
        stdin: BufWriter<ChildStdin>,
        stdout: BufReader<ChildStdout>,
        /// Set once the worker is gone: why, for every later request.
        dead: Option<String>,
    }

    /// One worker process, shared by the kinds of its library; requests from
    /// several threads take turns.
    #[derive(Debug)]
    struct Worker {
        pipe: Mutex<Pipe>,
    }

    impl std::fmt::Debug for Pipe {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "worker {}", self.child.id())
        }
    }

    impl Pipe {
        /// Why the worker is gone, after a failed read or write.
        fn ended(&mut self, during: &str) -> String {
            let status = match self.child.try_wait() {
                Ok(Some(s)) => s,
                _ => {
                    let _ = self.child.kill();
                    match self.child.wait() {
                        Ok(s) => s,
                        Err(e) => return format!("the plugin worker process failed {during}: {e}"),
                    }
                }
            };
            format!(
                "the plugin worker process ended ({status}) {during}: the plugin crashed or called exit \
                 (run without --isolate-plugins to see it fail in tvl itself)"
            )
        }
    }

    impl Worker {
        fn call(&self, kind: u32, values: &[f64], omega: f64, area: f64, depth: f64) -> Result<RawStiffness, String> {
            let mut pipe = self.pipe.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(why) = &pipe.dead {
                return Err(why.clone());
            }
            let sent = (|| -> io::Result<()> {
                put_u32(&mut pipe.stdin, kind)?;
                put_u32(&mut pipe.stdin, values.len() as u32)?;
                for &v in values {
                    put_f64(&mut pipe.stdin, v)?;
                }
                put_f64(&mut pipe.stdin, omega)?;
                put_f64(&mut pipe.stdin, area)?;
                put_f64(&mut pipe.stdin, depth)?;
                pipe.stdin.flush()
            })();
            let answer = sent.and_then(|()| -> io::Result<Result<RawStiffness, String>> {
                match get_u8(&mut pipe.stdout)? {
                    0 => {
                        let mut k = [[0.0; 2]; 4];
                        for entry in &mut k {
                            *entry = [get_f64(&mut pipe.stdout)?, get_f64(&mut pipe.stdout)?];
                        }
                        Ok(Ok(k))
                    }
                    _ => Ok(Err(escape_controls(&get_str(&mut pipe.stdout)?).into_owned())),
                }
            });
            match answer {
                Ok(result) => result,
                Err(_) => {
                    let why = pipe.ended("while computing a stiffness");
                    pipe.dead = Some(why.clone());
                    Err(why)
                }
            }
        }
    }

    /// A plugin kind computed by a worker.
    #[derive(Debug)]
    struct RemoteKind {
        plugin: String,
        name: String,
        index: u32,
        worker: Arc<Worker>,
    }

    impl ExternalStiffness for RemoteKind {
        fn plugin_name(&self) -> &str {
            &self.plugin
        }
        fn kind_name(&self) -> &str {
            &self.name
        }
        fn stiffness(&self, values: &[f64], omega: f64, area: f64, depth: f64) -> Result<RawStiffness, String> {
            self.worker.call(self.index, values, omega, area, depth)
        }
    }

    /// Start a worker for the library at `path` and read what it declares.
    pub(super) fn spawn(path: &Path) -> Result<Library, String> {
        let exe = std::env::current_exe().map_err(|e| format!("cannot start a plugin worker: {e}"))?;
        let mut child = std::process::Command::new(exe)
            .arg(SUBCOMMAND)
            .arg(path)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("cannot start a plugin worker: {e}"))?;
        let stdin = BufWriter::new(child.stdin.take().expect("piped"));
        let stdout = BufReader::new(child.stdout.take().expect("piped"));
        let mut pipe = Pipe { child, stdin, stdout, dead: None };
        let first = (|| -> io::Result<Result<Described, String>> {
            match get_u8(&mut pipe.stdout)? {
                0 => Ok(Ok(get_plugin(&mut pipe.stdout)?)),
                _ => Ok(Err(get_str(&mut pipe.stdout)?)),
            }
        })();
        let (name, version, metas) = match first {
            Ok(Ok(described)) => described,
            Ok(Err(msg)) => {
                let _ = pipe.child.wait();
                return Err(escape_controls(&msg).into_owned());
            }
            Err(_) => return Err(pipe.ended("while loading the library")),
        };
        let worker = Arc::new(Worker { pipe: Mutex::new(pipe) });
        let kinds = metas
            .into_iter()
            .enumerate()
            .map(|(i, meta)| {
                let code = RemoteKind {
                    plugin: meta.plugin.clone(),
                    name: meta.name.clone(),
                    index: i as u32,
                    worker: worker.clone(),
                };
                (meta, Arc::new(code) as Arc<dyn ExternalStiffness>)
            })
            .collect();
        Ok(Library { name, version, kinds })
    }
}
