#!/usr/bin/env python3
"""Runs the robot-dynamics tables of docs/comparison.md and prints them as markdown.

    python3 scripts/dynamics_tables.py [--covsim build/release/covsim] [--jobs 2]
                                       [--out output/dynamics-tables] [--seeds 6]

Table 1: the paper scene, paper mode, profile ideal against the default profile.
Table 2: every shipped scene x {paper, safe}, default profile.
Each run is a plain `covsim run` (no render) into its own folder under --out; the numbers
come from the runs' summary.json. Only the Python standard library is used.
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import subprocess
import sys

SCENES = ["panagou2015", "panagou2015_local", "head_on", "crowded", "obstacle_course"]


def run(covsim, out_root, scene, seed, mode, profile):
    name = f"{scene}-{mode}-{profile or 'default'}-{seed}"
    out = os.path.join(out_root, name)
    cmd = [covsim, "run", f"scenes/{scene}.yaml", "--no-render", "--quiet", "--overwrite",
           "--seed", str(seed), "--set", f"mode={mode}", "--out", out]
    if profile:
        cmd += ["--set", f"robots.profile={profile}"]
    subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def longest_non_coverage(s, states):
    best = 0.0
    for k, v in s["longest_stretch"].items():
        if k in states and v:
            best = max(best, v["seconds"])
    return best


def fmt_time(values):
    reached = [v for v in values if v is not None]
    if not reached:
        return f"never (0/{len(values)})"
    text = f"{statistics.mean(reached):.0f} s"
    return text if len(reached) == len(values) else f"{text} ({len(reached)}/{len(values)})"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--covsim", default="build/release/covsim")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="output/dynamics-tables")
    ap.add_argument("--seeds", type=int, default=6)
    a = ap.parse_args()
    seeds = range(1, a.seeds + 1)
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for profile in ["ideal", None]:
            for seed in seeds:
                key = ("t1", profile, seed)
                jobs[key] = pool.submit(run, a.covsim, a.out, "panagou2015", seed, "paper", profile)
        for scene in SCENES:
            for mode in ["paper", "safe"]:
                for seed in seeds:
                    if mode == "paper" and scene == "panagou2015":
                        continue  # the same runs as table 1's default rows
                    key = ("t2", scene, mode, seed)
                    jobs[key] = pool.submit(run, a.covsim, a.out, scene, seed, mode, None)
        res = {k: f.result() for k, f in jobs.items()}
    for seed in seeds:
        res[("t2", "panagou2015", "paper", seed)] = res[("t1", None, seed)]

    avoid = {"avoid", "avoid_ahead", "rear_blocked"}
    print("Table 1: panagou2015, paper mode, seeds 1-%d, Bullet world\n" % a.seeds)
    print("| profile | time to E <= 1 % | time to E <= 0.1 % | violations of r | min pair distance"
          " | min obstacle clearance | largest abs(u) | longest avoidance stretch |")
    print("|---|---|---|---|---|---|---|---|")
    for profile in ["ideal", None]:
        ss = [res[("t1", profile, s)] for s in seeds]
        print("| %s | %s | %s | %d (%d runs) | %.2f m | %.2f m | %.2f m/s | %.2f s |" % (
            profile or "jackal (default)",
            fmt_time([s["coverage"]["time_to_E"]["1%"] for s in ss]),
            fmt_time([s["coverage"]["time_to_E"]["0.1%"] for s in ss]),
            sum(s["safety"]["violations"] for s in ss),
            sum(1 for s in ss if s["safety"]["violations"] > 0),
            min(s["safety"]["min_pair_distance"] for s in ss),
            min(s["safety"]["min_obstacle_clearance"] for s in ss),
            max(s["limits"]["max_abs_u"] for s in ss),
            max(longest_non_coverage(s, avoid) for s in ss)))

    nonc = avoid | {"deadlock", "outside"}
    print("\nTable 2: every shipped scene, default profile, seeds 1-%d, Bullet world\n" % a.seeds)
    print("| scene | mode | contacts (robot/obstacle/wall) | violations | time outside D"
          " (max excursion) | longest non-coverage stretch | final E (mean, worst) |"
          " time to E <= 0.1 % |")
    print("|---|---|---|---|---|---|---|---|")
    for scene in SCENES:
        for mode in ["paper", "safe"]:
            ss = [res[("t2", scene, mode, s)] for s in seeds]
            sf = [s["safety"] for s in ss]
            fe = [s["coverage"]["final_uncovered_fraction"] for s in ss]
            print("| %s | %s | %d/%d/%d | %d | %.1f s (%.2f m) | %.1f s | %.3f %%, %.3f %% | %s |" % (
                scene, mode,
                sum(x["robot_contacts"] for x in sf), sum(x["obstacle_contacts"] for x in sf),
                sum(x["wall_contacts"] for x in sf), sum(x["violations"] for x in sf),
                sum(s["arena"]["time_outside"] for s in ss),
                max(s["arena"]["max_excursion"] for s in ss),
                max(longest_non_coverage(s, nonc) for s in ss),
                100 * statistics.mean(fe), 100 * max(fe),
                fmt_time([s["coverage"]["time_to_E"]["0.1%"] for s in ss])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
