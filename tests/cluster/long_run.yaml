# One run far longer than the tests wait (about 20,000 simulated seconds, minutes of wall
# time), for sweep_slurm.sh to cancel with SIGTERM as a Slurm time limit would.
name: long_run
base: ../scenes/small.yaml
set: {time.duration: 20000, render.enabled: false}
axes:
  seed: [7]
slurm: {time: "00:05:00", cpus_per_task: 1, mem: 1G}
