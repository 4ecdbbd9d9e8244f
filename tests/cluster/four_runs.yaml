# The cluster tests' sweep (tests/cluster/README.md): 2 modes x 2 seeds of the small obstacle
# scene (placement is drawn from the seed, so every row differs),
# 5 simulated seconds each (under a second of wall time), no rendering.
name: four_runs
base: ../scenes/small_obstacle.yaml
combine: product
set: {time.duration: 5, render.enabled: false}
axes:
  mode: [paper, safe]
  seed: {from: 1, to: 2}
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 1G}
