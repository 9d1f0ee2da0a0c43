"""Shared helpers of the pytest suite of the `tvl` package.

The suite compares the package with the `tvl` command: TVL_BIN names the
binary (tests/python/run.sh builds the workspace's debug binary and sets it).
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = sorted((ROOT / "examples").glob("*.tvl")) + sorted((ROOT / "examples" / "tutorial").glob("*.tvl"))


# Absolute, so that tests may change folder.
_BIN = os.path.abspath(os.environ.get("TVL_BIN") or str(ROOT / "target" / "debug" / "tvl"))


def tvl_bin() -> str:
    b = _BIN
    if not os.path.exists(b):
        pytest.skip(f"no tvl binary at {b}: set TVL_BIN or run tests/python/run.sh")
    return b


def cli(*args, check=True, cwd=ROOT):
    """Run the tvl command from the repository root; its completed process."""
    p = subprocess.run([tvl_bin(), *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"tvl {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
    return p


def cli_diagnostics(*paths):
    """`tvl check --format json` of the files: their diagnostics as (file, code, severity, line, column, message, help)."""
    p = cli("check", "--format", "json", *paths, check=False)
    return [
        (d["file"], d["code"], d["severity"], d["line"], d["column"], d["message"], d.get("help"))
        for d in json.loads(p.stdout)["diagnostics"]
    ]


def rel(p: pathlib.Path) -> str:
    return str(p.relative_to(ROOT))


@pytest.fixture(autouse=True)
def _at_root(monkeypatch):
    # Paths as the CLI sees them from the root, so diagnostics name files alike.
    monkeypatch.chdir(ROOT)
