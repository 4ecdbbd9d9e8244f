# The safety campaign's crowded part: safe mode, the default profile (jackal), seeds 1-400,
# no rendering. scripts/safety_campaign.sh runs the three parts and prints the table of docs/comparison.md.
#   covsim sweep scenes/sweeps/safety_crowded.yaml --jobs 2
name: safety_crowded
base: ../crowded.yaml
combine: product
set:
  mode: safe
  render.enabled: false
  outputs.plots: false
  outputs.robot_heatmaps: false
axes:
  seed: {from: 1, to: 400}
slurm:
  time: "00:20:00"
  cpus_per_task: 1
  mem: 2G
