"""The models `with_values` derives from one file share a cache of layer
stiffnesses, band weights and elimination states: their results equal the
same models loaded fresh (a cache of their own), to the bit, whatever was
solved before."""

import random
import warnings

import numpy as np

import tvl
from conftest import ROOT

TABLE1 = (ROOT / "examples" / "table1.tvl").read_text()
ALT3 = (ROOT / "bench" / "table2-alt3.tvl").read_text()

BAND_KEYS = ("floor_velocity_db", "floor_force_db", "floor_velocity_rms", "floor_force_rms", "floor_acceleration_rms")


def fresh(model):
    """The same model checked from its text, alone in its family."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return tvl.loads(model.text, name=model.name, dir=ROOT / "examples")


def assert_same(a, b):
    assert list(a.tracks) == list(b.tracks)
    for name in a.tracks:
        ba, bb = a.tracks[name].bands, b.tracks[name].bands
        for k in BAND_KEYS:
            assert np.array_equal(ba[k], bb[k]), (name, k)
        if a.spectra:
            for q in ("floor_force", "floor_velocity"):
                assert np.array_equal(getattr(a.tracks[name], q), getattr(b.tracks[name], q)), (name, q)
    for ca, cb in zip(a.comparisons, b.comparisons):
        assert np.array_equal(ca.force_db, cb.force_db)
        assert np.array_equal(ca.acceleration_db, cb.acceleration_db)


def test_variants_equal_the_same_files_loaded_fresh():
    base = tvl.loads(TABLE1, name="table1.tvl", dir=ROOT / "examples")
    keys = [
        ("with_mat.mat.s", lambda r: r.uniform(5e6, 1e8)),
        ("with_mat.ballast_lower.E", lambda r: r.uniform(1e8, 3e8)),
        ("with_mat.wagon.mass", lambda r: r.uniform(1e4, 3e4)),
        ("no_mat.ballast_upper.E", lambda r: r.uniform(1e8, 3e8)),
    ]
    rng = random.Random(18)
    variants = []
    for _ in range(12):
        key, draw = rng.choice(keys)
        variants.append(base.with_values({key: draw(rng)}))
    # Solved in one order, then in another, then each in a family of its own.
    first = [v.solve(spectra=False) for v in variants]
    order = list(range(len(variants)))
    rng.shuffle(order)
    again = {i: variants[i].solve(spectra=False) for i in order}
    for i, v in enumerate(variants):
        alone = fresh(v).solve(spectra=False)
        assert_same(first[i], alone)
        assert_same(again[i], alone)
    # With every spectrum kept, too.
    for v in variants[:3]:
        assert_same(v.solve(), fresh(v).solve())


def test_a_loop_over_the_mat_equals_each_model_loaded_fresh():
    base = tvl.loads(ALT3, name="alt3.tvl")
    values = np.geomspace(5e6, 1e8, 25)
    loop = [base.with_values({"alt3.mat.s": float(s)}).solve(spectra=False) for s in values]
    # A variant of a variant, and the base itself, after the loop.
    twice = base.with_values({"alt3.mat.s": 7e6}).with_values({"alt3.ballast.E": 1.2e8})
    assert_same(twice.solve(spectra=False), fresh(twice).solve(spectra=False))
    assert_same(base.solve(spectra=False), fresh(base).solve(spectra=False))
    for s, r in zip(values, loop):
        assert_same(r, fresh(base.with_values({"alt3.mat.s": float(s)})).solve(spectra=False))
