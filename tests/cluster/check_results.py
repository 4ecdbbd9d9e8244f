#!/usr/bin/env python3
"""Checks a sweep's results.csv (covsim report) against the runs' own files.

    check_results.py SWEEP_OUT RESULTS_CSV --axis mode=paper,safe --axis seed=1,2
        [--fixed time.duration=5 ...] [--status complete] [--sim-time 5]

Every run folder under SWEEP_OUT (a folder holding .covsim-run) must be one of the expected
runs (the product of the axes), each expected run must have exactly one folder and one row
(its folder named relative to RESULTS_CSV's folder), and each row's values must be those of
its folder's summary.json. Besides, the summaries
must show that the overrides took effect (seed, safety mode, simulated time).
Exit status 0 when all holds, 1 with one line per mismatch otherwise.
"""

import argparse
import csv
import itertools
import json
import math
import os
import sys

errors = []


def error(msg):
    errors.append(msg)


# results.csv column -> path in summary.json
COLUMNS = {
    "status": ("status",),
    "scene": ("scene",),
    "seed": ("seed",),
    "scene_hash": ("scene_hash",),
    "covered_threshold": ("coverage", "covered_threshold"),
    "time_to_covered": ("coverage", "time_to_covered"),
    "time_to_E_1pct": ("coverage", "time_to_E", "1%"),
    "time_to_E_0.1pct": ("coverage", "time_to_E", "0.1%"),
    "final_uncovered_fraction": ("coverage", "final_uncovered_fraction"),
    "min_pair_distance": ("safety", "min_pair_distance"),
    "min_obstacle_clearance": ("safety", "min_obstacle_clearance"),
    "contacts": ("safety", "contacts"),
    "violations": ("safety", "violations"),
    "sim_time": ("sim_time",),
    "wall_s": ("wall_s",),
}
RUN_COLUMNS = ("run", "run_folder", "folder", "run_dir")


def lookup(summary, path):
    v = summary
    for k in path:
        if not isinstance(v, dict) or k not in v:
            return KeyError
        v = v[k]
    return v


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def same(cell, value):
    """Whether a CSV cell says what a JSON value says (null is an empty cell)."""
    if value is None:
        return cell.strip().lower() in ("", "null", "none", "na", "nan")
    if isinstance(value, bool):
        return cell.strip().lower() in (("true", "1") if value else ("false", "0"))
    if isinstance(value, (int, float)):
        x = number(cell)
        if x is None:
            return False
        if math.isinf(value) or math.isinf(x):
            return x == value
        return math.isclose(x, value, rel_tol=1e-9, abs_tol=1e-12)
    a, b = number(cell), number(str(value))
    if a is not None and b is not None:
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return cell == str(value)


def read_marker(folder):
    fields = {}
    with open(os.path.join(folder, ".covsim-run"), encoding="utf-8") as f:
        for line in f:
            if ":" in line:
                k, v = line.split(":", 1)
                fields[k.strip()] = v.strip()
    return fields


