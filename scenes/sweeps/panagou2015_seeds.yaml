# The paper scene over its six seeds, in both control modes: 12 runs.
#   covsim sweep scenes/sweeps/panagou2015_seeds.yaml --jobs 2
#   covsim report output/sweeps/panagou2015_seeds
# The same runs for GNU parallel (--emit parallel FILE) or a Slurm job array
# (--emit slurm FILE); see docs/sweeps-and-reports.md.
name: panagou2015_seeds
base: ../panagou2015.yaml
combine: product
set:
  render.enabled: false
axes:
  mode: [paper, safe]
  seed: {from: 1, to: 6}
slurm:
  time: "00:30:00"
  cpus_per_task: 1
  mem: 2G
