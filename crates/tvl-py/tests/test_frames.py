"""to_pandas (and its dicts of arrays without pandas), plot and the Jupyter view."""

import sys

import numpy as np
import pytest

import tvl


@pytest.fixture(scope="module")
def result():
    return tvl.load("examples/table1.tvl").solve(quantity="vel")


def test_tidy_frames(result):
    pd = pytest.importorskip("pandas")
    f = result.to_pandas()
    assert set(f) == {"spectra", "bands", "insertion_loss"}
    s = f["spectra"]
    assert isinstance(s, pd.DataFrame)
    assert list(s.columns) == ["track", "node", "quantity", "frequency_hz", "value", "unit"]
    v = s[(s.track == "with_mat") & (s.node == "mat")]
    assert (v.unit == "m/s").all() and (v.quantity == "velocity").all()
    assert np.array_equal(v.value.to_numpy(), result.tracks["with_mat"].node("mat"))
    b = f["bands"]
    lv = b[(b.track == "no_mat") & (b.quantity == "floor_velocity_db")]
    assert lv.value.tolist() == result.tracks["no_mat"].bands["floor_velocity_db"].tolist()
    assert set(b.unit) == {"dB re 1e-9 m/s", "dB re 5e-8 m/s", "dB re 1 N"}
    il = f["insertion_loss"]
    band = il[(il.resolution == "band") & (il.quantity == "il_acceleration_db")]
    assert band.value.tolist() == result.insertion_loss("with_mat", "no_mat").acceleration_db.tolist()


def test_without_pandas_dicts_of_arrays(result, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    f = result.to_pandas()
    assert isinstance(f["bands"], dict)
    assert isinstance(f["bands"]["value"], np.ndarray)
    assert len(f["spectra"]["value"]) == len(f["spectra"]["track"])


def test_sweep_frames():
    pytest.importorskip("pandas")
    f = tvl.load("examples/sweep-mat.tvl").solve().to_pandas()
    s = f["sweeps"]
    assert {"mat.s", "mat.thickness", "point", "nominal_hz", "value", "unit"} <= set(s.columns)
    assert s.point.nunique() == 10


def test_html_view(result):
    html = result._repr_html_()
    assert html.count("<table>") == 2 and "IL_a" in html and "with_mat" in html


@pytest.mark.parametrize("what", [None, "insertion-loss", "accelerations", "floor"])
def test_plot_returns_a_figure(result, what):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    fig = result.plot(what)
    assert isinstance(fig, mpl.figure.Figure)
    assert fig.axes[0].get_lines()
    plt.close(fig)


def test_plot_refuses_what_it_cannot_draw(result):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    with pytest.raises(ValueError):
        result.plot("nonsense")
    with pytest.raises(KeyError):
        result.plot("floor", track="nope")
