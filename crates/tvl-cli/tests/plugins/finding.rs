//! Where libraries are found: `plugin` statements relative to the file,
//! `TVL_PLUGIN_PATH`, `--plugin`, `--no-plugins`, `--verbose`, a library named
//! twice, a missing one.

use super::support::*;

// ------------------------------------------------- where libraries are found

#[test]
fn a_plugin_statement_is_resolved_relative_to_the_file() {
    let dir = scratch("relative");
    std::fs::create_dir_all(dir.join("model/libs")).unwrap();
    c_plugin(&dir.join("model/libs"), "pspring", PSPRING);
    let file = write(
        &dir.join("model"),
        "m.tvl",
        &format!("plugin \"libs/{}\"\n{}", lib_name("pspring"), pad_track("t", "pspring pad k=1GN/m")),
    );
    // from another working directory: relative to the file, not to the cwd
    for cwd in [dir.clone(), std::env::temp_dir()] {
        let o = tvl_in(&cwd, &["check", s(&file)], &[]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    // the platform's naming from a bare stem: `plugin "libs/pspring"`
    let file = write(
        &dir.join("model"),
        "stem.tvl",
        &format!("plugin \"libs/pspring\"\n{}", pad_track("t", "pspring pad k=1GN/m")),
    );
    assert_eq!(code(&tvl(&["check", s(&file)])), 0);
}

#[test]
fn tvl_plugin_path_is_searched_after_the_file_folder() {
    let dir = scratch("search_path");
    let libs = dir.join("libs");
    std::fs::create_dir_all(&libs).unwrap();
    c_plugin(&libs, "pspring", PSPRING);
    let file = write(&dir, "m.tvl", &format!("plugin \"pspring\"\n{}", pad_track("t", "pspring pad k=1GN/m")));
    let o = tvl(&["check", s(&file)]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("tvl::plugin") && stderr(&o).contains("no such file"), "{}", stderr(&o));
    let path = std::env::join_paths([dir.join("empty"), libs.clone()]).unwrap();
    let o = tvl_in(&workspace(), &["--verbose", "check", s(&file)], &[("TVL_PLUGIN_PATH", path.to_str().unwrap())]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("from {}", libs.canonicalize().unwrap().join(lib_name("pspring")).display())));
}

#[test]
fn the_plugin_option_loads_a_library_for_every_file() {
    let dir = scratch("option");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(&dir, "m.tvl", &pad_track("t", "pspring pad k=1GN/m"));
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1);
    assert!(diags.iter().any(|d| d["code"] == "tvl::unknown_kind"), "{diags:#?}");
    let (status, diags) = check_json(&file, &["--plugin", s(&lib)]);
    assert_eq!((status, diags.len()), (0, 0), "{diags:#?}");
    // and after the subcommand too (a global option)
    let o = tvl(&["solve", s(&file), "--plugin", s(&lib), "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // a broken --plugin is a usage error, before any file is read
    let o = tvl(&["--plugin", s(&dir.join("missing.so")), "check", s(&file)]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("cannot load plugin"), "{}", stderr(&o));
}

#[test]
fn no_plugins_loads_nothing_and_only_warns() {
    let dir = scratch("no_plugins");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let text = format!(
        "{}plugin \"{}\"\n{}",
        plugin_line(&lib),
        dir.join("does-not-exist.so").display(),
        pad_track("t", "pspring pad k=1GN/m")
    );
    let file = write(&dir, "m.tvl", &text);
    let (status, _) = check_json(&file, &[]);
    assert_eq!(status, 1, "the missing library is an error when plugins load");
    let (status, diags) = check_json(&file, &["--no-plugins"]);
    assert_eq!(status, 0, "{diags:#?}");
    assert!(!diags.is_empty());
    for d in &diags {
        assert_eq!(d["severity"], "warning", "{d:#}");
        assert!(d["code"].as_str().unwrap().starts_with("tvl::warning::"), "{d:#}");
    }
    let o = tvl(&["--no-plugins", "--verbose", "--plugin", s(&lib), "check", s(&file)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(!stderr(&o).contains("loaded plugin"), "{}", stderr(&o));
}

#[test]
fn verbose_says_where_each_library_came_from() {
    let dir = scratch("verbose");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(
        &dir,
        "m.tvl",
        &format!("{}{}", plugin_line(rust_plugin("zener-pad")), pad_track("t", "pspring pad k=1GN/m")),
    );
    let o = tvl(&["--verbose", "--plugin", s(&lib), "check", s(&file)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let err = stderr(&o);
    let canon = |p: &Path| p.canonicalize().unwrap().display().to_string();
    assert!(err.contains(&format!("loaded plugin `cplugin` 1.0 from {} (kinds: pspring)", canon(&lib))), "{err}");
    assert!(
        err.contains(&format!(
            "loaded plugin `zener-pad` 0.1.0 from {} (kinds: zener_pad)",
            canon(rust_plugin("zener-pad"))
        )),
        "{err}"
    );
    // quiet without it
    let o = tvl(&["--plugin", s(&lib), "check", s(&file)]);
    assert!(!stderr(&o).contains("loaded plugin"), "{}", stderr(&o));
}

#[test]
fn a_library_named_twice_is_loaded_once() {
    let dir = scratch("twice");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let text = format!("{0}{0}{1}", plugin_line(&lib), pad_track("t", "pspring pad k=1GN/m"));
    let file = write(&dir, "m.tvl", &text);
    let o = tvl(&["--verbose", "--plugin", s(&lib), "check", s(&file)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.matches("loaded plugin `cplugin`").count(), 1, "{err}");
    assert_eq!(err.matches("is already loaded").count(), 2, "{err}");
    // but another library with a kind of the same name is refused
    let other = scratch("twice_other");
    let lib2 = c_plugin(&other, "pspring", PSPRING);
    let file = write(
        &dir,
        "two.tvl",
        &format!("{}{}{}", plugin_line(&lib), plugin_line(&lib2), pad_track("t", "pspring pad k=1GN/m")),
    );
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1);
    assert_plugin_diagnostic(
        &diags,
        &[
            "kind `pspring` of plugin `cplugin` is already defined by plugin `cplugin`",
            "two plugins cannot define the same kind",
        ],
    );
    assert!(!diags.iter().any(|d| d["message"].as_str().unwrap().contains("named like a built-in")), "{diags:#?}");
}

/// `--plugin` naming nothing, or a folder, says which (exit 2, before any file
/// is read); a `plugin` statement naming a folder says it is one.
#[test]
fn a_missing_plugin_or_a_folder_is_named_as_such() {
    let example = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table1.tvl");
    let dir = std::env::temp_dir().join(format!("tvl-plugin-folder-{}", std::process::id()));
    let folder = dir.join("kinds.so");
    std::fs::create_dir_all(&folder).unwrap();
    for (plugin, says) in [(dir.join("missing.so"), "no such file"), (folder.clone(), "it is a folder")] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_tvl"))
            .arg("--plugin")
            .arg(&plugin)
            .arg("check")
            .arg(&example)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains(says), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let file = dir.join("t.tvl");
    std::fs::write(&file, format!("plugin \"kinds.so\"\n{}", std::fs::read_to_string(&example).unwrap())).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tvl"))
        .arg("--plugins")
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("kinds.so`: it is a folder"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
