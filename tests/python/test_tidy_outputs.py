"""The CSV and the Excel workbook of `tvl solve` and `tvl optimize` read back
by independent readers (pandas for the CSV, openpyxl for the workbook) equal
the JSON of the same run, value for value and to the last bit.

The JSON is turned into the long rows that docs/outputs.md ("CSV and Excel")
describes, here, from the documentation alone: the CSV must hold exactly
these rows, and the workbook's sheets turned back into long rows must too.
Every example in examples/ and examples/tutorial/ that checks clean is run;
`tvl optimize` for every one with a `limit`.
"""

import json
import math
import os
import pathlib
import subprocess

import openpyxl
import pandas as pd
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
TVL = os.environ.get("TVL_BIN") or str(ROOT / "target" / "debug" / "tvl")

LABELS = ["track", "reference", "node", "load", "transfer", "transfer_method",
          "frequency_hz", "band_hz", "sweep_point", "design", "receiver"]
COLUMNS = ["table"] + LABELS[:-1] + ["quantity", "value", "value_im", "unit", "receiver"]


def tvl(*args):
    out = subprocess.run([TVL, *args], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, f"tvl {' '.join(args)}: {out.stderr}"
    return out.stdout


def examples():
    files = sorted(str(p.relative_to(ROOT)) for d in ("examples", "examples/tutorial")
                   for p in (ROOT / d).glob("*.tvl"))
    clean = []
    for f in files:
        if subprocess.run([TVL, "check", f], cwd=ROOT, capture_output=True).returncode == 0:
            clean.append(f)
    assert len(clean) >= 10, clean
    return clean


def has_limit(f):
    return any(line.lstrip().startswith("limit ") for line in (ROOT / f).read_text().splitlines())


def num(x):
    """A JSON number or null as a float (null: NaN)."""
    return math.nan if x is None else float(x)


def label(name, v):
    """A label as a key: empty or NaN → None; frequencies float; indices int."""
    if v is None or v == "" or (isinstance(v, float) and math.isnan(v)):
        return None
    if name in ("frequency_hz", "band_hz"):
        return float(v)
    if name in ("sweep_point", "design"):
        assert float(v) == int(v), v
        return int(v)
    return v


def key(table, quantity, **labels):
    return (table, *[label(n, labels.get(n)) for n in LABELS], quantity)


class Rows:
    """Long rows: key → (value, value_im or None, unit), and the parameter values per key."""

    def __init__(self):
        self.values = {}
        self.params = {}

    def add(self, table, quantity, value, unit, im=None, params=None, **labels):
        k = key(table, quantity, **labels)
        assert k not in self.values, f"two rows for {k}"
        self.values[k] = (value, im, unit)
        self.params[k] = params or {}


def solve_rows(j, quantity="displacement_m"):
    """The long rows docs/outputs.md gives for `tvl solve`'s JSON `j`."""
    r = Rows()
    w = "written"
    for t in j["tracks"]:
        r.add("tracks", "footprint_area_m2", num(t["footprint_area_m2"]), "m^2", track=t["name"])
        for n in t["nodes"]:
            r.add("nodes", "depth_m", num(n["depth_m"]), "m", track=t["name"], node=n["name"])
            r.add("nodes", "area_m2", num(n["area_m2"]), "m^2", track=t["name"], node=n["name"])
        b = t["bands"]
        for i, nom in enumerate(b["nominal_hz"]):
            for q, u in [("floor_velocity_db", "dB re 1e-9 m/s"), ("floor_velocity_db_re_5e8", "dB re 5e-8 m/s"),
                         ("floor_force_db", "dB re 1 N")]:
                r.add("bands", q, num(b[q][i]), u, track=t["name"], load=w, band_hz=nom)
        for i, f in enumerate(t["frequency_hz"]):
            for n in t["nodes"]:
                re_, im = n["displacement_m"][i]
                r.add("narrow_band", quantity, num(re_), "m", im=num(im), track=t["name"], node=n["name"],
                      load=w, frequency_hz=f)
            for q, field, u in [("floor_force_n", "force_n", "N"), ("floor_velocity_m_s", "velocity_m_s", "m/s"),
                                ("floor_acceleration_m_s2", "acceleration_m_s2", "m/s^2")]:
                re_, im = t["floor"][field][i]
                r.add("floor_narrow_band", q, num(re_), u, im=num(im), track=t["name"], load=w, frequency_hz=f)
        rail = t.get("rail")
        if rail is None:
            continue
        lab = dict(track=t["name"], node=rail["component"], load=w)
        rb = rail["bands"]
        for i, nom in enumerate(rb["nominal_hz"]):
            for q, u in [("decay_db_per_m", "dB/m"), ("receptance_m_n", "m/N"), ("sleeper_share", "1"),
                         ("floor_velocity_under_wheel_db", "dB re 1e-9 m/s")]:
                r.add("rail_bands", q, num(rb[q][i]), u, band_hz=nom, **lab)
        for i, f in enumerate(t["frequency_hz"]):
            for q, value, u in [("receptance_m_n", rail["receptance_m_n"], "m/N"),
                                ("support_stiffness_n_m", rail["support_stiffness_n_m"], "N/m"),
                                ("wheel_force_n", rail["wheel_force_n"], "N"),
                                ("sleeper_force_n", rail["sleeper_force_n"], "N"),
                                ("sleeper_force_sum_n", rail["sleeper_force_sum_n"], "N"),
                                ("floor_velocity_under_wheel_m_s", rail["floor_under_wheel"]["velocity_m_s"], "m/s")]:
                re_, im = value[i]
                r.add("rail_narrow_band", q, num(re_), u, im=num(im), frequency_hz=f, **lab)
    freqs = {t["name"]: t["frequency_hz"] for t in j["tracks"]}
    for c in j["comparisons"]:
        lab = dict(track=c["track"], reference=c["reference"], load=w)
        for i, nom in enumerate(c["bands"]["nominal_hz"]):
            for q in ("il_force_db", "il_acceleration_db"):
                r.add("il_bands", q, num(c["bands"][q][i]), "dB", band_hz=nom, **lab)
        for i, f in enumerate(freqs[c["track"]]):
            for q in ("il_force_db", "il_acceleration_db"):
                r.add("il_narrow_band", q, num(c[q][i]), "dB", frequency_hz=f, **lab)
    for x in j.get("excitations", []):
        for i, nom in enumerate(x["nominal_hz"]):
            for q, u in [("force_db", "dB re 1 N"), ("floor_velocity_db", "dB re 1e-9 m/s"),
                         ("floor_velocity_db_re_5e8", "dB re 5e-8 m/s")]:
                r.add("excitations", q, num(x[q][i]), u, track=x["track"], node=x["component"], load=x["name"],
                      band_hz=nom)
    for lim in j.get("limits", [j["limit"]] if "limit" in j else []):
        tr = dict(transfer=lim["transfer"], transfer_method=lim["transfer_method"], receiver=lim["receiver"])
        r.add("limit", "limit_dba", num(lim["limit_dba"]), "dB(A)", **tr)
        r.add("limit", "safety_margin_db", num(lim["safety_margin_db"]), "dB", **tr)
        r.add("limit", "all_pass", float(lim["all_pass"]), "", **tr)
        for a in lim["tracks"]:
            lab = dict(track=a["track"], load=a["excitation"] or w, **tr)
            r.add("limit", "cost_per_m", num(a["cost_per_m"]), "per m", **lab)
            r.add("limit", "total_dba", num(a["total_dba"]), "dB(A)", **lab)
            r.add("limit", "margin_db", num(a["margin_db"]), "dB", **lab)
            r.add("limit", "pass", float(a["pass"]), "", **lab)
            r.add("limit", "cheapest_passing", float(lim["cheapest_passing"] == a["track"]), "", **lab)
            for i, nom in enumerate(a["nominal_hz"]):
                for q, u in [("floor_velocity_db", "dB re 1e-9 m/s"), ("floor_velocity_db_re_5e8", "dB re 5e-8 m/s"),
                             ("transfer_db", "dB"), ("room_db", "dB re 20 uPa"), ("a_weighting_db", "dB"),
                             ("room_dba", "dB(A)")]:
                    r.add("limit_bands", q, num(a[q][i]), u, band_hz=nom, **lab)
                if "band_margin_db" in a:
                    m = a["band_margin_db"][i]
                    r.add("limit_bands", "band_limit_db", num(a["room_db"][i]) + num(m), "dB re 20 uPa",
                          band_hz=nom, **lab)
                    r.add("limit_bands", "band_margin_db", num(m), "dB", band_hz=nom, **lab)
    for t in j.get("requirements", []):
        for m in t["requirements"]:
            add_requirement(r, "requirements", m, track=t["track"], node=m["node"])
    for s in j["sweeps"]:
        b = s["bands"]
        for p, vals in enumerate(s["values"]):
            params = dict(zip(s["parameters"], vals))
            for i, nom in enumerate(b["nominal_hz"]):
                lab = dict(track=s["track"], load=w, band_hz=nom, sweep_point=p)
                r.add("sweeps", "floor_velocity_db", num(b["floor_velocity_db"][p][i]), "dB re 1e-9 m/s",
                      params=params, **lab)
                r.add("sweeps", "floor_force_db", num(b["floor_force_db"][p][i]), "dB re 1 N", params=params, **lab)
                for q in ("il_force_db", "il_acceleration_db"):
                    for ref, table in b[q].items():
                        r.add("il_sweeps", q, num(table[p][i]), "dB", params=params, reference=ref, **lab)
    return r


def add_requirement(r, table, m, **lab):
    """The rows of one evaluated `require`: its value, its bounds (where
    given) and its verdict, as quantities named after it."""
    q = m["quantity"]
    r.add(table, q, num(m["value"]), m["unit"], **lab)
    for bound in ("lower", "upper"):
        if m[bound] is not None:
            r.add(table, f"{q}_{bound}", num(m[bound]), m["unit"], **lab)
    r.add(table, f"{q}_pass", float(m["pass"]), "", **lab)


def optimize_rows(j):
    r = Rows()
    for rec in j["receivers"]:
        tr = dict(transfer=rec["transfer"], transfer_method=rec["transfer_method"], receiver=rec["receiver"])
        r.add("limit", "limit_dba", num(rec["limit_dba"]), "dB(A)", **tr)
        r.add("limit", "safety_margin_db", num(rec["safety_margin_db"]), "dB", **tr)
        for hz, v in rec["band_limits"]:
            r.add("limit", "band_limit_db", num(v), "dB re 20 uPa", band_hz=hz, **tr)
    key = lambda d: (d["track"], d["index"])
    front, short = {key(d) for d in j["pareto"]}, {key(d) for d in j["shortlist"]}
    for d in j["all"]:
        lab = dict(track=d["track"], design=d["index"], params=dict(map(tuple, d["choices"])))
        r.add("designs", "cost_per_m", num(d["cost_per_m"]), "per m", **lab)
        r.add("designs", "total_dba", num(d["total_dba"]), "dB(A)", **lab)
        r.add("designs", "margin_db", num(d["margin_db"]), "dB", **lab)
        r.add("designs", "pass", float(d["pass"]), "", **lab)
        r.add("designs", "exceedance_db", num(d["exceedance_db"]), "dB", **lab)
        r.add("designs", "pareto", float(key(d) in front), "", **lab)
        r.add("designs", "shortlist", float(key(d) in short), "", **lab)
        r.add("designs", "cheapest", float(j["cheapest"] is not None and key(d) == key(j["cheapest"])), "", **lab)
        for m in d.get("requirements", []):
            add_requirement(r, "designs", m, node=m["node"], **lab)
        for rv in d["receivers"]:
            rl = dict(lab, receiver=rv["receiver"], load=rv["excitation"])
            r.add("designs", "total_dba", num(rv["total_dba"]), "dB(A)", **rl)
            r.add("designs", "margin_db", num(rv["margin_db"]), "dB", **rl)
            r.add("designs", "pass", float(rv["pass"]), "", **rl)
    return r


def same(a, b):
    """Equal floats, NaN equal to NaN, to the last bit."""
    if a is None or b is None:
        return a is None and b is None
    a, b = float(a), float(b)
    return (math.isnan(a) and math.isnan(b)) or a == b


def assert_rows_equal(got, want, what):
    missing = set(want.values) - set(got.values)
    extra = set(got.values) - set(want.values)
    assert not missing and not extra, f"{what}: missing {sorted(missing, key=str)[:5]}, extra {sorted(extra, key=str)[:5]}"
    for k, (v, im, unit) in want.values.items():
        gv, gim, gunit = got.values[k]
        assert same(gv, v) and same(gim, im), f"{what}: {k}: {gv}, {gim} against the JSON's {v}, {im}"
        assert gunit == unit, f"{what}: {k}: unit {gunit!r}, documented {unit!r}"
        for p, pv in want.params[k].items():
            g = got.params[k].get(p)
            assert (same(g, pv) if isinstance(pv, float) else g == pv), f"{what}: {k}: {p} = {g!r}, not {pv!r}"


def csv_rows(path):
    df = pd.read_csv(path, keep_default_na=False, na_values=[""])
    assert list(df.columns[:len(COLUMNS)]) == COLUMNS
    params = list(df.columns[len(COLUMNS):])
    # Numbers are numbers: pandas reads these columns as floats without help.
    for c in ("frequency_hz", "band_hz", "value", "value_im"):
        assert df[c].dtype.kind == "f", f"{c} is {df[c].dtype}"
    r = Rows()
    for row in df.itertuples(index=False, name=None):
        d = dict(zip(df.columns, row))
        labels = {n: d[n] for n in LABELS}
        im = None if math.isnan(d["value_im"]) else d["value_im"]
        unit = label("unit", d["unit"]) or ""
        ps = {p: d[p] for p in params if label(p, d[p]) is not None}
        r.add(d["table"], d["quantity"], d["value"], unit, im=im, params=ps, **labels)
    return r


def split_header(h):
    """`name (unit)` → (name, unit); `name` → (name, "")."""
    if h.endswith(")") and " (" in h:
        name, unit = h.split(" (", 1)
        return name, unit[:-1]
    return h, ""


def cell(v):
    """A number cell as a float (empty: NaN; TRUE/FALSE: 1/0)."""
    return math.nan if v is None else float(v)


def xlsx_rows(path, params_known):
    """The long rows of every sheet but `input` (the last), and the workbook."""
    book = openpyxl.load_workbook(path, read_only=True)
    assert book.sheetnames[-1] == "input"
    r = Rows()
    for sheet in book.sheetnames[:-1]:
        rows = book[sheet].iter_rows(values_only=True)
        header = [split_header(h) for h in next(rows)]
        for cells in rows:
            labels, params, real, parts = {}, {}, {}, {}
            for (name, unit), v in zip(header, cells):
                if name in LABELS:
                    labels[name] = v
                elif name in params_known:
                    if v is not None:
                        params[name] = v
                elif name.endswith(" re") or name.endswith(" im"):
                    parts.setdefault(name[:-3], {"unit": unit})[name[-2:]] = v
                else:
                    real[name] = (v, unit)
            for q, (v, unit) in real.items():
                r.add(sheet, q, cell(v), unit, params=params, **labels)
            for q, p in parts.items():
                r.add(sheet, q, cell(p.get("re")), p["unit"], im=cell(p.get("im")), params=params, **labels)
    return r, book


def drop_absent(got, want):
    """Cells empty because their sheet row has no such quantity (each sheet
    row holds the quantities of its labels; not every quantity has every
    label): the keys the JSON does not have, whose cells are empty."""
    for k in list(got.values):
        v, im, _ = got.values[k]
        if k not in want.values and math.isnan(v) and (im is None or math.isnan(im)):
            del got.values[k]


@pytest.fixture(scope="module")
def tmp(tmp_path_factory):
    return tmp_path_factory.mktemp("tidy")


@pytest.mark.parametrize("example", examples())
def test_solve_csv_and_xlsx_equal_the_json(example, tmp):
    j = json.loads(tvl("solve", example, "--format", "json"))
    want = solve_rows(j)
    name = example.replace("/", "_")
    csv = tmp / f"{name}.csv"
    tvl("solve", example, "--format", "csv", "--output", str(csv))
    assert_rows_equal(csv_rows(csv), want, f"{example} CSV")
    # --bands: the same rows less those per grid frequency.
    tvl("solve", example, "--format", "csv", "--bands", "--output", str(csv))
    bands = Rows()
    for k, v in want.values.items():
        if k[0] not in ("narrow_band", "floor_narrow_band", "il_narrow_band", "rail_narrow_band"):
            bands.values[k], bands.params[k] = v, want.params[k]
    assert_rows_equal(csv_rows(csv), bands, f"{example} CSV --bands")
    book = tmp / f"{name}.xlsx"
    tvl("solve", example, "--format", "xlsx", "--output", str(book))
    params = {p for s in j["sweeps"] for p in s["parameters"]}
    got, wb = xlsx_rows(book, params)
    drop_absent(got, want)
    assert_rows_equal(got, want, f"{example} xlsx")
    inp = wb["input"]
    cells = {row[0]: row[1] for row in inp.iter_rows(values_only=True) if row and row[0] is not None}
    assert cells["file"] == example
    assert cells["tvl version"].count(".") == 2
    lines = [row[1] or "" for row in inp.iter_rows(min_row=6, values_only=True)]
    assert lines == (ROOT / example).read_text().splitlines()


@pytest.mark.parametrize("example", [e for e in examples() if has_limit(e)])
def test_optimize_csv_and_xlsx_equal_the_json(example, tmp):
    j = json.loads(tvl("optimize", example, "--format", "json", "--all"))
    want = optimize_rows(j)
    name = example.replace("/", "_")
    csv = tmp / f"{name}-designs.csv"
    tvl("optimize", example, "--format", "csv", "--all", "--output", str(csv))
    assert_rows_equal(csv_rows(csv), want, f"{example} optimize CSV")
    book = tmp / f"{name}-designs.xlsx"
    tvl("optimize", example, "--format", "xlsx", "--all", "--output", str(book))
    params = {c[0] for d in j["all"] for c in d["choices"]}
    got, _ = xlsx_rows(book, params)
    drop_absent(got, want)
    assert_rows_equal(got, want, f"{example} optimize xlsx")


def test_xlsx_sheets_have_units_frozen_headers_and_numbers(tmp):
    book = tmp / "sweep.xlsx"
    tvl("solve", "examples/sweep-mat.tvl", "--format", "xlsx", "--output", str(book))
    wb = openpyxl.load_workbook(book)
    assert wb.sheetnames == ["tracks", "nodes", "bands", "il_bands", "sweeps", "il_sweeps", "narrow_band",
                             "floor_narrow_band", "il_narrow_band", "input"]
    for ws in wb.worksheets[:-1]:
        assert ws.freeze_panes == "A2", ws.title
        assert all(c.font.b for c in ws[1]), ws.title
    sweeps = wb["sweeps"]
    header = [c.value for c in sweeps[1]]
    assert "mat.s (N/m3)" in header and "mat.thickness (m)" in header, header
    assert "floor_velocity_db (dB re 1e-9 m/s)" in header and "band_hz (Hz)" in header, header
    # From the band on, every cell of every row is a number (none left empty, none text).
    for row in sweeps.iter_rows(min_row=2, values_only=True):
        assert all(type(v) in (int, float) for v in row[header.index("band_hz (Hz)"):]), row
    assert [c.value for c in sweeps["A"][1:]] == ["with_mat"] * 10 * 13
    # Columns as wide as their header.
    for c in sweeps[1]:
        assert sweeps.column_dimensions[c.column_letter].width >= len(c.value), c.value


def test_xlsx_needs_an_output_file():
    out = subprocess.run([TVL, "solve", "examples/table1.tvl", "--format", "xlsx"], cwd=ROOT, capture_output=True)
    assert out.returncode == 2 and out.stdout == b""
    assert b"--output" in out.stderr


def test_optimize_csv_without_all_lists_the_shortlist_front_and_cheapest(tmp):
    j = json.loads(tvl("optimize", "examples/optimize.tvl", "--format", "json"))
    assert "all" not in j
    csv = tmp / "designs-short.csv"
    tvl("optimize", "examples/optimize.tvl", "--format", "csv", "--output", str(csv))
    got = pd.read_csv(csv)
    got = got[got["table"] == "designs"]
    want = {d["index"] for d in j["shortlist"] + j["pareto"] + [j["cheapest"]] if d is not None}
    assert set(got["design"].astype(int)) == want
    cheapest = got[(got["quantity"] == "cheapest") & (got["value"] == 1)]
    assert list(cheapest["design"].astype(int)) == [j["cheapest"]["index"]]
