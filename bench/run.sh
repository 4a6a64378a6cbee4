#!/usr/bin/env bash
# Runs every benchmark program of the build (Release) and prints its results.
set -euo pipefail
build=${1:-build}
shopt -s nullglob
for b in "$build"/bench/bench_*; do
  echo "== $b"
  "$b" --benchmark_counters_tabular=true
done
