"""Arrays: dtype, shape, views without copies, and memory that outlives the
Result (no dangling pointers); pickling."""

import gc
import pickle
import weakref

import numpy as np
import pytest

import tvl


@pytest.fixture(scope="module")
def result():
    return tvl.load("examples/table1.tvl").solve()


def test_dtypes_and_shapes(result):
    n = 600  # the file's grid: points=600
    assert result.frequencies.dtype == np.float64 and result.frequencies.shape == (n,)
    for t in result.tracks.values():
        assert len(t.node_names) == len(t.depths) == len(t.areas)
        for name in t.node_names:
            a = t.node(name)
            assert a.dtype == np.complex128 and a.shape == (n,)
        for a in (t.floor_force, t.floor_velocity, t.floor_acceleration):
            assert a.dtype == np.complex128 and a.shape == (n,)
        b = t.bands
        assert b["nominal_hz"].shape == b["floor_velocity_db"].shape == (13,)
        assert b["number"].dtype == np.int32
    il = result.insertion_loss("with_mat", "no_mat")
    assert il.acceleration_db.shape == (13,) and il.narrow_acceleration_db.shape == (n,)
    assert np.asarray(il).tolist() == il.acceleration_db.tolist()


def test_views_are_read_only_and_shared(result):
    t = result.tracks["with_mat"]
    a, b = t.node("mat"), t.node("mat")
    assert np.shares_memory(a, b), "each access is a view of the same memory, not a copy"
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0] = 0


def test_arrays_survive_the_result():
    r = tvl.load("examples/table1.tvl").solve()
    keep = r.tracks["with_mat"].node("mat")
    f = r.frequencies
    want = keep.copy()
    ref = weakref.ref(r._sol)
    del r
    gc.collect()
    # The array holds the solution alive: the memory is still there and the same.
    assert ref() is not None
    junk = [np.ones(10_000) for _ in range(100)]
    assert np.array_equal(keep, want) and f[0] == 1.0
    del keep, f, junk
    gc.collect()
    assert ref() is None, "once the arrays go, the solution is freed"


def test_model_and_result_pickle(result):
    m = pickle.loads(pickle.dumps(result.model))
    assert m.text == result.model.text and m.name == result.model.name
    r = pickle.loads(pickle.dumps(result))
    # Solved again on unpickling: the same numbers, digit for digit.
    assert r.to_json() == result.to_json()
    assert r.quantity == result.quantity


def test_tracks_view_of_the_model(result):
    tracks = result.model.tracks
    assert list(tracks) == ["no_mat", "with_mat"]
    t = tracks["with_mat"]
    assert t.nodes[0] == "wagon" and t["mat"].kind == "mat"
    assert t["mat"].parameters == {"thickness": 0.04, "s": 20e6, "rho": 10.0, "damp": 0.15}
    assert t["ballast_upper"]["E"] == 200e6 and t["floor"]["coupling"] == "rigid"
    assert t.loads == [("unsprung", 1000.0, 0.0)]
    assert np.array_equal(t.frequencies, result.tracks["with_mat"].frequencies)
    assert result.model.comparisons == [("with_mat", "no_mat")]
