//! `tvl._tvl`: the extension module under the Python package `tvl`
//! (the modules of python/tvl/ hold the Pythonic layer: `load`, `Model`,
//! `Result`, pandas, matplotlib). Nothing here parses or computes physics:
//! files are checked by `tvl-parser`, solved by `tvl-solver`, and the JSON,
//! the design search and the damping curve are those of the `tvl` command
//! (`tvl_cli::solve::json`, `tvl_cli::optimize`, `tvl_cli::damping`).
//!
//! Every read of the checked model's internals is in [`model_view`]; new
//! values are written into the text by [`edit`]; long work releases the GIL
//! and stays interruptible through [`interrupt`].

mod edit;
mod interrupt;
mod model_view;

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use numpy::ndarray::ArrayView1;
use numpy::{Complex64, Element, PyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use tvl_cli::files::Source;
use tvl_parser::ir::Model;
use tvl_parser::render::{self, Style};
use tvl_parser::{Diagnostic, Plugins, Registry};
use tvl_solver::{ModelSolution, SweepSolution};

pyo3::create_exception!(
    _tvl,
    ReadFailed,
    pyo3::exceptions::PyRuntimeError,
    "A file that could not be read: (kind, message, diagnostic)."
);
pyo3::create_exception!(
    _tvl,
    SolveFailed,
    pyo3::exceptions::PyRuntimeError,
    "A solve that failed: (message, diagnostics)."
);

/// Why a file's plugin statements are not loaded: the package runs no plugin code.
const NO_PLUGINS: &str = "the Python package runs no plugin code";

/// Diagnostics rendered for `str(ModelError)`: no colour, Unicode frame.
const STYLE: Style = Style { color: false, unicode: true, width: 100 };

/// A checked model, with the folders its file may read data from.
struct Loaded {
    allowed: Vec<PathBuf>,
    origin: Origin,
    /// The layer stiffnesses of the model's family: the file as loaded and
    /// every model `with_values` derives from it share one cache, so that a
    /// variant's solve recomputes only the layers it changed (the results
    /// are the same with or without it, see `tvl_solver::StampCache`).
    cache: Arc<tvl_solver::StampCache>,
}

/// Where a checked model comes from.
#[allow(clippy::large_enum_variant)] // one per model, behind an `Arc`: boxing buys nothing
enum Origin {
    /// A file's text, checked.
    Text(Source),
    /// New numbers put into the model of a checked file (`base`, always of
    /// `Origin::Text`) by [`tvl_parser::check::revalue`]: the model of `text`
    /// (the file with `values` written in, as [`edit`] writes them), whose
    /// check has no diagnostic. That check is run only when its syntax tree
    /// or spans are asked for ([`Loaded::src`]).
    Revalued { base: Arc<Loaded>, values: Vec<(String, f64)>, model: Model, text: String, src: OnceLock<Source> },
}

impl Loaded {
    /// The checked text: for a revalued model, its text checked now (once).
    fn src(&self) -> &Source {
        match &self.origin {
            Origin::Text(s) => s,
            Origin::Revalued { base, text, src, .. } => src.get_or_init(|| {
                let b = base.src();
                check_loaded(b.name.clone(), text.as_bytes(), b.dir.clone(), self.allowed.clone(), None).into_source()
            }),
        }
    }
    /// The source the file's name, folder and registry come from.
    fn file(&self) -> &Source {
        match &self.origin {
            Origin::Text(s) => s,
            Origin::Revalued { base, .. } => base.file(),
        }
    }
    fn name(&self) -> &str {
        &self.file().name
    }
    fn dir(&self) -> &Path {
        &self.file().dir
    }
    fn registry(&self) -> &Registry {
        &self.file().checked.registry
    }
    fn text(&self) -> &str {
        match &self.origin {
            Origin::Text(s) => &s.text,
            Origin::Revalued { text, .. } => text,
        }
    }
    /// The model, when the file has no errors.
    fn model(&self) -> Option<&Model> {
        match &self.origin {
            Origin::Text(s) => s.checked.model.as_ref(),
            Origin::Revalued { model, .. } => Some(model),
        }
    }
    /// Errors and warnings (a revalued model has none).
    fn diagnostics(&self) -> &[Diagnostic] {
        match &self.origin {
            Origin::Text(s) => &s.checked.diagnostics,
            Origin::Revalued { .. } => &[],
        }
    }
    fn into_source(self) -> Source {
        match self.origin {
            Origin::Text(s) => s,
            Origin::Revalued { .. } => unreachable!("check_loaded makes a checked text"),
        }
    }

    /// `values` put into this model without checking a text, when
    /// [`tvl_parser::check::revalue`] can: numbers only, each replacing a
    /// quantity written in a component statement (see there). The values of a
    /// revalued model are put in with its own, into its base.
    fn revalued(self: &Arc<Self>, values: &[(String, edit::NewValue)]) -> Option<Loaded> {
        let (base, mut merged) = match &self.origin {
            Origin::Text(_) => (self.clone(), Vec::new()),
            Origin::Revalued { base, values, .. } => (base.clone(), values.clone()),
        };
        for (key, value) in values {
            let edit::NewValue::Number(x) = value else { return None };
            match merged.iter_mut().find(|(k, _)| k == key) {
                Some(e) => e.1 = *x,
                None => merged.push((key.clone(), *x)),
            }
        }
        let Origin::Text(src) = &base.origin else { return None };
        let mut new = Vec::with_capacity(merged.len());
        for (key, x) in &merged {
            let mut parts = key.split('.');
            let (Some(track), Some(component), Some(param), None) =
                (parts.next(), parts.next(), parts.next(), parts.next())
            else {
                return None;
            };
            new.push(tvl_parser::check::NewValue { track, component, param, value: *x });
        }
        let model = tvl_parser::check::revalue(&src.checked, &new)?;
        let numbers: Vec<(String, edit::NewValue)> =
            merged.iter().map(|(k, x)| (k.clone(), edit::NewValue::Number(*x))).collect();
        let text = edit::with_values(&src.text, &src.checked.tree, &src.checked.registry, &numbers).ok()?;
        Some(Loaded {
            allowed: base.allowed.clone(),
            cache: base.cache.clone(),
            origin: Origin::Revalued { base, values: merged, model, text, src: OnceLock::new() },
        })
    }
}

/// The folders of `allow_paths`, canonical; each must be a folder.
fn canonical_folders(dirs: &[PathBuf]) -> PyResult<Vec<PathBuf>> {
    dirs.iter()
        .map(|d| match std::fs::canonicalize(d) {
            Ok(c) if c.is_dir() => Ok(c),
            Ok(_) => Err(PyValueError::new_err(format!("allow_paths: `{}` is not a folder", d.display()))),
            Err(e) => Err(PyValueError::new_err(format!("allow_paths: `{}`: {e}", d.display()))),
        })
        .collect()
}

/// The built-in kinds, built once (a check of a small file costs less than
/// building the registry).
fn registry() -> &'static Registry {
    static REGISTRY: std::sync::OnceLock<Registry> = std::sync::OnceLock::new();
    REGISTRY.get_or_init(Registry::builtin)
}

