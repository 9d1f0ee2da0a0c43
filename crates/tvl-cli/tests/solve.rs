//! `tvl solve` end to end on every example: insta snapshots of the table and of
//! the JSON (numbers rounded to 6 significant digits so they are stable across
//! machines), the JSON shape of docs/schema/solve.schema.json, CSV shape, exit codes and atomic output.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tvl"))
        .collect();
    v.sort();
    v
}

/// Round every number to 6 significant digits.
fn round(v: &mut Value) {
    match v {
        Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                if x != 0.0 && x.is_finite() {
                    let r: f64 = format!("{x:.5e}").parse().unwrap();
                    *v = serde_json::json!(r);
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(round),
        Value::Object(o) => o.values_mut().for_each(round),
        _ => {}
    }
}

/// JSON with arrays of scalars (and of [re, im] pairs) on one line.
fn compact(v: &Value, indent: usize, out: &mut String) {
    let pad = "  ".repeat(indent);
    let flat = |v: &Value| serde_json::to_string(v).unwrap();
    match v {
        Value::Object(o) => {
            out.push_str("{\n");
            for (i, (k, x)) in o.iter().enumerate() {
                out.push_str(&format!("{pad}  {k:?}: "));
                compact(x, indent + 1, out);
                out.push_str(if i + 1 < o.len() { ",\n" } else { "\n" });
            }
            out.push_str(&format!("{pad}}}"));
        }
        Value::Array(a) if a.iter().any(|x| x.is_object()) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                out.push_str(&format!("{pad}  "));
                compact(x, indent + 1, out);
                out.push_str(if i + 1 < a.len() { ",\n" } else { "\n" });
            }
            out.push_str(&format!("{pad}]"));
        }
        other => out.push_str(&flat(other)),
    }
}

#[test]
fn table_and_json_of_every_example() {
    for path in examples() {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        // Relative to the repository root, so the snapshot names the file the
        // same way on every machine.
        let root = path.parent().unwrap().parent().unwrap();
        let rel = Path::new("examples").join(path.file_name().unwrap());
        let out = tvl().arg("solve").arg(&rel).current_dir(root).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let table = String::from_utf8(out.stdout).unwrap();
        insta::assert_snapshot!(format!("table-{name}"), table);

        let out = tvl().args(["solve", "--format", "json"]).arg(&path).output().unwrap();
        assert!(out.status.success());
        let mut json: Value = serde_json::from_slice(&out.stdout).unwrap();
        check_shape(&json, &name);
        round(&mut json);
        let mut text = String::new();
        compact(&json, 0, &mut text);
        insta::assert_snapshot!(format!("json-{name}"), text);
    }
}

/// The keys and lengths of docs/outputs.md.
fn check_shape(j: &Value, name: &str) {
    assert_eq!(j["schema_version"], 1, "{name}");
    for t in j["tracks"].as_array().unwrap() {
        let n = t["frequency_hz"].as_array().unwrap().len();
        assert!(t["footprint_area_m2"].as_f64().unwrap() > 0.0);
        for node in t["nodes"].as_array().unwrap() {
            assert!(node["name"].is_string());
            assert!(node["depth_m"].is_null() || node["depth_m"].is_f64());
            assert!(node["area_m2"].is_null() || node["area_m2"].is_f64());
            let d = node["displacement_m"].as_array().unwrap();
            assert_eq!(d.len(), n);
            assert!(d.iter().all(|c| c.as_array().unwrap().len() == 2));
        }
        for k in ["force_n", "velocity_m_s", "acceleration_m_s2"] {
            assert_eq!(t["floor"][k].as_array().unwrap().len(), n, "{name}: floor.{k}");
        }
        let nb = t["bands"]["nominal_hz"].as_array().unwrap().len();
        assert_eq!(t["bands"]["floor_velocity_db"].as_array().unwrap().len(), nb);
        assert_eq!(t["bands"]["floor_force_db"].as_array().unwrap().len(), nb);
    }
    for c in j["comparisons"].as_array().unwrap() {
        assert!(c["track"].is_string() && c["reference"].is_string());
        for k in ["il_force_db", "il_acceleration_db"] {
            assert!(c[k].is_array() && c["bands"][k].is_array());
        }
    }
}

