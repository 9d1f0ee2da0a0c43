"""Every example loads and solves, and its results equal the command's JSON
to the last digit."""

import json
import warnings

import numpy as np
import pytest

import tvl
from conftest import EXAMPLES, cli, cli_diagnostics, rel



def _loads_ok(path):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            tvl.load(rel(path))
        return True
    except tvl.ModelError:
        return False


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_equals_cli_json(path):
    name = rel(path)
    p = cli("solve", name, "--format", "json", check=False)
    if not _loads_ok(path):
        # A file with errors (the tutorial's deliberate mistakes): the CLI refuses it too.
        assert p.returncode == 1
        with pytest.raises(tvl.ModelError):
            tvl.load(name)
        return
    assert p.returncode == 0, p.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = tvl.load(name).solve()
    # The very text, digit for digit.
    assert result.to_json() == p.stdout
    # And the arrays are the numbers of that JSON.
    doc = json.loads(p.stdout)
    for t in doc["tracks"]:
        tr = result.tracks[t["name"]]
        assert np.array_equal(tr.frequencies, np.array(t["frequency_hz"]))
        for n in t["nodes"]:
            z = np.array([complex(*x) for x in n["displacement_m"]])
            assert np.array_equal(tr.node(n["name"], "disp"), z)
        fv = np.array([complex(*x) for x in t["floor"]["velocity_m_s"]])
        assert np.array_equal(tr.floor_velocity, fv)
        b = tr.bands
        assert np.array_equal(b["nominal_hz"], np.array(t["bands"]["nominal_hz"]))
        got = b["floor_velocity_db"]
        want = np.array([np.nan if x is None else x for x in t["bands"]["floor_velocity_db"]], dtype=float)
        # JSON writes a level that is not finite (−∞ dB) as null.
        assert np.array_equal(np.where(np.isfinite(got), got, np.nan), want, equal_nan=True)
    for c in doc["comparisons"]:
        il = result.insertion_loss(c["track"], c["reference"])
        assert il.acceleration_db.tolist() == c["bands"]["il_acceleration_db"]
        assert il.force_db.tolist() == c["bands"]["il_force_db"]
        assert il.narrow_acceleration_db.tolist() == c["il_acceleration_db"]
    assert len(result.sweeps) == len(doc["sweeps"])
    for s, js in zip(result.sweeps, doc["sweeps"]):
        assert s.track == js["track"] and s.parameters == js["parameters"]
        assert s.values.tolist() == js["values"]
    if "limit" in doc:
        lim = result.limit
        assert lim["all_pass"] == doc["limit"]["all_pass"]
        assert [a["total_dba"] for a in lim["tracks"]] == [a["total_dba"] for a in doc["limit"]["tracks"]]
    else:
        assert result.limit is None
    assert len(result.excitations) == len(doc.get("excitations", []))


def test_table1_insertion_loss_prints_bands():
    r = tvl.load("examples/table1.tvl").solve()
    text = str(r.insertion_loss("with_mat", "no_mat"))
    assert text.splitlines()[0].startswith("insertion loss of with_mat against no_mat")
    # One line per band of the file's 20–315 Hz, as `tvl solve` prints them.
    table = cli("solve", "examples/table1.tvl").stdout
    assert text.splitlines()[-1] in table
    with pytest.raises(KeyError, match="with_mat against no_mat"):
        r.insertion_loss("no_mat", "with_mat")


def test_bands_only_solve_has_the_same_band_values():
    m = tvl.load("examples/table1.tvl")
    full, lean = m.solve(), m.solve(spectra=False)
    assert not lean.spectra and len(lean.frequencies) == 0
    for name in full.tracks:
        a, b = full.tracks[name].bands, lean.tracks[name].bands
        assert np.allclose(a["floor_velocity_db"], b["floor_velocity_db"], rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="spectra=True"):
        lean.to_json()


def test_quantity_vel_is_i_omega_u():
    r = tvl.load("examples/table1.tvl").solve(quantity="vel")
    t = r.tracks["with_mat"]
    w = 2 * np.pi * t.frequencies
    assert np.allclose(t.node("mat"), 1j * w * t.node("mat", "disp"), rtol=1e-15, atol=0)
    assert np.allclose(t.node("mat", "acc"), -(w**2) * t.node("mat", "disp"), rtol=1e-15, atol=0)
    with pytest.raises(ValueError):
        tvl.load("examples/table1.tvl").solve(quantity="speed")
    with pytest.raises(KeyError, match="no node"):
        t.node("nothing")


def test_diagnostics_of_examples_equal_check_json():
    got = []
    for p in EXAMPLES:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                diags = tvl.load(rel(p)).warnings
        except tvl.ModelError as e:
            diags = e.diagnostics
        got += [(d.file, d.code, d.severity, d.line, d.column, d.message, d.help) for d in diags]
    assert got == cli_diagnostics(*map(rel, EXAMPLES))
