//! Plugins give the numbers of the built-in kinds they mirror: a C spring, the
//! C example, and the workspace's Rust plugins (random-msd, zener-pad).

use std::collections::HashMap;

use super::support::*;

// ------------------------------------------------ a plugin spring = `spring`

#[test]
fn a_plugin_spring_gives_the_numbers_of_the_builtin_spring() {
    let dir = scratch("pspring");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(
        &dir,
        "pads.tvl",
        &format!(
            "{}{}{}",
            plugin_line(&lib),
            pad_track("builtin", "spring pad k=500MN/m damp=10%"),
            pad_track("plugin", "pspring pad k=500MN/m damp=10%")
        ),
    );
    let v = solve_json(&file, &[]);
    let tracks = v["tracks"].as_array().unwrap();
    assert_eq!(tracks.len(), 2);
    assert_eq!(tracks[0]["frequency_hz"], tracks[1]["frequency_hz"]);
    assert_same_track(&tracks[0], &tracks[1], 1e-12);
}

#[test]
fn plugin_parameters_get_the_builtin_checks() {
    let dir = scratch("pspring_params");
    let lib = c_plugin(&dir, "pspring", PSPRING);
    let file = write(
        &dir,
        "bad.tvl",
        &format!(
            "{}{}{}{}{}{}",
            plugin_line(&lib),
            pad_track("a", "pspring pad k=-5MN/m"),
            pad_track("b", "pspring pad k=5MPa"),
            pad_track("c", "pspring pad k=5MN/m kk=5MN/m"),
            pad_track("d", "pspring pad damp=1%"),
            pad_track("e", "pspring pad k=5MN/m damp=1")
        ),
    );
    let (status, diags) = check_json(&file, &[]);
    assert_eq!(status, 1);
    let codes: Vec<&str> = diags.iter().map(|d| d["code"].as_str().unwrap()).collect();
    for want in ["tvl::range", "tvl::dimension", "tvl::unknown_param", "tvl::missing_param"] {
        assert!(codes.contains(&want), "no {want} among {diags:#?}");
    }
    assert_eq!(diags.iter().filter(|d| d["code"] == "tvl::range").count(), 2, "{diags:#?}");
    let unknown = diags.iter().find(|d| d["code"] == "tvl::unknown_param").unwrap();
    assert!(unknown["help"].as_str().unwrap().contains("`k`"), "{unknown:#}");
}

// ------------------------------------------------------- the example plugins

#[test]
fn the_c_example_builds_with_cc_and_solves() {
    let dir = scratch("c_example");
    let example = workspace().join("plugins/c-example");
    cc(&dir, "kelvin", &example.join("kelvin.c"));
    // the example file as shipped, beside the library: `plugin "kelvin"`
    let file = dir.join("kelvin.tvl");
    std::fs::copy(example.join("kelvin.tvl"), &file).unwrap();
    let o = tvl_in(&dir, &["solve", "kelvin.tvl"], &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("insertion loss of viscous_pad against hysteretic_pad"), "{}", stdout(&o));

    // a mass on the Kelvin–Voigt element on a rigid floor:
    // F_floor/F = K/(K − Mω²), K = k + iωc
    let (m, k, c) = (100.0, 1e6, 300.0);
    let text = format!(
        "plugin \"kelvin\"\nfrequency 1Hz..50Hz step=0.25Hz\nbands third-octave 2Hz..40Hz\n\
         track t {{\n  mass top mass={m}kg\n  kelvin el k={k}N/m c={c}N*s/m\n  \
         spread area=1m2 angle=0deg\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load top 1N\n}}\n"
    );
    let v = solve_json(&write(&dir, "sdof.tvl", &text), &[]);
    let t = &v["tracks"][0];
    for (f, force) in t["frequency_hz"].as_array().unwrap().iter().zip(t["floor"]["force_n"].as_array().unwrap()) {
        let w = 2.0 * std::f64::consts::PI * f.as_f64().unwrap();
        let (kr, ki) = (k - m * w * w, w * c); // K − Mω²
        let den = kr * kr + ki * ki;
        // K / (K − Mω²) with K = k + iωc
        let (re, im) = ((k * kr + w * c * ki) / den, (w * c * kr - k * ki) / den);
        let (fr, fi) = (force[0].as_f64().unwrap(), force[1].as_f64().unwrap());
        let scale = re.hypot(im);
        assert!((fr - re).hypot(fi - im) <= 1e-12 * scale, "{f} Hz: {fr} + {fi}i vs {re} + {im}i");
    }
}

