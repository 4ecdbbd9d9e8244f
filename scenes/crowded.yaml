# Crowded: twelve robots in a 20 x 20 domain, placed from the seed at least 3.2 m apart
# (just above r = 3; they cannot all be R_d = 6 m apart, and the run warns so), with the
# safety layer (mode: safe, a control barrier filter on u and omega) and the supervisor.
# Stresses the pairwise avoidance where many neighbours are near at once.
name: crowded
seed: 1
mode: safe
world: bullet
domain: {min: [0, 0], max: [20, 20]}
grid: {resolution: 0.05}
time: {dt: 0.01, duration: 120}
stop_when_covered: false
sensing: {range: 6, half_angle: 0.5235987755982988}    # alpha = pi/6
coverage: {c_star: 0.7, k_u: 0.3, k_omega: 1.0, map: own}
avoidance: {r: 3, detection_radius: 6, beta: 0.2617993877991494, k_i: paper, k_i_margin: 1.1}
safety: {margin: 0.05, gamma: 2.0}
supervisor: {enabled: true}
robots:
  body_radius: 0.4
  rear_rays: 16
  placement: {count: 12, clearance: 3.2, margin: 1.0}
obstacles: []
outputs:
  record_every: 0.1
  heatmap_times: [1, 10, 50, 100]
  robot_heatmaps: true
  plots: true
  pixels_per_metre: 20
