#!/usr/bin/env bash
# Builds the benchmarks (Release) and runs each; figures go to docs/PERFORMANCE.md.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc)"
if [ "${1:-}" = "--vs-numpy" ]; then
  # twmock next to a numpy/scipy pipeline on the same snapshot and views
  # (tests/bench/bench_vs_numpy.py; further arguments go to it).
  shift
  exec /usr/bin/python3 tests/bench/bench_vs_numpy.py --twmock "$build/pipelines/twmock" "$@"
fi
for b in "$build"/tests/bench/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" "$@"
done
