domain: {min: [0, 0], max: [10, 10]}
grid: {resolution: 0.1}
time: {dt: 1e-300, duration: 1e300}
robots:
  poses: [[2, 2, 0]]
