"""docs/python.md shows what its code prints (tests/python/doc_outputs.py)."""

import subprocess
import sys

from conftest import ROOT


def test_the_walkthrough_shows_what_it_prints():
    p = subprocess.run(
        [sys.executable, str(ROOT / "tests" / "python" / "doc_outputs.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr
