"""Loading and the checked model: ``load``, ``loads``, ``Model``, ``Track``, ``Component``."""

from __future__ import annotations

import os as _os
import warnings as _warnings
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _tvl
from ._errors import Diagnostic, ModelError, TvlWarning, _diagnostics, _file_error, _solve_error
from ._result import _NODE_UNITS, Result

PathLike = Union[str, "os.PathLike[str]"]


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

        Numbers replacing quantities written in component statements of a
        file without warnings usually go into the checked model directly,
        by the checker's own rules, without parsing the text again (a few
        microseconds): the model, text, warnings and errors are the same.
        """
        if type(values) is not dict and not isinstance(values, Mapping):
            raise TypeError("with_values() takes a dict {'TRACK.COMPONENT.PARAM': value}")
        return Model._from_checked(self._checked.with_values(list(values.items())))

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
