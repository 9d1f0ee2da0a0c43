//! Plugin code runs only when asked (`--plugins`), an `exit()` or crash from a
//! plugin is no success, `--isolate-plugins` gives the same numbers, and plugin
//! strings cannot reach the terminal raw.

use super::support::*;

// ------------------------------------------------ plugin code only when asked

/// A plugin whose constructor, run by `dlopen`, writes the file named by
/// `TVL_TEST_MARKER`, and whose `pspring` calls `exit(0)` above 20 Hz when
/// `TVL_TEST_EXIT` is set (or crashes when `TVL_TEST_CRASH` is; prints to
/// standard output at every call when `TVL_TEST_PRINT` is).
const MARKER: &str = r#"
#include <stdlib.h>
__attribute__((constructor)) static void mark(void) {
    const char *path = getenv("TVL_TEST_MARKER");
    if (path) { FILE *f = fopen(path, "w"); if (f) fclose(f); }
}
static int32_t exiting(const void *ud, const double *v, size_t n, double omega, double area,
                       double depth, double out[8], char *msg, size_t len) {
    if (getenv("TVL_TEST_PRINT")) { printf("%s", "\x01\x02 garbage from the plugin\n"); fflush(stdout); }
    if (omega > 2.0 * 3.14159265358979 * 20.0) {
        if (getenv("TVL_TEST_EXIT")) exit(0);
        if (getenv("TVL_TEST_CRASH")) abort();
    }
    return pspring(ud, v, n, omega, area, depth, out, msg, len);
}
static const TvlKind KINDS[] = {KIND("pspring", exiting)}; PLUGIN(KINDS)
"#;

fn marker_setup(test: &str) -> (PathBuf, PathBuf, PathBuf) {
    let dir = scratch(test);
    let lib = c_plugin(&dir, "marker", MARKER);
    let file = write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "pspring pad k=500MN/m")));
    (dir.clone(), file, dir.join("marker-written"))
}

