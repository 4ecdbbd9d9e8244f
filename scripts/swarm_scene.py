#!/usr/bin/env python3
"""Writes a swarm scene: N robots in a square domain, by default of the paper's density (5
robots per 625 m^2), with cylinders of radius 1 m and height 1 m at the paper's 2 per 625 m^2,
placed from a seed at least 8 m apart (centres) and 2 m inside D, so that a robot fits
between any two.

    scripts/swarm_scene.py 100 > scenes/swarm_100.yaml
    scripts/swarm_scene.py 1000 --side 250 > scenes/swarm_1000.yaml

The robots are placed by covsim itself (robots.placement, uncongested: 6 m apart where D
holds them); only the obstacles are written out, so that the file is the whole scene.
"""
import argparse
import math
import random
import sys


def obstacles(side, count, seed, spacing=8.0, margin=2.0):
    rng = random.Random(seed)
    placed = []
    attempts = 0
    while len(placed) < count:
        attempts += 1
        if attempts > 1000 * count:
            sys.stderr.write(f"swarm_scene.py: could not place {count} obstacles {spacing} m apart\n")
            sys.exit(2)
        x = margin + rng.random() * (side - 2 * margin)
        y = margin + rng.random() * (side - 2 * margin)
        if all(math.hypot(x - a, y - b) >= spacing for a, b in placed):
            placed.append((x, y))
    return placed


def main():
    parser = argparse.ArgumentParser(description="Writes a swarm scene to stdout.")
    parser.add_argument("robots", type=int)
    parser.add_argument("--seed", type=int, default=7, help="of the obstacles' placement")
    parser.add_argument("--side", type=float, help="m; default: the paper's robot density")
    args = parser.parse_args()
    n = args.robots
    if not 1 <= n <= 10000:
        parser.error(f"ROBOTS must be in [1, 10000], got {n}")
    side = args.side if args.side else math.sqrt(625.0 * n / 5.0)
    if not 10.0 <= side <= 2000.0:
        parser.error(f"--side must be in [10, 2000] m, got {side:g}")
    side = round(side / 0.05) * 0.05  # a whole number of grid cells across
    count = round(2.0 * side * side / 625.0)
    density = n / (side * side) * 625.0
    cmd = f"scripts/swarm_scene.py {n}" + (f" --side {args.side:g}" if args.side else "")
    print(f"""# Swarm of {n} robots ({density:.3g} per 625 m^2; the paper has 5) among {count} cylinders
# of radius 1 m (the paper's 2 per 625 m^2) in a {side:.2f} x {side:.2f} m domain, safe mode,
# the supervisor, the Bullet world; the paper's sensing, coverage and avoidance parameters;
# robots placed uncongested from the seed (6 m apart where D holds them).
# Written by `{cmd}`.
# Covering it takes far longer than the default duration; runs are about scale (docs/performance.md,
# "Swarms").
name: swarm_{n}
seed: 1
mode: safe
world: bullet
domain: {{min: [0, 0], max: [{side:.2f}, {side:.2f}]}}
grid: {{resolution: 0.05}}
time: {{dt: 0.01, duration: 60}}
stop_when_covered: true
covered_threshold: 0.001
sensing: {{range: 6, half_angle: 0.5235987755982988}}    # alpha = pi/6
coverage: {{c_star: 0.7, k_u: 0.3, k_omega: 1.0, map: own}}
avoidance: {{r: 3, detection_radius: 6, beta: 0.2617993877991494, k_i: paper, k_i_margin: 1.1}}
safety: {{margin: 0.05, gamma: 2.0}}
supervisor: {{enabled: true}}
robots:
  body_radius: 0.4
  rear_rays: 16
  placement: {{count: {n}, clearance: 3.5, margin: 1.0}}
outputs:
  record_every: 1.0
  heatmap_times: []
  robot_heatmaps: false                              # per-robot pictures of so many robots
  plots: true
  pixels_per_metre: {max(1, min(20, round(2000 / side)))}
render:
  robots: false                                      # 1 camera tile a robot would be unreadable
obstacles:""" + ("" if count else " []"))
    for x, y in obstacles(side, count, args.seed):
        print(f"  - {{centre: [{x:.2f}, {y:.2f}], radius: 1, height: 1.0}}")


if __name__ == "__main__":
    main()
