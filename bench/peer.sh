#!/usr/bin/env bash
# Run the NumPy peer (../shared/peers/numpy_chain.py) and tvl on the same model
# (Table 2, alternative 3: ../shared/peers/table2_alt3.json and
# bench/table2-alt3.tvl) and the same grid, one after the other in one run, and
# print both in-process solve times, their ratio, and the largest difference
# of the band levels the two print.
#
#   bench/peer.sh [POINTS] [REPEAT]        (default 1000000 points, 3 repeats)
#
# Needs python3 with numpy (`pip install numpy`). OPENBLAS_CORETYPE and
# OPENBLAS_L2_SIZE are unset for the peer alone, as a current numpy wants.
set -euo pipefail
cd "$(dirname "$0")/.."
points=${1:-1000000}
repeat=${2:-3}
shared=${TVL_SHARED:-../shared}
cargo build --release -q -p tvl-solver --example peer
peer_out=$(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python3 "$shared/peers/numpy_chain.py" \
  "$shared/peers/table2_alt3.json" --points "$points" --repeat "$repeat")
# (the first tvl run also says on stderr which instruction set its blocks use)
tvl1_out=$(target/release/examples/peer bench/table2-alt3.tvl --points "$points" --repeat "$repeat" --threads 1)
tvl2_out=$(target/release/examples/peer bench/table2-alt3.tvl --points "$points" --repeat "$repeat" --threads 2 2>/dev/null)
python3 - "$peer_out" "$tvl1_out" "$tvl2_out" <<'PY'
import sys
def parse(out):
    lines = out.strip().splitlines()
    t, n = float(lines[0].split()[1]), int(lines[0].split()[3])
    bands = {l.split()[0]: float(l.split()[2]) for l in lines[1:]}
    return t, n, bands
(tp, n, bp), (t1, n1, b1), (t2, n2, b2) = map(parse, sys.argv[1:])
assert n == n1 == n2, (n, n1, n2)
diff = max(abs(bp[k] - b1[k]) for k in bp)
print(f"model: Table 2 alt. 3 (peer's table2_alt3.json), {n} points")
print(f"numpy peer        : {tp*1e3:9.2f} ms  ({n/tp/1e6:7.2f} M points/s)")
print(f"tvl, 1 thread     : {t1*1e3:9.2f} ms  ({n/t1/1e6:7.2f} M points/s)   ratio {tp/t1:6.1f}x")
print(f"tvl, 2 threads    : {t2*1e3:9.2f} ms  ({n/t2/1e6:7.2f} M points/s)   ratio {tp/t2:6.1f}x")
print(f"largest band level difference peer vs tvl: {diff:.3f} dB (both print 2 decimals)")
PY
