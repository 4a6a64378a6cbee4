#!/usr/bin/env python3
"""Comparison plot of a study (SPEC.md section 11): the force curves of several runs with their
6th-order polynomial least-squares fits (the fit of Eq. 20) and R^2 in the legend.

Usage: plot_study.py OUTDIR RUNDIR [RUNDIR ...]   (writes OUTDIR/study.png)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_force(directory):
    with open(os.path.join(directory, "force.csv")) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r])
    return data[:, header.index("t_ms")], data[:, header.index("force_N")]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    outdir, runs = sys.argv[1], sys.argv[2:]
    fig, ax = plt.subplots(figsize=(9, 5))
    for k, run in enumerate(runs):
        t, y = read_force(run)
        # Same scaled variable as src/coupling/smoothness.cc, so the fit is well conditioned.
        u = (2 * t - t[0] - t[-1]) / (t[-1] - t[0])
        fit = np.polynomial.polynomial.polyval(u, np.polynomial.polynomial.polyfit(u, y, 6))
        with open(os.path.join(run, "summary.json")) as f:
            s = json.load(f)
        colour = f"C{k}"
        label = f"{os.path.basename(run)}: {s['counts']['n_fibres']} fibres, {s['counts']['n_motor_units']} MUs, " \
                f"R^2 = {s['r2_published']:.4f}"
        ax.plot(t, y, color=colour, lw=1, label=label)
        ax.plot(t, fit, color=colour, lw=1.5, ls="--")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("force along the line of action (N)")
    ax.set_title("force curves (solid) and 6th-order fits (dashed)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(outdir, "study.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
