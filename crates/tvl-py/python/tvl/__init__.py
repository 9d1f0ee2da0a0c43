"""tvl from Python: check and solve ``.tvl`` railway track models.

A ``.tvl`` file describes wagon–track–tunnel chains; this package checks it
with the same front end as the ``tvl`` command and solves it with the same
solver, and hands back numpy arrays (pandas frames and matplotlib figures
when those are installed)::

    import tvl
    model = tvl.load("examples/table1.tvl")
    result = model.solve()
    print(result.insertion_loss("with_mat", "no_mat"))

Values are in SI throughout. ``result.to_json()`` is the text of
``tvl solve --format json``. The walk-through is docs/python.md.
"""

from __future__ import annotations

import json as _json
import os as _os
import warnings as _warnings
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _tvl

__version__: str = _tvl.__version__

__all__ = [
    "load",
    "loads",
    "optimize",
    "damping",
    "Model",
    "Result",
    "Track",
    "Component",
    "TrackResult",
    "InsertionLoss",
    "Sweep",
    "Optimization",
    "Damping",
    "Diagnostic",
    "ModelError",
    "FileError",
    "SolveError",
    "TvlWarning",
]

PathLike = Union[str, "os.PathLike[str]"]

# Units of the quantities, for tables and frames.
_NODE_UNITS = {"disp": "m", "vel": "m/s", "acc": "m/s2"}
_NODE_NAMES = {"disp": "displacement", "vel": "velocity", "acc": "acceleration"}


class TvlWarning(UserWarning):
    """A warning of a .tvl file (``tvl::warning::…``), issued on loading."""


@dataclass(frozen=True)
class Diagnostic:
    """One problem of a file, as ``tvl check --format json`` reports it.

    ``line`` and ``column`` count from 1 (the column in characters);
    ``offset`` and ``length`` are the span in bytes; ``rendered`` is the text
    ``tvl check`` prints (without colour).
    """

    code: str
    severity: str
    message: str
    file: str
    line: int
    column: int
    offset: int
    length: int
    help: Optional[str]
    rendered: str

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def __str__(self) -> str:
        return self.rendered


def _diagnostics(raw: Sequence[Mapping[str, Any]]) -> List[Diagnostic]:
    return [Diagnostic(**d) for d in raw]


