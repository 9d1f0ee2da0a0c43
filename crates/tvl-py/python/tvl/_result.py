"""A solved model: ``Result``, ``TrackResult``, ``InsertionLoss``, ``Sweep``.

The arrays are views of the extension's solution; ``Result.to_pandas`` builds
its tables with ``_frames``, ``Result.plot`` draws with ``_plot``.
"""

from __future__ import annotations

import json as _json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Tuple

import numpy as np

from ._frames import _Columns

if TYPE_CHECKING:
    from ._model import Model

# Units of the quantities, for tables and frames.
_NODE_UNITS = {"disp": "m", "vel": "m/s", "acc": "m/s2"}
_NODE_NAMES = {"disp": "displacement", "vel": "velocity", "acc": "acceleration"}


def _hz(x: float) -> str:
    return f"{x:g}"


class InsertionLoss:
    """The insertion loss of ``track`` against ``reference`` (positive:
    ``track`` transmits less), dB.

    ``nominal_hz``, ``force_db`` (IL_F) and ``acceleration_db`` (IL_a) are
    per third-octave band; ``frequencies``, ``narrow_force_db`` and
    ``narrow_acceleration_db`` per frequency (empty for ``spectra=False``).
    ``np.asarray(il)`` is the band IL_a.
    """

    def __init__(self, track: str, reference: str, d: Mapping[str, np.ndarray], frequencies: np.ndarray) -> None:
        self.track = track
        self.reference = reference
        self.number: np.ndarray = d["number"]
        self.nominal_hz: np.ndarray = d["nominal_hz"]
        self.force_db: np.ndarray = d["band_il_force_db"]
        self.acceleration_db: np.ndarray = d["band_il_acceleration_db"]
        self.frequencies: np.ndarray = frequencies
        self.narrow_force_db: np.ndarray = d["il_force_db"]
        self.narrow_acceleration_db: np.ndarray = d["il_acceleration_db"]

    def __array__(self, dtype=None, copy=None):
        a = np.array(self.acceleration_db, dtype=dtype)
        return a

    def __len__(self) -> int:
        return len(self.nominal_hz)

    def as_dict(self) -> Dict[float, Tuple[float, float]]:
        """``{nominal_hz: (IL_F, IL_a)}``."""
        return {float(n): (float(f), float(a)) for n, f, a in zip(self.nominal_hz, self.force_db, self.acceleration_db)}

    def __repr__(self) -> str:
        lines = [
            f"insertion loss of {self.track} against {self.reference} (positive: {self.track} transmits less)",
            f"  {'band Hz':>8}  {'IL_F dB':>10}  {'IL_a dB':>10}",
        ]
        for n, f, a in zip(self.nominal_hz, self.force_db, self.acceleration_db):
            lines.append(f"  {_hz(n):>8}  {f:>10.2f}  {a:>10.2f}")
        return "\n".join(lines)

    __str__ = __repr__


