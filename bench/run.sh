#!/usr/bin/env bash
# Runs every benchmark program of the build (Release) and prints its results: bench_cell (cell rhs and
# fast step), bench_cell_roofline (the same against the core's measured peak: counted flops, fraction
# of peak, division bound), bench_cellml, bench_fiber, bench_mechanics.
set -euo pipefail
build=${1:-build}
shopt -s nullglob
for b in "$build"/bench/bench_*; do
  echo "== $b"
  "$b" --benchmark_counters_tabular=true
done
