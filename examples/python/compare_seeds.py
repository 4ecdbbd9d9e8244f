#!/usr/bin/env python3
"""The paper scene over a few seeds for each controller (paper, isotropic, lawnmower, voronoi):
one run folder each, then E(t) of every run in output/compare_seeds.png, the seeds' median
bold, and a Markdown table of the outcomes, from Python (the README's comparison is the sweep
scenes/sweeps/compare_panagou2015.yaml, its report and scripts/comparison_table.py).

    PYTHONPATH=build/release/python python3 examples/python/compare_seeds.py --duration 200

A controller the build does not know is skipped with its message. Reads the runs' global.csv
with pandas when it is installed, with the csv module otherwise.
"""

import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import covsim  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CONTROLLERS = ("paper", "isotropic", "lawnmower", "voronoi")

try:
    import pandas
except ImportError:
    pandas = None


def read_error(path):
    """(t, E) of a run's global.csv."""
    if pandas is not None:
        df = pandas.read_csv(path)
        return df["t"].to_numpy(), df["E"].to_numpy()
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["t"]) for r in rows]), np.array([float(r["E"]) for r in rows])


def error_at(t, e, when):
    """E at time `when`: the last logged value at or before it (a run that stopped once
    covered keeps its last E)."""
    k = np.searchsorted(t, when + 1e-9, side="right") - 1
    return float(e[max(k, 0)])


def fmt(v, digits=1):
    return "never" if v is None else f"{v:.{digits}f}"


def table(rows, at):
    """Markdown: per controller, the seeds' median (min to max) of each outcome."""
    out = [f"| controller | seeds | time to E <= 1 % [s] | E({at:g}) | distance [m] | violations | contacts |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for controller in CONTROLLERS:
        rs = [r for r in rows if r["controller"] == controller]
        if not rs:
            continue
        reached = [r["t1"] for r in rs if r["t1"] is not None]
        t1 = (f"{np.median(reached):.0f} ({min(reached):.0f} to {max(reached):.0f})"
              + ("" if len(reached) == len(rs) else f", {len(rs) - len(reached)} never")
              if reached else "never")

        def span(key, digits):
            v = [r[key] for r in rs]
            return f"{np.median(v):.{digits}f} ({min(v):.{digits}f} to {max(v):.{digits}f})"

        out.append(f"| {controller} | {len(rs)} | {t1} | {span('E_at', 3)} | {span('distance', 0)} | "
                   f"{span('violations', 0)} | {span('contacts', 0)} |")
    return "\n".join(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default=os.path.join(HERE, "..", "..", "scenes", "panagou2015.yaml"))
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--duration", type=float, default=200.0, help="simulated seconds a run")
    p.add_argument("--out", default="output")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--at", type=float, default=180.0, help="the time of the table's E column, s")
    a = p.parse_args()

    fig, ax = plt.subplots(figsize=(8, 5))
    rows = []
    for colour, controller in zip(("C0", "C1", "C2"), CONTROLLERS):
        curves = []
        for seed in range(1, a.seeds + 1):
            try:
                scene = covsim.load_scene(a.scene, {"controller": controller, "seed": seed,
                                                    "time.duration": a.duration})
            except ValueError as e:
                print(f"{controller}: skipped ({e})")
                break
            folder = os.path.join(a.out, "compare_seeds", f"{controller}_seed{seed}")
            sim = covsim.Simulation(scene, out=folder, overwrite=True, threads=a.threads)
            sim.run()
            sim.close()
            s = sim.summary()
            t, e = read_error(os.path.join(folder, "global.csv"))
            curves.append((t, e))
            ax.plot(t, e, color=colour, alpha=0.3, linewidth=0.8)
            rows.append({
                "controller": controller,
                "seed": seed,
                "t1": s["coverage"]["time_to_E"]["1%"],
                "E_at": error_at(t, e, a.at),
                "E_final": s["coverage"]["final_uncovered_fraction"],
                "distance": s["motion"]["distance_travelled"],
                "violations": s["safety"]["violations"],
                "contacts": s["safety"]["contacts"],
            })
            r = rows[-1]
            print(f"{controller} seed {seed}: E <= 1 % at {fmt(r['t1'])} s, E({a.at:g}) = "
                  f"{r['E_at']:.4f}, final E = {r['E_final']:.4f}, distance {r['distance']:.0f} m, "
                  f"violations {r['violations']}, contacts {r['contacts']}")
        if curves:
            # A run that stopped once covered holds its last E to the common end.
            t = curves[0][0] if len(curves) == 1 else max((c[0] for c in curves), key=len)
            median = np.median([np.interp(t, ct, ce) for ct, ce in curves], axis=0)
            ax.plot(t, median, color=colour, linewidth=2.0,
                    label=f"{controller} (median of {len(curves)})")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("E: fraction of D below C*")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title(f"{os.path.basename(a.scene)}: E(t) per controller, {a.seeds} seeds")
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "compare_seeds.png")
    fig.savefig(png, dpi=120, bbox_inches="tight")
    print(f"plot in {png}")
    print(table(rows, a.at))


if __name__ == "__main__":
    main()
