# Panagou (2015), "Dynamic coverage control in unicycle multi-robot networks under
# anisotropic sensing", section 3: five agents cover a 25 x 25 domain with
# two cylinder obstacles, local coverage law (11) plus the stall supervisor of section 3.
# The paper gives neither initial poses, beta, k_u, k_omega nor dt: the poses are placed from
# the seed, the other values are the ones that reproduced the paper in the numpy reference
# (docs/coverage-math.md sections 3-5). Runs until E <= 0.1 % or t = 600 s.
name: panagou2015
seed: 1
mode: paper
world: bullet
domain: {min: [0, 0], max: [25, 25]}
grid: {resolution: 0.05}
time: {dt: 0.01, duration: 600}
stop_when_covered: true
covered_threshold: 0.001
sensing: {range: 6, half_angle: 0.5235987755982988}    # R = 6 m, alpha = pi/6
coverage: {c_star: 0.7, k_u: 0.3, k_omega: 1.0, map: own}
avoidance:
  r: 3
  detection_radius: 6
  beta: 0.2617993877991494                             # alpha / 2
  k_i: paper                                           # 1.1 x bound (27a)
  k_i_margin: 1.1
supervisor:
  enabled: true
  stall_rate: 2.0e-4
  window: 10
  obstacle_clearance: 3.5
  waypoint_separation: 3.0
  arrive_tolerance: 0.25
  cruise_speed: 1.0
  heading_gain: 2.0
  turn_rate: 1.0
  give_up_progress: 1.0
  give_up_time: 15
robots:
  body_radius: 0.4
  rear_rays: 16
  placement: {count: 5, clearance: 3.5, margin: 1.0}
obstacles:
  - {centre: [11, 15], radius: 1, height: 1.0}
  - {centre: [15, 5], radius: 1, height: 1.0}
outputs:
  record_every: 0.1
  heatmap_times: [1, 10, 50, 100, 180]
  robot_heatmaps: true
  plots: true
  pixels_per_metre: 20