/// Below this many element-frequencies a solve runs on the calling thread
/// alone (about a millisecond): starting threads would cost more than it.
const SMALL_WORK: f64 = 2.0e5;

/// `family`: the cache of the model this one is derived from (a new one when `None`).
fn check_loaded(
    name: String,
    bytes: &[u8],
    dir: PathBuf,
    allowed: Vec<PathBuf>,
    family: Option<Arc<tvl_solver::StampCache>>,
) -> Loaded {
    let (text, checked) =
        tvl_parser::check_bytes_with(bytes, registry(), Plugins::Skip { reason: NO_PLUGINS }, Some(&dir), &allowed);
    Loaded { origin: Origin::Text(Source { name, text, checked, dir }), allowed, cache: family.unwrap_or_default() }
}

/// Check `text`, named `name` in diagnostics, whose `file="…"` data is read
/// relative to `dir` (the current folder when `None`).
#[pyfunction]
#[pyo3(signature = (text, name, dir=None, allow_paths=Vec::new()))]
fn check_text(text: &str, name: &str, dir: Option<PathBuf>, allow_paths: Vec<PathBuf>) -> PyResult<Checked> {
    let allowed = canonical_folders(&allow_paths)?;
    let dir = dir.filter(|d| !d.as_os_str().is_empty()).unwrap_or_else(|| PathBuf::from("."));
    let name = render::escape_controls(name).into_owned();
    Ok(Checked { inner: Arc::new(check_loaded(name, text.as_bytes(), dir, allowed, None)) })
}

