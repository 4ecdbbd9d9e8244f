# The safety campaign's obstacle_course part: safe mode, the default profile (jackal), seeds 1-200,
# no rendering. scripts/safety_campaign.sh runs the three parts and prints the table of docs/comparison.md.
#   covsim sweep scenes/sweeps/safety_obstacle_course.yaml --jobs 2
name: safety_obstacle_course
base: ../obstacle_course.yaml
combine: product
set:
  mode: safe
  render.enabled: false
  outputs.plots: false
  outputs.robot_heatmaps: false
  time.duration: 180
axes:
  seed: {from: 1, to: 200}
slurm:
  time: "00:20:00"
  cpus_per_task: 1
  mem: 2G