#[test]
fn check_runs_no_plugin_code_unless_asked() {
    let (dir, file, marker) = marker_setup("marker");
    let m = marker.to_str().unwrap();
    for args in [vec!["check", s(&file)], vec!["check", "--format", "json", s(&file)], vec!["fmt", "--check", s(&file)]]
    {
        let o = tvl_asked(&dir, &args, &[("TVL_TEST_MARKER", m)]);
        assert!(!marker.exists(), "tvl {args:?} ran the plugin's constructor:\n{}", stderr(&o));
        assert!(o.status.code().is_some());
    }
    // `check` says what it did not check, and how to check it.
    let o = tvl_asked(&dir, &["check", s(&file)], &[("TVL_TEST_MARKER", m)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("components of plugin kinds were not checked"), "{}", stdout(&o));
    assert!(stdout(&o).contains("no plugin code was run: give --plugins"), "{}", stdout(&o));
    assert!(stderr(&o).contains("plugin code runs only when asked: give `--plugins`"), "{}", stderr(&o));
    // A command that needs numbers refuses, saying how to opt in.
    let out = dir.join("out.json");
    for cmd in [vec!["solve", s(&file), "-o", s(&out)], vec!["plot", s(&file), "-o", s(&dir.join("p.svg"))]] {
        let o = tvl_asked(&dir, &cmd, &[("TVL_TEST_MARKER", m)]);
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert!(stderr(&o).contains("give `--plugins`"), "{}", stderr(&o));
        assert!(!marker.exists());
    }
    assert!(!out.exists());
    // Asked: the library loads (its constructor runs) and the file solves.
    let o = tvl_asked(&dir, &["--plugins", "solve", s(&file), "-o", s(&out)], &[("TVL_TEST_MARKER", m)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(marker.exists() && out.exists());
    // --plugin PATH is consent for that library only.
    std::fs::remove_file(&marker).unwrap();
    let plain = write(&dir, "plain.tvl", &pad_track("t", "pspring pad k=500MN/m"));
    let lib = dir.join(lib_name("marker"));
    let o = tvl_asked(&dir, &["--plugin", s(&lib), "check", s(&plain)], &[("TVL_TEST_MARKER", m)]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(marker.exists());
}

/// The entries of `dir` other than `keep`.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn a_plugin_calling_exit_mid_solve_is_not_success() {
    let (dir, file, _) = marker_setup("exit");
    let before = entries(&dir);
    for format in ["table", "json", "csv"] {
        let out = dir.join(format!("out.{format}"));
        let o = tvl_in(&dir, &["solve", s(&file), "--format", format, "-o", s(&out)], &[("TVL_TEST_EXIT", "1")]);
        assert_eq!(code(&o), 70, "exit(0) in a plugin must not exit 0:\n{}", stderr(&o));
        assert!(stderr(&o).contains("ended by exit() before tvl finished"), "{}", stderr(&o));
        assert!(!out.exists(), "an output was written");
        assert_eq!(entries(&dir), before, "a file was left beside the output");
        assert!(stdout(&o).is_empty(), "{}", stdout(&o));
        // To standard output: nothing written, and the status says so.
        let o = tvl_in(&dir, &["solve", s(&file), "--format", format], &[("TVL_TEST_EXIT", "1")]);
        assert_eq!(code(&o), 70, "{}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    }
    // Isolated, the worker's exit is a diagnostic of the component.
    let out = dir.join("iso.json");
    for (var, says) in [("TVL_TEST_EXIT", "exit status: 0"), ("TVL_TEST_CRASH", "signal")] {
        let o = tvl_in(&dir, &["--isolate-plugins", "solve", s(&file), "-o", s(&out)], &[(var, "1")]);
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("tvl::plugin") && err.contains("the plugin worker process ended"), "{err}");
        assert!(err.contains(says), "{err}");
        assert!(err.contains("component `pad` of track `t`"), "{err}");
        assert!(!out.exists());
        assert_eq!(entries(&dir), before);
    }
}

#[test]
fn isolated_plugins_give_the_same_numbers() {
    let dir = scratch("isolated");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file =
        write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "pspring pad k=500MN/m damp=10%")));
    let a = solve_json(&file, &[]);
    let b = solve_json(&file, &["--isolate-plugins"]);
    assert_same_track(&a["tracks"][0], &b["tracks"][0], 0.0);
    // A refusal and a bad parameter are the same diagnostics through a worker.
    let bad = c_plugin(&dir, "bad", BAD_RESULTS);
    let file = write(&dir, "r.tvl", &format!("{}{}", plugin_line(&bad), pad_track("t", "refuses pad k=500MN/m")));
    let o = tvl(&["--isolate-plugins", "solve", s(&file)]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("k must not exceed 1 GN/m here"), "{}", stderr(&o));
    let file = write(&dir, "p.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "pspring pad k=-1MN/m")));
    let (status, diags) = check_json(&file, &["--isolate-plugins"]);
    assert_eq!(status, 1, "{diags:#?}");
    // A load failure in the worker is the load diagnostic.
    let null = c_plugin(
        &dir,
        "null_entry",
        "TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return NULL; }",
    );
    let file = write(&dir, "n.tvl", &format!("{}{}", plugin_line(&null), pad_track("t", "spring pad k=1GN/m")));
    let (status, diags) = check_json(&file, &["--isolate-plugins"]);
    assert_eq!(status, 1);
    assert_plugin_diagnostic(&diags, &["`tvl_plugin_entry` returned a null descriptor"]);
}

/// `tvl` must end by itself within a minute (not wait on a special file, or
/// on an editor that is gone).
fn wait_bounded(child: std::process::Child, what: &str) -> Output {
    let o = crate::common::finish_within(child, std::time::Duration::from_secs(60), what);
    crate::common::assert_ended_cleanly(&o, what, &["panicked"]);
    o
}

#[cfg(unix)]
#[test]
fn a_fifo_or_device_as_plugin_is_named_and_not_waited_on() {
    let dir = scratch("fifo");
    let fifo = dir.join(lib_name("fifo"));
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let mut cases = vec![(fifo.clone(), "named pipe (FIFO)")];
    if Path::new("/dev/null").exists() {
        cases.push((PathBuf::from("/dev/null"), "it is a device"));
    }
    for (lib, says) in cases {
        let spawn = |args: &[&str]| {
            Command::new(env!("CARGO_BIN_EXE_tvl"))
                .args(args)
                .current_dir(&dir)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        };
        let file = write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "spring pad k=1GN/m")));
        let o = wait_bounded(spawn(&["--plugin", s(&lib), "check", s(&file)]), "tvl --plugin LIB check");
        assert_eq!(code(&o), 2, "{}", stderr(&o));
        assert!(stderr(&o).contains(says) && !stderr(&o).contains("no such file"), "{}", stderr(&o));
        let o = wait_bounded(spawn(&["--plugins", "check", s(&file)]), "tvl --plugins check");
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert!(stderr(&o).contains(says) && !stderr(&o).contains("no such file"), "{}", stderr(&o));
    }
}