/// Read and check a file as `tvl check` does (at most 12 MB, a regular file).
#[pyfunction]
#[pyo3(signature = (path, allow_paths=Vec::new()))]
fn check_file(py: Python<'_>, path: PathBuf, allow_paths: Vec<PathBuf>) -> PyResult<Checked> {
    let allowed = canonical_folders(&allow_paths)?;
    let name = render::escape_controls(&path.display().to_string()).into_owned();
    let bytes = match tvl_cli::files::read_input(&path) {
        Ok(b) => b,
        Err(e) => return Err(read_failed(py, &path, &name, &e)),
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    Ok(Checked { inner: Arc::new(check_loaded(name, &bytes, dir, allowed, None)) })
}

/// `ReadFailed(kind, message, diagnostic)`: the message and the `tvl::io`
/// diagnostic of `tvl check` for a file that cannot be read.
fn read_failed(py: Python<'_>, path: &Path, name: &str, e: &std::io::Error) -> PyErr {
    let msg = format!("cannot read `{name}`: {}", tvl_cli::files::io_reason(e));
    let kind = match e.kind() {
        std::io::ErrorKind::NotFound => "not_found",
        std::io::ErrorKind::PermissionDenied => "permission",
        _ => "other",
    };
    let j = tvl_cli::check::io_diagnostic(path, &msg);
    let d = PyDict::new(py);
    let filled = (|| -> PyResult<()> {
        d.set_item("code", &j.code)?;
        d.set_item("severity", "error")?;
        d.set_item("message", &j.message)?;
        d.set_item("file", &j.file)?;
        d.set_item("line", j.line)?;
        d.set_item("column", j.column)?;
        d.set_item("offset", j.span.offset)?;
        d.set_item("length", j.span.length)?;
        d.set_item("help", &j.help)?;
        d.set_item("rendered", format!("{}: {msg}\n", j.code))?;
        Ok(())
    })();
    match filled {
        Ok(()) => ReadFailed::new_err((kind, msg, d.unbind())),
        Err(e) => e,
    }
}

/// Diagnostics as dicts: the fields of `tvl check --format json`, and
/// `rendered`, the text `tvl check` prints.
fn diagnostics_list<'py>(
    py: Python<'py>,
    diags: &[Diagnostic],
    name: &str,
    text: &str,
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    if diags.is_empty() {
        // No line index of the text to build.
        return Ok(list);
    }
    for (d, j) in diags.iter().zip(render::json_all(diags, name, text)) {
        let x = PyDict::new(py);
        x.set_item("code", &j.code)?;
        x.set_item("severity", if d.is_error() { "error" } else { "warning" })?;
        x.set_item("message", &j.message)?;
        x.set_item("file", &j.file)?;
        x.set_item("line", j.line)?;
        x.set_item("column", j.column)?;
        x.set_item("offset", j.span.offset)?;
        x.set_item("length", j.span.length)?;
        x.set_item("help", &j.help)?;
        x.set_item("rendered", render::human(d, name, text, STYLE))?;
        list.append(x)?;
    }
    Ok(list)
}

