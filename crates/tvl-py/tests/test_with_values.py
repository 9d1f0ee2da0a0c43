"""`Model.with_values` equals editing the text."""

import warnings

import numpy as np
import pytest

import tvl
from conftest import ROOT

TABLE1 = (ROOT / "examples" / "table1.tvl").read_text()


def solved_json(text, name="examples/table1.tvl"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return tvl.loads(text, name=name, dir=ROOT / "examples").solve().to_json()


@pytest.fixture
def table1():
    return tvl.load("examples/table1.tvl")


def test_replacing_a_value_equals_editing_the_text(table1):
    edited = TABLE1.replace("s=20MN/m3", "s=30MN/m3")
    m = table1.with_values({"with_mat.mat.s": 30e6})
    assert m.tracks["with_mat"]["mat"]["s"] == 30e6
    assert m.solve().to_json() == solved_json(edited)
    # The original is unchanged.
    assert table1.tracks["with_mat"]["mat"]["s"] == 20e6


def test_text_values_and_several_keys(table1):
    edited = TABLE1.replace("thickness=40mm", "thickness=60mm").replace(
        "mass_spring wagon    mass=22500kg k=8MN/m   damp=10%\n  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%\n  spread angle=26.6deg length=2.6m width=0.3m\n  layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%\n  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%\n  mat",
        "mass_spring wagon    mass=22500kg k=8MN/m   damp=10%\n  mass_spring unsprung mass=1500kg  k=395GN/m damp=10%\n  spread angle=26.6deg length=2.6m width=0.3m\n  layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%\n  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=180MPa damp=15%\n  mat",
    )
    assert edited.count("E=180MPa") == 1
    m = table1.with_values({"with_mat.mat.thickness": "60mm", "with_mat.ballast_lower.E": 180e6})
    assert m.solve().to_json() == solved_json(edited)


def test_an_alternative_replaces_the_other_one(table1):
    # The mat's stiffness as k: `s=` goes, `k=` comes.
    m = table1.with_values({"with_mat.mat.k": 2e7})
    p = m.tracks["with_mat"]["mat"].parameters
    assert p["k"] == 2e7 and "s" not in p
    assert "s=20MN/m3" not in m.text and "k=2e7N/m" in m.text


def test_an_option_not_written_is_added(table1):
    m = table1.with_values({"with_mat.ballast_upper.sublayers": 3})
    assert m.tracks["with_mat"]["ballast_upper"]["sublayers"] == 3
    assert len(m.tracks["with_mat"].nodes) == len(table1.tracks["with_mat"].nodes) + 2
    assert m.solve().to_json() == solved_json(
        TABLE1.replace(
            "layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15%\n  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%\n  mat",
            "layer ballast_upper thickness=0.3m rho=2100kg/m3 E=200MPa damp=15% sublayers=3\n  layer ballast_lower thickness=0.3m rho=2100kg/m3 E=160MPa damp=15%\n  mat",
        )
    )


def test_numbers_round_trip_exactly(table1):
    for v in (1.0 / 3.0 * 1e7, 2.718281828459045e7, 12345678.9):
        m = table1.with_values({"with_mat.mat.s": v})
        assert m.tracks["with_mat"]["mat"]["s"] == v


@pytest.mark.parametrize(
    "values, message",
    [
        ({"nope.mat.s": 1.0}, "no track `nope`"),
        ({"with_mat.pad.s": 1.0}, "no component `pad`"),
        ({"with_mat.mat.E": 1.0}, "no parameter `E`"),
        ({"with_mat.mat": 1.0}, "TRACK.COMPONENT.PARAM"),
        ({"with_mat.mat.s": float("nan")}, "not a finite number"),
        ({"with_mat.mat.s": [1, 2]}, "a value is a number"),
        ({"with_mat.mat.s": True}, "not a bool"),
        ({"with_mat.ballast_upper.sublayers": 2.5}, "whole number"),
        ({"with_mat.floor.coupling": 1.0}, "words"),
        ({"with_mat.mat.s": 1.0, "with_mat.mat.k": 1.0}, "same option"),
    ],
)
def test_bad_keys_are_value_errors(table1, values, message):
    with pytest.raises(ValueError, match=message):
        table1.with_values(values)


def test_bad_values_are_model_errors_with_diagnostics(table1):
    with pytest.raises(tvl.ModelError) as e:
        table1.with_values({"with_mat.mat.s": -1.0})
    assert [d.code for d in e.value.errors] == ["tvl::range"]
    with pytest.raises(tvl.ModelError) as e:
        table1.with_values({"with_mat.mat.thickness": "40 furlongs"})
    assert e.value.errors


def test_a_python_sweep_equals_the_files_sweep():
    model = tvl.load("examples/sweep-mat.tvl")
    (s,) = model.solve().sweeps
    assert s.values.shape == (10, 2) and s.parameters == ["mat.s", "mat.thickness"]
    # The same grid point by point: the file without its sweep lines, with_values at each point.
    text = "\n".join(l for l in model.text.splitlines() if not l.strip().startswith("sweep "))
    base = tvl.loads(text, name="sweep-mat.tvl", dir=ROOT / "examples")
    for p, vals in enumerate(s.values):
        keys = {f"{s.track}.{name}": float(v) for name, v in zip(s.parameters, vals)}
        one = base.with_values(keys).solve(spectra=False)
        assert np.allclose(one.tracks[s.track].bands["floor_velocity_db"], s.floor_velocity_db[p], rtol=0, atol=1e-9)
        il = one.insertion_loss("with_mat", "no_mat").acceleration_db
        assert np.allclose(il, s.il_acceleration_db["no_mat"][p], rtol=0, atol=1e-9)
