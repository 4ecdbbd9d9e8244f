#!/usr/bin/env python3
"""What driving robots from Python step by step costs, on the paper scene without rendering:

(a) a numpy policy (every robot steers round D's centre) as a command(obs) controller and as
    set_commands + step, in simulated seconds per wall second (target: at least 20x);
(b) covsim.env.CoverageEnv.step against sim.set_commands + sim.step with the same commands
    (random, fixed in advance; the actions' dicts are made before the clock starts), as the
    ratio of their loops' wall times (target: at most 1.10). The two loops drive two copies of
    one run in turns of 100 steps, so that a shared machine's load falls on both alike; the
    ratio is the median of the runs'.

    PYTHONPATH=build/release/python python3 bench/python_env_bench.py [--duration 60]

Each figure is the best of --repeat runs (the machine may be shared).
"""

import argparse
import json
import os
import sys
import time

import numpy as np

import covsim
from covsim.env import CoverageEnv

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "scenes", "panagou2015.yaml")
CENTRE, RADIUS = np.array([12.5, 12.5]), 6.0
CHUNK = 100  # steps each loop of (b) takes in its turn


def to_centre(p):
    """(n, 2) [u, omega] steering each pose of p (n, 3) to a point ahead on a circle."""
    rel = p[:, :2] - CENTRE
    angle = np.arctan2(rel[:, 1], rel[:, 0]) + 0.5
    target = CENTRE + RADIUS * np.column_stack((np.cos(angle), np.sin(angle)))
    d = target - p[:, :2]
    error = np.arctan2(d[:, 1], d[:, 0]) - p[:, 2]
    error = np.arctan2(np.sin(error), np.cos(error))
    return np.column_stack((np.maximum(np.cos(error), 0.0), 2.0 * error))


class ToCentre:
    def command(self, obs):
        return to_centre(obs.poses)


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds a run")
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args()
    overrides = {"time.duration": a.duration, "stop_when_covered": False}
    scene = covsim.load_scene(SCENE, overrides)
    steps = round(a.duration / scene.dt)
    n = scene.robot_count
    ids = list(range(n))

    def controller():
        sim = covsim.Simulation(scene, dense_own_maps=False)
        sim.set_controller(ToCentre())
        sim.run()

    def imperative():
        sim = covsim.Simulation(scene, dense_own_maps=False)
        while True:
            sim.set_commands(ids, to_centre(sim.poses))
            if not sim.step():
                break

    rng = np.random.default_rng(1)
    u_max, omega_max = scene.command_bounds
    commands = rng.uniform([-u_max, -omega_max], [u_max, omega_max], size=(steps, n, 2))
    env = CoverageEnv(SCENE, overrides=overrides)
    actions = [dict(zip(env.possible_agents, c)) for c in commands]

    def lockstep():
        # Both loops drive the same run, taking turns every CHUNK steps (which one goes first
        # alternating), so that the load of a shared machine falls on both alike.
        sim = covsim.Simulation(scene, dense_own_maps=False)
        env.reset(seed=scene.seed)
        wall = {"commands": 0.0, "env": 0.0}

        def commands_chunk(ks):
            for k in ks:
                sim.set_commands(ids, commands[k])
                sim.step()

        def env_chunk(ks):
            for k in ks:
                env.step(actions[k])

        for c, start in enumerate(range(0, steps, CHUNK)):
            ks = range(start, min(start + CHUNK, steps))
            order = (("commands", commands_chunk), ("env", env_chunk))
            for key, f in order if c % 2 == 0 else order[::-1]:
                t0 = time.perf_counter()
                f(ks)
                wall[key] += time.perf_counter() - t0
        # The env must have driven the very same run, or the ratio compares different work.
        assert np.array_equal(sim.poses, env.sim.poses)
        return wall

    results = {"controller": [], "imperative": [], "commands": [], "env": []}
    for _ in range(a.repeat):
        results["controller"].append(timed(controller))
        results["imperative"].append(timed(imperative))
        wall = lockstep()
        results["commands"].append(wall["commands"])
        results["env"].append(wall["env"])
    best = {k: min(v) for k, v in results.items()}
    print(f"paper scene, {a.duration:g} s simulated ({steps} steps), no render, "
          f"best of {a.repeat}")
    for key, what in (("controller", "numpy policy, command(obs) controller"),
                      ("imperative", "numpy policy, set_commands + step")):
        print(f"  {what:<40} {best[key]:7.3f} s wall  {a.duration / best[key]:6.1f}x real time")
    ratio = float(np.median(np.array(results["env"]) / np.array(results["commands"])))
    print(f"  {'set_commands + step, random commands':<40} {best['commands']:7.3f} s wall  "
          f"{best['commands'] / steps * 1e6:6.1f} us a step")
    print(f"  {'CoverageEnv.step, the same commands':<40} {best['env']:7.3f} s wall  "
          f"{best['env'] / steps * 1e6:6.1f} us a step, {ratio:5.3f}x set_commands + step "
          f"(median of the runs' ratios)")
    best["env_ratio"] = ratio
    json.dump(best, sys.stderr)
    print(file=sys.stderr)


if __name__ == "__main__":
    main()
