domain: {min: [0, 0], max: [10, 10]}
grid: {resolution: 0.1}
time: {dt: 0.01, duration: 5}
robots:
  poses: [[2, 2, 0]]
render: {enabled: true, rate: 5, overview: true, robots: true, png: true, video: false, depth: true, tint_ground: true, codec: MJPG, camera: {width: 64, height: 48, mount_x: 0.2, mount_z: 0.3, pitch: 0.1}, overview_size: [100, 100], obstacle_mesh: ../tests/io/assets/triangle.obj}
physics: {substep_hz: 120, walls: true, wall_height: 0.4}
world: bullet
