#!/usr/bin/env python3
"""What stepping from Python costs, on the paper scene without rendering:

(a) the same run as `covsim run --no-render` (outputs included), from Python: sim.run() into
    a folder, and a bare simulation by sim.run() and by a per-step loop; ratios to the
    binary's wall time (target: at most 1.10x);
(b) a Python controller driving the 5 robots: a numpy one and the pass-through of the scene's
    commands, in simulated seconds per wall second (target: at least 20x real time).

    PYTHONPATH=build/release/python python3 bench/python_bench.py [--duration 60]

Each figure is the best of --repeat runs (the machine may be shared).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import covsim

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "scenes", "panagou2015.yaml")


class ToCentre:
    """A numpy controller: every robot steers to a point ahead on a circle round D's centre."""

    def __init__(self, centre, radius):
        self.centre, self.radius = np.asarray(centre), radius

    def command(self, obs):
        p = obs.poses
        rel = p[:, :2] - self.centre
        angle = np.arctan2(rel[:, 1], rel[:, 0]) + 0.5
        target = self.centre + self.radius * np.column_stack((np.cos(angle), np.sin(angle)))
        d = target - p[:, :2]
        error = np.arctan2(d[:, 1], d[:, 0]) - p[:, 2]
        error = np.arctan2(np.sin(error), np.cos(error))
        return np.column_stack((np.maximum(np.cos(error), 0.0), 2.0 * error))


class SceneCommands:
    def command(self, obs):
        return obs.scene_commands()


def best(repeat, f):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds a run")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--covsim", default=os.path.join(os.path.dirname(covsim.__file__), "..", "..",
                                                    "covsim"), help="the covsim binary")
    a = p.parse_args()
    overrides = {"time.duration": a.duration, "stop_when_covered": False}
    scene = covsim.load_scene(SCENE, overrides)
    steps = round(a.duration / scene.dt)
    work = tempfile.mkdtemp(prefix="covsim_python_bench_")

    def binary():
        subprocess.run([a.covsim, "run", SCENE, "--out", os.path.join(work, "cli"), "--overwrite",
                        "--no-render", "--quiet", "--set", f"time.duration={a.duration:g}",
                        "--set", "stop_when_covered=false"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def python_run():
        with covsim.Simulation(covsim.load_scene(SCENE, overrides), out=os.path.join(work, "py"),
                               overwrite=True, dense_own_maps=False) as sim:
            sim.run()

    def bare_run():
        covsim.Simulation(scene, dense_own_maps=False).run()

    def bare_loop():
        sim = covsim.Simulation(scene, dense_own_maps=False)
        for _ in range(steps):
            sim.step()

    def controlled(ctrl):
        def f():
            sim = covsim.Simulation(scene, dense_own_maps=False)
            sim.set_controller(ctrl)
            sim.run()
        return f

    def loop_wall(run):
        # The stepping loop's wall time, without loading and writing: summary.json's wall_s.
        with open(os.path.join(work, run, "summary.json")) as f:
            return json.load(f)["wall_s"]

    t_cli = best(a.repeat, binary)
    cli_loop = loop_wall("cli")
    results = {
        "binary": t_cli,
        "python_run_out": best(a.repeat, python_run),
        "bare_run": best(a.repeat, bare_run),
        "bare_step_loop": best(a.repeat, bare_loop),
        "numpy_controller": best(a.repeat, controlled(ToCentre((12.5, 12.5), 6.0))),
        "scene_commands_controller": best(a.repeat, controlled(SceneCommands())),
    }
    print(f"paper scene, {a.duration:g} s simulated ({steps} steps), no render, best of {a.repeat}")
    py_loop = loop_wall("py")
    results.update(binary_loop=cli_loop, python_run_out_loop=py_loop)
    print(f"  covsim run --no-render          {t_cli:7.3f} s wall (its loop: {cli_loop:.3f} s)")
    print(f"  python run into a folder: loop  {py_loop:7.3f} s wall  "
          f"{py_loop / cli_loop:5.3f}x the binary's loop")
    for key in ("python_run_out", "bare_run", "bare_step_loop"):
        r = results[key]
        print(f"  {key:<31} {r:7.3f} s wall  {r / t_cli:5.3f}x the binary, "
              f"{a.duration / r:6.1f}x real time")
    for key in ("numpy_controller", "scene_commands_controller"):
        r = results[key]
        print(f"  {key:<31} {r:7.3f} s wall  {a.duration / r:6.1f}x real time, "
              f"{(r - results['bare_run']) / steps * 1e6:6.1f} us a step over the bare run")
    json.dump(results, sys.stderr)
    print(file=sys.stderr)


if __name__ == "__main__":
    main()
