#!/usr/bin/env python3
"""Plot conduction velocity vs grid resolution (the CSV files of `musculus fiber-cv`).

Usage: plot_cv.py OUT.png CV.csv [CV2.csv ...]
Each CSV has the columns points_per_mm,cv_m_per_s; the legend is the file name's last '_' part
(cv_fast.csv -> fast), as `musculus fiber-cv --type both` names them.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in sys.argv[2:]:
        with open(name, newline="") as f:
            rows = list(csv.DictReader(f))
        if not rows:
            sys.exit(f"{name}: no rows")
        x = [float(r["points_per_mm"]) for r in rows]
        y = [float(r["cv_m_per_s"]) for r in rows]
        label = os.path.splitext(os.path.basename(name))[0].split("_")[-1]
        ax.plot(x, y, "o-", label=label)
    ax.set_xscale("log", base=2)
    ax.set_xlabel("resolution (points per mm)")
    ax.set_ylabel("conduction velocity (m/s)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=120)


if __name__ == "__main__":
    main()