fn value_to_py<'py>(py: Python<'py>, v: &model_view::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        model_view::Value::Number(x) => x.into_pyobject(py)?.into_any(),
        model_view::Value::Integer(n) => n.into_pyobject(py)?.into_any(),
        model_view::Value::Word(w) => w.into_pyobject(py)?.into_any(),
        model_view::Value::List(l) => PyArray1::from_slice(py, l).into_any(),
    })
}

/// A checked file: the model when it has no errors, and its diagnostics.
#[pyclass(frozen, module = "tvl._tvl")]
struct Checked {
    inner: Arc<Loaded>,
}

#[pymethods]
impl Checked {
    /// Whether the file checked into a model (no errors).
    #[getter]
    fn ok(&self) -> bool {
        self.inner.model().is_some()
    }
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }
    #[getter]
    fn text(&self) -> &str {
        self.inner.text()
    }
    #[getter]
    fn dir(&self) -> PathBuf {
        self.inner.dir().to_path_buf()
    }
    #[getter]
    fn allow_paths(&self) -> Vec<PathBuf> {
        self.inner.allowed.clone()
    }
    /// Every diagnostic, errors and warnings, in the order of `tvl check`.
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let l = &self.inner;
        diagnostics_list(py, l.diagnostics(), l.name(), l.text())
    }
    /// The tracks: names, nodes, components and their parameters in SI.
    fn tracks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        let Some(model) = self.inner.model() else { return Ok(list) };
        for t in model_view::tracks(model, self.inner.registry()) {
            let d = PyDict::new(py);
            d.set_item("name", &t.name)?;
            d.set_item("nodes", &t.nodes)?;
            let comps = PyList::empty(py);
            for c in &t.components {
                let cd = PyDict::new(py);
                cd.set_item("name", &c.name)?;
                cd.set_item("kind", &c.kind)?;
                cd.set_item("node", c.node)?;
                let params = PyDict::new(py);
                for (k, v) in &c.parameters {
                    params.set_item(k, value_to_py(py, v)?)?;
                }
                cd.set_item("parameters", params)?;
                comps.append(cd)?;
            }
            d.set_item("components", comps)?;
            d.set_item("loads", &t.loads)?;
            d.set_item("frequencies", PyArray1::from_vec(py, t.frequencies))?;
            d.set_item("cost_per_m", t.cost_per_m)?;
            list.append(d)?;
        }
        Ok(list)
    }
    /// `(track, reference)` of every comparison.
    fn comparisons(&self) -> Vec<(String, String)> {
        let Some(m) = self.inner.model() else { return Vec::new() };
        let name = |i: usize| m.tracks[i].name.clone();
        m.comparisons.iter().map(|c| (name(c.track), name(c.reference))).collect()
    }
    /// Whether the file has a `limit` statement.
    #[getter]
    fn has_limit(&self) -> bool {
        self.inner.model().is_some_and(|m| !m.limits.is_empty())
    }
    /// A new checked model with new values (`[(key, number or str)]`): the
    /// file's text with them written in, checked like a written file (a
    /// `ModelError` for a bad value). When `tvl_parser::check::revalue` can
    /// tell that text's model without checking it (numbers replacing
    /// quantities, no diagnostic), the model is made that way and the text
    /// is checked only if its syntax is asked for.
    fn with_values(&self, values: Vec<(String, Bound<'_, PyAny>)>) -> PyResult<Checked> {
        let mut v = Vec::with_capacity(values.len());
        for (key, value) in values {
            let nv = if let Ok(s) = value.extract::<String>() {
                edit::NewValue::Text(s)
            } else if value.is_instance_of::<pyo3::types::PyBool>() {
                return Err(PyValueError::new_err(format!("`{key}`: a value is a number or a str, not a bool")));
            } else if let Ok(x) = value.extract::<f64>() {
                edit::NewValue::Number(x)
            } else {
                return Err(PyValueError::new_err(format!(
                    "`{key}`: a value is a number (in SI) or a str such as \"40mm\", not {}",
                    value.get_type().name()?
                )));
            };
            v.push((key, nv));
        }
        if let Some(l) = self.inner.revalued(&v) {
            return Ok(Checked { inner: Arc::new(l) });
        }
        let s = self.inner.src();
        let text =
            edit::with_values(&s.text, &s.checked.tree, &s.checked.registry, &v).map_err(PyValueError::new_err)?;
        let family = Some(self.inner.cache.clone());
        let loaded = check_loaded(s.name.clone(), text.as_bytes(), s.dir.clone(), self.inner.allowed.clone(), family);
        Ok(Checked { inner: Arc::new(loaded) })
    }
    /// Whether this model was made by `revalue` (for the tests of both paths).
    #[getter]
    fn revalued(&self) -> bool {
        matches!(self.inner.origin, Origin::Revalued { .. })
    }
    /// The same model checked from its text (for the tests of both paths):
    /// a model made by `revalue` is checked from its text now.
    fn checked_from_text(&self) -> Checked {
        let s = self.inner.src();
        Checked {
            inner: Arc::new(Loaded {
                allowed: self.inner.allowed.clone(),
                cache: self.inner.cache.clone(),
                origin: Origin::Text(Source {
                    name: s.name.clone(),
                    text: s.text.clone(),
                    checked: s.checked.clone(),
                    dir: s.dir.clone(),
                }),
            }),
        }
    }
    /// Whether two checked models are equal (their IR, `==`).
    fn same_model(&self, other: &Checked) -> bool {
        self.inner.model() == other.inner.model()
    }
    /// Solve every track, comparison and sweep. `spectra=False`: band values
    /// only, streamed (memory independent of the grid). Raises `SolveFailed`.
    #[pyo3(signature = (spectra=true))]
    fn solve(&self, py: Python<'_>, spectra: bool) -> PyResult<Solution> {
        let loaded = self.inner.clone();
        let Some(model) = loaded.model() else {
            return Err(PyValueError::new_err("the file has errors: nothing to solve"));
        };
        let full = spectra || model_view::has_roughness(model);
        if full {
            use tvl_parser::budget;
            let values = budget::spectra_values(model);
            if values > budget::MAX_SPECTRA_VALUES {
                return Err(PyValueError::new_err(format!(
                    "{}: a solve with spectra keeps every node at every frequency: {} values, above the limit of {}; \
                     solve with spectra=False for the band values, or use fewer frequencies or sublayers",
                    loaded.name(),
                    budget::count(values),
                    budget::count(budget::MAX_SPECTRA_VALUES)
                )));
            }
        }
        // A small model (the usual one of a loop over `with_values`) is
        // solved on this thread, the GIL released: it takes about a
        // millisecond, less than starting threads. A large one runs on every
        // core, on a thread of its own, interruptible.
        let small = model.sweeps.is_empty() && model_view::work(model) < SMALL_WORK;
        let solve = move |loaded: &Loaded, options: tvl_solver::SolveOptions| {
            let model = loaded.model().expect("checked above");
            let sol = if full {
                tvl_solver::solve_model_with(model, options)
            } else {
                tvl_solver::solve_model_bands_in(model, options, Some(&loaded.cache))
            }?;
            let sweeps = if model.sweeps.is_empty() { Vec::new() } else { tvl_cli::sweeps::solve_all(model)? };
            Ok::<_, tvl_solver::SolveError>((sol, sweeps))
        };
        let solved = if small {
            let one = tvl_solver::SolveOptions::threads(1);
            let l = loaded.clone();
            py.detach(move || solve(&l, one))
        } else {
            let l = loaded.clone();
            interrupt::run(py, move || solve(&l, tvl_solver::SolveOptions::default()))?
        };
        match solved {
            Ok((sol, sweeps)) => Ok(Solution { loaded, sol, sweeps, spectra: full }),
            Err(e) => {
                let src = loaded.src();
                let d = tvl_cli::solve_error::diagnostic(&src.checked, &e);
                Err(solve_failed(py, src, &[d]))
            }
        }
    }
    /// `tvl optimize --format json` of this file.
    fn optimize(&self, py: Python<'_>) -> PyResult<String> {
        let loaded = self.inner.clone();
        let Some(model) = loaded.src().checked.model.as_ref() else {
            return Err(PyValueError::new_err("the file has errors: nothing to optimize"));
        };
        if model.limits.is_empty() {
            return Err(PyValueError::new_err(format!(
                "{}: optimize needs a `limit` statement (e.g. `limit 32dBA transfer=NAME`)",
                loaded.name()
            )));
        }
        let work = {
            let loaded = loaded.clone();
            move || {
                let src = loaded.src();
                let model = src.checked.model.as_ref().expect("checked above");
                tvl_cli::optimize::search(src, model, &|_, _| {})
            }
        };
        match interrupt::run(py, work)? {
            Ok(outcome) => Ok(tvl_cli::optimize::json(&outcome)),
            Err(tvl_cli::optimize::Failure::Refused(d)) => Err(solve_failed(py, loaded.src(), &[d])),
            Err(tvl_cli::optimize::Failure::Design { text, diagnostics }) => {
                let design = Source {
                    name: format!("{} (design)", loaded.name()),
                    text,
                    checked: loaded.src().checked.clone(),
                    dir: loaded.dir().to_path_buf(),
                };
                Err(solve_failed(py, &design, &diagnostics))
            }
        }
    }
}

