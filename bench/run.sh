#!/usr/bin/env bash
# Runs every benchmark program of the build (Release) and prints its results: bench_cell (cell rhs and
# fast step), bench_cell_roofline (the same against the core's measured peak: counted flops, fraction
# of peak, division bound), bench_cellml, bench_fiber, bench_mechanics. Output folders of
# `musculus run` given after the build folder get the whole-run figure, cell node-ms per core-second
# (tools/cell_rate.py):
#   bench/run.sh [BUILD_DIR [OUTPUT_DIR...]]
set -euo pipefail
build=${1:-build}
shift || true
shopt -s nullglob
for b in "$build"/bench/bench_*; do
  echo "== $b"
  "$b" --benchmark_counters_tabular=true
done
if [ $# -gt 0 ]; then
  echo "== tools/cell_rate.py"
  /usr/bin/python3 "$(dirname "$0")/../tools/cell_rate.py" "$@"
fi
