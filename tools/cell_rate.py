#!/usr/bin/env python3
"""The whole-run cell rate of a `musculus run` output folder: cell node-ms per core-second.

    PYTHONPATH=tools /usr/bin/python3 tools/cell_rate.py OUTPUT_DIR [OUTPUT_DIR ...]

From summary.json: the cable nodes (counts/n_cable_points) times the simulated time (parameters/end_time_ms)
over the core-seconds of the fibre stage (wall_time/loop/fibres_s of each process, times the threads per process,
provenance/threads); also over the core-seconds of the whole time loop (wall_time/loop_total_s), and the inverse, us
of CPU per node per simulated ms. "node-steps/s (cell step)" is the figure bench_cell_roofline's FastStep512 rows
compare with: the rate if every node took fast cell steps of the run's Cell time step (parameters.prm). Quiescent
blocks take longer steps (Rest time step), so fewer steps are taken than this assumes and the figure can exceed the
kernel's rate. Core-seconds are wall seconds times threads: on a shared machine they overstate the CPU the run got.
Standard library only.
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import musculus  # noqa: E402


def cell_time_step(directory, default=0.005):
    """`set Cell time step = x` of the run's parameters.prm (ms), else @p default (the built-in default)."""
    try:
        with open(os.path.join(directory, "parameters.prm")) as f:
            for line in f:
                m = re.match(r"\s*set\s+Cell time step\s*=\s*([0-9.eE+-]+)", line)
                if m:
                    return float(m.group(1))
    except OSError:
        pass
    return default


def cell_rate(directory):
    """The rates of one output folder, as a dict."""
    s = musculus.load(directory).summary
    nodes = s["counts"]["n_cable_points"]
    end_ms = s["parameters"]["end_time_ms"]
    threads = s["provenance"]["threads"]
    processes = s.get("processes", {})
    fibres_s = processes.get("fibres_s") or [s["wall_time"]["loop"]["fibres_s"]]
    n_processes = len(fibres_s)
    fibre_core_s = sum(fibres_s) * threads
    loop_core_s = s["wall_time"]["loop_total_s"] * threads * n_processes
    node_ms = nodes * end_ms
    dt = cell_time_step(directory)
    return {
        "directory": directory,
        "completed": s.get("completed", False),
        "nodes": nodes,
        "end_ms": end_ms,
        "processes": n_processes,
        "threads": threads,
        "fibres_s": max(fibres_s),
        "loop_s": s["wall_time"]["loop_total_s"],
        "node_ms_per_core_s": node_ms / fibre_core_s,
        "node_ms_per_core_s_loop": node_ms / loop_core_s,
        "us_per_node_ms": 1e6 * fibre_core_s / node_ms,
        "cell_time_step_ms": dt,
        "node_steps_per_core_s": node_ms / dt / fibre_core_s,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directories", nargs="+", metavar="OUTPUT_DIR", help="output folder of a musculus run")
    args = parser.parse_args(argv)
    status = 0
    for directory in args.directories:
        try:
            r = cell_rate(directory)
        except (OSError, KeyError, ValueError) as e:
            print(f"cell_rate: {directory}: {e}", file=sys.stderr)
            status = 1
            continue
        print(f"{r['directory']}{'' if r['completed'] else ' (incomplete run)'}: {r['nodes']} cable nodes x "
              f"{r['end_ms']:g} ms, {r['processes']} process(es) x {r['threads']} thread(s), fibres "
              f"{r['fibres_s']:.1f} s of a {r['loop_s']:.1f} s loop")
        print(f"  cell node-ms per core-second: {r['node_ms_per_core_s']:.0f} (fibre stage), "
              f"{r['node_ms_per_core_s_loop']:.0f} (whole loop)")
        print(f"  CPU per node per simulated ms: {r['us_per_node_ms']:.1f} us (fibre stage)")
        print(f"  node-steps/s per core at the cell step {r['cell_time_step_ms']:g} ms: "
              f"{r['node_steps_per_core_s'] / 1e6:.2f} M (fibre stage: cells, diffusion, activation)")
    return status


if __name__ == "__main__":
    sys.exit(main())
