# The controllers compared on crowded: every controller in both modes over 30 seeds, each run
# until E = 0 (covered_threshold 1e-9: no cell left) or 300 s, no rendering.
#   covsim sweep scenes/sweeps/compare_crowded.yaml --jobs 2
#   covsim report output/sweeps/compare_crowded
#   /usr/bin/python3 scripts/comparison_table.py output/sweeps/compare_crowded/report/groups.csv
name: compare_crowded
base: ../crowded.yaml
combine: product
set:
  render.enabled: false
  outputs.plots: false
  outputs.robot_heatmaps: false
  stop_when_covered: true
  covered_threshold: 1.0e-9
  time.duration: 300
axes:
  controller: [paper, isotropic, lawnmower, voronoi]
  mode: [paper, safe]
  seed: {from: 1, to: 30}
slurm:
  time: "01:00:00"
  cpus_per_task: 1
  mem: 2G
