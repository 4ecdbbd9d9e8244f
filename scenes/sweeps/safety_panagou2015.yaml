# The safety campaign's panagou2015 part: safe mode, the default profile (jackal), seeds 1-400,
# no rendering. scripts/safety_campaign.sh runs the three parts and prints the table of docs/comparison.md.
#   covsim sweep scenes/sweeps/safety_panagou2015.yaml --jobs 2
name: safety_panagou2015
base: ../panagou2015.yaml
combine: product
set:
  mode: safe
  render.enabled: false
  outputs.plots: false
  outputs.robot_heatmaps: false
  time.duration: 180
axes:
  seed: {from: 1, to: 400}
slurm:
  time: "00:20:00"
  cpus_per_task: 1
  mem: 2G
