#!/usr/bin/env python3
"""Run the walk-through of docs/python.md and write (or check) its outputs.

Every ```python block of the walk-through runs in order, in one namespace,
from the repository root (as a notebook started there); what it prints is
the ```text block that follows it. `--write` puts the outputs into the
document; `--check` (the default) exits 1 and shows the first difference
when the document shows anything other than what the code prints, so that
the document cannot drift from the package. Figures the code saves under
docs/img/ go to a temporary folder with --check.

    python tests/python/doc_outputs.py [--write | --check] [DOC]
"""

import contextlib
import io
import os
import pathlib
import re
import sys
import tempfile
import warnings

ROOT = pathlib.Path(__file__).resolve().parents[2]
BLOCK = re.compile(r"```python\n(.*?)```\n(?:\n```text\n(.*?)```\n)?", re.S)


def run(doc: str, images: str) -> list:
    """The output of each python block of `doc`, in order."""
    namespace: dict = {"__name__": "__walkthrough__"}
    outputs = []
    os.chdir(ROOT)
    # `tvl` on the PATH, as after `cargo install --path crates/tvl-cli`: the
    # workspace's binary (TVL_BIN, else the debug build).
    tvl_bin = pathlib.Path(os.environ.get("TVL_BIN") or ROOT / "target" / "debug" / "tvl").resolve()
    os.environ["PATH"] = f"{tvl_bin.parent}{os.pathsep}{os.environ.get('PATH', '')}"
    import matplotlib

    matplotlib.use("Agg")
    for m in BLOCK.finditer(doc):
        code = m.group(1).replace("docs/img/", images)
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf), warnings.catch_warnings():
            # The walk-through shows warnings as the package issues them: on stdout here.
            warnings.simplefilter("always")
            warnings.showwarning = lambda msg, cat, *a, **k: print(f"{cat.__name__}: {msg}")
            exec(compile(code, "docs/python.md", "exec"), namespace)
        outputs.append(buf.getvalue())
    return outputs


def rewrite(doc: str, outputs: list) -> str:
    it = iter(outputs)

    def one(m):
        out = next(it)
        block = f"```python\n{m.group(1)}```\n"
        return block + (f"\n```text\n{out}```\n" if out else "")

    return BLOCK.sub(one, doc)


def main() -> int:
    args = sys.argv[1:]
    write = "--write" in args
    paths = [a for a in args if not a.startswith("--")]
    path = pathlib.Path(paths[0]) if paths else ROOT / "docs" / "python.md"
    doc = path.read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory() as tmp:
        images = "docs/img/" if write else tmp + "/"
        outputs = run(doc, images)
    new = rewrite(doc, outputs)
    if write:
        path.write_text(new, encoding="utf-8")
        print(f"wrote {len(outputs)} outputs into {path}")
        return 0
    if new != doc:
        import difflib

        diff = difflib.unified_diff(doc.splitlines(), new.splitlines(), "shown", "printed", lineterm="", n=2)
        print("\n".join(list(diff)[:60]))
        print(f"{path}: the outputs shown differ from what the code prints; run {sys.argv[0]} --write")
        return 1
    print(f"{path}: {len(outputs)} blocks, every output as shown")
    return 0


if __name__ == "__main__":
    sys.exit(main())
