//! Several receivers, per-band limits, several excitations and a safety
//! margin in `tvl optimize`, against an independent exhaustive evaluation:
//! every design written out as its own track of one file, solved with
//! `tvl solve --format json`, and judged here from its floor velocity levels
//! under each excitation (L_p = L_v + transfer, L_pA = L_p + A, the energy
//! sum; a receiver passes when, under every excitation, L_pA ≤ limit − margin
//! and every band's L_p ≤ its limit − margin; the worst excitation and the
//! receiver with the largest exceedance govern).

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn tvl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tvl"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tvl-receivers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const BANDS: [&str; 13] = ["20", "25", "31.5", "40", "50", "63", "80", "100", "125", "160", "200", "250", "315"];

/// The transfer of the building, dB per band.
const BUILDING: [f64; 13] = [-38.1, -38.1, -38.2, -38.2, -38.3, -38.4, -38.5, -38.6, -38.8, -39.0, -39.3, -39.6, -40.1];

/// A second building nearer the track: 6 dB more at the low bands, 2 dB less at the high ones.
const NEAR: [f64; 13] = [-32.1, -32.1, -32.2, -32.2, -33.3, -34.4, -36.5, -38.6, -40.8, -41.0, -41.3, -41.6, -42.1];

const FREIGHT: [&str; 13] =
    ["6kN", "5.6kN", "5.2kN", "4.8kN", "4.4kN", "4kN", "3.7kN", "3.4kN", "3.1kN", "2.8kN", "2.5kN", "2.2kN", "2kN"];

/// Lighter at the low bands, heavier at the high ones than the freight axle.
const PASSENGER: [&str; 13] =
    ["1kN", "1kN", "1.2kN", "1.5kN", "2kN", "3kN", "4kN", "6kN", "8kN", "9kN", "9kN", "9kN", "9kN"];

const MATS: [(&str, f64); 3] = [("10MN/m3", 300.0), ("24MN/m3", 200.0), ("40MN/m3", 150.0)];
const FILLS: [&str; 3] = ["0.8m", "1.2m", "1.6m"];

fn bands(values: &[f64]) -> String {
    BANDS.iter().zip(values).map(|(b, v)| format!("{b}Hz={v}dB")).collect::<Vec<_>>().join(" ")
}

fn spectrum(name: &str, values: &[&str]) -> String {
    let v: Vec<String> = BANDS.iter().zip(values).map(|(b, f)| format!("{b}Hz={f}")).collect();
    format!("  spectrum axle name={name} {}\n", v.join(" "))
}

/// One receiver: its `limit` line's words after the level, and how the test
/// judges it: (name, transfer, dB(A) limit, per-band limits, margin).
#[derive(Clone)]
struct Receiver {
    name: &'static str,
    transfer: &'static [f64; 13],
    dba: Option<f64>,
    bands: Option<[f64; 13]>,
    margin: f64,
}

impl Receiver {
    fn line(&self) -> String {
        let transfer = if std::ptr::eq(self.transfer, &BUILDING) { "building" } else { "near" };
        let mut s = format!("limit {}", self.name);
        if let Some(l) = self.dba {
            s += &format!(" {l}dBA");
        }
        s += &format!(" transfer={transfer}");
        if self.margin != 0.0 {
            s += &format!(" margin={}dB", self.margin);
        }
        if let Some(b) = &self.bands {
            s += " ";
            s += &bands(b);
        }
        s + "\n"
    }
}

fn head(receivers: &[Receiver]) -> String {
    let mut s = format!(
        "tvl 1\nfrequency 10Hz..500Hz points=120\nbands third-octave 20Hz..315Hz\n\
         transfer building method=empirical {}\ntransfer near method=measured {}\n",
        bands(&BUILDING),
        bands(&NEAR)
    );
    for r in receivers {
        s += &r.line();
    }
    s
}

const CHAIN_TOP: &str = "  mass_spring wagon mass=22500kg f0=3Hz damp=10%
  mass_spring axle mass=1200kg k=500MN/m damp=10%
  mass sleeper mass=300kg
  spread angle=26.6deg length=2.6m width=0.3m
  layer ballast thickness=0.6m rho=2100kg/m3 E=200MPa damp=15%
";