#[test]
fn plugin_strings_cannot_write_escape_sequences() {
    let dir = scratch("escapes");
    let lib = c_plugin(
        &dir,
        "esc",
        r#"static int32_t refuses(const void *ud, const double *v, size_t n, double omega, double area,
                       double depth, double out[8], char *msg, size_t len) {
    (void)ud; (void)v; (void)n; (void)omega; (void)area; (void)depth; (void)out;
    snprintf(msg, len, "no \x1b[2J\x1b]0;owned\x07 way");
    return TVL_STATUS_INVALID_PARAMETERS;
}
static const TvlKind KINDS[] = {{sizeof(TvlKind), 0, "refuses", "doc \x1b[31m", SPRING_PARAMS, 2, refuses, NULL}};
static const TvlPluginDescriptor DESC = {TVL_PLUGIN_ABI_VERSION, sizeof(TvlPluginDescriptor),
    "c\x1b[8mplugin", "1\x1b[0m", KINDS, 1};
TVL_PLUGIN_EXPORT const TvlPluginDescriptor *tvl_plugin_entry(void) { return &DESC; }"#,
    );
    let file = write(&dir, "m.tvl", &format!("{}{}", plugin_line(&lib), pad_track("t", "refuses pad k=1GN/m")));
    for extra in [vec![], vec!["--isolate-plugins"]] {
        let mut args = extra.clone();
        args.extend(["--verbose", "solve", s(&file)]);
        let o = tvl(&args);
        assert_eq!(code(&o), 1);
        let err = stderr(&o);
        assert!(!err.contains('\x1b') && !err.contains('\x07'), "{err:?}");
        assert!(err.contains("no \\u{1b}[2J"), "{err}");
    }
}

/// `tvl lsp` started with `--no-plugins` says so, even when its client asks
/// for plugins (it does not blame the client's `loadPlugins`).
#[test]
fn the_language_servers_no_plugins_warning_is_accurate() {
    use std::io::Write as _;
    let frame = |v: Value| {
        let body = v.to_string();
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    };
    let dir = scratch("lsp_no_plugins");
    let uri = format!("file://{}/m.tvl", dir.display());
    let text = format!("plugin \"libnothing.so\"\n{}", pad_track("t", "spring pad k=1GN/m"));
    let run = |args: &[&str], load: bool| -> String {
        let mut input = String::new();
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "id": 1, "method": "initialize",
            "params": {"capabilities": {}, "initializationOptions": {"loadPlugins": load}}}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
            "textDocument": {"uri": uri, "languageId": "tvl", "version": 1, "text": text}}}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}));
        input += &frame(serde_json::json!({"jsonrpc": "2.0", "method": "exit"}));
        let mut child = Command::new(env!("CARGO_BIN_EXE_tvl"))
            .args(args)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
        String::from_utf8_lossy(&wait_bounded(child, "tvl lsp").stdout).into_owned()
    };
    let out = run(&["--no-plugins", "lsp"], true);
    assert!(out.contains("was not loaded: the language server was started with `--no-plugins`"), "{out}");
    assert!(!out.contains("loadPlugins"), "{out}");
    let out = run(&["lsp"], false);
    assert!(out.contains("plugins are loaded only when the client enables `loadPlugins`"), "{out}");
}

