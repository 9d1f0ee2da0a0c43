"""``tvl optimize`` and ``tvl damping`` from Python: ``optimize``, ``Optimization``,
``damping``, ``Damping``."""

from __future__ import annotations

import json as _json
from typing import List, Optional, Tuple, Union

import numpy as np

from . import _tvl
from ._errors import _solve_error
from ._model import Model


class Optimization:
    """The search of ``tvl optimize``: every design of the file's ``choose``
    alternatives against its ``limit``, as ``tvl optimize --format json --all``.
    ``designs`` are dicts (track, index, choices, cost_per_m, total_dba,
    margin_db, pass, and the governing receiver, excitation and
    exceedance_db, and per receiver its verdict in receivers), every design
    in the search order; ``receivers`` every receiver's limit; ``cheapest`` is the
    cheapest design that meets the limit (or None); ``shortlist`` the
    cheapest compliant designs (ten); ``pareto`` the cost–level front,
    cheapest first; ``sensitivity`` per ``choose`` how level and cost move
    over its values, the other choices at the optimum."""

    def __init__(self, text: str) -> None:
        self._text = text
        d = _json.loads(text)
        self.limit_dba: float = d["limit_dba"]
        self.receivers: List[dict] = d["receivers"]
        self.designs: List[dict] = d["all"]
        self.cheapest: Optional[dict] = d["cheapest"]
        self.pareto: List[dict] = d["pareto"]
        self.shortlist: List[dict] = d["shortlist"]
        self.sensitivity: List[dict] = d["sensitivity"]

    def to_json(self) -> str:
        """The text of ``tvl optimize --format json --all``."""
        return self._text

    def to_pandas(self):
        """One row per design (a dict of arrays without pandas)."""
        rows = {
            "track": [d["track"] for d in self.designs],
            "choices": [" ".join(f"{k}={v}" for k, v in d["choices"]) for d in self.designs],
            "cost_per_m": [np.nan if d["cost_per_m"] is None else d["cost_per_m"] for d in self.designs],
            "total_dba": [d["total_dba"] for d in self.designs],
            "margin_db": [d["margin_db"] for d in self.designs],
            "pass": [d["pass"] for d in self.designs],
            "receiver": [d["receiver"] for d in self.designs],
            "excitation": [d["excitation"] for d in self.designs],
            "exceedance_db": [d["exceedance_db"] for d in self.designs],
        }
        try:
            import pandas as pd
        except ImportError:
            return {k: np.array(v) for k, v in rows.items()}
        return pd.DataFrame(rows)

    def __repr__(self) -> str:
        best = "none meets the limit"
        if self.cheapest:
            c = self.cheapest
            ch = " ".join(f"{k}={v}" for k, v in c["choices"]) or "as written"
            best = f"cheapest: {c['track']} with {ch} (cost {c['cost_per_m']}, {c['total_dba']:.1f} dB(A))"
        return f"<tvl.Optimization {len(self.designs)} designs, limit {self.limit_dba} dB(A); {best}>"


def optimize(model: Model) -> Optimization:
    """``tvl optimize``: every combination of the model's ``choose``
    alternatives, in parallel, the GIL released. Raises ValueError without a
    ``limit``, SolveError when the designs are too many or one fails."""
    if not isinstance(model, Model):
        raise TypeError("optimize() takes a tvl.Model")
    try:
        return Optimization(model._checked.optimize())
    except _tvl.SolveFailed as e:
        raise _solve_error(e) from None


class Damping:
    """``tvl damping``: the apparent damping of a random granular layer per
    cov value. ``cov``, ``half_power``, ``least_squares`` (damping ratios)
    and ``resonance_ratio`` are arrays over the points."""

    def __init__(self, text: str) -> None:
        self._text = text
        d = _json.loads(text)
        self.subsystems: int = d["subsystems"]
        self.seed: int = d["seed"]
        self.material_damping: float = d["material_damping"]
        pts = d["points"]
        self.cov = np.array([p["cov"] for p in pts], dtype=float)
        self.half_power = np.array([p["half_power_damping"] for p in pts], dtype=float)
        self.least_squares = np.array([p["least_squares_damping"] for p in pts], dtype=float)
        self.resonance_ratio = np.array([p["resonance_ratio"] for p in pts], dtype=float)

    def to_json(self) -> str:
        """The text of ``tvl damping --format json``."""
        return self._text

    def __repr__(self) -> str:
        rows = "\n".join(
            f"{100 * c:>8.1f}   {h:>12.4f}   {l:>15.4f}   {r:>10.4f}"
            for c, h, l, r in zip(self.cov, self.half_power, self.least_squares, self.resonance_ratio)
        )
        return f"   cov %   ξ half-power   ξ least squares   f₀/f₀,mean\n{rows}"


def _ratio_text(x: Union[float, str], what: str) -> str:
    if isinstance(x, str):
        return x
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(f"{what} is a number (0.3) or a str ('30%'), not {type(x).__name__}")
    return repr(float(x))


def damping(
    subsystems: int = 1000,
    cov: Union[float, str, Tuple[float, float]] = 0.3,
    *,
    steps: int = 10,
    seed: int = 1,
    damp: Union[float, str] = 0.02,
) -> Damping:
    """``tvl damping --subsystems N --cov X``: ``cov`` is one value (0.3,
    "30%") or a range (a pair, or "0.05..0.5") of ``steps`` values; ``damp``
    is the material damping ratio. Raises ValueError on bad arguments."""
    if isinstance(cov, tuple):
        if len(cov) != 2:
            raise ValueError("a cov range is a pair (FROM, TO)")
        cov_text = f"{_ratio_text(cov[0], 'cov')}..{_ratio_text(cov[1], 'cov')}"
    else:
        cov_text = _ratio_text(cov, "cov")
    for name, v in (("subsystems", subsystems), ("steps", steps), ("seed", seed)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise ValueError(f"{name} is a whole number ≥ 0, not {v!r}")
    return Damping(_tvl.damping(subsystems, cov_text, steps, seed, _ratio_text(damp, "damp")))