/// The C example declares a typical range for `k` (ABI 1.1): a bare `k=500`
/// (meant: MN/m) warns as a built-in parameter would, naming MN/m.
#[test]
fn a_plugin_typical_range_warns_like_a_builtin_one() {
    let dir = scratch("c_example_typical");
    let example = workspace().join("plugins/c-example");
    cc(&dir, "kelvin", &example.join("kelvin.c"));
    let text = "plugin \"kelvin\"\ntrack t {\n  mass top mass=100kg\n  kelvin el k=500 c=300N*s/m\n  \
                spread area=1m2 angle=0deg\n  rock floor rho=2700kg/m3 cp=5000m/s\n  load top 1N\n}\n";
    let file = write(&dir, "typical.tvl", text);
    let o = tvl_in(&dir, &["check", file.to_str().unwrap()], &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("tvl::warning::implausible") && err.contains("`k=500MN/m`"), "{err}");
    assert!(err.contains("1–10000 MN/m") && err.contains("rail pad and baseplate datasheets"), "{err}");
    let o = tvl_in(&dir, &["check", "--deny-warnings", file.to_str().unwrap()], &[]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
}

#[test]
fn random_msd_without_scatter_is_the_builtin_mat() {
    let dir = scratch("random_msd_mat");
    let lib = rust_plugin("random-msd");
    let layer = |kind: &str| {
        format!(
            "track {kind} {{
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%
  {}
  rock floor rho=2700kg/m3 cp=5000m/s
  load sleeper 1kN
}}
",
            if kind == "mat" {
                "mat granular thickness=0.4m s=500MN/m3 rho=2100kg/m3 damp=2%".to_owned()
            } else {
                format!(
                    "random_msd granular thickness=0.4m n={kind_n} cov=0 seed=3 E=200MPa rho=2100kg/m3",
                    kind_n = &kind[1..]
                )
            }
        )
    };
    let text = format!("{}{}{}{}", plugin_line(lib), layer("mat"), layer("n1"), layer("n1000"));
    let v = solve_json(&write(&dir, "layers.tvl", &text), &[]);
    let t = v["tracks"].as_array().unwrap();
    // the node depths and areas too: the plugin's thickness advances the spread
    assert_eq!(t[0]["footprint_area_m2"], t[1]["footprint_area_m2"]);
    assert_same_track(&t[0], &t[1], 1e-12);
    assert_same_track(&t[0], &t[2], 1e-12);
}

#[test]
fn random_msd_fig4c_example_runs_and_one_path_is_the_mean_layer() {
    let dir = scratch("fig4c");
    let example = workspace().join("plugins/random-msd/examples/fig4c.tvl");
    let text = std::fs::read_to_string(example).unwrap();
    let line = text.lines().find(|l| l.starts_with("plugin ")).unwrap();
    let text = text.replace(line, plugin_line(rust_plugin("random-msd")).trim_end());
    let v = solve_json(&write(&dir, "fig4c.tvl", &text), &[]);
    let tracks: HashMap<&str, &Value> =
        v["tracks"].as_array().unwrap().iter().map(|t| (t["name"].as_str().unwrap(), t)).collect();
    assert_eq!(tracks.len(), 7);
    // n = 1 is the mean layer whatever the scatter: the `mat` with 2 %
    assert_same_track(tracks["n1"], tracks["sdof_2pct"], 1e-12);
    // and 1000 random paths smear the 246 Hz resonance: the largest floor
    // force over the grid drops several-fold
    let peak = |t: &Value| {
        t["floor"]["force_n"]
            .as_array()
            .unwrap()
            .iter()
            .fold(0.0f64, |m, z| m.max(z[0].as_f64().unwrap().hypot(z[1].as_f64().unwrap())))
    };
    let (one, many, damped) = (peak(tracks["n1"]), peak(tracks["n1000"]), peak(tracks["sdof_23pct"]));
    assert!(many < 0.3 * one, "peak |F|: n=1 {one} N, n=1000 {many} N");
    assert!(many < 1.5 * damped && many > 0.75 * damped, "peak |F|: n=1000 {many} N, 23 % mat {damped} N");
}

#[test]
fn zener_pad_loads_and_solves() {
    let dir = scratch("zener");
    let text = format!(
        "{}{}",
        plugin_line(rust_plugin("zener-pad")),
        pad_track("soft", "zener_pad pad k0=500MN/m kinf=1500MN/m tau=0.2ms alpha=1")
    );
    let v = solve_json(&write(&dir, "zener.tvl", &text), &[]);
    assert_eq!(v["tracks"][0]["name"], "soft");
}
