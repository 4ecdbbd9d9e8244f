#!/usr/bin/python3
"""The README's comparison table from a `covsim report` of a compare_* sweep.

    /usr/bin/python3 scripts/comparison_table.py output/sweeps/compare_panagou2015/report/groups.csv

One row a group (controller x mode): for the times to E <= 1 %, 0.1 % and 0, the median over
the runs that reached it and how many did; for E(180), distance, energy, violations and
contacts, the median and the mean's 95 % confidence interval over all runs.
"""
import csv
import sys
from collections import OrderedDict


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
    needed = {"group", "controller", "mode", "runs", "metric", "n", "median", "ci95_low", "ci95_high"}
    if not rows or not needed <= set(rows[0]):
        sys.stderr.write(f"comparison_table.py: {argv[1]}: not the groups.csv of a compare_* sweep's "
                         f"report (needs the columns {', '.join(sorted(needed))})\n")
        return 2
    groups = OrderedDict()
    for r in rows:
        groups.setdefault(r["group"], {"controller": r["controller"] or "paper",
                                       "mode": r["mode"], "runs": int(r["runs"]), "m": {}})
        groups[r["group"]]["m"][r["metric"]] = r

    def reached(g, metric):
        m = g["m"][metric]
        n = int(m["n"])
        if n == 0:
            return f"never (0/{g['runs']})"
        return f"{short(number(m['median']))} ({n}/{g['runs']})"

    def spread(g, metric):
        m = g["m"][metric]
        if int(m["n"]) == 0:
            return "-"
        lo, hi = number(m["ci95_low"]), number(m["ci95_high"])
        ci = f" [{short(lo)}, {short(hi)}]" if lo is not None and hi is not None else ""
        return f"{short(number(m['median']))}{ci}"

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
