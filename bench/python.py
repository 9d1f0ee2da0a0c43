#!/usr/bin/env python3
"""The cost of calling tvl from Python (docs/performance.md, "Python").

1. A 10^6-point solve: `tvl.loads(text).solve(spectra=False)` from Python
   against the same check and solve in Rust, `tvl solve` (its band table:
   the same `solve_model_bands` on as many threads), wall time of each, on
   bench/table2-alt3.tvl with its grid replaced by 10^6 points.
2. 1000 variants: a Python loop that solves 1000 values of the mat's bed
   modulus with `with_values` (each a new checked model, solved), against
   the NumPy peer (numpy_chain.py, an independent program outside this
   repository) solving the same 1000 models in the same process; then the
   time per variant of each step of the loop alone, and the extension's
   solve of a variant through its family's cache against the same model
   loaded alone.

    TVL_PEER=DIR python bench/python.py [ROUNDS]    (default 3 rounds; best round reported)

Needs the package installed with an optimised build
(`pip install ./crates/tvl-py`) and builds the command in release.
TVL_PEER names the folder of numpy_chain.py and table2_alt3.json. The peer
runs in this process, with its numpy: run the script with OPENBLAS_CORETYPE
and OPENBLAS_L2_SIZE unset (`env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE`),
as bench/peer.sh runs the peer.
"""

import importlib.util
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import tvl

ROOT = pathlib.Path(__file__).resolve().parents[1]
POINTS = 1_000_000
VARIANTS = 1000


def rust_solve_seconds(path: pathlib.Path) -> float:
    t = time.perf_counter()
    subprocess.run([str(ROOT / "target/release/tvl"), "solve", str(path)], cwd=ROOT, capture_output=True, check=True)
    return time.perf_counter() - t


def python_solve_seconds(text: str) -> float:
    t = time.perf_counter()
    tvl.loads(text, name="alt3-1e6.tvl").solve(spectra=False)
    return time.perf_counter() - t


def peer_module(folder: pathlib.Path):
    spec = importlib.util.spec_from_file_location("numpy_chain", folder / "numpy_chain.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main() -> int:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "tvl-cli"], cwd=ROOT, check=True)
    text = (ROOT / "bench/table2-alt3.tvl").read_text()
    big_text = text.replace("frequency 10Hz..500Hz step=1Hz", f"frequency 10Hz..500Hz points={POINTS}")
    threads = os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as tmp:
        big = pathlib.Path(tmp) / "alt3-1e6.tvl"
        big.write_text(big_text)
        python_solve_seconds(big_text)  # warm up
        py, rs = [], []
        for r in range(rounds):
            rs.append(rust_solve_seconds(big))
            py.append(python_solve_seconds(big_text))
            print(f"round {r + 1}: 10^6 points, Rust {rs[-1]:.3f} s, Python {py[-1]:.3f} s", flush=True)
    print(f"10^6-point check and solve ({threads} threads): Rust (tvl solve) {min(rs):.3f} s, "
          f"Python {min(py):.3f} s, Python/Rust {min(py) / min(rs):.3f}")

    peer_dir = pathlib.Path(os.environ.get("TVL_PEER", ""))
    if not os.environ.get("TVL_PEER") or not (peer_dir / "numpy_chain.py").exists():
        print("no NumPy peer: set TVL_PEER to its folder; the variant loop is not compared")
        return 0
    peer = peer_module(peer_dir)
    pmodel = json.loads((peer_dir / "table2_alt3.json").read_text())
    mat = next(c for c in pmodel["components"] if c["kind"] == "mat")
    f = np.arange(pmodel["frequency"][0], pmodel["frequency"][1] + 1e-9, 1.0)
    values = np.geomspace(5e6, 100e6, VARIANTS)
    model = tvl.loads(text, name="alt3.tvl")
    best_peer = best_tvl = best_full = float("inf")
    for r in range(rounds):
        t = time.perf_counter()
        peer_levels = []
        for s in values:
            mat["s"] = float(s)
            peer_levels.append([lv for _, lv in peer.bands(f, peer.solve(pmodel, f))])
        dt_peer = time.perf_counter() - t
        t = time.perf_counter()
        tvl_levels = [model.with_values({"alt3.mat.s": float(s)}).solve(spectra=False).tracks["alt3"].bands["floor_velocity_db"]
                      for s in values]
        dt_tvl = time.perf_counter() - t
        t = time.perf_counter()
        for s in values:
            model.with_values({"alt3.mat.s": float(s)}).solve()
        dt_full = time.perf_counter() - t
        best_peer, best_tvl, best_full = min(best_peer, dt_peer), min(best_tvl, dt_tvl), min(best_full, dt_full)
        print(f"round {r + 1}: {VARIANTS} variants, peer {dt_peer:.3f} s, tvl {dt_tvl:.3f} s (bands), "
              f"{dt_full:.3f} s (every spectrum)", flush=True)
    # Where a variant's time goes: each step of the loop alone, best of the rounds.
    one = model.with_values({"alt3.mat.s": 3e7})
    solved = one.solve(spectra=False)

    def per_variant(step) -> float:
        best = float("inf")
        for _ in range(rounds):
            t = time.perf_counter()
            for s in values:
                step(float(s))
            best = min(best, time.perf_counter() - t)
        return best / VARIANTS * 1e6

    t_with = per_variant(lambda s: model.with_values({"alt3.mat.s": s}))
    t_ext = per_variant(lambda s: one._checked.solve(False))
    t_solve = per_variant(lambda s: one.solve(spectra=False))
    t_read = per_variant(lambda s: solved.tracks["alt3"].bands["floor_velocity_db"])
    # The family cache: the extension's solve of 1000 prepared variants
    # through their family, against the same models each loaded alone (a
    # family of one, solved once: no cache used).
    variants = [model.with_values({"alt3.mat.s": float(s)})._checked for s in values]
    alone = [tvl.loads(v.text, name="alt3.tvl")._checked for v in variants]
    t_family = t_alone = float("inf")
    for _ in range(rounds):
        t = time.perf_counter()
        for c in variants:
            c.solve(False)
        t_family = min(t_family, time.perf_counter() - t)
        t = time.perf_counter()
        for c in alone:
            c.solve(False)
        t_alone = min(t_alone, time.perf_counter() - t)
        alone = [tvl.loads(v.text, name="alt3.tvl")._checked for v in variants]
    print(f"the extension's solve of a variant: {t_family / VARIANTS * 1e6:.1f} us through its family, "
          f"{t_alone / VARIANTS * 1e6:.1f} us loaded alone")
    print(f"per variant: with_values {t_with:.1f} us (without checking a text: {one._checked.revalued}), "
          f"solve {t_solve:.1f} us (of which the extension's solve {t_ext:.1f} us), "
          f"reading the band table {t_read:.1f} us; the peer {best_peer / VARIANTS * 1e6:.0f} us")
    diff = float(np.max(np.abs(np.array(peer_levels) - np.array(tvl_levels))))
    print(f"{VARIANTS} variants with with_values: peer {best_peer:.3f} s, tvl {best_tvl:.3f} s (bands only), "
          f"{best_full:.3f} s (every spectrum); peer/tvl {best_peer / best_tvl:.1f} and {best_peer / best_full:.1f}; "
          f"largest band-level difference {diff:.2g} dB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