/// `SolveFailed(message, diagnostics)`: the message is the rendered text.
fn solve_failed(py: Python<'_>, src: &Source, diags: &[Diagnostic]) -> PyErr {
    let rendered: String = diags.iter().map(|d| render::human(d, &src.name, &src.text, STYLE)).collect();
    match diagnostics_list(py, diags, &src.name, &src.text) {
        Ok(list) => SolveFailed::new_err((rendered, list.unbind())),
        Err(e) => e,
    }
}

/// A solved model: arrays are views of its memory (read-only; each keeps the
/// solution alive).
#[pyclass(frozen, weakref, module = "tvl._tvl")]
struct Solution {
    loaded: Arc<Loaded>,
    sol: ModelSolution,
    sweeps: Vec<SweepSolution>,
    spectra: bool,
}

/// A read-only NumPy view of `data`, which `owner` holds.
fn view<'py, T: Element>(owner: &Bound<'py, Solution>, data: &[T]) -> PyResult<Bound<'py, PyArray1<T>>> {
    let a = ArrayView1::from(data);
    // SAFETY: `data` lives in the frozen `Solution` that `owner` is, which is
    // never mutated; the array holds a reference to it, so the memory lives
    // as long as the array. The array is made read-only below.
    let arr = unsafe { PyArray1::borrow_from_array(&a, owner.clone().into_any()) };
    // SAFETY: the array was just made and nothing borrows it; clearing
    // WRITEABLE is what `setflags(write=False)` does, without the call.
    unsafe {
        use numpy::PyUntypedArrayMethods;
        (*numpy::npyffi::_PyArray_GET_ITEM_DATA(arr.as_array_ptr())).flags &=
            !numpy::npyffi::flags::NPY_ARRAY_WRITEABLE;
    }
    Ok(arr)
}

