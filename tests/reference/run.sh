#!/usr/bin/env bash
# Cross-check `tvl solve --format json` against the independent NumPy reference
# (tests/reference/reference_solver.py). Usage: tests/reference/run.sh [MODEL...]
# TVL_BIN overrides the binary (default: the debug build of this workspace).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
python3 -c 'import numpy' 2>/dev/null || python3 -m pip install --quiet numpy
if [[ -z "${TVL_BIN:-}" ]]; then
  (cd "$root" && cargo build -q -p tvl-cli)
  export TVL_BIN="$root/target/debug/tvl"
fi
exec python3 "$here/cross_check.py" "$@"