fn chain(mat: &str, fill: &str, spectra: &[&str]) -> String {
    let mut s = CHAIN_TOP.to_string();
    s += &format!("  mat mat thickness=85mm s={mat} damp=15%\n");
    s += &format!("  layer fill thickness={fill} rho=1900kg/m3 E=100MPa damp=15%\n");
    s += "  layer levelling thickness=0.1m rho=2000kg/m3 E=150MPa damp=15%\n  rock floor rho=2700kg/m3 cp=5000m/s\n";
    s += "  load axle 1kN\n";
    for sp in spectra {
        s += &spectrum(sp, if *sp == "freight" { &FREIGHT } else { &PASSENGER });
    }
    s += "  cost fill per_m3=25 width=4.5m\n";
    s
}

/// The file with `choose` statements (mat values priced per value).
fn file(receivers: &[Receiver], spectra: &[&str]) -> String {
    let mut s = head(receivers);
    s += "track t {\n";
    s += &chain(MATS[0].0, FILLS[0], spectra);
    s += "  cost mat per_m=100\n";
    s += &format!(
        "  choose mat.s {}\n",
        MATS.iter().map(|(v, p)| format!("{v} per_m={p}")).collect::<Vec<_>>().join(" ")
    );
    s += &format!("  choose fill.thickness {}\n}}\n", FILLS.join(" "));
    s
}

/// Every design as its own track `d{mat}{fill}` of one file.
fn by_hand(receivers: &[Receiver], spectra: &[&str]) -> String {
    let mut s = head(&receivers[..1]);
    for (m, (mat, price)) in MATS.iter().enumerate() {
        for (f, fill) in FILLS.iter().enumerate() {
            s += &format!("track d{m}{f} {{\n");
            s += &chain(mat, fill, spectra);
            s += &format!("  cost mat per_m={price}\n}}\n");
        }
    }
    s
}

fn run(args: &[&str], text: &str, name: &str) -> (i32, Value, String) {
    let path = tmp(name);
    std::fs::write(&path, text).unwrap();
    let out = tvl().args(args).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let j = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    (out.status.code().unwrap_or(-1), j, err)
}

/// One receiver's verdict on one design, judged here.
#[derive(Debug, Clone)]
struct Verdict {
    excitation: String,
    total: f64,
    margin: f64,
    pass: bool,
}

