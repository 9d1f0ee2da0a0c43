"""optimize and damping equal `tvl optimize` and `tvl damping`."""

import pytest

import tvl
from conftest import cli


def test_optimize_equals_the_command():
    o = tvl.optimize(tvl.load("examples/optimize.tvl"))
    assert o.to_json() == cli("optimize", "examples/optimize.tvl", "--format", "json", "--all").stdout
    assert o.cheapest is not None and o.cheapest in o.designs
    assert len(o.designs) == 18
    assert "cheapest" in repr(o)


def test_optimize_needs_a_limit():
    with pytest.raises(ValueError, match="limit"):
        tvl.optimize(tvl.load("examples/table1.tvl"))
    with pytest.raises(TypeError):
        tvl.optimize("examples/optimize.tvl")


@pytest.mark.parametrize(
    "kwargs, args",
    [
        (dict(subsystems=200, cov=0.3), ["--subsystems", "200", "--cov", "0.3"]),
        (dict(subsystems=100, cov=(0.05, 0.5), steps=3, seed=7), ["-n", "100", "--cov", "0.05..0.5", "--steps", "3", "--seed", "7"]),
        (dict(subsystems=100, cov="20%", damp="5%"), ["-n", "100", "--cov", "20%", "--damp", "5%"]),
    ],
)
def test_damping_equals_the_command(kwargs, args):
    d = tvl.damping(**kwargs)
    assert d.to_json() == cli("damping", *args, "--format", "json").stdout
    assert d.cov.shape == d.half_power.shape


def test_damping_refuses_bad_arguments():
    with pytest.raises(ValueError, match="cov"):
        tvl.damping(100, cov=30)
    with pytest.raises(ValueError, match="subsystems"):
        tvl.damping(0, cov=0.3)
    with pytest.raises(ValueError):
        tvl.damping(100, cov=0.3, damp=0)


def test_receivers_and_excitations_as_the_command():
    m = tvl.load("examples/receivers.tvl")
    o = tvl.optimize(m)
    assert o.to_json() == cli("optimize", "examples/receivers.tvl", "--format", "json", "--all").stdout
    assert [r["receiver"] for r in o.receivers] == ["bedroom", "office"]
    assert all(len(d["receivers"]) == 2 for d in o.designs)
    assert {d["excitation"] for d in o.designs} <= {"freight", "passenger"}
    r = m.solve()
    lims = r.limits
    assert [lim["receiver"] for lim in lims] == ["bedroom", "office"]
    assert r.limit["receiver"] == "bedroom"
    assert lims[1]["tracks"][0]["excitation"] in ("freight", "passenger")
    assert len(lims[1]["tracks"][0]["under"]) == 2
