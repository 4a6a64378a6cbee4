#!/usr/bin/env python3
"""Plot vS and A_2 of a single-cell run (the CSV written by `musculus cell`).

Usage: plot_cell.py CELL.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{sys.argv[1]}: no rows")
    t = [float(r["t"]) for r in rows]
    v_name = "vS" if "vS" in rows[0] else "V"
    fig, ax_v = plt.subplots(figsize=(7, 4))
    ax_v.plot(t, [float(r[v_name]) for r in rows], color="tab:blue", label=v_name)
    ax_v.set_xlabel("t (ms)")
    ax_v.set_ylabel(f"{v_name} (mV)", color="tab:blue")
    if "A_2" in rows[0]:
        ax_a = ax_v.twinx()
        ax_a.plot(t, [float(r["A_2"]) for r in rows], color="tab:red", label="A_2")
        ax_a.set_ylabel("A_2 (uM)", color="tab:red")
    ax_v.set_title(sys.argv[1])
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