/// The C header and docs/plugins.md list every name the host reserves: the
/// built-in kinds and statement keywords it passes to `host::load`.
#[test]
fn the_header_and_the_docs_list_every_reserved_name() {
    let header = std::fs::read_to_string(workspace().join("crates/tvl-plugin/include/tvl_plugin.h")).unwrap();
    let docs = std::fs::read_to_string(workspace().join("docs/plugins.md")).unwrap();
    let header_list = &header[header.find("built-in kinds:").unwrap()..header.find("nor like a kind").unwrap()];
    let docs_list = &docs[docs.find("### Reserved names").unwrap()..];
    let docs_list = &docs_list[..docs_list.find("\n## ").unwrap()];
    let words = |text: &str| -> Vec<String> {
        text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).map(str::to_owned).collect()
    };
    let (h, d) = (words(header_list), words(docs_list));
    for name in tvl_parser::registry::builtin_kinds().iter().chain(tvl_parser::syntax::KEYWORDS.iter()) {
        assert!(h.iter().any(|w| w == name), "`{name}` is reserved but not listed in tvl_plugin.h");
        assert!(d.iter().any(|w| w == name), "`{name}` is reserved but not listed in docs/plugins.md");
    }
    // And each reserved name is refused at load.
    let dir = scratch("reserved");
    for name in ["choose", "profile", "rock"] {
        let lib = c_plugin(
            &dir,
            &format!("named_{name}"),
            &format!(r#"static const TvlKind KINDS[] = {{KIND("{name}", pspring)}}; PLUGIN(KINDS)"#),
        );
        let file = write(
            &dir,
            &format!("{name}.tvl"),
            &format!("{}{}", plugin_line(&lib), pad_track("t", "spring pad k=1GN/m")),
        );
        let (status, diags) = check_json(&file, &[]);
        assert_eq!(status, 1);
        assert_plugin_diagnostic(&diags, &[&format!("kind `{name}` is named like a built-in kind or keyword")]);
    }
}

/// A plugin that prints to its standard output cannot corrupt the worker's
/// protocol: the numbers are those of the quiet in-process run.
#[test]
fn a_printing_plugin_does_not_corrupt_the_isolated_protocol() {
    let (dir, file, _) = marker_setup("printing");
    let quiet = tvl_in(&dir, &["solve", s(&file), "--format", "json"], &[]);
    assert_eq!(code(&quiet), 0, "{}", stderr(&quiet));
    let loud = tvl_in(&dir, &["--isolate-plugins", "solve", s(&file), "--format", "json"], &[("TVL_TEST_PRINT", "1")]);
    assert_eq!(code(&loud), 0, "{}", stderr(&loud));
    assert_eq!(stdout(&quiet), stdout(&loud));
    assert!(stderr(&loud).contains("garbage from the plugin"), "the plugin's output goes to standard error");
}

/// `--help` says how plugins and data files are trusted.
#[test]
fn help_says_what_runs_and_what_is_read() {
    let o = tvl_asked(&workspace(), &["--help"], &[]);
    assert_eq!(code(&o), 0);
    let help = stdout(&o);
    for needle in
        ["--plugins", "--plugin <PATH>", "--isolate-plugins", "--no-plugins", "--allow-path <DIR>", "status 70"]
    {
        assert!(help.contains(needle), "`{needle}` not in --help:\n{help}");
    }
    let o = tvl_asked(&workspace(), &["check", "--help"], &[]);
    assert!(stdout(&o).contains("--plugins"), "{}", stdout(&o));
}
