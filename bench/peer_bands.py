#!/usr/bin/env python3
"""How far the NumPy peer's band levels are from tvl's, on the peer's model
(Table 2 alternative 3, bench/table2-alt3.tvl) and linear grids.

The peer takes a band value as the plain mean of |v|^2 over the grid points
inside the band; tvl weights each point by its cell's share of the band (the
band's energy integral, docs/model.md). This script runs the peer's own solve
and band function on each grid, `tvl solve --format json` on the same grid,
and prints the largest difference of the floor velocity band levels, and the
largest difference of tvl's levels against the peer's band function applied to
tvl's own spectrum (the part that is the band definition alone).

  bench/peer_bands.py [POINTS ...]   (default: the 1 Hz grid, 491 points; 4901; 49001)

TVL_BIN is the tvl binary (default target/release/tvl, else target/debug/tvl);
TVL_PEER the folder that holds the peer's numpy_chain.py (as for bench/peer.sh).
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
peer_dir = os.environ.get("TVL_PEER")
if not peer_dir:
    sys.exit("set TVL_PEER to the folder of the NumPy peer (numpy_chain.py), as for bench/peer.sh")
spec = importlib.util.spec_from_file_location("numpy_chain", os.path.join(peer_dir, "numpy_chain.py"))
peer = importlib.util.module_from_spec(spec)
spec.loader.exec_module(peer)
model = json.load(open(os.path.join(peer_dir, "table2_alt3.json")))
tvl = os.environ.get("TVL_BIN") or next(
    p for p in (os.path.join(root, "target", d, "tvl") for d in ("release", "debug")) if os.path.exists(p)
)
text = open(os.path.join(root, "bench", "table2-alt3.tvl")).read()

worst = 0.0
for points in [int(a) for a in sys.argv[1:]] or [491, 4901, 49001]:
    f = np.linspace(10.0, 500.0, points)
    peer_db = np.array([lv for _, lv in peer.bands(f, peer.solve(model, f))])
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "m.tvl")
        open(path, "w").write(text.replace("frequency 10Hz..500Hz step=1Hz", f"frequency 10Hz..500Hz points={points}"))
        out = json.loads(subprocess.run([tvl, "solve", path, "--format", "json"], check=True,
                                        capture_output=True, text=True).stdout)
    t = out["tracks"][0]
    tvl_db = np.array(t["bands"]["floor_velocity_db"])
    v = np.array([complex(a, b) for a, b in t["floor"]["velocity_m_s"]])
    definition = np.abs(tvl_db - np.array([lv for _, lv in peer.bands(np.array(t["frequency_hz"]), v)]))
    d = np.abs(tvl_db - peer_db)
    worst = max(worst, d.max())
    print(f"{points:>6} points ({(490 / (points - 1)):.3g} Hz step): peer vs tvl up to {d.max():.4f} dB "
          f"(at {t['bands']['nominal_hz'][int(d.argmax())]} Hz); band definition alone {definition.max():.4f} dB")
print(f"largest difference: {worst:.4f} dB")
