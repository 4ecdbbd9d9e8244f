# Small with an obstacle: three placed robots and one cylinder in a 10 x 10 domain, safety
# layer and supervisor on, grid 0.1, 5 s. Fast; for tests of placement, obstacles, mode safe.
name: small_obstacle
seed: 7
mode: safe
domain: {min: [0, 0], max: [10, 10]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
sensing: {range: 3, half_angle_deg: 30}
avoidance: {r: 1.5, detection_radius: 3}
supervisor: {enabled: true, window: 2}
robots:
  placement: {count: 3, clearance: 2.0, margin: 1.0}
obstacles:
  - {centre: [5, 5], radius: 0.8}
outputs:
  record_every: 0.1
  heatmap_times: [1]