impl Solution {
    fn track(&self, t: usize) -> PyResult<&tvl_solver::TrackSolution> {
        self.sol.tracks.get(t).ok_or_else(|| PyValueError::new_err(format!("no track {t}")))
    }
}

#[pymethods]
impl Solution {
    /// Whether the per-frequency spectra are held (`spectra=True`).
    #[getter]
    fn spectra(&self) -> bool {
        self.spectra
    }
    fn track_names(&self) -> Vec<String> {
        self.sol.tracks.iter().map(|t| t.name.clone()).collect()
    }
    fn node_names(&self, t: usize) -> PyResult<Vec<String>> {
        Ok(self.track(t)?.nodes.iter().map(|n| n.name.clone()).collect())
    }
    /// `(depth_m, area_m2)` of each node (`None` above the `spread`).
    fn node_geometry(&self, t: usize) -> PyResult<Vec<(Option<f64>, Option<f64>)>> {
        Ok(self.track(t)?.nodes.iter().map(|n| (n.depth_m, n.area_m2)).collect())
    }
    fn footprint_area(&self, t: usize) -> PyResult<f64> {
        Ok(self.track(t)?.footprint_area_m2)
    }
    fn applied_load(&self, t: usize) -> PyResult<f64> {
        Ok(self.track(t)?.applied_load_n)
    }
    fn frequencies<'py>(slf: &Bound<'py, Self>, t: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        view(slf, &slf.get().track(t)?.frequency_hz)
    }
    /// Node `n`'s displacement (m), a view; velocity (m/s) and acceleration
    /// (m/s²) are computed from it (iω U, −ω² U) into new arrays.
    fn node<'py>(
        slf: &Bound<'py, Self>,
        t: usize,
        n: usize,
        quantity: &str,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let tr = slf.get().track(t)?;
        let node = tr.nodes.get(n).ok_or_else(|| PyValueError::new_err(format!("no node {n}")))?;
        let factor = |f: f64| {
            let w = std::f64::consts::TAU * f;
            match quantity {
                "vel" => Complex64::new(0.0, w),
                _ => Complex64::new(-w * w, 0.0),
            }
        };
        match quantity {
            "disp" => view(slf, &node.displacement),
            "vel" | "acc" => {
                let v: Vec<Complex64> =
                    node.displacement.iter().zip(&tr.frequency_hz).map(|(u, &f)| u * factor(f)).collect();
                Ok(PyArray1::from_vec(slf.py(), v))
            }
            _ => Err(PyValueError::new_err(format!("quantity is \"disp\", \"vel\" or \"acc\", not {quantity:?}"))),
        }
    }
    /// The floor force (N), velocity (m/s) or acceleration (m/s²), a view.
    fn floor<'py>(slf: &Bound<'py, Self>, t: usize, what: &str) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let f = &slf.get().track(t)?.floor;
        match what {
            "force" => view(slf, &f.force),
            "velocity" => view(slf, &f.velocity),
            "acceleration" => view(slf, &f.acceleration),
            _ => Err(PyValueError::new_err(format!("no floor quantity {what:?}"))),
        }
    }
    /// The band values of track `t`.
    fn track_bands<'py>(slf: &Bound<'py, Self>, t: usize) -> PyResult<Bound<'py, PyDict>> {
        let py = slf.py();
        let b = &slf.get().track(t)?.bands;
        let d = PyDict::new(py);
        d.set_item("number", view(slf, &b.layout.number)?)?;
        d.set_item("nominal_hz", view(slf, &b.layout.nominal_hz)?)?;
        d.set_item("floor_velocity_db", view(slf, &b.floor_velocity_db)?)?;
        d.set_item("floor_velocity_db_re_5e8", PyArray1::from_vec(py, tvl_solver::levels::velocity_levels(b).1))?;
        d.set_item("floor_force_db", view(slf, &b.floor_force_db)?)?;
        d.set_item("floor_velocity_rms", view(slf, &b.floor_velocity_rms)?)?;
        d.set_item("floor_force_rms", view(slf, &b.floor_force_rms)?)?;
        d.set_item("floor_acceleration_rms", view(slf, &b.floor_acceleration_rms)?)?;
        Ok(d)
    }
    /// `(track index, reference index)` of every comparison.
    fn comparisons(&self) -> Vec<(usize, usize)> {
        self.sol.comparisons.iter().map(|c| (c.track, c.reference)).collect()
    }
    /// The insertion losses of comparison `i`: narrow band and per band.
    fn comparison<'py>(slf: &Bound<'py, Self>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let c = slf.get().sol.comparisons.get(i).ok_or_else(|| PyValueError::new_err(format!("no comparison {i}")))?;
        let d = PyDict::new(slf.py());
        d.set_item("il_force_db", view(slf, &c.il_force_db)?)?;
        d.set_item("il_acceleration_db", view(slf, &c.il_acceleration_db)?)?;
        d.set_item("number", view(slf, &c.bands.layout.number)?)?;
        d.set_item("nominal_hz", view(slf, &c.bands.layout.nominal_hz)?)?;
        d.set_item("band_il_force_db", view(slf, &c.bands.il_force_db)?)?;
        d.set_item("band_il_acceleration_db", view(slf, &c.bands.il_acceleration_db)?)?;
        Ok(d)
    }
    /// The text of `tvl solve --format json` for this file.
    fn to_json(&self) -> PyResult<String> {
        if !self.spectra {
            return Err(PyValueError::new_err(
                "to_json() is the JSON of `tvl solve`, which holds every spectrum: solve with spectra=True",
            ));
        }
        let model = self.loaded.model().expect("a solution has a model");
        Ok(tvl_cli::solve::json(model, &self.sol, &self.sweeps))
    }
    /// The JSON of `tvl solve` without the spectra (`frequency_hz`, node
    /// displacements and floor spectra empty): its `limit`, `excitations`
    /// and `sweeps` are the command's.
    fn summary_json(&self) -> String {
        let model = self.loaded.model().expect("a solution has a model");
        // A roughness needs the spectra for its levels: the whole JSON then.
        if model_view::has_roughness(model) {
            return tvl_cli::solve::json(model, &self.sol, &self.sweeps);
        }
        let mut light = self.sol.clone();
        for t in &mut light.tracks {
            t.frequency_hz.clear();
            for n in &mut t.nodes {
                n.displacement.clear();
            }
            t.floor.force.clear();
            t.floor.velocity.clear();
            t.floor.acceleration.clear();
        }
        for c in &mut light.comparisons {
            c.il_force_db.clear();
            c.il_acceleration_db.clear();
        }
        tvl_cli::solve::json(model, &light, &self.sweeps)
    }
}

