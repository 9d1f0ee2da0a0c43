"""Builders of the reference dicts (plain SI values) that the cross-check models use.

Each function returns the dict that `reference_solver.py` reads for one chain
item or one load (the format is in that module's docstring). `collector(models)`
gives the `model(name, tvl, ref)` function with which a models module appends
its models, in file order, to its own list.
"""

from __future__ import annotations

import math

DEG = math.pi / 180.0


def ms(name, **p):
    return {"kind": "mass_spring", "name": name, **p}


def mass(name, m):
    return {"kind": "mass", "name": name, "mass": m}


def spring(name, **p):
    return {"kind": "spring", "name": name, **p}


def mat(name, **p):
    return {"kind": "mat", "name": name, **p}


def layer(name, **p):
    return {"kind": "layer", "name": name, **p}


def rock(name, **p):
    return {"kind": "rock", "name": name, **p}


def spread(**p):
    return {"kind": "spread", **p}


def load(target, amplitude, phase=0.0):
    return {"target": target, "amplitude": amplitude, "phase": phase}



def collector(models: list):
    """The `model(name, tvl, ref)` function that appends to `models`."""

    def model(name, tvl, ref):
        models.append((name, tvl, ref))

    return model
