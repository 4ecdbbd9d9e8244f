# The paper scene over its six seeds with the paper's controller and the two baselines
# (isotropic disk footprint; boustrophedon lanes): 18 runs, the README's comparison table.
#   covsim sweep scenes/sweeps/panagou2015_baselines.yaml --jobs 2
#   covsim report output/sweeps/panagou2015_baselines
name: panagou2015_baselines
base: ../panagou2015.yaml
combine: product
set:
  render.enabled: false
  time.duration: 600
axes:
  controller: [paper, isotropic, lawnmower]
  seed: {from: 1, to: 6}
slurm:
  time: "00:30:00"
  cpus_per_task: 1
  mem: 2G
