#!/usr/bin/env python3
"""Runs a sweep of coupled simulations (SPEC.md section 11, studies a and b) and writes its table and
a comparison plot of the force curves with their 6th-order polynomial fits.

Usage: run_study.py STUDY.txt OUTDIR [--musculus PATH] [-p 'Subsection/Entry=value' ...] [--plot-only]
STUDY.txt lists one scenario file per line ('#' comments). Each case runs into OUTDIR/<scenario name>/;
a case whose summary.json says completed is not run again. Writes OUTDIR/study.csv, OUTDIR/study.md and
OUTDIR/study.png (tools/plot_study.py).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("outdir")
    ap.add_argument("--musculus", default=os.path.join(HERE, "..", "build", "musculus"))
    ap.add_argument("-p", "--parameter", action="append", default=[])
    ap.add_argument("--plot-only", action="store_true")
    args = ap.parse_args()

    with open(args.study) as f:
        cases = [l.strip() for l in f if l.strip() and not l.strip().startswith("#")]
    os.makedirs(args.outdir, exist_ok=True)
    rows = []
    for prm in cases:
        name = os.path.splitext(os.path.basename(prm))[0]
        out = os.path.join(args.outdir, name)
        summary_file = os.path.join(out, "summary.json")
        done = False
        if os.path.exists(summary_file):
            with open(summary_file) as f:
                done = json.load(f).get("completed", False)
        if not done and not args.plot_only:
            cmd = [args.musculus, "run", prm, "--output-dir", out]
            for p in args.parameter:
                cmd += ["-p", p]
            print("run_study:", " ".join(cmd), flush=True)
            subprocess.run(cmd, check=True)
        with open(summary_file) as f:
            s = json.load(f)
        rows.append({
            "case": name,
            "n_fibres": s["counts"]["n_fibres"],
            "n_motor_units": s["counts"]["n_motor_units"],
            "fibre_diameter_mm": s["parameters"]["fibre_diameter_mm"],
            "peak_force_N": s["peak_force_N"],
            "peak_force_above_rest_N": s["peak_force_above_rest_N"],
            "r2_published": s["r2_published"],
            "r2": s["r2"],
            "wall_time_s": s["wall_time_s"],
        })
    keys = list(rows[0].keys())
    with open(os.path.join(args.outdir, "study.csv"), "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(str(r[k]) for k in keys) + "\n")
    with open(os.path.join(args.outdir, "study.md"), "w") as f:
        f.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            f.write("| " + " | ".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + " |\n")
    with open(os.path.join(args.outdir, "study.md")) as f:
        print(f.read())
    subprocess.run([sys.executable, os.path.join(HERE, "plot_study.py"), args.outdir]
                   + [os.path.join(args.outdir, r["case"]) for r in rows], check=True)


if __name__ == "__main__":
    main()
