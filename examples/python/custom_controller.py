#!/usr/bin/env python3
"""A coverage controller written in Python: every second each robot picks the nearest cell
of the global map still below C* that no other robot has picked, and drives to it at a
constant speed, turning in proportion to its heading error. The scene's own controller keeps
the robots whose picks are all covered (and every robot in its avoidance branches: safe mode
filters whatever the Python controller asks).

    PYTHONPATH=build/release/python python3 examples/python/custom_controller.py --duration 60

writes a run folder (logs, heatmaps, plots, summary.json) as `covsim run` does.
"""

import argparse
import math
import os

import numpy as np

import covsim

HERE = os.path.dirname(os.path.abspath(__file__))


class NearestUncovered:
    """Go to the nearest uncovered cell; replans every `replan` seconds."""

    def __init__(self, grid, mask, speed=1.0, turn_gain=2.0, replan=1.0):
        self.grid, self.speed, self.turn_gain, self.replan = grid, speed, turn_gain, replan
        iy, ix = np.nonzero(mask)
        self.cells = np.column_stack((grid["xmin"] + (ix + 0.5) * grid["cell_size"],
                                      grid["ymin"] + (iy + 0.5) * grid["cell_size"]))
        self.flat = iy * grid["nx"] + ix  # where each cell of D sits in the flat map
        self.targets = None
        self.next_plan = 0.0

    def plan(self, obs):
        q = obs.global_map.ravel()[self.flat]
        open_cells = self.cells[q < self.grid["c_star"]]
        self.targets = np.full((len(obs.ids), 2), np.nan)
        taken = np.zeros(len(open_cells), dtype=bool)
        for k, (x, y, _) in enumerate(obs.poses):
            if not len(open_cells):
                break
            d = np.hypot(open_cells[:, 0] - x, open_cells[:, 1] - y)
            d[taken] = np.inf
            j = int(np.argmin(d))
            if math.isfinite(d[j]):
                self.targets[k] = open_cells[j]
                # Others look elsewhere: cells within a sensing range of this pick are taken.
                taken |= np.hypot(*(open_cells - open_cells[j]).T) < 4.0
        self.next_plan = obs.t + self.replan

    def command(self, obs):
        if self.targets is None or obs.t >= self.next_plan:
            self.plan(obs)
        scene = obs.scene_commands()
        out = scene.copy()
        for k, (x, y, theta) in enumerate(obs.poses):
            tx, ty = self.targets[k]
            if math.isnan(tx):
                continue  # nothing left for it: the scene's controller drives it
            error = math.remainder(math.atan2(ty - y, tx - x) - theta, 2 * math.pi)
            out[k] = (self.speed * max(0.0, math.cos(error)), self.turn_gain * error)
        return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default=os.path.join(HERE, "..", "..", "scenes", "panagou2015.yaml"))
    p.add_argument("--duration", type=float, default=120.0, help="simulated seconds")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default=os.path.join("output", "python_custom_controller"))
    a = p.parse_args()

    scene = covsim.load_scene(a.scene, {"time.duration": a.duration, "seed": a.seed,
                                        "mode": "safe"})
    with covsim.Simulation(scene, out=a.out, overwrite=True) as sim:
        sim.set_controller(NearestUncovered(sim.grid, sim.mask))
        sim.run()
    s = sim.summary()
    E = s["coverage"]["final_uncovered_fraction"]
    print(f"{scene.name}: t = {s['sim_time']:g} s, E = {E:.4f}, "
          f"min pair distance {s['safety']['min_pair_distance']:.2f} m; outputs in {sim.out}")


if __name__ == "__main__":
    main()