#[test]
fn csv_has_one_row_per_value_and_the_documented_columns() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/getting-started.tvl");
    for (q, quantity, unit) in
        [("disp", "displacement_m", "m"), ("vel", "velocity_m_s", "m/s"), ("acc", "acceleration_m_s2", "m/s^2")]
    {
        let out = tvl().args(["solve", "--format", "csv", "--quantity", q]).arg(&path).output().unwrap();
        assert!(out.status.success());
        let text = String::from_utf8(out.stdout).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "table,track,reference,node,load,transfer,transfer_method,frequency_hz,band_hz,sweep_point,design,\
             quantity,value,value_im,unit,receiver"
        );
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert!(rows.iter().all(|r| r.len() == 16), "a row of another length");
        // 491 frequencies × the 2 + 3 nodes of the two tracks, and each
        // track's floor force, velocity and acceleration.
        let count = |table: &str, q: &str| rows.iter().filter(|r| r[0] == table && r[11] == q).count();
        assert_eq!(count("narrow_band", quantity), 491 * 5);
        assert!(rows.iter().filter(|r| r[11] == quantity).all(|r| r[14] == unit && !r[13].is_empty()));
        for q in ["floor_force_n", "floor_velocity_m_s", "floor_acceleration_m_s2"] {
            assert_eq!(count("floor_narrow_band", q), 491 * 2, "{q}");
        }
        assert_eq!(count("il_narrow_band", "il_acceleration_db"), 491);
        assert_eq!(count("bands", "floor_velocity_db"), 2 * 13);
    }
}

#[test]
fn output_is_written_whole_and_errors_leave_nothing() {
    let dir = std::env::temp_dir().join(format!("tvl-solve-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/getting-started.tvl");
    let target = dir.join("out.json");
    let st = tvl().args(["solve", "--format", "json", "--output"]).arg(&target).arg(&good).status().unwrap();
    assert!(st.success());
    let first = std::fs::read(&target).unwrap();
    serde_json::from_slice::<Value>(&first).unwrap();
    // A file with an error: exit 1, the old output untouched, no temporary left.
    let bad = dir.join("bad.tvl");
    std::fs::write(&bad, "track t {\n  mass m mass=1kg\n  rock r rho=1 cp=1\n}\n").unwrap();
    let st = tvl().args(["solve", "--format", "json", "--output"]).arg(&target).arg(&bad).status().unwrap();
    assert_eq!(st.code(), Some(1));
    assert_eq!(std::fs::read(&target).unwrap(), first);
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 2, "{left:?}");
    // A missing folder: exit 2, nothing created.
    let st = tvl().args(["solve", "--output"]).arg(dir.join("no/such/dir/out.txt")).arg(&good).status().unwrap();
    assert_eq!(st.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_singular_system_is_a_diagnostic_naming_the_frequency() {
    let dir = std::env::temp_dir().join(format!("tvl-singular-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("singular.tvl");
    std::fs::write(
        &f,
        "track t {\n  mass_spring m mass=1kg f0=20Hz\n  spread angle=0deg area=1m2\n  rock r rho=2700kg/m3 cp=5000m/s\n  load m 1N\n}\n",
    )
    .unwrap();
    for format in ["table", "json"] {
        let out = tvl().args(["solve", "--format", format]).arg(&f).output().unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("tvl::singular") && err.contains("20 Hz"), "{err}");
        assert!(out.stdout.is_empty());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Flags that do nothing with the chosen format say so instead of being
/// silently ignored.
#[test]
fn flags_that_do_not_apply_are_named() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table1.tvl");
    let out = tvl().args(["solve", "--bands", "--quantity", "vel"]).arg(&path).output().unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--bands applies to --format csv and xlsx only"), "{err}");
    assert!(err.contains("--quantity applies to the narrow-band rows"), "{err}");
    let out = tvl().args(["solve", "--format", "csv", "--quantity", "vel"]).arg(&path).output().unwrap();
    assert!(out.status.success() && out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// A damped component cannot be at a resonance of its own: when its values
/// are absurd (a mat of 1e300 kg/m3, a layer of 1e20 GPa) the solve says what
/// happened — an overflow of that component, or an ill-conditioned system
/// naming the stiffest part — never "an undamped resonance".
#[test]
fn absurd_values_of_damped_components_are_not_called_undamped_resonances() {
    let dir = std::env::temp_dir().join(format!("tvl-absurd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let table1 =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table1.tvl")).unwrap();
    let cases = [
        (
            "rho=10kg/m3   s=20MN/m3",
            "rho=1e300kg/m3   s=20MN/m3",
            &[
                "tvl::overflow",
                "the dynamic stiffness of `mat` in track `with_mat`",
                "`mat` is damped, so this is no resonance",
            ][..],
        ),
        (
            "thickness=0.3m rho=2100kg/m3 E=200MPa",
            "thickness=0.3m rho=2100kg/m3 E=1e20GPa",
            &["cannot be solved", "beyond the precision of 64-bit numbers", "`ballast_upper` is the stiffest part"][..],
        ),
    ];
    for (i, (from, to, needles)) in cases.iter().enumerate() {
        assert!(table1.contains(from), "the example changed");
        let f = dir.join(format!("absurd{i}.tvl"));
        std::fs::write(&f, table1.replacen(from, to, 1)).unwrap();
        let out = tvl().arg("check").arg(&f).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let out = tvl().arg("solve").arg(&f).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(out.stdout.is_empty());
        assert!(!err.contains("undamped resonance"), "{err}");
        for n in *needles {
            assert!(err.contains(n), "`{n}` not in:\n{err}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