class ModelError(ValueError):
    """A file that does not check: ``.diagnostics`` lists every problem
    (errors and warnings, in file order); ``str()`` is the rendered text."""

    def __init__(self, diagnostics: List[Diagnostic], name: str, note: str = "") -> None:
        self.diagnostics = diagnostics
        self.name = name
        self.note = note
        super().__init__(self.__str__())

    @property
    def errors(self) -> List[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    def __str__(self) -> str:
        text = "".join(d.rendered for d in self.diagnostics)
        n = len(self.errors)
        tail = self.note or f"{self.name}: {n} error{'s' if n != 1 else ''}"
        return f"{text}{tail}" if text else tail


class SolveError(RuntimeError):
    """A checked model that cannot be solved (a singular system, an
    overflow, an optimizer refusal): ``.diagnostics`` as for ModelError."""

    def __init__(self, message: str, diagnostics: List[Diagnostic]) -> None:
        self.diagnostics = diagnostics
        super().__init__(message)


class FileError(ModelError, OSError):
    """A file that cannot be read: a ModelError whose one diagnostic is the
    ``tvl::io`` of ``tvl check --format json``, and an OSError (a
    FileNotFoundError or PermissionError where that is the cause)."""

    def __str__(self) -> str:
        return self.note


class _FileNotFound(FileError, FileNotFoundError):
    pass


class _PermissionDenied(FileError, PermissionError):
    pass


_FILE_ERRORS = {"not_found": _FileNotFound, "permission": _PermissionDenied}


def _file_error(e: Exception) -> FileError:
    kind, message, diag = e.args
    err = _FILE_ERRORS.get(kind, FileError)(_diagnostics([diag]), diag["file"], message)
    return err


def _solve_error(e: Exception) -> SolveError:
    message, raw = e.args
    return SolveError(message, _diagnostics(raw))


# ---------------------------------------------------------------------------
# Loading


def load(path: PathLike, *, allow_paths: Sequence[PathLike] = ()) -> "Model":
    """Read and check a ``.tvl`` file. ``file="…"`` data is read from the
    file's folder and below, and from the folders ``allow_paths``.

    Raises ModelError when the file has errors, FileError (a ModelError and
    an OSError: FileNotFoundError, PermissionError) when it cannot be read.
    Warnings are issued as
    TvlWarning and kept in ``model.warnings``.
    """
    try:
        checked = _tvl.check_file(_os.fspath(path), [_os.fspath(p) for p in allow_paths])
    except _tvl.ReadFailed as e:
        raise _file_error(e) from None
    return Model._from_checked(checked)


def loads(
    text: str,
    name: str = "model.tvl",
    *,
    dir: Optional[PathLike] = None,
    allow_paths: Sequence[PathLike] = (),
) -> "Model":
    """Check ``.tvl`` text; ``name`` is the file name diagnostics show, and
    ``dir`` the folder ``file="…"`` data is read from (default: the current one)."""
    if not isinstance(text, str):
        raise TypeError(f"loads() takes the text as a str, not {type(text).__name__}")
    d = None if dir is None else _os.fspath(dir)
    checked = _tvl.check_text(text, name, d, [_os.fspath(p) for p in allow_paths])
    return Model._from_checked(checked)


def _restore_model(text: str, name: str, dir: str, allow_paths: List[str]) -> "Model":
    with _warnings.catch_warnings():
        _warnings.simplefilter("ignore", TvlWarning)
        return loads(text, name, dir=dir, allow_paths=allow_paths)


# ---------------------------------------------------------------------------
# The model


@dataclass(frozen=True)
class Component:
    """A component as checked: its parameters in SI under the names a file
    writes (``model.tracks["with_mat"]["mat"]["s"]``)."""

    name: str
    kind: str
    node: int
    parameters: Dict[str, Any]

    def __getitem__(self, param: str) -> Any:
        return self.parameters[param]


@dataclass(frozen=True)
class Track:
    """A track as checked: nodes top to bottom, components, loads (component,
    amplitude N, phase rad), the frequency grid (Hz) and the cost per metre."""

    name: str
    nodes: List[str]
    components: Dict[str, Component]
    loads: List[Tuple[str, float, float]]
    frequencies: np.ndarray
    cost_per_m: Optional[float]

    def __getitem__(self, component: str) -> Component:
        return self.components[component]


class Model:
    """A checked ``.tvl`` file (from :func:`load` or :func:`loads`).

    Immutable: :meth:`with_values` makes a new, checked model. A model
    pickles as its text and is checked again on unpickling.
    """

    __slots__ = ("_checked", "_diagnostics", "_tracks")

    def __init__(self) -> None:
        raise TypeError("make a Model with tvl.load(path) or tvl.loads(text)")

    @classmethod
    def _from_checked(cls, checked: Any) -> "Model":
        diags = _diagnostics(checked.diagnostics())
        if not checked.ok:
            note = ""
            if not any(d.is_error for d in diags):
                note = (
                    f"{checked.name}: nothing solvable: components of plugin kinds need their plugin's code, "
                    "which the Python package does not run (use the tvl command with --plugins)"
                )
            raise ModelError(diags, checked.name, note)
        self = object.__new__(cls)
        self._checked = checked
        self._diagnostics = diags
        self._tracks = None
        for d in diags:
            _warnings.warn(
                TvlWarning(f"{d.file}:{d.line}:{d.column}: {d.code}: {d.message}"),
                stacklevel=3,
            )
        return self

    @property
    def name(self) -> str:
        """The file name diagnostics show."""
        return self._checked.name

    @property
    def text(self) -> str:
        """The file's text."""
        return self._checked.text

    @property
    def warnings(self) -> List[Diagnostic]:
        """The file's warnings (a model has no errors)."""
        return list(self._diagnostics)

    @property
    def tracks(self) -> Dict[str, Track]:
        """The tracks by name, in file order."""
        if self._tracks is None:
            out = {}
            for t in self._checked.tracks():
                comps = {
                    c["name"]: Component(c["name"], c["kind"], c["node"], dict(c["parameters"]))
                    for c in t["components"]
                }
                freq = t["frequencies"]
                freq.setflags(write=False)
                out[t["name"]] = Track(
                    t["name"], list(t["nodes"]), comps, [tuple(x) for x in t["loads"]], freq, t["cost_per_m"]
                )
            self._tracks = out
        return dict(self._tracks)

    @property
    def comparisons(self) -> List[Tuple[str, str]]:
        """``(track, reference)`` of every ``compare`` statement."""
        return [tuple(c) for c in self._checked.comparisons()]

    def with_values(self, values: Mapping[str, Union[float, str]]) -> "Model":
        """A new model with parameters changed, as if the file were edited.

        Keys are ``"TRACK.COMPONENT.PARAM"``; a number is in SI, a str is
        written as it stands (``"40mm"``). The option is replaced where the
        component statement has it, else added; the other way of giving the
        same quantity (``k`` when ``s`` is set) is removed. The new text is
        checked like a written file: a bad value raises ModelError.
        """
        if not isinstance(values, Mapping):
            raise TypeError("with_values() takes a dict {'TRACK.COMPONENT.PARAM': value}")
        text = self._checked.with_values(list(values.items()))
        c = self._checked
        checked = _tvl.check_text(text, c.name, _os.fspath(c.dir), [_os.fspath(p) for p in c.allow_paths])
        return Model._from_checked(checked)

    def solve(self, quantity: str = "disp", *, bands: bool = True, spectra: bool = True) -> "Result":
        """Solve every track, comparison and sweep of the file.

        ``quantity`` ("disp", "vel" or "acc") is what the node responses of
        the result hold (m, m/s, m/s²). ``bands=False`` leaves the band
        tables out of ``to_pandas()`` and the HTML view. ``spectra=False``
        solves for band values only, streamed, so memory does not grow with
        the grid (as ``tvl solve --format table``): no per-frequency arrays
        and no ``to_json()`` then.

        The GIL is released while the solver works. A large solve (above
        2e5 element-frequencies, or with sweeps) runs on every core and
        Ctrl-C interrupts it; a small one runs on the calling thread.
        Raises SolveError.
        """
        if quantity not in _NODE_UNITS:
            raise ValueError(f'quantity is "disp", "vel" or "acc", not {quantity!r}')
        try:
            sol = self._checked.solve(bool(spectra))
        except _tvl.SolveFailed as e:
            raise _solve_error(e) from None
        return Result(self, sol, quantity, bool(bands))

    def __reduce__(self):
        c = self._checked
        return (_restore_model, (c.text, c.name, _os.fspath(c.dir), [_os.fspath(p) for p in c.allow_paths]))

    def __repr__(self) -> str:
        tracks = ", ".join(self.tracks)
        return f"<tvl.Model {self.name!r}: tracks {tracks}; {len(self.comparisons)} comparisons>"


# ---------------------------------------------------------------------------
# Results


def _db_text(x: float) -> str:
    return "   -inf" if x == -np.inf else ("    nan" if np.isnan(x) else f"{x:7.2f}")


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

    def __init__(self, result: "Result", index: int, name: str) -> None:
        self._result = result
        self._i = index
        self.name = name
        sol = result._sol
        self.node_names: List[str] = sol.node_names(index)
        geo = sol.node_geometry(index)
        self.depths: List[Optional[float]] = [g[0] for g in geo]
        self.areas: List[Optional[float]] = [g[1] for g in geo]
        self.footprint_area: float = sol.footprint_area(index)
        self.applied_load: float = sol.applied_load(index)

    @property
    def frequencies(self) -> np.ndarray:
        """The frequency grid, Hz (empty for ``spectra=False``)."""
        return self._result._sol.frequencies(self._i)

    def node(self, name: str, quantity: Optional[str] = None) -> np.ndarray:
        """The complex response of node ``name``: displacement (m), velocity
        (m/s) or acceleration (m/s²); default: the result's quantity."""
        q = quantity or self._result.quantity
        if q not in _NODE_UNITS:
            raise ValueError(f'quantity is "disp", "vel" or "acc", not {q!r}')
        try:
            j = self.node_names.index(name)
        except ValueError:
            raise KeyError(f"track {self.name!r} has no node {name!r} (its nodes: {', '.join(self.node_names)})") from None
        return self._result._sol.node(self._i, j, q)

    @property
    def nodes(self) -> Dict[str, np.ndarray]:
        return {n: self.node(n) for n in self.node_names}

    @property
    def floor_force(self) -> np.ndarray:
        return self._result._sol.floor(self._i, "force")

    @property
    def floor_velocity(self) -> np.ndarray:
        return self._result._sol.floor(self._i, "velocity")

    @property
    def floor_acceleration(self) -> np.ndarray:
        return self._result._sol.floor(self._i, "acceleration")

    @property
    def bands(self) -> Dict[str, np.ndarray]:
        """``number``, ``nominal_hz``, ``floor_velocity_db`` (re 1e-9 m/s),
        ``floor_velocity_db_re_5e8``, ``floor_force_db`` (re 1 N) and the RMS
        values ``floor_velocity_rms``, ``floor_force_rms``, ``floor_acceleration_rms``."""
        return dict(self._result._sol.track_bands(self._i))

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


class _Columns:
    """Tidy tables built column-wise from numpy arrays."""

    def __init__(self) -> None:
        self._t: Dict[str, Dict[str, List[np.ndarray]]] = {}

    def add(self, table: str, like: np.ndarray, **columns: Any) -> None:
        n = len(like)
        t = self._t.setdefault(table, {})
        for k, v in columns.items():
            arr = np.asarray(v) if isinstance(v, np.ndarray) else np.full(n, v, dtype=object if isinstance(v, str) else None)
            t.setdefault(k, []).append(arr)

    def frames(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for name, cols in self._t.items():
            d = {k: np.concatenate(v) if len(v) > 1 else np.array(v[0]) for k, v in cols.items()}
            out[name] = d
        try:
            import pandas as pd
        except ImportError:
            return out
        return {k: pd.DataFrame(v) for k, v in out.items()}


# ---------------------------------------------------------------------------
# optimize and damping


class Optimization:
    """The search of ``tvl optimize``: every design of the file's ``choose``
    alternatives against its ``limit``. ``designs`` are dicts (track,
    choices, cost_per_m, total_dba, margin_db, pass); ``cheapest`` is the
    cheapest design that meets the limit (or None); ``pareto`` the
    cost–level front, cheapest first."""

    def __init__(self, text: str) -> None:
        self._text = text
        d = _json.loads(text)
        self.limit_dba: float = d["limit_dba"]
        self.designs: List[dict] = d["all"]
        self.cheapest: Optional[dict] = d["cheapest"]
        self.pareto: List[dict] = d["pareto"]

    def to_json(self) -> str:
        """The text of ``tvl optimize --format json``."""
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
