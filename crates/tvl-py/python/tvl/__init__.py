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

from . import _tvl
from ._commands import Damping, Optimization, damping, optimize
from ._errors import Diagnostic, FileError, ModelError, SolveError, TvlWarning, _FileNotFound, _PermissionDenied
from ._model import Component, Model, PathLike, Track, _restore_model, load, loads
from ._result import InsertionLoss, Result, Sweep, TrackResult, _resolve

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

# The package's layers are its modules (_errors, _model, _result, _frames,
# _commands, _plot); its names are tvl's. So reprs, tracebacks, help() and
# pickles say tvl.Model (and tvl._FileNotFound), as before the split, and
# pickles made by an earlier version (which name tvl._restore_model and
# tvl._resolve) still load.
for _name in __all__ + ["_FileNotFound", "_PermissionDenied", "_restore_model", "_resolve"]:
    globals()[_name].__module__ = __name__
del _name