def run_folders(root):
    """Run folders under root (the sweep's own files, e.g. slurm/, are not runs)."""
    found = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if not d.startswith(".")]
        if ".covsim-run" in filenames:
            found.append(os.path.normpath(dirpath))
            dirnames[:] = []
    return sorted(found)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep_out")
    ap.add_argument("results_csv")
    ap.add_argument("--axis", action="append", default=[], help="KEY=V1,V2,...")
    ap.add_argument("--fixed", action="append", default=[], help="KEY=VALUE")
    ap.add_argument("--status", default="complete")
    ap.add_argument("--sim-time", type=float, default=None)
    args = ap.parse_args()

    axes = []
    for a in args.axis:
        k, v = a.split("=", 1)
        axes.append((k, v.split(",")))
    fixed = dict(f.split("=", 1) for f in args.fixed)
    expected = {
        tuple(zip([k for k, _ in axes], combo))
        for combo in itertools.product(*[vs for _, vs in axes])
    }

    folders = run_folders(args.sweep_out)
    summaries = {}
    seen = {}
    for folder in folders:
        name = os.path.relpath(folder, args.sweep_out)
        marker = read_marker(folder)
        if marker.get("status") != args.status:
            error(f"{name}: .covsim-run says status '{marker.get('status')}', expected '{args.status}'")
        try:
            with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
                s = json.load(f)
        except (OSError, ValueError) as e:
            error(f"{name}: summary.json unreadable: {e}")
            continue
        summaries[folder] = s
        if s.get("status") != args.status:
            error(f"{name}: summary.json status '{s.get('status')}', expected '{args.status}'")
        ov = s.get("overrides")
        if not isinstance(ov, dict):
            error(f"{name}: summary.json has no overrides object (got {ov!r})")
            continue
        # The run's place in the sweep, in the axis values' own text.
        key = []
        for k, values in axes:
            v = str(ov.get(k))
            match = next((x for x in values if same(v, x)), None)
            if match is None:
                error(f"{name}: overrides {k} = {ov.get(k)!r}, not one of the axis values {values}")
            key.append((k, match if match is not None else v))
        key = tuple(key)
        for k, v in fixed.items():
            if k not in ov or not same(str(ov[k]), v):
                error(f"{name}: overrides {k} = {ov.get(k)!r}, expected {v} (the sweep's set)")
        # The overrides took effect, not only were recorded.
        if "seed" in ov and not same(str(s.get("seed")), str(ov["seed"])):
            error(f"{name}: seed {s.get('seed')} but overrides seed = {ov['seed']}")
        if "mode" in ov and lookup(s, ("safety", "mode")) != str(ov["mode"]):
            error(f"{name}: safety.mode {lookup(s, ('safety', 'mode'))} but overrides mode = {ov['mode']}")
        if args.sim_time is not None and not same(str(s.get("sim_time")), args.sim_time):
            error(f"{name}: sim_time {s.get('sim_time')}, expected {args.sim_time}")
        if key in seen:
            error(f"{name} and {seen[key]}: the same run {dict(key)} twice")
        seen[key] = name
    missing = expected - set(seen)
    for key in sorted(missing):
        error(f"no run folder for {dict(key)}")
    extra = set(seen) - expected
    for key in sorted(extra):
        error(f"{seen[key]}: not an expected run: {dict(key)}")

    with open(args.results_csv, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        rows = list(reader)
    run_col = next((c for c in RUN_COLUMNS if c in header), None)
    if run_col is None:
        error(f"results.csv: no run folder column (one of {RUN_COLUMNS}) in {header}")
        return
    for c in list(COLUMNS) + [k for k, _ in axes] + list(fixed):
        if c not in header:
            error(f"results.csv: no column '{c}' (columns: {header})")
    if len(rows) != len(expected):
        error(f"results.csv: {len(rows)} rows, expected {len(expected)}")

    by_folder = {}
    for i, row in enumerate(rows, start=2):
        cell = row[run_col]
        # covsim report names run folders relative to the report folder.
        real = os.path.realpath(os.path.join(os.path.dirname(args.results_csv), cell))
        folder = next((f for f in summaries if os.path.realpath(f) == real), None)
        if folder is None:
            error(f"results.csv line {i}: run '{cell}' (from the report folder) is none of the run "
                  f"folders {folders}")
            continue
        if folder in by_folder:
            error(f"results.csv line {i}: run '{cell}' already on line {by_folder[folder]}")
        by_folder[folder] = i
        s = summaries[folder]
        for col, path in COLUMNS.items():
            if col not in row:
                continue
            v = lookup(s, path)
            if v is KeyError:
                error(f"{cell}: summary.json has no {'.'.join(path)} (for column {col})")
            elif not same(row[col], v):
                error(f"results.csv line {i} ({cell}): {col} = '{row[col]}', summary.json {'.'.join(path)} = {v!r}")
        ov = s.get("overrides") or {}
        for k in [k for k, _ in axes] + list(fixed):
            if k in row and k in ov and not same(row[k], ov[k]):
                error(f"results.csv line {i} ({cell}): {k} = '{row[k]}', summary.json overrides {k} = {ov[k]!r}")
    for folder in summaries:
        if folder not in by_folder:
            error(f"{folder}: no row in results.csv")


if __name__ == "__main__":
    try:
        main()
    except (OSError, ValueError) as e:
        error(str(e))
    for e in errors:
        print(f"check_results: {e}", file=sys.stderr)
    if not errors:
        print("check_results: results.csv matches the run folders' summaries", file=sys.stderr)
    sys.exit(1 if errors else 0)
