# E = 0 on obstacle_course: the paper's controller in both modes, occlusion off and on (by obstacles and
# robots), over 6 seeds, each run until no cell is left (covered_threshold 1e-9) or 1800 s.
#   covsim sweep scenes/sweeps/e_zero_obstacle_course.yaml --jobs 2
#   covsim report output/sweeps/e_zero_obstacle_course
name: e_zero_obstacle_course
base: ../obstacle_course.yaml
combine: product
set:
  render.enabled: false
  outputs.plots: false
  outputs.robot_heatmaps: false
  stop_when_covered: true
  covered_threshold: 1.0e-9
  time.duration: 1800
  sensing.occluded_by_robots: true
axes:
  mode: [paper, safe]
  sensing.occlusion: [false, true]
  seed: {from: 1, to: 6}
slurm:
  time: "01:00:00"
  cpus_per_task: 1
  mem: 2G