/// One design judged here: cost, per receiver its verdict, the governing
/// receiver, its exceedance, and whether all pass.
#[derive(Debug, Clone)]
struct Judged {
    pick: (usize, usize),
    cost: f64,
    receivers: Vec<Verdict>,
    governing: usize,
    exceed: f64,
    pass: bool,
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Every design solved alone and judged against `receivers` under `spectra`.
fn exhaustive(receivers: &[Receiver], spectra: &[&str], tag: &str) -> Vec<Judged> {
    let (code, j, err) = run(&["solve", "--format", "json"], &by_hand(receivers, spectra), &format!("{tag}-hand.tvl"));
    assert_eq!(code, 0, "{err}");
    let a: Vec<f64> = floats(&j["limit"]["tracks"][0]["a_weighting_db"]);
    let mut out = Vec::new();
    for m in 0..3 {
        for f in 0..3 {
            let name = format!("d{m}{f}");
            let cost = j["limit"]["tracks"].as_array().unwrap().iter().find(|t| t["track"] == name.as_str()).unwrap()
                ["cost_per_m"]
                .as_f64()
                .unwrap();
            let mut verdicts = Vec::new();
            for r in receivers {
                let mut worst: Option<Verdict> = None;
                let mut pass = true;
                for sp in spectra {
                    let x = j["excitations"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .find(|x| x["track"] == name.as_str() && x["name"] == *sp)
                        .unwrap();
                    let lv = floats(&x["floor_velocity_db"]);
                    let lp: Vec<f64> = lv.iter().zip(r.transfer).map(|(l, t)| l + t).collect();
                    let total = 10.0 * lp.iter().zip(&a).map(|(l, a)| 10f64.powf((l + a) / 10.0)).sum::<f64>().log10();
                    let mut margin = f64::INFINITY;
                    let mut ok = true;
                    if let Some(l) = r.dba {
                        margin = margin.min(l - total);
                        ok &= total <= l - r.margin;
                    }
                    if let Some(b) = &r.bands {
                        for (l, b) in lp.iter().zip(b) {
                            margin = margin.min(b - l);
                            ok &= *l <= b - r.margin;
                        }
                    }
                    pass &= ok;
                    if worst.as_ref().is_none_or(|w| margin < w.margin) {
                        worst = Some(Verdict { excitation: sp.to_string(), total, margin, pass: ok });
                    }
                }
                verdicts.push(Verdict { pass, ..worst.unwrap() });
            }
            let mut governing = 0;
            let mut exceed = f64::NEG_INFINITY;
            for (k, (v, r)) in verdicts.iter().zip(receivers).enumerate() {
                if r.margin - v.margin > exceed {
                    exceed = r.margin - v.margin;
                    governing = k;
                }
            }
            let pass = verdicts.iter().all(|v| v.pass);
            out.push(Judged { pick: (m, f), cost, receivers: verdicts, governing, exceed, pass });
        }
    }
    out
}

fn pick_of(d: &Value) -> (usize, usize) {
    let c = d["choices"].as_array().unwrap();
    let m = MATS.iter().position(|(v, _)| *v == c[0][1].as_str().unwrap()).unwrap();
    let f = FILLS.iter().position(|v| *v == c[1][1].as_str().unwrap()).unwrap();
    (m, f)
}

fn cents(c: f64) -> i64 {
    (c * 100.0).round() as i64
}

/// The cheapest compliant design: cost to the cent, then exceedance, then the search order.
fn cheapest(all: &[Judged]) -> Option<&Judged> {
    all.iter()
        .filter(|d| d.pass)
        .min_by(|x, y| cents(x.cost).cmp(&cents(y.cost)).then(x.exceed.total_cmp(&y.exceed)).then(x.pick.cmp(&y.pick)))
}

/// The Pareto front of cost against exceedance, cheapest first.
fn front(all: &[Judged]) -> Vec<(usize, usize)> {
    let mut sorted: Vec<&Judged> = all.iter().collect();
    sorted.sort_by(|x, y| {
        cents(x.cost).cmp(&cents(y.cost)).then(x.exceed.total_cmp(&y.exceed)).then(x.pick.cmp(&y.pick))
    });
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut best = f64::INFINITY;
    for d in sorted {
        if d.exceed < best {
            best = d.exceed;
            out.push(d.pick);
        }
    }
    out
}

/// `tvl optimize --format json --all` of the case agrees with the
/// exhaustive evaluation in every design; returns both.
fn agree(receivers: &[Receiver], spectra: &[&str], tag: &str) -> (Value, Vec<Judged>) {
    let (code, j, err) =
        run(&["optimize", "--format", "json", "--all"], &file(receivers, spectra), &format!("{tag}.tvl"));
    assert_eq!(code, 0, "{err}");
    let all = exhaustive(receivers, spectra, tag);
    assert_eq!(j["designs"], 9);
    assert_eq!(j["receivers"].as_array().unwrap().len(), receivers.len());
    for d in j["all"].as_array().unwrap() {
        let e = all.iter().find(|x| x.pick == pick_of(d)).unwrap();
        assert!((d["cost_per_m"].as_f64().unwrap() - e.cost).abs() < 1e-9, "{tag}: {d} vs {e:?}");
        assert_eq!(d["pass"], e.pass, "{tag}: {d} vs {e:?}");
        assert!((d["exceedance_db"].as_f64().unwrap() - e.exceed).abs() < 1e-9, "{tag}: {d} vs {e:?}");
        assert_eq!(d["receiver"], receivers[e.governing].name, "{tag}: {d} vs {e:?}");
        let g = &e.receivers[e.governing];
        assert!((d["total_dba"].as_f64().unwrap() - g.total).abs() < 1e-9, "{tag}: {d} vs {e:?}");
        assert!((d["margin_db"].as_f64().unwrap() - g.margin).abs() < 1e-9, "{tag}: {d} vs {e:?}");
        assert_eq!(d["excitation"], g.excitation.as_str(), "{tag}: {d} vs {e:?}");
        for (got, want) in d["receivers"].as_array().unwrap().iter().zip(&e.receivers) {
            assert!((got["total_dba"].as_f64().unwrap() - want.total).abs() < 1e-9, "{tag}: {got} vs {want:?}");
            assert!((got["margin_db"].as_f64().unwrap() - want.margin).abs() < 1e-9, "{tag}: {got} vs {want:?}");
            assert_eq!(got["pass"], want.pass, "{tag}: {got} vs {want:?}");
            assert_eq!(got["excitation"], want.excitation.as_str(), "{tag}: {got} vs {want:?}");
        }
    }
    assert_eq!(j["compliant"], all.iter().filter(|d| d.pass).count(), "{tag}");
    match cheapest(&all) {
        Some(c) => assert_eq!(pick_of(&j["cheapest"]), c.pick, "{tag}"),
        None => assert!(j["cheapest"].is_null(), "{tag}"),
    }
    let got: Vec<(usize, usize)> = j["pareto"].as_array().unwrap().iter().map(pick_of).collect();
    assert_eq!(got, front(&all), "{tag}");
    (j, all)
}

const BEDROOM: Receiver = Receiver { name: "bedroom", transfer: &BUILDING, dba: Some(32.0), bands: None, margin: 0.0 };

#[test]
fn one_receiver_and_one_excitation_as_before() {
    let (j, all) = agree(&[BEDROOM], &["freight"], "one");
    let c = cheapest(&all).expect("a compliant design");
    assert!((j["cheapest"]["margin_db"].as_f64().unwrap() - (32.0 - c.receivers[0].total)).abs() < 1e-9);
}

#[test]
fn a_margin_flips_the_cheapest_design() {
    let (_, plain) = agree(&[BEDROOM], &["freight"], "no-margin");
    let c0 = cheapest(&plain).unwrap();
    // A margin just above the plain optimum's spare: it no longer complies.
    let spare = c0.receivers[0].margin;
    let m = (spare * 10.0).floor() / 10.0 + 0.1;
    let with = Receiver { margin: m, ..BEDROOM };
    let (j, all) = agree(&[with], &["freight"], "margin");
    let c1 = cheapest(&all).expect("a design with the margin");
    assert_ne!(c0.pick, c1.pick, "the margin of {m} dB moves the optimum");
    // The margin reported stays limit − level; pass is level ≤ limit − margin.
    let d = &j["cheapest"];
    assert!(d["margin_db"].as_f64().unwrap() >= m);
    assert_eq!(j["receivers"][0]["safety_margin_db"], m);
}

#[test]
fn a_per_band_limit_binds_where_the_dba_limit_does_not() {
    let (_, plain) = agree(&[Receiver { dba: Some(40.0), ..BEDROOM }], &["freight"], "loose");
    let loose = cheapest(&plain).unwrap();
    // A per-band limit 1 dB below the loose optimum's loudest band, nothing elsewhere.
    let (_, j0, _) = run(&["solve", "--format", "json"], &by_hand(&[BEDROOM], &["freight"]), "band-probe.tvl");
    let name = format!("d{}{}", loose.pick.0, loose.pick.1);
    let x = j0["excitations"].as_array().unwrap().iter().find(|x| x["track"] == name.as_str()).unwrap().clone();
    let lp: Vec<f64> = floats(&x["floor_velocity_db"]).iter().zip(&BUILDING).map(|(l, t)| l + t).collect();
    let k = (0..13).max_by(|&a, &b| lp[a].total_cmp(&lp[b])).unwrap();
    let mut b = [120.0; 13];
    b[k] = (lp[k] - 1.0).round();
    let banded = Receiver { dba: Some(40.0), bands: Some(b), ..BEDROOM };
    let (j, all) = agree(&[banded], &["freight"], "banded");
    let c = cheapest(&all).expect("a design under the band limit");
    assert_ne!(c.pick, loose.pick, "the band limit at {} Hz moves the optimum", BANDS[k]);
    // The dB(A) limit alone would pass the loose optimum: the band binds.
    assert!(all.iter().find(|d| d.pick == loose.pick).unwrap().receivers[0].total <= 40.0);
    assert_eq!(j["receivers"][0]["band_limits"].as_array().unwrap().len(), 13);
    // A per-band limit alone (no dB(A) level).
    let alone = Receiver { dba: None, bands: Some(b), ..BEDROOM };
    agree(&[alone], &["freight"], "band-alone");
}

#[test]
fn a_second_receiver_binds() {
    let (_, one) = agree(&[BEDROOM], &["freight"], "first-only");
    let c0 = cheapest(&one).unwrap();
    let near = Receiver { name: "office", transfer: &NEAR, dba: Some(35.0), bands: None, margin: 1.0 };
    let (j, all) = agree(&[BEDROOM, near.clone()], &["freight"], "two");
    let c = cheapest(&all).expect("a design for both");
    assert_ne!(c.pick, c0.pick, "the office moves the optimum");
    assert!(all.iter().any(|d| d.governing == 1), "the office governs some design");
    assert_eq!(j["receivers"][1]["receiver"], "office");
}

#[test]
fn a_second_excitation_governs() {
    let (_, one) = agree(&[BEDROOM], &["freight"], "freight-only");
    let (_, all) = agree(&[BEDROOM], &["freight", "passenger"], "two-trains");
    assert!(
        all.iter().any(|d| d.receivers[0].excitation == "passenger"),
        "the passenger train governs some design: {all:?}"
    );
    let (c0, c) = (cheapest(&one).map(|d| d.pick), cheapest(&all).map(|d| d.pick));
    assert_ne!(c0, c, "the passenger train moves the optimum");
    // And both with two receivers.
    let near = Receiver { name: "office", transfer: &NEAR, dba: Some(35.0), bands: None, margin: 1.0 };
    agree(&[BEDROOM, near], &["freight", "passenger"], "two-by-two");
}

#[test]
fn no_compliant_design_exits_1_with_require_limit() {
    let tight = Receiver { name: "quiet", dba: Some(5.0), ..BEDROOM };
    let (_, all) = agree(&[BEDROOM, tight.clone()], &["freight"], "none");
    assert!(all.iter().all(|d| !d.pass));
    let text = file(&[BEDROOM, tight], &["freight"]);
    let (code, j, err) = run(&["optimize", "--format", "json", "--require-limit"], &text, "none-require.tvl");
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no design meets the limits"), "{err}");
    assert!(j["cheapest"].is_null() && j["compliant"] == 0);
}

#[test]
fn solve_reports_the_governing_excitation_per_receiver() {
    let near = Receiver { name: "office", transfer: &NEAR, dba: Some(35.0), bands: None, margin: 1.0 };
    let receivers = [BEDROOM, near];
    let text = by_hand(&receivers, &["freight", "passenger"]).replacen(&head(&receivers[..1]), &head(&receivers), 1);
    let (code, j, err) = run(&["solve", "--format", "json"], &text, "solve-two.tvl");
    assert_eq!(code, 0, "{err}");
    let all = exhaustive(&receivers, &["freight", "passenger"], "solve-two");
    let limits = j["limits"].as_array().unwrap();
    assert_eq!(limits.len(), 2);
    assert_eq!(j["limit"], limits[0]);
    for (r, l) in limits.iter().enumerate() {
        assert_eq!(l["receiver"], receivers[r].name);
        for t in l["tracks"].as_array().unwrap() {
            let name = t["track"].as_str().unwrap();
            let pick = (name[1..2].parse().unwrap(), name[2..3].parse().unwrap());
            let e = &all.iter().find(|d| d.pick == pick).unwrap().receivers[r];
            assert_eq!(t["excitation"], e.excitation.as_str(), "{t}");
            assert!((t["total_dba"].as_f64().unwrap() - e.total).abs() < 1e-9);
            assert!((t["margin_db"].as_f64().unwrap() - e.margin).abs() < 1e-9);
            assert_eq!(t["pass"], e.pass);
            assert_eq!(t["under"].as_array().unwrap().len(), 2);
        }
    }
    // --require-limit names the receiver that fails.
    let (code, _, err) = run(&["solve", "--require-limit"], &text, "solve-two.tvl");
    let fails = all.iter().any(|d| !d.pass);
    assert_eq!(code, if fails { 1 } else { 0 }, "{err}");
}

#[test]
fn equal_designs_tie_to_the_search_order() {
    // Two mat values that are the same design at the same price: the first written wins.
    let text = file(&[BEDROOM], &["freight"]).replace("40MN/m3 per_m=150", "24MN/m3 per_m=200");
    let (code, j, err) = run(&["optimize", "--format", "json", "--all"], &text, "tie.tvl");
    assert_eq!(code, 0, "{err}");
    let all = j["all"].as_array().unwrap();
    for f in 0..3 {
        let (a, b) = (&all[3 + f], &all[6 + f]);
        assert_eq!(a["total_dba"], b["total_dba"]);
        assert_eq!(a["cost_per_m"], b["cost_per_m"]);
    }
    let c = &j["cheapest"];
    if c["choices"][0][1] == "24MN/m3" {
        assert!(c["index"].as_u64().unwrap() < 6, "the first of the equals: {c}");
    }
    let front: Vec<u64> = j["pareto"].as_array().unwrap().iter().map(|d| d["index"].as_u64().unwrap()).collect();
    assert!(front.iter().all(|&i| !(6..9).contains(&i)), "a tie is not on the front twice: {front:?}");
}