/// `tvl damping --format json` for these arguments (`cov` and `damp` as the
/// command takes them: `0.3`, `30%`, `0.05..0.5`).
#[pyfunction]
#[pyo3(signature = (subsystems, cov, steps, seed, damp))]
fn damping(py: Python<'_>, subsystems: usize, cov: String, steps: usize, seed: u64, damp: String) -> PyResult<String> {
    let args = tvl_cli::damping::DampingArgs {
        subsystems,
        cov,
        steps,
        seed,
        damp,
        plot: None,
        format: tvl_cli::damping::Format::Json,
    };
    interrupt::run(py, move || tvl_cli::damping::compute(&args))?.map_err(PyValueError::new_err)
}

/// The number of frequencies of every track of a checked model (0 with errors).
#[pyfunction]
fn frequency_count(c: &Checked) -> usize {
    c.inner.model().map_or(0, model_view::frequency_count)
}

#[pymodule]
fn _tvl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Checked>()?;
    m.add_class::<Solution>()?;
    m.add_function(wrap_pyfunction!(check_text, m)?)?;
    m.add_function(wrap_pyfunction!(check_file, m)?)?;
    m.add_function(wrap_pyfunction!(damping, m)?)?;
    m.add_function(wrap_pyfunction!(frequency_count, m)?)?;
    m.add("SolveFailed", m.py().get_type::<SolveFailed>())?;
    m.add("ReadFailed", m.py().get_type::<ReadFailed>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
