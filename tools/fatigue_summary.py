#!/usr/bin/env python3
"""Fatigue of a coupled run (`musculus run` with a sustained or intermittent drive): the force per contraction,
the fatigue index, the A_2 peaks per fibre type and per motor unit and the fatigue states per fibre type, as tables
and a figure.

From a run's output folder (force.csv, cell_states.csv, motor_unit_states.csv, firings.csv):
  contractions   the on periods of the drive, where force.csv's E is above --threshold (default 0); a run with a
                 single on period (a sustained hold, or firing times from a file: E is nan, the whole run) is cut
                 into windows of --window ms (default 1000; the last may be shorter);
  per contraction, from its start to the next one's (the force outlasts the drive): the peak of force_N and of
                 force_above_rest_N (and when) and, over the on period itself, their time averages (trapezoids); relative
                 to the first contraction (the last row's relative values are the fatigue index, last over first);
                 per type the peak of the mean A_2 (slow_A_2, fast_A_2, and of the recruited MUs' where written);
                 at the on period's end the fatigue states of cell_states.csv (K_t, P, P_SR, P_C_SR per type);
  per contraction and motor unit (motor_unit_states.csv: mu1_slow_A_2, ..., the mean A_2 over each MU's fibre
                 points), over the same span: the MU's type, its number of firings, the peak of its A_2 and that
                 peak relative to the MU's first contraction's.
Writes DIR/fatigue.csv (one row per contraction), DIR/fatigue_motor_units.csv (one row per contraction and MU; not
for a run without motor_unit_states.csv, one of an older musculus) and DIR/fatigue.png: the force
over time with the contractions' peaks and means, the firings by MU (raster), K_t and P per type, the force per
contraction, the A_2 peaks per type and, per MU that fired in the first contraction, its A_2 peak per contraction
relative to the first's (coloured by type). Prints the fatigue index.

Usage:
  fatigue_summary.py RUN_DIR [--window MS] [--threshold E] [--output-dir DIR] [--no-figure]

Needs numpy (and matplotlib for the figure): Debian's python3-numpy, python3-matplotlib in /usr/bin/python3.
"""
import argparse
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import musculus  # noqa: E402

# The states of cell_states.csv reported at each contraction's end, per type, where the run wrote them.
FATIGUE_STATES = ("K_t", "P", "P_SR", "P_C_SR")
TYPES = ("slow", "fast")
# A column of motor_unit_states.csv: the MU (1-based, as in firings.csv), its type, the state.
MOTOR_UNIT_COLUMN = re.compile(r"^mu(\d+)_(slow|fast)_A_2$")
MOTOR_UNIT_FILE = "motor_unit_states.csv"