class TrackResult:
    """One solved track. ``nodes`` maps node names (top to the rock) to
    complex responses of the result's quantity; ``floor_force`` (N),
    ``floor_velocity`` (m/s) and ``floor_acceleration`` (m/s²) are complex;
    ``bands`` holds the third-octave values. Arrays are read-only views
    of the solution (the displacement ones without a copy)."""

    # Read from the solution when first asked for: a loop over variants that
    # reads one band table builds nothing else. It holds the solution, not
    # the Result (which holds it): without a reference cycle a Result and
    # its solution are freed as soon as they are dropped, not by a later
    # pass of the garbage collector.
    def __init__(self, result: "Result", index: int, name: str) -> None:
        self._sol = result._sol
        self._quantity = result.quantity
        self._i = index
        self.name = name
        self._node_names: Optional[List[str]] = None
        self._geometry: Optional[List[Tuple[Optional[float], Optional[float]]]] = None

    @property
    def node_names(self) -> List[str]:
        """The node names, top to the rock."""
        if self._node_names is None:
            self._node_names = self._sol.node_names(self._i)
        return self._node_names

    def _geo(self) -> List[Tuple[Optional[float], Optional[float]]]:
        if self._geometry is None:
            self._geometry = self._sol.node_geometry(self._i)
        return self._geometry

    @property
    def depths(self) -> List[Optional[float]]:
        """Each node's depth below the ``spread``, m (None above it)."""
        return [g[0] for g in self._geo()]

    @property
    def areas(self) -> List[Optional[float]]:
        """Each node's spread area, m² (None above the ``spread``)."""
        return [g[1] for g in self._geo()]

    @property
    def footprint_area(self) -> float:
        """The footprint area on the rock A_t, m²."""
        return self._sol.footprint_area(self._i)

    @property
    def applied_load(self) -> float:
        """The track's applied load, N: the magnitude of the resultant of its
        load phasors (what the insertion losses divide the responses by)."""
        return self._sol.applied_load(self._i)

    @property
    def frequencies(self) -> np.ndarray:
        """The frequency grid, Hz (empty for ``spectra=False``)."""
        return self._sol.frequencies(self._i)

    def node(self, name: str, quantity: Optional[str] = None) -> np.ndarray:
        """The complex response of node ``name``: displacement (m), velocity
        (m/s) or acceleration (m/s²); default: the result's quantity."""
        q = quantity or self._quantity
        if q not in _NODE_UNITS:
            raise ValueError(f'quantity is "disp", "vel" or "acc", not {q!r}')
        try:
            j = self.node_names.index(name)
        except ValueError:
            raise KeyError(f"track {self.name!r} has no node {name!r} (its nodes: {', '.join(self.node_names)})") from None
        return self._sol.node(self._i, j, q)

    @property
    def nodes(self) -> Dict[str, np.ndarray]:
        return {n: self.node(n) for n in self.node_names}

    @property
    def floor_force(self) -> np.ndarray:
        return self._sol.floor(self._i, "force")

    @property
    def floor_velocity(self) -> np.ndarray:
        return self._sol.floor(self._i, "velocity")

    @property
    def floor_acceleration(self) -> np.ndarray:
        return self._sol.floor(self._i, "acceleration")

    @property
    def bands(self) -> Dict[str, np.ndarray]:
        """``number``, ``nominal_hz``, ``floor_velocity_db`` (re 1e-9 m/s),
        ``floor_velocity_db_re_5e8``, ``floor_force_db`` (re 1 N) and the RMS
        values ``floor_velocity_rms``, ``floor_force_rms``, ``floor_acceleration_rms``."""
        # A new dict on every call, made by the extension.
        return self._sol.track_bands(self._i)

    def __repr__(self) -> str:
        return f"<tvl.TrackResult {self.name!r}: {len(self.node_names)} nodes, {len(self.frequencies)} frequencies>"


@dataclass(frozen=True)
class Sweep:
    """A ``sweep`` grid: per point (rows) the parameter values in SI and the
    band values (columns: ``nominal_hz``); IL per comparison reference."""

    track: str
    parameters: List[str]
    values: np.ndarray
    nominal_hz: np.ndarray
    floor_velocity_db: np.ndarray
    floor_force_db: np.ndarray
    il_acceleration_db: Dict[str, np.ndarray]
    il_force_db: Dict[str, np.ndarray]


def _arrays(x: Any) -> Any:
    """JSON values with lists of numbers as float arrays (null → nan)."""
    if isinstance(x, dict):
        return {k: _arrays(v) for k, v in x.items()}
    if isinstance(x, list) and x and all(v is None or isinstance(v, (int, float)) and not isinstance(v, bool) for v in x):
        return np.array([np.nan if v is None else v for v in x], dtype=float)
    if isinstance(x, list):
        return [_arrays(v) for v in x]
    return x


def _resolve(model: Model, quantity: str, bands: bool, spectra: bool) -> "Result":
    return model.solve(quantity, bands=bands, spectra=spectra)


