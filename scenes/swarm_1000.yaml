# Swarm of 1000 robots (10 per 625 m^2; the paper has 5) among 200 cylinders
# of radius 1 m (the paper's 2 per 625 m^2) in a 250.00 x 250.00 m domain, safe mode,
# the supervisor, the Bullet world; the paper's sensing, coverage and avoidance parameters;
# robots placed uncongested from the seed (6 m apart where D holds them).
# Written by `scripts/swarm_scene.py 1000 --side 250`.
# Covering it takes far longer than the default duration; runs are about scale (docs/performance.md,
# "Swarms").
name: swarm_1000
seed: 1
mode: safe
world: bullet
domain: {min: [0, 0], max: [250.00, 250.00]}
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
  placement: {count: 1000, clearance: 3.5, margin: 1.0}
outputs:
  record_every: 1.0
  heatmap_times: []
  robot_heatmaps: false                              # per-robot pictures of so many robots
  plots: true
  pixels_per_metre: 8
render:
  robots: false                                      # 1 camera tile a robot would be unreadable
obstacles:
  - {centre: [81.66, 39.11], radius: 1, height: 1.0}
  - {centre: [162.13, 19.82], radius: 1, height: 1.0}
  - {centre: [133.83, 91.96], radius: 1, height: 1.0}
  - {centre: [16.27, 126.83], radius: 1, height: 1.0}
  - {centre: [11.22, 108.68], radius: 1, height: 1.0}
  - {centre: [19.18, 24.32], radius: 1, height: 1.0}
  - {centre: [106.43, 205.41], radius: 1, height: 1.0}
  - {centre: [32.46, 56.92], radius: 1, height: 1.0}
  - {centre: [156.35, 235.14], radius: 1, height: 1.0}
  - {centre: [143.97, 99.58], radius: 1, height: 1.0}
  - {centre: [242.16, 13.46], radius: 1, height: 1.0}
  - {centre: [213.18, 73.24], radius: 1, height: 1.0}
  - {centre: [37.49, 30.98], radius: 1, height: 1.0}
  - {centre: [77.89, 202.77], radius: 1, height: 1.0}
  - {centre: [46.46, 145.07], radius: 1, height: 1.0}
  - {centre: [159.17, 93.61], radius: 1, height: 1.0}
  - {centre: [136.75, 17.45], radius: 1, height: 1.0}
  - {centre: [16.66, 52.67], radius: 1, height: 1.0}
  - {centre: [169.38, 107.19], radius: 1, height: 1.0}
  - {centre: [79.28, 146.05], radius: 1, height: 1.0}
  - {centre: [113.48, 75.74], radius: 1, height: 1.0}
  - {centre: [197.42, 173.95], radius: 1, height: 1.0}
  - {centre: [62.05, 143.31], radius: 1, height: 1.0}
  - {centre: [131.20, 217.28], radius: 1, height: 1.0}
  - {centre: [181.44, 72.83], radius: 1, height: 1.0}
  - {centre: [243.12, 31.04], radius: 1, height: 1.0}
  - {centre: [104.86, 188.26], radius: 1, height: 1.0}
  - {centre: [39.39, 122.28], radius: 1, height: 1.0}
  - {centre: [11.64, 166.38], radius: 1, height: 1.0}
  - {centre: [190.08, 142.96], radius: 1, height: 1.0}
  - {centre: [173.04, 148.21], radius: 1, height: 1.0}
  - {centre: [144.65, 114.23], radius: 1, height: 1.0}
  - {centre: [208.63, 234.39], radius: 1, height: 1.0}
  - {centre: [118.63, 165.38], radius: 1, height: 1.0}
  - {centre: [16.92, 174.57], radius: 1, height: 1.0}
  - {centre: [161.19, 246.30], radius: 1, height: 1.0}
  - {centre: [204.19, 72.01], radius: 1, height: 1.0}
  - {centre: [96.90, 166.49], radius: 1, height: 1.0}
  - {centre: [16.50, 190.99], radius: 1, height: 1.0}
  - {centre: [98.17, 216.37], radius: 1, height: 1.0}
  - {centre: [21.82, 112.50], radius: 1, height: 1.0}
  - {centre: [203.54, 214.54], radius: 1, height: 1.0}
  - {centre: [70.49, 104.16], radius: 1, height: 1.0}
  - {centre: [90.26, 219.51], radius: 1, height: 1.0}
  - {centre: [237.60, 39.13], radius: 1, height: 1.0}
  - {centre: [45.35, 59.06], radius: 1, height: 1.0}
  - {centre: [59.40, 121.30], radius: 1, height: 1.0}
  - {centre: [146.92, 66.64], radius: 1, height: 1.0}
  - {centre: [3.01, 105.06], radius: 1, height: 1.0}
  - {centre: [92.84, 141.32], radius: 1, height: 1.0}
  - {centre: [236.46, 171.86], radius: 1, height: 1.0}
  - {centre: [128.81, 153.93], radius: 1, height: 1.0}
  - {centre: [223.29, 193.87], radius: 1, height: 1.0}
  - {centre: [98.53, 100.15], radius: 1, height: 1.0}
  - {centre: [27.47, 158.04], radius: 1, height: 1.0}
  - {centre: [53.36, 41.93], radius: 1, height: 1.0}
  - {centre: [85.65, 14.93], radius: 1, height: 1.0}
  - {centre: [2.06, 39.21], radius: 1, height: 1.0}
  - {centre: [26.96, 91.45], radius: 1, height: 1.0}
  - {centre: [8.27, 217.09], radius: 1, height: 1.0}
  - {centre: [153.06, 38.54], radius: 1, height: 1.0}
  - {centre: [64.06, 87.46], radius: 1, height: 1.0}
  - {centre: [91.58, 32.22], radius: 1, height: 1.0}
  - {centre: [210.84, 246.30], radius: 1, height: 1.0}
  - {centre: [116.63, 121.02], radius: 1, height: 1.0}
  - {centre: [86.29, 67.13], radius: 1, height: 1.0}
  - {centre: [205.90, 41.71], radius: 1, height: 1.0}
  - {centre: [7.68, 235.94], radius: 1, height: 1.0}
  - {centre: [131.95, 38.06], radius: 1, height: 1.0}
  - {centre: [135.62, 8.65], radius: 1, height: 1.0}
  - {centre: [131.91, 242.71], radius: 1, height: 1.0}
  - {centre: [214.38, 173.26], radius: 1, height: 1.0}
  - {centre: [43.09, 191.90], radius: 1, height: 1.0}
  - {centre: [133.02, 193.65], radius: 1, height: 1.0}
  - {centre: [83.10, 56.87], radius: 1, height: 1.0}
  - {centre: [201.63, 244.29], radius: 1, height: 1.0}
  - {centre: [211.75, 200.30], radius: 1, height: 1.0}
  - {centre: [203.31, 184.01], radius: 1, height: 1.0}
  - {centre: [57.78, 129.34], radius: 1, height: 1.0}
  - {centre: [8.87, 70.74], radius: 1, height: 1.0}
  - {centre: [65.76, 172.36], radius: 1, height: 1.0}
  - {centre: [237.30, 112.02], radius: 1, height: 1.0}
  - {centre: [232.51, 245.06], radius: 1, height: 1.0}
  - {centre: [236.93, 91.70], radius: 1, height: 1.0}
  - {centre: [56.23, 57.80], radius: 1, height: 1.0}
  - {centre: [50.39, 52.28], radius: 1, height: 1.0}
  - {centre: [155.52, 223.48], radius: 1, height: 1.0}
  - {centre: [208.75, 119.95], radius: 1, height: 1.0}
  - {centre: [162.63, 198.71], radius: 1, height: 1.0}
  - {centre: [186.53, 119.60], radius: 1, height: 1.0}
  - {centre: [241.03, 99.38], radius: 1, height: 1.0}
  - {centre: [100.74, 234.91], radius: 1, height: 1.0}
  - {centre: [180.30, 43.82], radius: 1, height: 1.0}
  - {centre: [33.25, 39.18], radius: 1, height: 1.0}
  - {centre: [37.96, 205.32], radius: 1, height: 1.0}
  - {centre: [243.16, 163.69], radius: 1, height: 1.0}
  - {centre: [34.22, 5.50], radius: 1, height: 1.0}
  - {centre: [131.54, 231.67], radius: 1, height: 1.0}
  - {centre: [108.72, 216.45], radius: 1, height: 1.0}
  - {centre: [205.23, 53.92], radius: 1, height: 1.0}
  - {centre: [63.95, 74.07], radius: 1, height: 1.0}
  - {centre: [34.24, 225.86], radius: 1, height: 1.0}
  - {centre: [89.03, 114.71], radius: 1, height: 1.0}
  - {centre: [145.50, 224.46], radius: 1, height: 1.0}
  - {centre: [105.47, 227.76], radius: 1, height: 1.0}
  - {centre: [125.41, 132.83], radius: 1, height: 1.0}
  - {centre: [110.27, 47.04], radius: 1, height: 1.0}
  - {centre: [2.97, 198.60], radius: 1, height: 1.0}
  - {centre: [180.40, 138.89], radius: 1, height: 1.0}
  - {centre: [82.19, 129.51], radius: 1, height: 1.0}
  - {centre: [28.10, 139.83], radius: 1, height: 1.0}
  - {centre: [191.98, 126.90], radius: 1, height: 1.0}
  - {centre: [140.19, 188.96], radius: 1, height: 1.0}
  - {centre: [226.47, 111.04], radius: 1, height: 1.0}
  - {centre: [152.68, 126.37], radius: 1, height: 1.0}
  - {centre: [127.99, 172.41], radius: 1, height: 1.0}
  - {centre: [113.28, 133.19], radius: 1, height: 1.0}
  - {centre: [119.60, 233.61], radius: 1, height: 1.0}
  - {centre: [174.01, 217.63], radius: 1, height: 1.0}
  - {centre: [233.78, 65.86], radius: 1, height: 1.0}
  - {centre: [139.64, 234.04], radius: 1, height: 1.0}
  - {centre: [31.92, 110.76], radius: 1, height: 1.0}
  - {centre: [19.85, 61.20], radius: 1, height: 1.0}
  - {centre: [19.99, 166.69], radius: 1, height: 1.0}
  - {centre: [194.85, 222.67], radius: 1, height: 1.0}
  - {centre: [39.99, 178.17], radius: 1, height: 1.0}
  - {centre: [164.42, 37.17], radius: 1, height: 1.0}
  - {centre: [219.18, 240.02], radius: 1, height: 1.0}
  - {centre: [56.02, 236.32], radius: 1, height: 1.0}
  - {centre: [99.97, 121.87], radius: 1, height: 1.0}
  - {centre: [245.51, 206.78], radius: 1, height: 1.0}
  - {centre: [41.72, 108.15], radius: 1, height: 1.0}
  - {centre: [128.84, 85.42], radius: 1, height: 1.0}
  - {centre: [50.15, 80.36], radius: 1, height: 1.0}
  - {centre: [179.65, 6.79], radius: 1, height: 1.0}
  - {centre: [6.45, 83.55], radius: 1, height: 1.0}
  - {centre: [17.82, 244.33], radius: 1, height: 1.0}
  - {centre: [27.78, 67.33], radius: 1, height: 1.0}
  - {centre: [68.53, 33.87], radius: 1, height: 1.0}
  - {centre: [142.37, 174.30], radius: 1, height: 1.0}
  - {centre: [24.01, 16.15], radius: 1, height: 1.0}
  - {centre: [19.81, 232.83], radius: 1, height: 1.0}
  - {centre: [22.60, 212.63], radius: 1, height: 1.0}
  - {centre: [113.63, 85.43], radius: 1, height: 1.0}
  - {centre: [131.62, 60.66], radius: 1, height: 1.0}
  - {centre: [78.75, 77.03], radius: 1, height: 1.0}
  - {centre: [125.02, 45.76], radius: 1, height: 1.0}
  - {centre: [87.36, 6.47], radius: 1, height: 1.0}
  - {centre: [63.61, 5.78], radius: 1, height: 1.0}
  - {centre: [48.61, 118.79], radius: 1, height: 1.0}
  - {centre: [231.92, 28.15], radius: 1, height: 1.0}
  - {centre: [203.45, 108.32], radius: 1, height: 1.0}
  - {centre: [123.77, 207.32], radius: 1, height: 1.0}
  - {centre: [171.18, 243.68], radius: 1, height: 1.0}
  - {centre: [86.31, 206.74], radius: 1, height: 1.0}
  - {centre: [175.85, 158.45], radius: 1, height: 1.0}
  - {centre: [101.56, 87.50], radius: 1, height: 1.0}
  - {centre: [15.38, 33.94], radius: 1, height: 1.0}
  - {centre: [64.88, 42.16], radius: 1, height: 1.0}
  - {centre: [71.36, 61.58], radius: 1, height: 1.0}
  - {centre: [74.09, 115.03], radius: 1, height: 1.0}
  - {centre: [66.76, 238.60], radius: 1, height: 1.0}
  - {centre: [241.27, 136.58], radius: 1, height: 1.0}
  - {centre: [78.15, 89.72], radius: 1, height: 1.0}
  - {centre: [2.26, 95.88], radius: 1, height: 1.0}
  - {centre: [24.08, 100.28], radius: 1, height: 1.0}
  - {centre: [12.25, 7.53], radius: 1, height: 1.0}
  - {centre: [146.05, 132.18], radius: 1, height: 1.0}
  - {centre: [186.63, 163.76], radius: 1, height: 1.0}
  - {centre: [12.77, 207.48], radius: 1, height: 1.0}
  - {centre: [221.42, 156.32], radius: 1, height: 1.0}
  - {centre: [182.53, 201.81], radius: 1, height: 1.0}
  - {centre: [36.27, 130.84], radius: 1, height: 1.0}
  - {centre: [199.95, 205.30], radius: 1, height: 1.0}
  - {centre: [169.99, 172.56], radius: 1, height: 1.0}
  - {centre: [139.40, 156.43], radius: 1, height: 1.0}
  - {centre: [156.05, 169.44], radius: 1, height: 1.0}
  - {centre: [122.37, 2.82], radius: 1, height: 1.0}
  - {centre: [183.25, 64.04], radius: 1, height: 1.0}
  - {centre: [181.42, 52.48], radius: 1, height: 1.0}
  - {centre: [184.00, 242.03], radius: 1, height: 1.0}
  - {centre: [123.51, 96.11], radius: 1, height: 1.0}
  - {centre: [190.67, 153.78], radius: 1, height: 1.0}
  - {centre: [38.27, 64.47], radius: 1, height: 1.0}
  - {centre: [168.22, 73.55], radius: 1, height: 1.0}
  - {centre: [129.07, 116.31], radius: 1, height: 1.0}
  - {centre: [116.72, 31.15], radius: 1, height: 1.0}
  - {centre: [221.84, 51.02], radius: 1, height: 1.0}
  - {centre: [242.62, 232.32], radius: 1, height: 1.0}
  - {centre: [203.77, 127.15], radius: 1, height: 1.0}
  - {centre: [58.92, 222.84], radius: 1, height: 1.0}
  - {centre: [2.88, 122.96], radius: 1, height: 1.0}
  - {centre: [36.61, 86.61], radius: 1, height: 1.0}
  - {centre: [2.43, 186.68], radius: 1, height: 1.0}
  - {centre: [208.42, 31.53], radius: 1, height: 1.0}
  - {centre: [229.89, 177.40], radius: 1, height: 1.0}
  - {centre: [223.79, 73.30], radius: 1, height: 1.0}
  - {centre: [247.70, 146.94], radius: 1, height: 1.0}
  - {centre: [69.69, 13.87], radius: 1, height: 1.0}
  - {centre: [72.26, 232.16], radius: 1, height: 1.0}
