domain: {min: [0, 0], max: [10, 10]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
robots:
  poses: [[2, 2, 0]]
#set safety.gamma=4
