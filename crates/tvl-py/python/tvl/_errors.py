"""The package's warning and errors, and their making from the extension's.

``TvlWarning`` (a file's warnings), ``Diagnostic`` (one problem, as ``tvl check
--format json`` reports it), ``ModelError``, ``FileError`` and ``SolveError``;
``_file_error`` and ``_solve_error`` turn the extension's ``ReadFailed`` and
``SolveFailed`` into them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, List, Mapping, Optional, Sequence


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
