#!/usr/bin/env bash
# Run the NumPy peer and tvl on the same model (Table 2, alternative 3: the
# peer's table2_alt3.json and bench/table2-alt3.tvl) and the same grid, in one run, and print both
# in-process solve times, their ratio, and the largest difference of the band
# levels the two print.
#
#   TVL_PEER=DIR bench/peer.sh [POINTS] [REPEAT] [ROUNDS]   (default 1000000 points, 3 repeats, 3 rounds)
#
# The peer is an independent NumPy program that is not part of this
# repository: TVL_PEER names the folder that holds its numpy_chain.py and
# table2_alt3.json.
#
# Each program times REPEAT solves itself and prints their mean (the peer's own
# timing). The programs run in ROUNDS interleaved rounds (peer, tvl on 1 thread,
# tvl on 2 threads, then again), and each one's best round is reported, so
# that a burst of load from elsewhere on a shared machine does not decide the
# ratio; every round is printed too.
#
# Needs python3 with numpy (`pip install numpy`). OPENBLAS_CORETYPE and
# OPENBLAS_L2_SIZE are unset for the peer alone, as a current numpy wants.
set -euo pipefail
cd "$(dirname "$0")/.."
points=${1:-1000000}
repeat=${2:-3}
rounds=${3:-3}
peer=${TVL_PEER:?set TVL_PEER to the folder of the NumPy peer (numpy_chain.py, table2_alt3.json)}
cargo build --release -q -p tvl-solver --example peer
target/release/examples/peer bench/table2-alt3.tvl --points 1000 2>&1 >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for r in $(seq "$rounds"); do
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python3 "$peer/numpy_chain.py" \
    "$peer/table2_alt3.json" --points "$points" --repeat "$repeat" >"$out/peer.$r"
  target/release/examples/peer bench/table2-alt3.tvl --points "$points" --repeat "$repeat" --threads 1 \
    >"$out/tvl1.$r" 2>/dev/null
  target/release/examples/peer bench/table2-alt3.tvl --points "$points" --repeat "$repeat" --threads 2 \
    >"$out/tvl2.$r" 2>/dev/null
done
python3 - "$out" "$rounds" <<'PY'
import sys
out, rounds = sys.argv[1], int(sys.argv[2])
def parse(path):
    lines = open(path).read().strip().splitlines()
    t, n = float(lines[0].split()[1]), int(lines[0].split()[3])
    bands = {l.split()[0]: float(l.split()[2]) for l in lines[1:]}
    return t, n, bands
runs = {k: [parse(f"{out}/{k}.{r}") for r in range(1, rounds + 1)] for k in ("peer", "tvl1", "tvl2")}
ns = {run[1] for rs in runs.values() for run in rs}
assert len(ns) == 1, ns
n = ns.pop()
for r in range(rounds):
    tp, t1, t2 = (runs[k][r][0] for k in ("peer", "tvl1", "tvl2"))
    print(f"round {r + 1}: peer {tp*1e3:8.2f} ms, tvl 1 thread {t1*1e3:7.2f} ms ({tp/t1:5.1f}x), "
          f"2 threads {t2*1e3:7.2f} ms ({tp/t2:5.1f}x)")
tp, t1, t2 = (min(run[0] for run in runs[k]) for k in ("peer", "tvl1", "tvl2"))
diff = max(abs(a[2][k] - b[2][k]) for a in runs["peer"] for b in runs["tvl1"] + runs["tvl2"] for k in a[2])
print(f"model: Table 2 alt. 3 (peer's table2_alt3.json), {n} points; best of {rounds} rounds")
print(f"numpy peer        : {tp*1e3:9.2f} ms  ({n/tp/1e6:7.2f} M points/s)")
print(f"tvl, 1 thread     : {t1*1e3:9.2f} ms  ({n/t1/1e6:7.2f} M points/s)   ratio {tp/t1:6.1f}x")
print(f"tvl, 2 threads    : {t2*1e3:9.2f} ms  ({n/t2/1e6:7.2f} M points/s)   ratio {tp/t2:6.1f}x")
print(f"largest band level difference peer vs tvl: {diff:.3f} dB (both print 2 decimals)")
PY
