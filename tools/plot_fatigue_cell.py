#!/usr/bin/env python3
"""Force decline of single cells over repeated tetanic trains (`musculus cell --protocol trains`).

Plots, per train, the A_2 peak and mean (the force proxy) relative to the first train, and the fatigue
states at each train's end (T-tubular K+ K_t, inorganic phosphate P), one line per summary file (e.g. a
fast and a slow cell). The summaries are the `.trains.csv` files the command writes beside its output.

Usage:
  plot_fatigue_cell.py OUT.png SUMMARY.trains.csv[=LABEL] ...
  plot_fatigue_cell.py --run DIR [--trains N] [--integrator NAME] OUT.png
      runs `musculus cell --protocol trains --steady-state` for shorten-fast and shorten-slow into DIR
      (100 Hz, 350 ms trains every second, the defaults; about 1 s of wall time per train and model with
      the fast scheme), then plots both.

Needs numpy and matplotlib (Debian's python3-numpy, python3-matplotlib: /usr/bin/python3); tools/musculus.py
finds the program (build/musculus, $MUSCULUS_BINARY or PATH).
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import musculus  # noqa: E402


def run_cells(directory, n_trains, integrator):
    """Runs both Shorten types under the default trains; returns [(summary file, label)]."""
    os.makedirs(directory, exist_ok=True)
    binary = musculus.find_binary()
    summaries = []
    for model in ("shorten-fast", "shorten-slow"):
        output = os.path.join(directory, f"{model}.csv")
        command = [binary, "cell", "--model", model, "--steady-state", "--protocol", "trains", "--trains",
                   str(n_trains), "--integrator", integrator, "--output-interval", "5", "--output", output]
        print(" ".join(command), flush=True)
        finished = subprocess.run(command)
        if finished.returncode != 0:
            sys.exit(f"plot_fatigue_cell.py: {model} failed (exit status {finished.returncode})")
        summaries.append((os.path.join(directory, f"{model}.trains.csv"), model))
    return summaries


def plot(summaries, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_force, ax_k, ax_p) = plt.subplots(1, 3, figsize=(13, 4))
    for filename, label in summaries:
        table = musculus.read_table(filename)
        train = table["train"]
        line, = ax_force.plot(train, table["A2_peak_over_first"], "o-", ms=3,
                              label=f"{label}: peak (fatigue index {table['A2_peak_over_first'][-1]:.3f})")
        ax_force.plot(train, table["A2_mean_uM"] / table["A2_mean_uM"][0], "--", color=line.get_color(),
                      label=f"{label}: mean over the train")
        if "K_t_end_mM" in table:
            ax_k.plot(train, table["K_t_end_mM"], "o-", ms=3, color=line.get_color(), label=label)
        if "P_end_mM" in table:
            ax_p.plot(train, table["P_end_mM"], "o-", ms=3, color=line.get_color(), label=f"{label}: P")
        if "P_SR_end_mM" in table:
            ax_p.plot(train, table["P_SR_end_mM"], ":", color=line.get_color(), label=f"{label}: P_SR")
    ax_force.set_xlabel("train")
    ax_force.set_ylabel("A_2 relative to the first train")
    ax_force.set_title("force proxy per train")
    ax_force.legend(fontsize=7)
    ax_k.set_xlabel("train")
    ax_k.set_ylabel("K_t at the train's end (mM)")
    ax_k.set_title("T-tubular K+ (membrane fatigue)")
    ax_k.legend(fontsize=7)
    ax_p.set_xlabel("train")
    ax_p.set_ylabel("at the train's end (mM)")
    ax_p.set_title("inorganic phosphate (metabolic fatigue)")
    ax_p.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("out", help="the figure (PNG)")
    parser.add_argument("summaries", nargs="*", help="SUMMARY.trains.csv[=LABEL]")
    parser.add_argument("--run", metavar="DIR", help="run shorten-fast and shorten-slow into DIR first")
    parser.add_argument("--trains", type=int, default=30, help="trains of --run (default 30)")
    parser.add_argument("--integrator", default="rush-larsen-heun", help="integrator of --run")
    args = parser.parse_args()
    summaries = []
    if args.run:
        summaries += run_cells(args.run, args.trains, args.integrator)
    for given in args.summaries:
        filename, _, label = given.partition("=")
        summaries.append((filename, label or os.path.basename(filename).replace(".trains.csv", "")))
    if not summaries:
        parser.error("give summary files or --run DIR")
    plot(summaries, args.out)


if __name__ == "__main__":
    main()