class Result:
    """A solved model (from :meth:`Model.solve`).

    ``tracks`` maps names to :class:`TrackResult`; :meth:`insertion_loss`
    gives a comparison of the file; ``limit``, ``excitations`` and ``sweeps``
    are there when the file has them. :meth:`to_json` is ``tvl solve
    --format json``; :meth:`to_pandas` gives tidy frames; :meth:`plot` the
    figures of ``tvl plot``. A Result pickles as its model and options and
    is solved again on unpickling (the solve is deterministic: the same
    numbers).
    """

    def __init__(self, model: Model, sol: Any, quantity: str, bands: bool) -> None:
        self.model = model
        self._sol = sol
        self.quantity = quantity
        self.bands = bands
        names = sol.track_names()
        self.tracks: Dict[str, TrackResult] = {n: TrackResult(self, i, n) for i, n in enumerate(names)}
        self._summary: Optional[dict] = None

    @property
    def spectra(self) -> bool:
        """Whether per-frequency responses are held."""
        return self._sol.spectra

    @property
    def frequencies(self) -> np.ndarray:
        """The frequency grid of the first track, Hz (each track has its own
        as ``tracks[name].frequencies``; they may differ)."""
        return next(iter(self.tracks.values())).frequencies

    @property
    def comparisons(self) -> List[InsertionLoss]:
        """Every comparison of the file, in file order."""
        names = list(self.tracks)
        out = []
        for i, (t, r) in enumerate(self._sol.comparisons()):
            out.append(InsertionLoss(names[t], names[r], self._sol.comparison(i), self.tracks[names[t]].frequencies))
        return out

    def insertion_loss(self, track: str, reference: str) -> InsertionLoss:
        """The file's comparison ``compare TRACK against REFERENCE``."""
        for c in self.comparisons:
            if c.track == track and c.reference == reference:
                return c
        have = ", ".join(f"{c.track} against {c.reference}" for c in self.comparisons) or "none"
        raise KeyError(f"the file compares no {track!r} against {reference!r} (its comparisons: {have})")

    def _sections(self) -> dict:
        if self._summary is None:
            self._summary = _json.loads(self._sol.summary_json())
        return self._summary

    @property
    def limit(self) -> Optional[dict]:
        """The noise-limit assessment (the ``limit`` of ``tvl solve`` JSON,
        lists as arrays), or None without a ``limit`` statement."""
        lim = self._sections().get("limit")
        return None if lim is None else _arrays(lim)

    @property
    def limits(self) -> List[dict]:
        """Every receiver's noise-limit assessment, in the order written (the
        ``limits`` of ``tvl solve`` JSON, or its one ``limit``; lists as
        arrays): per track the governing ``excitation``, ``margin_db``,
        ``pass`` and each excitation's verdict in ``under``."""
        sec = self._sections()
        lims = sec.get("limits") or ([sec["limit"]] if "limit" in sec else [])
        return [_arrays(lim) for lim in lims]

    @property
    def excitations(self) -> List[dict]:
        """Tracks under a ``spectrum`` or ``roughness`` (the JSON's ``excitations``)."""
        return [_arrays(x) for x in self._sections().get("excitations", [])]

    @property
    def sweeps(self) -> List[Sweep]:
        """The file's ``sweep`` grids."""
        out = []
        for s in self._sections().get("sweeps", []):
            b = s["bands"]
            f2 = lambda v: np.array([[np.nan if x is None else x for x in row] for row in v], dtype=float)
            out.append(
                Sweep(
                    s["track"],
                    list(s["parameters"]),
                    np.array(s["values"], dtype=float),
                    np.array(b["nominal_hz"], dtype=float),
                    f2(b["floor_velocity_db"]),
                    f2(b["floor_force_db"]),
                    {k: f2(v) for k, v in b["il_acceleration_db"].items()},
                    {k: f2(v) for k, v in b["il_force_db"].items()},
                )
            )
        return out

    def to_json(self) -> str:
        """The text of ``tvl solve --format json`` (with its final newline)."""
        return self._sol.to_json()

    def to_pandas(self) -> Dict[str, Any]:
        """Tidy tables, one row per value, with its unit in a column:

        - ``"spectra"``: track, node, quantity, frequency_hz, value (complex), unit
          (the nodes in the result's quantity, then the floor force, velocity
          and acceleration as node ``"floor"``);
        - ``"bands"``: track, quantity, nominal_hz, value, unit;
        - ``"insertion_loss"``: track, reference, quantity (IL_F, IL_a),
          resolution ("band" or "narrow"), frequency_hz, value, unit;
        - ``"sweeps"``: track, point, parameter values…, quantity, reference,
          nominal_hz, value, unit (when the file has sweeps).

        pandas DataFrames when pandas is installed, else dicts of numpy arrays.
        """
        cols = _Columns()
        for t in self.tracks.values():
            f = t.frequencies
            if len(f) == 0:
                continue
            unit = _NODE_UNITS[self.quantity]
            for n in t.node_names:
                cols.add("spectra", f, track=t.name, node=n, quantity=_NODE_NAMES[self.quantity], frequency_hz=f, value=t.node(n), unit=unit)
            for q, arr, u in (("force", t.floor_force, "N"), ("velocity", t.floor_velocity, "m/s"), ("acceleration", t.floor_acceleration, "m/s2")):
                cols.add("spectra", f, track=t.name, node="floor", quantity=q, frequency_hz=f, value=arr, unit=u)
        if self.bands:
            for t in self.tracks.values():
                b = t.bands
                nom = b["nominal_hz"]
                for q, u in (("floor_velocity_db", "dB re 1e-9 m/s"), ("floor_velocity_db_re_5e8", "dB re 5e-8 m/s"), ("floor_force_db", "dB re 1 N")):
                    cols.add("bands", nom, track=t.name, quantity=q, nominal_hz=nom, value=b[q], unit=u)
        for c in self.comparisons:
            if self.bands:
                for q, v in (("il_force_db", c.force_db), ("il_acceleration_db", c.acceleration_db)):
                    cols.add("insertion_loss", v, track=c.track, reference=c.reference, quantity=q, resolution="band", frequency_hz=c.nominal_hz, value=v, unit="dB")
            if len(c.frequencies):
                for q, v in (("il_force_db", c.narrow_force_db), ("il_acceleration_db", c.narrow_acceleration_db)):
                    cols.add("insertion_loss", v, track=c.track, reference=c.reference, quantity=q, resolution="narrow", frequency_hz=c.frequencies, value=v, unit="dB")
        for s in self.sweeps:
            nb = len(s.nominal_hz)
            for p, vals in enumerate(s.values):
                series = [("floor_velocity_db", "", s.floor_velocity_db[p], "dB re 1e-9 m/s"), ("floor_force_db", "", s.floor_force_db[p], "dB re 1 N")]
                for r, v in s.il_force_db.items():
                    series.append(("il_force_db", r, v[p], "dB"))
                for r, v in s.il_acceleration_db.items():
                    series.append(("il_acceleration_db", r, v[p], "dB"))
                params = {name: np.full(nb, vals[k]) for k, name in enumerate(s.parameters)}
                for q, r, v, u in series:
                    cols.add("sweeps", s.nominal_hz, track=s.track, point=p, **params, quantity=q, reference=r, nominal_hz=s.nominal_hz, value=v, unit=u)
        return cols.frames()

    def plot(self, what: Optional[str] = None, *, track: Optional[str] = None, il: str = "both"):
        """The figures of ``tvl plot`` as a matplotlib Figure.

        ``what``: ``"insertion-loss"`` (every comparison, narrow band and
        third-octave steps; default when the file compares), ``"accelerations"``
        (|a| at every node of one track, log scale; default otherwise) or
        ``"floor"`` (floor velocity level of every track). ``track`` and ``il``
        ("force", "acceleration", "both") as the command's options.
        """
        from . import _plot

        return _plot.plot(self, what, track, il)

    def _repr_html_(self) -> str:
        from html import escape

        parts = [f"<p><b>tvl result</b> {escape(self.model.name)}</p>"]

        def table(title: str, noms: np.ndarray, rows: List[Tuple[str, np.ndarray]]) -> str:
            head = "".join(f"<th>{_hz(n)}</th>" for n in noms)
            body = "".join(
                f"<tr><th style='text-align:left'>{escape(name)}</th>" + "".join(f"<td>{v:.1f}</td>" for v in vals) + "</tr>"
                for name, vals in rows
            )
            return f"<p>{escape(title)}</p><table><tr><th>band Hz</th>{head}</tr>{body}</table>"

        if self.bands:
            by_layout: Dict[Tuple[float, ...], List[Tuple[str, np.ndarray]]] = {}
            for t in self.tracks.values():
                b = t.bands
                by_layout.setdefault(tuple(b["nominal_hz"]), []).append((t.name, b["floor_velocity_db"]))
            for noms, rows in by_layout.items():
                parts.append(table("Floor velocity level L_v, dB re 1e-9 m/s", np.array(noms), rows))
        for c in self.comparisons:
            parts.append(
                table(
                    f"Insertion loss of {c.track} against {c.reference}, dB",
                    c.nominal_hz,
                    [("IL_F", c.force_db), ("IL_a", c.acceleration_db)],
                )
            )
        return "".join(parts)

    def __repr__(self) -> str:
        lines = [f"<tvl.Result {self.model.name!r} ({_NODE_NAMES[self.quantity]})>"]
        for c in self.comparisons:
            lines.append(repr(c))
        return "\n".join(lines)

    def __reduce__(self):
        return (_resolve, (self.model, self.quantity, self.bands, self.spectra))
