# Swarm of 100 robots (5 per 625 m^2; the paper has 5) among 40 cylinders
# of radius 1 m (the paper's 2 per 625 m^2) in a 111.80 x 111.80 m domain, safe mode,
# the supervisor, the Bullet world; the paper's sensing, coverage and avoidance parameters;
# robots placed uncongested from the seed (6 m apart where D holds them).
# Written by `scripts/swarm_scene.py 100`.
# Covering it takes far longer than the default duration; runs are about scale (docs/performance.md,
# "Swarms").
name: swarm_100
seed: 1
mode: safe
world: bullet
domain: {min: [0, 0], max: [111.80, 111.80]}
grid: {resolution: 0.05}
time: {dt: 0.01, duration: 60}
stop_when_covered: true
covered_threshold: 0.001
sensing: {range: 6, half_angle: 0.5235987755982988}    # alpha = pi/6
coverage: {c_star: 0.7, k_u: 0.3, k_omega: 1.0, map: own}
avoidance: {r: 3, detection_radius: 6, beta: 0.2617993877991494, k_i: paper, k_i_margin: 1.1}
safety: {margin: 0.05, gamma: 2.0}
supervisor: {enabled: true}
robots:
  body_radius: 0.4
  rear_rays: 16
  placement: {count: 100, clearance: 3.5, margin: 1.0}
outputs:
  record_every: 1.0
  heatmap_times: []
  robot_heatmaps: false                              # per-robot pictures of so many robots
  plots: true
  pixels_per_metre: 18
render:
  robots: false                                      # 1 camera tile a robot would be unreadable
obstacles:
  - {centre: [36.91, 18.26], radius: 1, height: 1.0}
  - {centre: [72.17, 9.81], radius: 1, height: 1.0}
  - {centre: [59.77, 41.42], radius: 1, height: 1.0}
  - {centre: [8.25, 56.70], radius: 1, height: 1.0}
  - {centre: [6.04, 48.75], radius: 1, height: 1.0}
  - {centre: [9.53, 11.78], radius: 1, height: 1.0}
  - {centre: [47.76, 91.13], radius: 1, height: 1.0}
  - {centre: [15.35, 26.07], radius: 1, height: 1.0}
  - {centre: [69.64, 104.16], radius: 1, height: 1.0}
  - {centre: [107.24, 7.02], radius: 1, height: 1.0}
  - {centre: [94.54, 33.22], radius: 1, height: 1.0}
  - {centre: [17.55, 14.70], radius: 1, height: 1.0}
  - {centre: [35.25, 89.98], radius: 1, height: 1.0}
  - {centre: [21.48, 64.70], radius: 1, height: 1.0}
  - {centre: [70.87, 42.14], radius: 1, height: 1.0}
  - {centre: [61.05, 8.77], radius: 1, height: 1.0}
  - {centre: [35.87, 65.12], radius: 1, height: 1.0}
  - {centre: [50.85, 34.31], radius: 1, height: 1.0}
  - {centre: [87.63, 77.35], radius: 1, height: 1.0}
  - {centre: [58.62, 96.34], radius: 1, height: 1.0}
  - {centre: [80.63, 33.04], radius: 1, height: 1.0}
  - {centre: [18.38, 54.71], radius: 1, height: 1.0}
  - {centre: [6.23, 74.03], radius: 1, height: 1.0}
  - {centre: [84.42, 63.77], radius: 1, height: 1.0}
  - {centre: [64.51, 51.18], radius: 1, height: 1.0}
  - {centre: [92.55, 103.84], radius: 1, height: 1.0}
  - {centre: [53.11, 73.60], radius: 1, height: 1.0}
  - {centre: [43.59, 74.08], radius: 1, height: 1.0}
  - {centre: [8.36, 84.82], radius: 1, height: 1.0}
  - {centre: [90.32, 95.14], radius: 1, height: 1.0}
  - {centre: [32.01, 46.77], radius: 1, height: 1.0}
  - {centre: [40.68, 97.32], radius: 1, height: 1.0}
  - {centre: [105.24, 18.27], radius: 1, height: 1.0}
  - {centre: [27.15, 54.28], radius: 1, height: 1.0}
  - {centre: [65.51, 30.32], radius: 1, height: 1.0}
  - {centre: [104.74, 76.44], radius: 1, height: 1.0}
  - {centre: [98.97, 86.08], radius: 1, height: 1.0}
  - {centre: [44.30, 45.01], radius: 1, height: 1.0}
  - {centre: [24.50, 19.50], radius: 1, height: 1.0}
  - {centre: [38.66, 7.67], radius: 1, height: 1.0}
