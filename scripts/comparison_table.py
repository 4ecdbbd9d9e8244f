#!/usr/bin/python3
"""The comparison table of docs/comparison.md from a `covsim report` of a compare_* sweep.

    /usr/bin/python3 scripts/comparison_table.py output/sweeps/compare_panagou2015/report/groups.csv

One row a group (controller x mode), each cell a median with its 95 % confidence interval in
brackets (groups.csv's median_ci95_low and median_ci95_high: order statistics, no assumption
on the distribution, none for fewer than 6 values, which the cell then says): for the times to
E <= 1 %, 0.1 % and 0 over the runs that reached it, with how many did; for E(180), distance,
energy, violations and contacts over all runs.
"""
import csv
import sys
from collections import OrderedDict

# The fewest values with a 95 % interval of the median (kMedianIntervalMinN in
# src/core/statistics.hpp): for 5, even [min, max] holds it only with 93.75 %.
MEDIAN_CI_MIN_N = 6


def number(text):
    return float(text) if text not in ("", None) else None


def short(v):
    if v is None:
        return "-"
    if v == 0:
        return "0"
    if abs(v) >= 100:
        return f"{v:.0f}"
    if abs(v) >= 1:
        return f"{v:.3g}"
    return f"{v:.2g}"


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    try:
        with open(argv[1], newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.stderr.write(f"comparison_table.py: {argv[1]}: {e.strerror}\n")
        return 2
    needed = {"group", "controller", "mode", "runs", "metric", "n", "median", "median_ci95_low",
              "median_ci95_high"}
    if not rows or not needed <= set(rows[0]):
        sys.stderr.write(f"comparison_table.py: {argv[1]}: not the groups.csv of a compare_* sweep's "
                         f"report (needs the columns {', '.join(sorted(needed))})\n")
        return 2
    groups = OrderedDict()
    for r in rows:
        groups.setdefault(r["group"], {"controller": r["controller"] or "paper",
                                       "mode": r["mode"], "runs": int(r["runs"]), "m": {}})
        groups[r["group"]]["m"][r["metric"]] = r

    def median_ci(m):
        lo, hi = number(m["median_ci95_low"]), number(m["median_ci95_high"])
        if lo is None or hi is None:
            return f"{short(number(m['median']))} [no interval: n < {MEDIAN_CI_MIN_N}]"
        return f"{short(number(m['median']))} [{short(lo)}, {short(hi)}]"

    def reached(g, metric):
        m = g["m"][metric]
        n = int(m["n"])
        if n == 0:
            return f"never (0/{g['runs']})"
        return f"{median_ci(m)} ({n}/{g['runs']})"

    def spread(g, metric):
        m = g["m"][metric]
        return median_ci(m) if int(m["n"]) > 0 else "-"

    print("| controller | mode | runs | time to E <= 1 % [s] | time to E <= 0.1 % [s] | time to E = 0 [s] "
          "| E(180) | distance [m] | energy [m^2/s + rad^2/s] | violations | contacts |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for g in sorted(groups.values(), key=lambda g: (g["controller"], g["mode"])):
        print(f"| {g['controller']} | {g['mode']} | {g['runs']} | {reached(g, 'time_to_E_1pct')} "
              f"| {reached(g, 'time_to_E_0.1pct')} | {reached(g, 'time_to_E_0')} | {spread(g, 'E_180')} "
              f"| {spread(g, 'distance')} | {spread(g, 'control_energy')} | {spread(g, 'violations')} "
              f"| {spread(g, 'contacts')} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
