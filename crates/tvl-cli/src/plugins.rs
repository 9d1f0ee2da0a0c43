//! Loading component plugins into the registry: the `plugin "path"`
//! statement (resolved relative to the .tvl file, then along
//! `TVL_PLUGIN_PATH`), and `tvl --plugin PATH`. Only libraries the user names
//! are loaded; `--no-plugins` loads none.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use tvl_parser::ir::{ExternalStiffness, RawStiffness};
use tvl_parser::registry::{Bound, KindSchema, NeedsSpread, Origin, ParamSchema, ParamType, Typical, BUILTIN_KINDS};
use tvl_parser::units::Dimension;
use tvl_parser::{PluginHost, Registry};
use tvl_plugin::host::{self, KindInfo, LoadedPlugin};

/// A plugin kind as the solver sees it.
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
        let k = self.0.stiffness(values, omega, area, depth).map_err(|e| e.to_string())?;
        Ok([[k[0].0, k[0].1], [k[1].0, k[1].1], [k[2].0, k[2].1], [k[3].0, k[3].1]])
    }
}

/// The schema of a plugin kind, so its parameters get exactly the checks of
/// built-in kinds. A dimensionless parameter is a ratio: a bare number, or `%`.
fn schema(kind: &KindInfo) -> KindSchema {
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
        origin: Origin::Plugin { plugin: kind.plugin.clone(), stiffness: Arc::new(PluginKind(kind.clone())) },
    }
}

/// A plugin's typical range as the registry holds it: shown in its unit
/// when that is a unit tvl reads of the parameter's dimension, else in SI.
fn typical(t: &tvl_plugin::host::TypicalRange, dim: Dimension, plugin: &str) -> Typical {
    let fits = tvl_parser::units::parse_unit(&t.unit).is_ok_and(|u| u.dim == dim);
    Typical {
        lo: t.min,
        hi: t.max,
        unit: if fits { t.unit.clone() } else { dim.si_unit() },
        source: if t.source.is_empty() { format!("the plugin `{plugin}`") } else { t.source.clone() },
    }
}

/// The libraries loaded so far in this process, by canonical path. A library
/// is never unloaded, so a second `dlopen` of the same path would return the
/// same code: reuse what was read (an editor checks a file at every change).
static LOADED: Mutex<Vec<(PathBuf, LoadedPlugin)>> = Mutex::new(Vec::new());

/// Load one library and add its kinds to `registry`. A library whose kinds
/// `registry` already has from it (named by `--plugin` and by a `plugin`
/// statement, or by two statements) is not added again.
pub fn load_into(path: &Path, registry: &mut Registry, verbose: bool) -> Result<Vec<String>, String> {
    let shown = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    let cached =
        LOADED.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|(p, _)| *p == shown).map(|(_, l)| l.clone());
    let plugin = match cached {
        Some(plugin) => {
            let from_it = |k: &KindInfo| matches!(registry.get(&k.name).map(|s| &s.origin), Some(Origin::Plugin { plugin: p, .. }) if *p == plugin.name);
            if plugin.kinds.iter().all(from_it) {
                if verbose {
                    eprintln!("tvl: plugin `{}` from {} is already loaded", plugin.name, shown.display());
                }
                return Ok(plugin.kinds.iter().map(|k| k.name.clone()).collect());
            }
            if let Some(k) = plugin.kinds.iter().find(|k| registry.get(&k.name).is_some()) {
                return Err(host::PluginError::ReservedKind { kind: k.name.clone() }.to_string());
            }
            plugin
        }
        None => {
            let mut reserved: Vec<&str> = BUILTIN_KINDS.to_vec();
            reserved.extend(tvl_parser::syntax::KEYWORDS);
            let existing: Vec<String> = registry.kinds().filter(|k| !k.is_builtin()).map(|k| k.name.clone()).collect();
            reserved.extend(existing.iter().map(String::as_str));
            let plugin = host::load(path, &reserved).map_err(|e| e.to_string())?;
            LOADED.lock().unwrap_or_else(|e| e.into_inner()).push((shown.clone(), plugin.clone()));
            plugin
        }
    };
    let mut names = Vec::new();
    for kind in &plugin.kinds {
        registry.add(schema(kind))?;
        names.push(kind.name.clone());
    }
    if verbose {
        eprintln!(
            "tvl: loaded plugin `{}` {} from {} (kinds: {})",
            plugin.name,
            plugin.version,
            shown.display(),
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
    /// tries the platform's library naming (`libNAME.so`).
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
        candidates.iter().find(|c| c.is_file()).cloned().ok_or_else(|| {
            if let Some(dir) = candidates.iter().find(|c| c.is_dir()) {
                return format!("`{}` is a folder, not a shared library", dir.display());
            }
            let tried: Vec<String> = candidates.iter().map(|c| c.display().to_string()).collect();
            format!("no such file (looked at {})", tried.join(", "))
        })
    }
}

impl PluginHost for FileHost {
    fn load(&mut self, path: &str, registry: &mut Registry) -> Result<Vec<String>, String> {
        let resolved = self.resolve(path)?;
        load_into(&resolved, registry, self.verbose)
    }
}
