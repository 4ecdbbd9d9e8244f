# One robot in a 4 x 4 box with walls, a supervisor that fires at once: the robot is sent
# about and meets the walls, whose contacts must be counted (robot-wall slots).
name: walls
seed: 1
mode: paper
world: bullet
physics: {walls: true}
domain: {min: [0, 0], max: [4, 4]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 30}
sensing: {range: 3, half_angle_deg: 30}
coverage: {c_star: 0.7, k_u: 0.3, k_omega: 1.0}
avoidance: {r: 1.5, detection_radius: 3}
supervisor: {enabled: true, window: 0.5, stall_rate: 10, min_region_area: 0.01, give_up_time: 3,
             standoff: 0, edge_clearance: 0}
robots:
  body_radius: 0.4
  poses:
    - [2.0, 2.0, 0.3]
outputs: {record_every: 0.1, heatmap_times: [], plots: false, robot_heatmaps: false}
render: {enabled: false}
