#!/usr/bin/env bash
# The default simulation of `make run`. Until the coupled simulation lands (issue 7), a single-cell
# Shorten 2007 fast-twitch twitch: CSV and a plot of vS and A_2.
set -euo pipefail
build=${1:-build}
output=${2:-output}
mkdir -p "$output"
"$build/musculus" cell --model shorten-fast --stimulus single --duration 100 --output-interval 0.05 \
  --output "$output/cell_twitch.csv"
python=${MUSCULUS_PYTHON:-/usr/bin/python3}  # Debian's, with python3-matplotlib
"$python" tools/plot_cell.py "$output/cell_twitch.csv" "$output/cell_twitch.png"
echo "wrote $output/cell_twitch.csv and $output/cell_twitch.png"
