# Obstacle course: six robots cover a 30 x 30 domain among eight cylinders of mixed radii,
# with the supervisor and the safety layer, in a walled arena. The paper's parameters
# otherwise (R = 6, r = 3, alpha = pi/6, C* = 0.7); obstacles limit the speed towards their
# surface (avoidance.obstacles: surface). Covering it to 0.1 % takes 480-600 s in safe mode
# and longer in paper mode (docs/comparison.md), so the run may last 1200 s; it stops once E <= 0.1 %.
name: obstacle_course
seed: 3
mode: safe
world: bullet
physics: {substep_hz: 240, walls: true, wall_height: 0.5}
domain: {min: [0, 0], max: [30, 30]}
grid: {resolution: 0.05}
time: {dt: 0.01, duration: 1200}
stop_when_covered: true
covered_threshold: 0.001
sensing: {range: 6, half_angle: 0.5235987755982988}    # alpha = pi/6
coverage: {c_star: 0.7, k_u: 0.3, k_omega: 1.0, map: own}
avoidance: {r: 3, detection_radius: 6, beta: 0.2617993877991494, k_i: paper, k_i_margin: 1.1}
safety: {margin: 0.05, gamma: 2.0}
supervisor: {enabled: true, window: 10, obstacle_clearance: 3.5, waypoint_separation: 3.0}
robots:
  body_radius: 0.4
  mass: 10
  friction: 0.5
  rear_rays: 16
  placement: {count: 6, clearance: 3.5, margin: 1.0}
obstacles:
  - {centre: [7, 7], radius: 1.0, height: 1.0}
  - {centre: [15, 6], radius: 0.5, height: 0.8}
  - {centre: [23, 8], radius: 1.5, height: 1.2}
  - {centre: [6, 17], radius: 0.8, height: 1.0}
  - {centre: [15, 15], radius: 2.0, height: 1.5}
  - {centre: [24, 19], radius: 0.6, height: 0.8}
  - {centre: [9, 25], radius: 1.2, height: 1.0}
  - {centre: [21, 26], radius: 0.9, height: 1.0}
outputs:
  record_every: 0.1
  heatmap_times: [1, 10, 50, 100, 200]
  robot_heatmaps: true
  plots: true
  pixels_per_metre: 20
