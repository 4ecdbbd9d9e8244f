domain: {min: [0, 0], max: [10, 10]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
robots:
  poses: [[2, 2, 0]]
sensing: {range: 5}
coverage: {k_u: 0.5, c_star: 1}
avoidance: {k_i: paper, k_i_margin: 2, detection_radius: 5}
