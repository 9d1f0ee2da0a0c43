"""Cross-check `tvl solve --format json` against the independent NumPy reference.

Every model is written twice, by hand and independently:

* as `.tvl` text, in the units an engineer would write (mm, MN/m3, kN/mm, t/m3,
  km/s, GPa, %, deg, ...), which this script writes to a temporary folder and
  hands to `tvl solve FILE --format json`;
* as a reference dict in plain SI values, solved by `reference_solver.py`
  (dense numpy.linalg.solve, plain complex cot/csc).

So the check covers the unit conversion and the parser as well as the solver.
Every number tvl reports is compared:

* complex vectors (node displacements, floor force, velocity, acceleration):
  max|tvl − ref| / max|ref| ≤ 1e-9 per vector;
* dB values (band levels, IL per frequency and per band): |tvl − ref| ≤ 1e-9 dB
  (band values: the band's mean energy, each grid point weighted by its cell
  clipped at the band edges; IL: per newton of each track's applied load);
* node names exactly; depths, areas, footprint and the frequency grid within
  1e-12 (relative to max(1, |ref|)); band labels exactly.

Before the models, `self_checks()` tests the reference itself against closed
forms, without tvl: the static limit (F_floor → the sum of the loads), the
paper's Fig. 6 formula for a nearly massless ballast on a mat, exact slicing
at angle 0, the thick-layer radiation impedance and dashpot → rigid.

The files of this folder, by concern:

* `reference_solver.py`: the reference implementation (elements, the chain,
  dense assembly and solve, grids, bands and levels);
* `ref_dicts.py`: builders of its SI dicts, used by the models;
* `models_chains.py` (models 1-8), `models_comparisons.py` (9-13) and
  `models_regimes.py` (14-18): the models, each (name, tvl text, reference dict);
* `compare_json.py`: `Report` and `compare`, tvl's JSON against the reference;
* `self_checks.py`: the closed-form checks of the reference;
* this file: the command line (`run.sh` calls it).

The binary is $TVL_BIN (default: target/debug/tvl of this workspace). Arguments, if
any, select models by name (`self` for the self-checks). One line is printed
per model and a final line `N passed, M failed`; the exit status is 1 on any
failure.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import models_chains  # noqa: E402
import models_comparisons  # noqa: E402
import models_regimes  # noqa: E402
from compare_json import Report, compare  # noqa: E402
from reference_solver import solve_model  # noqa: E402
from self_checks import self_checks  # noqa: E402

TVL_BIN = os.environ.get(
    "TVL_BIN",
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "target", "debug", "tvl"),
)

# In the order they are run and printed.
MODELS = models_chains.MODELS + models_comparisons.MODELS + models_regimes.MODELS


def main() -> int:
    passed = failed = 0
    worst = {"vec": (0.0, ""), "db": (0.0, ""), "geom": (0.0, "")}
    only = set(sys.argv[1:])
    if not only or "self" in only:
        errs = self_checks()
        if errs:
            failed += 1
            print("FAIL reference self-checks (closed forms, no tvl)")
            for e in errs:
                print(f"     {e}")
        else:
            passed += 1
            print("ok   reference self-checks (static limit, Fig. 6 closed form, angle-0 slicing, thick layer, stiff dashpot)")
    with tempfile.TemporaryDirectory(prefix="tvl-xcheck-") as tmp:
        for name, text, ref_model in MODELS:
            if only and name not in only:
                continue
            path = os.path.join(tmp, name + ".tvl")
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(text.lstrip("\n"))
            rep = Report()
            proc = subprocess.run([TVL_BIN, "solve", path, "--format", "json"], capture_output=True, text=True)
            if proc.returncode != 0:
                rep.errors.append(f"tvl exited {proc.returncode}: {proc.stderr.strip()[:2000]}")
            else:
                try:
                    out = json.loads(proc.stdout)
                    ref = solve_model(ref_model)
                    compare(out, ref, rep)
                except Exception as exc:  # a crash in the comparison is a failure too
                    rep.errors.append(f"{type(exc).__name__}: {exc}")
            w = rep.worst
            summary = f"vec {w['vec'][0]:.2e}  dB {w['db'][0]:.2e}  geom {w['geom'][0]:.2e}"
            if rep.errors:
                failed += 1
                print(f"FAIL {name}: {summary}")
                for e in rep.errors[:20]:
                    print(f"     {e}")
                if len(rep.errors) > 20:
                    print(f"     ... {len(rep.errors) - 20} more")
            else:
                passed += 1
                print(f"ok   {name}: {summary}")
            for cat in worst:
                if w[cat][0] >= worst[cat][0]:
                    worst[cat] = (w[cat][0], f"{name}: {w[cat][1]}")
    for cat, label in (("vec", "complex vectors (relative)"), ("db", "dB values (absolute)"), ("geom", "grid/depth/area")):
        print(f"worst {label}: {worst[cat][0]:.3e} at {worst[cat][1]}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