def on_periods(t, E, threshold=0.0):
    """The [start, end] times (ms) of the maximal runs of samples with E > threshold: a period starts at its
    first such sample and ends at the next sample (where E is off again; the run's last sample if never). E all
    nan (firing times from a file): the whole run, one period."""
    np = musculus._numpy()
    t, E = np.asarray(t, float), np.asarray(E, float)
    if len(t) == 0:
        return []
    if np.all(np.isnan(E)):
        return [(float(t[0]), float(t[-1]))]
    on = np.nan_to_num(E, nan=0.0) > threshold
    periods, k = [], 0
    while k < len(t):
        if not on[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(t) and on[j + 1]:
            j += 1
        periods.append((float(t[k]), float(t[min(j + 1, len(t) - 1)])))
        k = j + 1
    return periods


def windows(period, length):
    """@p period cut into windows of @p length ms (the last one shorter if the period is not a multiple)."""
    start, end = period
    if not length > 0:
        raise ValueError(f"--window must be a positive number of ms (got {length})")
    out, a = [], start
    while a < end - 1e-9:
        out.append((a, min(a + length, end)))
        a += length
    return out or [period]


def contractions(t, E, threshold=0.0, window=1000.0):
    """The contractions of a run as (start, end) of their on periods: the drive's on periods, or windows of
    @p window ms of a single one (a sustained drive)."""
    periods = on_periods(t, E, threshold)
    if len(periods) == 1:
        return windows(periods[0], window)
    return periods


def spans(periods, t_end):
    """Per contraction (start, end, until): its on period and the end of the span of its peaks, the next
    contraction's start (the force outlasts the drive), @p t_end (the run's last sample) after the last."""
    return [(a, b, periods[i + 1][0] if i + 1 < len(periods) else t_end) for i, (a, b) in enumerate(periods)]


def _mean(t, y, a, b):
    """The time average of y(t) over [a, b] (trapezoids on the samples inside; the value at a if a == b)."""
    np = musculus._numpy()
    inside = (t >= a - 1e-9) & (t <= b + 1e-9)
    ts, ys = t[inside], y[inside]
    if len(ts) == 0:
        return math.nan
    if len(ts) == 1 or ts[-1] == ts[0]:
        return float(ys[0])
    return float(np.trapz(ys, ts) / (ts[-1] - ts[0]))


def _peak(t, y, a, b):
    """The largest y(t) over [a, b] and its time (nan, nan if none)."""
    np = musculus._numpy()
    inside = (t >= a - 1e-9) & (t <= b + 1e-9)
    if not inside.any() or np.all(np.isnan(y[inside])):
        return math.nan, math.nan
    k = int(np.nanargmax(y[inside]))
    return float(y[inside][k]), float(t[inside][k])


def _at(t, y, time):
    """y at the last sample not after @p time."""
    np = musculus._numpy()
    k = int(np.searchsorted(t, time + 1e-9)) - 1
    return float(y[max(k, 0)])


def summarize(directory, threshold=0.0, window=1000.0):
    """The table of fatigue.csv as (columns, rows) for the run in @p directory."""
    np = musculus._numpy()
    run = musculus.load(directory)
    force = run.force
    t = force["t_ms"]
    periods = contractions(t, force["E"], threshold, window)
    if not periods:
        raise ValueError(f"{run.path('force.csv')}: the drive E is never above {threshold}: no contraction")
    states = run.cell_states if os.path.exists(run.path("cell_states.csv")) else None
    a2_columns, end_columns = [], []
    if states is not None:
        for ty in TYPES:
            a2_columns += [c for c in (f"{ty}_A_2", f"{ty}_A_2_recruited") if c in states]
            end_columns += [f"{ty}_{s}" for s in FATIGUE_STATES if f"{ty}_{s}" in states]
    columns = ["contraction", "start_ms", "end_ms", "peak_force_N", "peak_time_ms", "peak_force_above_rest_N",
               "mean_force_N", "mean_force_above_rest_N", "peak_relative", "mean_relative"]
    columns += [f"peak_{c}" for c in a2_columns] + [f"end_{c}" for c in end_columns]
    rows = []
    for i, (a, b, until) in enumerate(spans(periods, float(t[-1]))):
        row = {"contraction": i + 1, "start_ms": a, "end_ms": b,
               "peak_force_N": _peak(t, force["force_N"], a, until)[0],
               "peak_force_above_rest_N": _peak(t, force["force_above_rest_N"], a, until)[0],
               "peak_time_ms": _peak(t, force["force_above_rest_N"], a, until)[1],
               "mean_force_N": _mean(t, force["force_N"], a, b),
               "mean_force_above_rest_N": _mean(t, force["force_above_rest_N"], a, b)}
        if states is not None:
            ts = states["t_ms"]
            for c in a2_columns:
                row[f"peak_{c}"] = _peak(ts, states[c], a, until)[0]
            for c in end_columns:
                row[f"end_{c}"] = _at(ts, states[c], b)
        rows.append(row)
    first = rows[0]
    for row in rows:
        for what in ("peak", "mean"):
            ref = first[f"{what}_force_above_rest_N"]
            row[f"{what}_relative"] = row[f"{what}_force_above_rest_N"] / ref if ref else math.nan
    return columns, [[row[c] for c in columns] for row in rows], np


def motor_unit_columns(table):
    """The per-MU columns of a motor_unit_states.csv Table as (mu, type, column name), by MU."""
    found = []
    for c in table.columns:
        m = MOTOR_UNIT_COLUMN.match(c)
        if m:
            found.append((int(m.group(1)), m.group(2), c))
    return sorted(found)


def summarize_motor_units(directory, threshold=0.0, window=1000.0):
    """The table of fatigue_motor_units.csv as (columns, rows) for the run in @p directory, over the contractions
    of summarize(); None if the run has no motor_unit_states.csv (a run of an older musculus)."""
    np = musculus._numpy()
    run = musculus.load(directory)
    if not os.path.exists(run.path(MOTOR_UNIT_FILE)):
        return None
    table = run.motor_unit_states
    units = motor_unit_columns(table)
    if not units:
        raise ValueError(f"{run.path(MOTOR_UNIT_FILE)}: no column muK_TYPE_A_2")
    t = run.force["t_ms"]
    periods = spans(contractions(t, run.force["E"], threshold, window), float(t[-1]))
    firings = run.firings if os.path.exists(run.path("firings.csv")) else None
    ts = table["t_ms"]
    columns = ["contraction", "mu", "type", "firings", "peak_A_2", "peak_relative"]
    rows, first = [], {}
    for i, (a, _, until) in enumerate(periods):
        last = i + 1 == len(periods)
        for mu, ty, c in units:
            n = math.nan
            if firings is not None:
                f = firings["time_ms"][firings["mu"] == mu]
                n = int(np.count_nonzero((f >= a - 1e-9) & ((f <= until + 1e-9) if last else (f < until - 1e-9))))
            peak = _peak(ts, table[c], a, until)[0]
            first.setdefault(mu, peak)
            rows.append([i + 1, mu, ty, n, peak, peak / first[mu] if first[mu] else math.nan])
    return columns, rows


def fatigue_index(columns, rows, what="peak"):
    """The last contraction's force (above rest) over the first's."""
    return rows[-1][columns.index(f"{what}_relative")]


def write_csv(filename, columns, rows):
    tmp = filename + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([v if isinstance(v, (int, str)) else repr(float(v)) for v in r])
    os.replace(tmp, filename)


def plot(directory, columns, rows, filename, motor_units=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    np = musculus._numpy()
    run = musculus.load(directory)
    force = run.force
    states = run.cell_states if os.path.exists(run.path("cell_states.csv")) else None
    col = {c: i for i, c in enumerate(columns)}
    R = np.array(rows, dtype=float)
    t_s = force["t_ms"] / 1000.0

    fig = plt.figure(figsize=(11, 9))
    grid = fig.add_gridspec(1, 3, wspace=0.35)
    left = grid[0, :2].subgridspec(4, 1, height_ratios=[1.3, 1, 0.8, 0.8], hspace=0.12)
    # The force per contraction, the A_2 peaks per type and (with motor_unit_states.csv) per MU.
    right = grid[0, 2].subgridspec(2 if motor_units is None else 3, 1, hspace=0.3,
                                   height_ratios=[2.3, 1.6] if motor_units is None else [2.3, 1, 1])
    ax_f = fig.add_subplot(left[0])
    ax_r = fig.add_subplot(left[1], sharex=ax_f)
    ax_k = fig.add_subplot(left[2], sharex=ax_f)
    ax_p = fig.add_subplot(left[3], sharex=ax_f)
    ax_c = fig.add_subplot(right[0])
    ax_a = fig.add_subplot(right[1])
    ax_m = None if motor_units is None else fig.add_subplot(right[2], sharex=ax_a)

    ax_f.plot(t_s, force["force_above_rest_N"], color="k", lw=1, label="force above rest")
    start, end = R[:, col["start_ms"]] / 1000.0, R[:, col["end_ms"]] / 1000.0
    for a, b in zip(start, end):
        ax_f.axvspan(a, b, color="tab:orange", alpha=0.12, lw=0)
    ax_f.plot(R[:, col["peak_time_ms"]] / 1000.0, R[:, col["peak_force_above_rest_N"]], "v", color="tab:red",
              label="peak")
    ax_f.plot((start + end) / 2, R[:, col["mean_force_above_rest_N"]], "o", color="tab:blue", ms=4,
              label="mean (on period)")
    ax_f.set_ylabel("force above rest (N)")
    ax_f.legend(loc="upper left", fontsize=8)
    ax_f.set_title(f"{os.path.basename(os.path.normpath(directory))}: fatigue index (peak) "
                   f"{fatigue_index(columns, rows):.3f}, (mean) {fatigue_index(columns, rows, 'mean'):.3f}")

    firings = run.firings
    if len(firings):
        ax_r.vlines(firings["time_ms"] / 1000.0, firings["mu"] - 0.4, firings["mu"] + 0.4, color="k", lw=0.5)
    ax_r.set_ylabel("MU")
    for ax, state, unit in ((ax_k, "K_t", "mM"), (ax_p, "P", "mM")):
        if states is not None:
            for ty, colour in zip(TYPES, ("tab:red", "tab:blue")):
                if f"{ty}_{state}" in states:
                    ax.plot(states["t_ms"] / 1000.0, states[f"{ty}_{state}"], color=colour, lw=1, label=ty)
            ax.legend(loc="upper left", fontsize=8)
        ax.set_ylabel(f"{state} ({unit})")
    ax_p.set_xlabel("t (s)")
    for ax in (ax_f, ax_r, ax_k):
        plt.setp(ax.get_xticklabels(), visible=False)

    n = R[:, col["contraction"]]
    ax_c.plot(n, R[:, col["peak_relative"]], "v-", color="tab:red", label="peak")
    ax_c.plot(n, R[:, col["mean_relative"]], "o-", color="tab:blue", ms=4, label="mean")
    ax_c.set_xlabel("contraction")
    ax_c.xaxis.get_major_locator().set_params(integer=True)
    ax_c.set_ylabel("force / first contraction's")
    ax_c.legend(fontsize=8)
    for ty, colour in zip(TYPES, ("tab:red", "tab:blue")):
        c = f"peak_{ty}_A_2"
        if c in col:
            ax_a.plot(n, R[:, col[c]], "o-", color=colour, ms=4, label=f"{ty} (all)")
        c = f"peak_{ty}_A_2_recruited"
        if c in col:
            ax_a.plot(n, R[:, col[c]], "s--", color=colour, ms=3, label=f"{ty} (recruited)")
    ax_a.xaxis.get_major_locator().set_params(integer=True)
    ax_a.set_ylabel("A_2 peak (uM)\ntype mean")
    if ax_a.lines:
        ax_a.legend(fontsize=8)
    if ax_m is None:
        ax_a.set_xlabel("contraction")
    else:
        plt.setp(ax_a.get_xticklabels(), visible=False)
        _plot_motor_units(ax_m, *motor_units)
    tmp = filename + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, filename)


def _plot_motor_units(ax, columns, rows):
    """Per MU that fired in the first contraction (every MU if none did), its A_2 peak per contraction relative
    to the first's, one line per MU coloured by type."""
    col = {c: i for i, c in enumerate(columns)}
    first = [r for r in rows if r[col["contraction"]] == 1]
    shown = {r[col["mu"]] for r in first if not r[col["firings"]] == 0} or {r[col["mu"]] for r in first}
    for ty, colour in zip(TYPES, ("tab:red", "tab:blue")):
        mus = sorted(mu for mu in shown if any(r[col["mu"]] == mu and r[col["type"]] == ty for r in first))
        for j, mu in enumerate(mus):
            own = [r for r in rows if r[col["mu"]] == mu]
            ax.plot([r[col["contraction"]] for r in own], [r[col["peak_relative"]] for r in own], "o-",
                    color=colour, ms=2, lw=0.8, alpha=0.6, label=f"{ty} ({len(mus)} MUs)" if j == 0 else None)
    ax.set_xlabel("contraction")
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.set_ylabel("A_2 peak / first\nper MU")
    if ax.lines:
        ax.legend(fontsize=8)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", help="the output folder of a `musculus run`")
    parser.add_argument("--window", type=float, default=1000.0,
                        help="ms per contraction of a single on period (sustained drive); default 1000")
    parser.add_argument("--threshold", type=float, default=0.0, help="E above which the drive is on; default 0")
    parser.add_argument("--output-dir", help="where fatigue.csv and fatigue.png go; default RUN_DIR")
    parser.add_argument("--no-figure", action="store_true", help="the table only")
    args = parser.parse_args(argv)
    try:
        columns, rows, _ = summarize(args.run_dir, args.threshold, args.window)
        motor_units = summarize_motor_units(args.run_dir, args.threshold, args.window)
    except (FileNotFoundError, ValueError, KeyError) as e:
        print(f"fatigue_summary.py: {e}", file=sys.stderr)
        return 1
    out = args.output_dir or args.run_dir
    os.makedirs(out, exist_ok=True)
    write_csv(os.path.join(out, "fatigue.csv"), columns, rows)
    print(f"{len(rows)} contractions; fatigue index (force above rest, last over first): peak "
          f"{fatigue_index(columns, rows):.4g}, mean {fatigue_index(columns, rows, 'mean'):.4g}")
    print(f"wrote {os.path.join(out, 'fatigue.csv')}")
    if motor_units is not None:
        write_csv(os.path.join(out, "fatigue_motor_units.csv"), *motor_units)
        print(f"wrote {os.path.join(out, 'fatigue_motor_units.csv')}")
    if not args.no_figure:
        try:
            plot(args.run_dir, columns, rows, os.path.join(out, "fatigue.png"), motor_units)
            print(f"wrote {os.path.join(out, 'fatigue.png')}")
        except ImportError as e:
            print(f"fatigue_summary.py: warning: no figure ({e}; Debian: python3-matplotlib)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
